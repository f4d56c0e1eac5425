#include "solver/mps/sparse_spd_solver.hpp"

#include "solver/common/error.hpp"
#include "solver/mps/paired_component_operator.hpp"
#include "solver/mps/two_level_preconditioner.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

namespace rbc::mps {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Eigen's CG stops at ||r|| <= tol ||b||: the tolerance that makes that the bound
/// relative_tolerance * reference_norm, clamped to [1e-13, 0.5].
double tolerance_relative_to_b(double relative_tolerance, double reference_norm, double b_norm) {
  return b_norm > 0.0 ? std::clamp(relative_tolerance * reference_norm / b_norm, 1e-13, 0.5) : relative_tolerance;
}

/// Fills the report from a finished CG; NumericalError if it did not converge.
template <typename Cg>
void report_cg(const Cg& cg, double b_norm, double reference_norm, SpdSolverMethod method, const char* what,
               double relative_tolerance, SpdSolveReport& report) {
  report.iterations = static_cast<int>(cg.iterations());
  report.relative_residual = reference_norm > 0.0 ? cg.error() * b_norm / reference_norm : cg.error();
  rbc::ensure_numerics(cg.info() == Eigen::Success, "conjugate gradients (", to_string(method), what,
                       ") did not converge: relative residual ", report.relative_residual, " after ", cg.iterations(),
                       " iterations (tolerance ", relative_tolerance, ")");
}
} // namespace

std::string to_string(SpdSolverMethod m) {
  switch (m) {
  case SpdSolverMethod::jacobi_cg: return "jacobi_cg";
  case SpdSolverMethod::incomplete_cholesky_cg: return "incomplete_cholesky_cg";
  case SpdSolverMethod::cholmod: return "cholmod";
  case SpdSolverMethod::two_level_cg: return "two_level_cg";
  case SpdSolverMethod::automatic: return "automatic";
  }
  return "unknown";
}

struct SparseSpdSolver::Impl {
  using JacobiCg = Eigen::ConjugateGradient<SymmetricCsrMatrix, Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<double>>;
  using IcCg = Eigen::ConjugateGradient<SparseMatrixRM, Eigen::Lower | Eigen::Upper,
                                        Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>>>;
  using Cholmod = Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>;
  std::optional<JacobiCg> jacobi;
  std::optional<IcCg> ic;
  std::optional<Cholmod> cholmod;
  using TwoLevelCg = Eigen::ConjugateGradient<SymmetricCsrMatrix, Eigen::Lower | Eigen::Upper, TwoLevelPreconditioner>;
  std::optional<TwoLevelCg> two_level;
  // Both components in one CG, with the scalar preconditioner of set_matrix applied to each.
  using PairedJacobiCg = Eigen::ConjugateGradient<PairedComponentOperator, Eigen::Lower | Eigen::Upper,
                                                  PairedComponentPreconditioner<Eigen::DiagonalPreconditioner<double>>>;
  using PairedTwoLevelCg = Eigen::ConjugateGradient<PairedComponentOperator, Eigen::Lower | Eigen::Upper,
                                                    PairedComponentPreconditioner<TwoLevelPreconditioner>>;
  std::optional<PairedJacobiCg> paired_jacobi;
  std::optional<PairedTwoLevelCg> paired_two_level;
  PairedComponentOperator paired_operator;
  std::shared_ptr<const std::vector<int>> aggregates;
  int aggregate_count = 0;
  Eigen::SparseMatrix<double> column_major;
  SparseMatrixRM sorted;             ///< incomplete Cholesky's copy of A (it needs sorted rows)
  SymmetricCsrMatrix owned;          ///< the copy set_matrix(const SparseMatrixRM&) makes
  const SymmetricCsrMatrix* a = nullptr;
  // Two-level coarse-level reuse: its age in set_matrix calls (-1: none yet), the most iterations a
  // solve took while it was fresh, and whether a later solve asked for a rebuild.
  int coarse_age = -1;
  int fresh_iterations = 0;
  bool rebuild_coarse = false;
  void note_two_level_solve(int iterations, double ratio);
};

void SparseSpdSolver::Impl::note_two_level_solve(int iterations, double ratio) {
  if (coarse_age == 0) fresh_iterations = std::max(fresh_iterations, iterations);
  else if (iterations > ratio * std::max(fresh_iterations, 1)) rebuild_coarse = true;
}

