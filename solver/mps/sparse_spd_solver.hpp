#pragma once
// Solves the symmetric positive-definite systems of the MPS step (implicit viscosity, pressure
// Poisson equation) with one of three library solvers, chosen by measurement (see
// solver/mps/BENCHMARKS.md): Eigen's conjugate gradients with a Jacobi or an incomplete-
// Cholesky preconditioner, warm-started from the caller's guess, or a CHOLMOD supernodal
// Cholesky factorisation (SuiteSparse, through Eigen) as the direct reference.
#include "solver/mps/symmetric_csr_matrix.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <memory>
#include <string>
#include <vector>

namespace rbc::mps {

enum class SpdSolverMethod {
  jacobi_cg,              ///< Eigen CG, diagonal preconditioner
  incomplete_cholesky_cg, ///< Eigen CG, Eigen IncompleteCholesky (natural ordering)
  cholmod,                ///< CHOLMOD supernodal Cholesky (direct)
  two_level_cg,           ///< Eigen CG, Jacobi + aggregation coarse level (needs set_aggregates)
  automatic,              ///< jacobi_cg below automatic_threshold_unknowns, two_level_cg above
};

[[nodiscard]] std::string to_string(SpdSolverMethod m);

struct SpdSolverSettings {
  SpdSolverMethod method = SpdSolverMethod::jacobi_cg;
  /// Stop when ||b - A x|| <= relative_tolerance ||b|| (Eigen's CG criterion).
  double relative_tolerance = 1.0e-6;
  int max_iterations = 5000;
  /// For `automatic`: measured break-even of one- and two-level CG on this machine with the
  /// earlier square aggregates (at 2.9k particles Jacobi-CG was ~15 % cheaper per step, from ~10k
  /// on the two-level method won; BENCHMARKS.md). With layer aggregates two-level CG is cheaper at
  /// every size measured, and the MPS core's defaults name it directly.
  int automatic_threshold_unknowns = 8000;
  /// two_level_cg: the coarse level (aggregates, coarse matrix, its factor) is kept for up to this many
  /// set_matrix calls, with the Jacobi part renewed at every call; 1 rebuilds it at every call. The
  /// coarse set-up was 14 % of the step at 102k particles, and a coarse level 10 steps old needed as
  /// many iterations in the shear channel as a fresh one (BENCHMARKS.md, 2026-12-23).
  int two_level_coarse_reuse = 10;
  /// ... but it is rebuilt at the next call once a solve needs more than this many times the
  /// iterations of the solves made with it when it was fresh (the particles have left their aggregates).
  double two_level_rebuild_iteration_ratio = 1.5;
  /// Whether set_aggregates() is needed for this method.
  [[nodiscard]] bool uses_aggregates() const {
    return method == SpdSolverMethod::two_level_cg || method == SpdSolverMethod::automatic;
  }
};

struct SpdSolveReport {
  int iterations = 0;          ///< CG iterations (0 for CHOLMOD)
  double relative_residual = 0.0;
  double setup_s = 0.0;        ///< preconditioner / factorisation
  int coarse_level_age = 0;    ///< two_level_cg: set_matrix calls since its coarse level was built (0: built for this matrix)
  double solve_s = 0.0;
};

class SparseSpdSolver {
public:
  explicit SparseSpdSolver(SpdSolverSettings settings = {});
  ~SparseSpdSolver();
  SparseSpdSolver(SparseSpdSolver&&) noexcept;
  SparseSpdSolver& operator=(SparseSpdSolver&&) noexcept;

  /// For two_level_cg: the spatial aggregate of each unknown (see TwoLevelPreconditioner).
  void set_aggregates(std::vector<int> aggregate_of, int count);

  /// Sets up the preconditioner or factorisation for A, which must outlive the solves (it is not
  /// copied). Throws NumericalError if a factorisation fails (A not positive definite).
  void set_matrix(const SymmetricCsrMatrix& a);
  void set_matrix(const SymmetricCsrMatrix&& a) = delete;  ///< a temporary would dangle
  /// The same for an Eigen matrix, which is copied (tests, the coupled-block path).
  void set_matrix(const SparseMatrixRM& a);
  /// x holds the initial guess on entry (CG warm start) and the solution on exit. Throws
  /// NumericalError if CG does not reach the tolerance within max_iterations.
  SpdSolveReport solve(const Eigen::VectorXd& b, Eigen::VectorXd& x);
  /// As solve(), but stops at ||b - A x|| <= relative_tolerance * reference_norm (e.g. the
  /// residual of the old solution over both velocity components); the effective tolerance
  /// relative to ||b|| is clamped to [1e-13, 0.5].
  SpdSolveReport solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, double reference_norm);
  /// Solves A x_c = b_c for both rows c of b (two right-hand sides on the one matrix, e.g. the
  /// velocity components) to ||B - A X|| <= relative_tolerance * reference_norm over both
  /// together. With jacobi_cg and two_level_cg one CG runs on blockdiag(A, A)
  /// (PairedComponentOperator), which reads A once per iteration for both; the other methods
  /// solve the rows in turn, each to the same bound. x holds the guess on entry.
  SpdSolveReport solve_paired(const Eigen::Matrix2Xd& b, Eigen::Matrix2Xd& x, double reference_norm);

  [[nodiscard]] const SpdSolverSettings& settings() const { return settings_; }
  [[nodiscard]] double last_setup_s() const { return setup_s_; }
  /// The method actually used for the current matrix (resolves `automatic`).
  [[nodiscard]] SpdSolverMethod active_method() const { return active_; }

private:
  struct Impl;
  SpdSolverSettings settings_;
  std::unique_ptr<Impl> impl_;
  double setup_s_ = 0.0;
  SpdSolverMethod active_ = SpdSolverMethod::jacobi_cg;
};

/// Builds a symmetric CSR matrix from a diagonal and a list of off-diagonal pair entries (each
/// pair once, stored at (i, j) and (j, i)) in one pass over the pairs: each row holds its diagonal
/// first, then its off-diagonal entries in pair order (SymmetricCsrMatrix). Much cheaper than
/// setFromTriplets for the ~15 pairs per particle of an MPS stencil.
class SymmetricPairAssembler {
public:
  void reset(int n_unknowns);
  void add_diagonal(int i, double v) { diagonal_[static_cast<std::size_t>(i)] += v; }
  void add_pair(int i, int j, double off_diagonal) {
    pairs_.push_back({i, j, off_diagonal});
    ++off_diagonal_count_[static_cast<std::size_t>(i) + 1];
    ++off_diagonal_count_[static_cast<std::size_t>(j) + 1];
  }
  [[nodiscard]] double diagonal(int i) const { return diagonal_[static_cast<std::size_t>(i)]; }
  /// Writes the matrix into `a` (reusing its storage).
  void build(SymmetricCsrMatrix& a);

private:
  struct Entry { int i; int j; double v; };
  std::vector<double> diagonal_;
  std::vector<Entry> pairs_;
  std::vector<int> off_diagonal_count_;  ///< of row r at r + 1, counted as the pairs come (no extra pass over them)
  std::vector<int> fill_;
};

} // namespace rbc::mps
