#pragma once
// Two-level additive preconditioner for Eigen's ConjugateGradient:
//   M^-1 r = D^-1 r + P A_c^-1 P^T r,   A_c = P^T A P,
// with D the diagonal of A (Jacobi) and P the piecewise-constant prolongation from spatial
// aggregates of particles (the caller assigns each unknown an aggregate: by default in the MPS
// core a layer one particle row high across the period, which holds every function of y, the
// content that dominates a channel flow's sources; or a square of ~4 d0 for flows with long
// waves along x). The coarse level removes the long-wavelength error that Jacobi-CG needs O(N^1/2)
// iterations for on the pressure Poisson equation, so the iteration count stays flat as the
// domain grows, for the error the coarse space holds (layers: none along x; BENCHMARKS.md) (aggregation-based two-level methods: e.g. Notay, ETNA 37:123, 2010; Vanek,
// Mandel & Brezina, Computing 56:179, 1996 for the smoothed variant). The coarse matrix is
// factorised with CHOLMOD's simplicial LDL^T in AMD order: its triangular solves, one per CG
// iteration, took 0.16 ms at 6,400 coarse unknowns against 0.29 ms for Eigen's SimplicialLDLT
// (BENCHMARKS.md, 2026-12-23); AMD only, since CHOLMOD's METIS ordering draws from the process's
// rand() (solver/rbc/cholmod_analysis_lock.hpp). A relative shift of 1e-10 on the diagonal keeps
// the singular Neumann case factorisable (the residuals CG feeds it then have zero mean).
#include <Eigen/CholmodSupport>
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <memory>
#include <vector>

namespace rbc::mps {

/// Rectangular bins, `length_m` along x by `height_m` along y, over the given particles' current
/// positions, renumbered densely (empty bins dropped): the aggregates of TwoLevelPreconditioner.
/// Returns the count. length_m = infinity makes each bin a layer across the whole x extent.
int spatial_aggregates(const Eigen::Matrix2Xd& position_m, const std::vector<int>& particle_of_unknown, double length_m,
                       double height_m, std::vector<int>& aggregate_of_unknown);

/// InputError naming `owner` unless the bin height (in d0) is in [0.5, 100] and the length is in
/// [0.5, 100] or +infinity (layers).
void require_aggregate_bins(const char* owner, double length_over_d0, double height_over_d0);

class TwoLevelPreconditioner {
public:
  TwoLevelPreconditioner() {
    solver_.cholmod().nmethods = 1;
    solver_.cholmod().method[0].ordering = CHOLMOD_AMD;
  }

  /// Aggregate of each unknown in [0, count); must be set before compute().
  void set_aggregates(std::shared_ptr<const std::vector<int>> aggregate_of, int count) {
    aggregate_of_ = std::move(aggregate_of);
    count_ = count;
  }

  template <typename MatrixType> TwoLevelPreconditioner& analyzePattern(const MatrixType&) { return *this; }
  template <typename MatrixType> TwoLevelPreconditioner& factorize(const MatrixType& a) { return compute(a); }
  /// If set, the next compute() renews only the Jacobi part D^-1 and keeps the coarse level (the
  /// aggregates and A_c of an earlier matrix of the same size). M^-1 = D^-1 + P A_c,old^-1 P^T stays
  /// symmetric positive definite, so CG still converges to its tolerance; the coarse level only
  /// weakens as the particles move away from the aggregates it was built on.
  void keep_coarse_level(bool keep) { keep_coarse_ = keep; }
  [[nodiscard]] Eigen::Index rows() const { return inverse_diagonal_.size(); }