SparseSpdSolver::SparseSpdSolver(SpdSolverSettings settings) : settings_(settings), impl_(std::make_unique<Impl>()) {
  rbc::require(settings.relative_tolerance > 0.0 && settings.relative_tolerance < 1.0,
               "solver: relative_tolerance must be in (0, 1), got ", settings.relative_tolerance);
  rbc::require(settings.max_iterations > 0, "solver: max_iterations must be > 0, got ", settings.max_iterations);
  rbc::require(settings.two_level_coarse_reuse >= 1, "solver: two_level_coarse_reuse must be >= 1, got ",
               settings.two_level_coarse_reuse);
  rbc::require(settings.two_level_rebuild_iteration_ratio >= 1.0,
               "solver: two_level_rebuild_iteration_ratio must be >= 1, got ", settings.two_level_rebuild_iteration_ratio);
}
SparseSpdSolver::~SparseSpdSolver() = default;
SparseSpdSolver::SparseSpdSolver(SparseSpdSolver&&) noexcept = default;
SparseSpdSolver& SparseSpdSolver::operator=(SparseSpdSolver&&) noexcept = default;

void SparseSpdSolver::set_aggregates(std::vector<int> aggregate_of, int count) {
  impl_->aggregates = std::make_shared<const std::vector<int>>(std::move(aggregate_of));
  impl_->aggregate_count = count;
}

void SparseSpdSolver::set_matrix(const SparseMatrixRM& a) {
  impl_->owned = SymmetricCsrMatrix(a);
  set_matrix(impl_->owned);
}

void SparseSpdSolver::set_matrix(const SymmetricCsrMatrix& a) {
  const auto t0 = std::chrono::steady_clock::now();
  impl_->a = &a;
  active_ = settings_.method;
  if (active_ == SpdSolverMethod::automatic)
    active_ = a.rows() >= settings_.automatic_threshold_unknowns ? SpdSolverMethod::two_level_cg : SpdSolverMethod::jacobi_cg;
  switch (active_) {
  case SpdSolverMethod::jacobi_cg:
    if (!impl_->jacobi) impl_->jacobi.emplace();
    impl_->jacobi->setTolerance(settings_.relative_tolerance);
    impl_->jacobi->setMaxIterations(settings_.max_iterations);
    impl_->jacobi->compute(a);
    break;
  case SpdSolverMethod::incomplete_cholesky_cg:
    if (!impl_->ic) impl_->ic.emplace();
    impl_->ic->setTolerance(settings_.relative_tolerance);
    impl_->ic->setMaxIterations(settings_.max_iterations);
    impl_->sorted = a.sorted();
    impl_->ic->compute(impl_->sorted);
    rbc::ensure_numerics(impl_->ic->info() == Eigen::Success, "incomplete Cholesky factorisation failed");
    break;
  case SpdSolverMethod::two_level_cg:
    rbc::ensure_numerics(impl_->aggregates && static_cast<Eigen::Index>(impl_->aggregates->size()) == a.rows(),
                         "two_level_cg: set_aggregates() must give one aggregate per unknown");
    if (!impl_->two_level) impl_->two_level.emplace();
    impl_->two_level->setMaxIterations(settings_.max_iterations);
    {
      auto& preconditioner = impl_->two_level->preconditioner();
      const bool keep = impl_->coarse_age >= 0 && impl_->coarse_age + 1 < settings_.two_level_coarse_reuse &&
                        !impl_->rebuild_coarse && preconditioner.rows() == a.rows();
      if (keep) {
        ++impl_->coarse_age;
      } else {
        preconditioner.set_aggregates(impl_->aggregates, impl_->aggregate_count);
        impl_->coarse_age = 0;
        impl_->fresh_iterations = 0;
        impl_->rebuild_coarse = false;
      }
      preconditioner.keep_coarse_level(keep);
    }
    impl_->two_level->compute(a);
    rbc::ensure_numerics(impl_->two_level->preconditioner().info() == Eigen::Success, "two-level coarse factorisation failed");
    break;
  case SpdSolverMethod::cholmod:
    if (!impl_->cholmod) impl_->cholmod.emplace();
    impl_->column_major = a.sorted();  // symmetric: same entries, CHOLMOD wants CSC
    impl_->cholmod->compute(impl_->column_major);
    rbc::ensure_numerics(impl_->cholmod->info() == Eigen::Success, "CHOLMOD factorisation failed (matrix not SPD?)");
    break;
  case SpdSolverMethod::automatic: break;  // resolved above
  }
  setup_s_ = seconds_since(t0);
}

SpdSolveReport SparseSpdSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) { return solve(b, x, b.norm()); }

