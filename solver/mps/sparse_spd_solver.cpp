#include "solver/mps/sparse_spd_solver.hpp"

#include "solver/common/error.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>

#include <chrono>
#include <optional>

namespace rbc::mps {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
} // namespace

std::string to_string(SpdSolverMethod m) {
  switch (m) {
  case SpdSolverMethod::jacobi_cg: return "jacobi_cg";
  case SpdSolverMethod::incomplete_cholesky_cg: return "incomplete_cholesky_cg";
  case SpdSolverMethod::cholmod: return "cholmod";
  }
  return "unknown";
}

struct SparseSpdSolver::Impl {
  using JacobiCg = Eigen::ConjugateGradient<SparseMatrixRM, Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<double>>;
  using IcCg = Eigen::ConjugateGradient<SparseMatrixRM, Eigen::Lower | Eigen::Upper,
                                        Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>>>;
  using Cholmod = Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>;
  std::optional<JacobiCg> jacobi;
  std::optional<IcCg> ic;
  std::optional<Cholmod> cholmod;
  Eigen::SparseMatrix<double> column_major;
  const SparseMatrixRM* a = nullptr;
};

SparseSpdSolver::SparseSpdSolver(SpdSolverSettings settings) : settings_(settings), impl_(std::make_unique<Impl>()) {
  rbc::require(settings.relative_tolerance > 0.0 && settings.relative_tolerance < 1.0,
               "solver: relative_tolerance must be in (0, 1), got ", settings.relative_tolerance);
  rbc::require(settings.max_iterations > 0, "solver: max_iterations must be > 0, got ", settings.max_iterations);
}
SparseSpdSolver::~SparseSpdSolver() = default;
SparseSpdSolver::SparseSpdSolver(SparseSpdSolver&&) noexcept = default;
SparseSpdSolver& SparseSpdSolver::operator=(SparseSpdSolver&&) noexcept = default;

void SparseSpdSolver::set_matrix(const SparseMatrixRM& a) {
  const auto t0 = std::chrono::steady_clock::now();
  impl_->a = &a;
  switch (settings_.method) {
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
    impl_->ic->compute(a);
    rbc::ensure_numerics(impl_->ic->info() == Eigen::Success, "incomplete Cholesky factorisation failed");
    break;
  case SpdSolverMethod::cholmod:
    if (!impl_->cholmod) impl_->cholmod.emplace();
    impl_->column_major = a;  // symmetric: same entries, CHOLMOD wants CSC
    impl_->cholmod->compute(impl_->column_major);
    rbc::ensure_numerics(impl_->cholmod->info() == Eigen::Success, "CHOLMOD factorisation failed (matrix not SPD?)");
    break;
  }
  setup_s_ = seconds_since(t0);
}

SpdSolveReport SparseSpdSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  rbc::ensure_numerics(impl_->a != nullptr, "SparseSpdSolver::solve called before set_matrix");
  SpdSolveReport report;
  report.setup_s = setup_s_;
  const auto t0 = std::chrono::steady_clock::now();
  auto run_cg = [&](auto& cg) {
    x = cg.solveWithGuess(b, x);
    report.iterations = static_cast<int>(cg.iterations());
    report.relative_residual = cg.error();
    rbc::ensure_numerics(cg.info() == Eigen::Success, "conjugate gradients (", to_string(settings_.method),
                         ") did not converge: relative residual ", cg.error(), " after ", cg.iterations(),
                         " iterations (tolerance ", settings_.relative_tolerance, ")");
  };
  switch (settings_.method) {
  case SpdSolverMethod::jacobi_cg: run_cg(*impl_->jacobi); break;
  case SpdSolverMethod::incomplete_cholesky_cg: run_cg(*impl_->ic); break;
  case SpdSolverMethod::cholmod: {
    x = impl_->cholmod->solve(b);
    const double bn = b.norm();
    report.relative_residual = bn > 0.0 ? (b - *impl_->a * x).norm() / bn : 0.0;
    rbc::ensure_numerics(impl_->cholmod->info() == Eigen::Success, "CHOLMOD solve failed");
    break;
  }
  }
  report.solve_s = seconds_since(t0);
  return report;
}

void SymmetricPairAssembler::reset(int n_unknowns) {
  diagonal_.assign(static_cast<std::size_t>(n_unknowns), 0.0);
  pairs_.clear();
}

void SymmetricPairAssembler::build(SparseMatrixRM& a) const {
  const int n = static_cast<int>(diagonal_.size());
  std::vector<int> count(static_cast<std::size_t>(n) + 1, 0);
  for (int i = 0; i < n; ++i) count[static_cast<std::size_t>(i) + 1] = 1;
  for (const auto& e : pairs_) {
    ++count[static_cast<std::size_t>(e.i) + 1];
    ++count[static_cast<std::size_t>(e.j) + 1];
  }
  for (int i = 0; i < n; ++i) count[static_cast<std::size_t>(i) + 1] += count[static_cast<std::size_t>(i)];
  const int nnz = count[static_cast<std::size_t>(n)];
  a.resize(n, n);
  a.resizeNonZeros(nnz);
  int* outer = a.outerIndexPtr();
  int* inner = a.innerIndexPtr();
  double* values = a.valuePtr();
  std::vector<int> fill(count.begin(), count.end() - 1);
  for (int i = 0; i < n; ++i) {
    outer[i] = count[static_cast<std::size_t>(i)];
    const int k = fill[static_cast<std::size_t>(i)]++;
    inner[k] = i;
    values[k] = diagonal_[static_cast<std::size_t>(i)];
  }
  outer[n] = nnz;
  for (const auto& e : pairs_) {
    int k = fill[static_cast<std::size_t>(e.i)]++;
    inner[k] = e.j;
    values[k] = e.v;
    k = fill[static_cast<std::size_t>(e.j)]++;
    inner[k] = e.i;
    values[k] = e.v;
  }
  // Insertion sort of each short row by column (merging is not needed: pairs are unique).
  for (int i = 0; i < n; ++i) {
    for (int k = outer[i] + 1; k < outer[i + 1]; ++k) {
      const int c = inner[k];
      const double v = values[k];
      int m = k - 1;
      while (m >= outer[i] && inner[m] > c) {
        inner[m + 1] = inner[m];
        values[m + 1] = values[m];
        --m;
      }
      inner[m + 1] = c;
      values[m + 1] = v;
    }
  }
}

} // namespace rbc::mps