  template <typename MatrixType> TwoLevelPreconditioner& compute(const MatrixType& a) {
    const auto n = a.rows();
    if (keep_coarse_ && inverse_diagonal_.size() == n) {
      for (Eigen::Index r = 0; r < a.outerSize(); ++r)
        for (typename MatrixType::InnerIterator it(a, r); it; ++it)
          if (it.row() == it.col()) {
            inverse_diagonal_[it.row()] = 1.0 / it.value();
            break;  // SymmetricCsrMatrix stores it first
          }
      return *this;
    }
    inverse_diagonal_.resize(n);
    info_ = Eigen::Success;
    if (n == 0) return *this;  // nothing to factorise (CHOLMOD refuses a 0 x 0 matrix)
    const std::vector<int>& agg = *aggregate_of_;
    // Each row touches only a few aggregates: sum its entries per aggregate first, so the
    // triplet list is a few entries per row rather than one per non-zero.
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(static_cast<std::size_t>(n) * 6);
    std::vector<int> local_aggregate;
    std::vector<double> local_sum;
    for (Eigen::Index r = 0; r < a.outerSize(); ++r) {
      local_aggregate.clear();
      local_sum.clear();
      for (typename MatrixType::InnerIterator it(a, r); it; ++it) {
        if (it.row() == it.col()) inverse_diagonal_[it.row()] = 1.0 / it.value();
        const int g = agg[static_cast<std::size_t>(it.index())];
        std::size_t slot = 0;
        while (slot < local_aggregate.size() && local_aggregate[slot] != g) ++slot;
        if (slot == local_aggregate.size()) {
          local_aggregate.push_back(g);
          local_sum.push_back(0.0);
        }
        local_sum[slot] += it.value();
      }
      const int row_aggregate = agg[static_cast<std::size_t>(r)];
      for (std::size_t slot = 0; slot < local_aggregate.size(); ++slot)
        t.emplace_back(row_aggregate, local_aggregate[slot], local_sum[slot]);
    }
    Eigen::SparseMatrix<double> coarse(count_, count_);
    coarse.setFromTriplets(t.begin(), t.end());
    const double shift = 1e-10 * coarse.diagonal().cwiseAbs().mean();
    for (int c = 0; c < count_; ++c) coarse.coeffRef(c, c) += shift;
    solver_.compute(coarse);
    info_ = solver_.info();
    return *this;
  }

  /// solve() and solve_interleaved() are const but write to the factor's CHOLMOD workspace (its
  /// cholmod_common): one object must not be used by two threads at once.
  template <typename Rhs> Eigen::VectorXd solve(const Rhs& r) const {
    if (r.size() == 0) return Eigen::VectorXd();
    const std::vector<int>& agg = *aggregate_of_;
    Eigen::VectorXd restricted = Eigen::VectorXd::Zero(count_);
    for (Eigen::Index i = 0; i < r.size(); ++i) restricted[agg[static_cast<std::size_t>(i)]] += r[i];
    const Eigen::VectorXd coarse = solver_.solve(restricted);
    Eigen::VectorXd z = inverse_diagonal_.cwiseProduct(r);
    for (Eigen::Index i = 0; i < r.size(); ++i) z[i] += coarse[agg[static_cast<std::size_t>(i)]];
    return z;
  }

  /// The same for both components of an interleaved vector (x of unknown u at 2u, y at 2u+1),
  /// with one coarse solve for the two (PairedComponentOperator's layout).
  [[nodiscard]] Eigen::VectorXd solve_interleaved(const Eigen::Ref<const Eigen::VectorXd>& r) const {
    if (r.size() == 0) return Eigen::VectorXd();
    const std::vector<int>& agg = *aggregate_of_;
    const Eigen::Index m = r.size() / 2;
    Eigen::Matrix<double, Eigen::Dynamic, 2> restricted = Eigen::Matrix<double, Eigen::Dynamic, 2>::Zero(count_, 2);
    for (Eigen::Index i = 0; i < m; ++i) {
      const int g = agg[static_cast<std::size_t>(i)];
      restricted(g, 0) += r[2 * i];
      restricted(g, 1) += r[2 * i + 1];
    }
    const Eigen::Matrix<double, Eigen::Dynamic, 2> coarse = solver_.solve(restricted);
    Eigen::VectorXd z(r.size());
    for (Eigen::Index i = 0; i < m; ++i) {
      const int g = agg[static_cast<std::size_t>(i)];
      z[2 * i] = inverse_diagonal_[i] * r[2 * i] + coarse(g, 0);
      z[2 * i + 1] = inverse_diagonal_[i] * r[2 * i + 1] + coarse(g, 1);
    }
    return z;
  }

  [[nodiscard]] Eigen::ComputationInfo info() const { return info_; }

private:
  std::shared_ptr<const std::vector<int>> aggregate_of_;
  int count_ = 0;
  bool keep_coarse_ = false;
  Eigen::VectorXd inverse_diagonal_;
  Eigen::CholmodSimplicialLDLT<Eigen::SparseMatrix<double>> solver_;
  Eigen::ComputationInfo info_ = Eigen::Success;
};

} // namespace rbc::mps