SpdSolveReport SparseSpdSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, double reference_norm) {
  rbc::ensure_numerics(impl_->a != nullptr, "SparseSpdSolver::solve called before set_matrix");
  const double bn = b.norm();
  const double tolerance = tolerance_relative_to_b(settings_.relative_tolerance, reference_norm, bn);
  SpdSolveReport report;
  report.setup_s = setup_s_;
  const auto t0 = std::chrono::steady_clock::now();
  auto run_cg = [&](auto& cg) {
    cg.setTolerance(tolerance);
    x = cg.solveWithGuess(b, x);
    report_cg(cg, bn, reference_norm, active_, "", settings_.relative_tolerance, report);
  };
  switch (active_) {
  case SpdSolverMethod::automatic: break;  // resolved in set_matrix
  case SpdSolverMethod::jacobi_cg: run_cg(*impl_->jacobi); break;
  case SpdSolverMethod::incomplete_cholesky_cg: run_cg(*impl_->ic); break;
  case SpdSolverMethod::two_level_cg:
    run_cg(*impl_->two_level);
    report.coarse_level_age = impl_->coarse_age;
    impl_->note_two_level_solve(report.iterations, settings_.two_level_rebuild_iteration_ratio);
    break;
  case SpdSolverMethod::cholmod: {
    x = impl_->cholmod->solve(b);
    report.relative_residual = reference_norm > 0.0 ? (b - *impl_->a * x).norm() / reference_norm : 0.0;
    rbc::ensure_numerics(impl_->cholmod->info() == Eigen::Success, "CHOLMOD solve failed");
    break;
  }
  }
  report.solve_s = seconds_since(t0);
  return report;
}

SpdSolveReport SparseSpdSolver::solve_paired(const Eigen::Matrix2Xd& b, Eigen::Matrix2Xd& x, double reference_norm) {
  rbc::ensure_numerics(impl_->a != nullptr, "SparseSpdSolver::solve_paired called before set_matrix");
  rbc::ensure_numerics(b.cols() == impl_->a->rows() && x.cols() == b.cols(), "SparseSpdSolver::solve_paired: ",
                       b.cols(), " right-hand-side and ", x.cols(), " guess columns for ", impl_->a->rows(), " unknowns");
  if (active_ != SpdSolverMethod::jacobi_cg && active_ != SpdSolverMethod::two_level_cg) {
    SpdSolveReport report;
    double residual2 = 0.0;
    for (int c = 0; c < 2; ++c) {
      Eigen::VectorXd xc = x.row(c).transpose();
      const SpdSolveReport rc = solve(b.row(c).transpose(), xc, reference_norm);
      x.row(c) = xc.transpose();
      report.iterations += rc.iterations;
      report.solve_s += rc.solve_s;
      residual2 += rc.relative_residual * rc.relative_residual;
    }
    report.setup_s = setup_s_;
    report.relative_residual = std::sqrt(residual2);
    return report;
  }
  const Eigen::Map<const Eigen::VectorXd> bv(b.data(), b.size());
  Eigen::Map<Eigen::VectorXd> xv(x.data(), x.size());
  const double bn = bv.norm();
  const double tolerance = tolerance_relative_to_b(settings_.relative_tolerance, reference_norm, bn);
  SpdSolveReport report;
  report.setup_s = setup_s_;
  const auto t0 = std::chrono::steady_clock::now();
  impl_->paired_operator = PairedComponentOperator(*impl_->a);
  auto run_cg = [&](auto& cg, const auto& scalar_preconditioner) {
    cg.setMaxIterations(settings_.max_iterations);
    cg.setTolerance(tolerance);
    cg.preconditioner().set_scalar(&scalar_preconditioner);
    cg.compute(impl_->paired_operator);
    const Eigen::VectorXd guess = xv;
    xv = cg.solveWithGuess(bv, guess);
    report_cg(cg, bn, reference_norm, active_, ", both components", settings_.relative_tolerance, report);
  };
  if (active_ == SpdSolverMethod::jacobi_cg) {
    if (!impl_->paired_jacobi) impl_->paired_jacobi.emplace();
    run_cg(*impl_->paired_jacobi, impl_->jacobi->preconditioner());
  } else {
    if (!impl_->paired_two_level) impl_->paired_two_level.emplace();
    run_cg(*impl_->paired_two_level, impl_->two_level->preconditioner());
    report.coarse_level_age = impl_->coarse_age;
    impl_->note_two_level_solve(report.iterations, settings_.two_level_rebuild_iteration_ratio);
  }
  report.solve_s = seconds_since(t0);
  return report;
}

int spatial_aggregates(const Eigen::Matrix2Xd& position_m, const std::vector<int>& particle_of_unknown, double length_m,
                       double height_m, std::vector<int>& aggregate) {
  const auto m = particle_of_unknown.size();
  aggregate.assign(m, 0);
  if (m == 0) return 0;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (int k : particle_of_unknown) {
    lo = lo.cwiseMin(position_m.col(k));
    hi = hi.cwiseMax(position_m.col(k));
  }
  // Bins are aligned to x = 0 and y = 0 rather than to the lowest particle, so that they do not
  // move with it: ChannelLattice's rows sit at half-integer d0 above the wall plane y = 0, and
  // one-d0 layers are then centred on them whatever the jitter.
  const bool layers = std::isinf(length_m);
  const double x0 = layers ? 0.0 : std::floor(lo.x() / length_m) * length_m;
  const double y0 = std::floor(lo.y() / height_m) * height_m;
  const int columns = layers ? 1 : static_cast<int>((hi.x() - x0) / length_m) + 1;
  const int rows = static_cast<int>((hi.y() - y0) / height_m) + 1;
  int count = 0;
  for (std::size_t u = 0; u < m; ++u) {
    const Eigen::Vector2d r = position_m.col(particle_of_unknown[u]);
    const int row = std::min(static_cast<int>((r.y() - y0) / height_m), rows - 1);
    const int column = layers ? 0 : std::min(static_cast<int>((r.x() - x0) / length_m), columns - 1);
    aggregate[u] = row * columns + column;
    count = std::max(count, aggregate[u] + 1);
  }
  std::vector<int> dense(static_cast<std::size_t>(count), -1);
  int used = 0;
  for (auto& g : aggregate) {
    if (dense[static_cast<std::size_t>(g)] < 0) dense[static_cast<std::size_t>(g)] = used++;
    g = dense[static_cast<std::size_t>(g)];
  }
  return used;
}

void require_aggregate_bins(const char* owner, double length_over_d0, double height_over_d0) {
  rbc::require(height_over_d0 >= 0.5 && height_over_d0 <= 100.0, owner,
               ": aggregate_height_over_d0 must be in [0.5, 100], got ", height_over_d0);
  rbc::require((length_over_d0 >= 0.5 && length_over_d0 <= 100.0) ||
                   length_over_d0 == std::numeric_limits<double>::infinity(),
               owner, ": aggregate_length_over_d0 must be in [0.5, 100] or infinity (layers), got ", length_over_d0);
}

void SymmetricPairAssembler::reset(int n_unknowns) {
  diagonal_.assign(static_cast<std::size_t>(n_unknowns), 0.0);
  off_diagonal_count_.assign(static_cast<std::size_t>(n_unknowns) + 1, 0);
  pairs_.clear();
}

void SymmetricPairAssembler::build(SymmetricCsrMatrix& a) {
  const auto n = diagonal_.size();
  // Row r starts with its diagonal, then its off-diagonal entries in the order the pairs come:
  // one scattered pass over the pairs, and none over the matrix to sort its rows.
  a.outer_.resize(n + 1);
  a.outer_[0] = 0;
  for (std::size_t r = 0; r < n; ++r) a.outer_[r + 1] = a.outer_[r] + 1 + off_diagonal_count_[r + 1];
  const auto nnz = static_cast<std::size_t>(a.outer_[n]);
  a.inner_.resize(nnz);
  a.value_.resize(nnz);
  fill_.resize(n);
  for (std::size_t r = 0; r < n; ++r) {
    const auto d = static_cast<std::size_t>(a.outer_[r]);
    a.inner_[d] = static_cast<int>(r);
    a.value_[d] = diagonal_[r];
    fill_[r] = a.outer_[r] + 1;
  }
  for (const auto& e : pairs_) {
    auto k = static_cast<std::size_t>(fill_[static_cast<std::size_t>(e.i)]++);
    a.inner_[k] = e.j;
    a.value_[k] = e.v;
    k = static_cast<std::size_t>(fill_[static_cast<std::size_t>(e.j)]++);
    a.inner_[k] = e.i;
    a.value_[k] = e.v;
  }
}

SymmetricCsrMatrix::SymmetricCsrMatrix(const SparseMatrixRM& a) {
  SparseMatrixRM compressed = a;
  compressed.makeCompressed();
  const auto n = static_cast<std::size_t>(compressed.rows());
  outer_.assign(compressed.outerIndexPtr(), compressed.outerIndexPtr() + n + 1);
  inner_.assign(compressed.innerIndexPtr(), compressed.innerIndexPtr() + compressed.nonZeros());
  value_.assign(compressed.valuePtr(), compressed.valuePtr() + compressed.nonZeros());
}

SparseMatrixRM SymmetricCsrMatrix::sorted() const {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(value_.size());
  for (Eigen::Index r = 0; r < rows(); ++r)
    for (InnerIterator it(*this, r); it; ++it) t.emplace_back(static_cast<int>(r), static_cast<int>(it.col()), it.value());
  SparseMatrixRM a(rows(), cols());
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

} // namespace rbc::mps
