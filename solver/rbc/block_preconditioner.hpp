#pragma once
// Block-triangular preconditioner for the flipped coupled system of coupled_step.hpp,
//
//   M = [ A   B^T ]      P = [ A   B^T ]      A: velocity block (SPD)
//       [ B   -C  ]          [ 0   -S^ ]      C: stabiliser + compressibility (PSD), negated rows
//
// with the Schur complement S = C + B A^-1 B^T replaced by S^ = C + beta diag(B diag(A)^-1 B^T).
// With S^ = S, P^-1 M has a single eigenvalue 1 and GMRES converges in two iterations (Elman,
// Silvester & Wathen, "Finite Elements and Fast Iterative Solvers", OUP 2014, ch. 9). At the
// paper's step the velocity block is dominated by viscosity (nu dt/d0^2 = 250 in the plasma,
// 1,250 inside), the Stokes regime, where the viscosity-weighted pressure mass matrix is the
// spectrally equivalent choice; the lumped diagonal of B diag(A)^-1 B^T is that matrix in MPS
// form, and beta scales it. A and the pressure-sized S^ get CHOLMOD simplicial LL^T factors (A's
// is 12x cheaper than the LDL^T of all of M: solver/rbc/BENCHMARKS.md), kept for several steps.
#include <Eigen/Sparse>

#include <memory>

namespace rbc::coupled {

class BlockTriangularPreconditioner {
public:
  BlockTriangularPreconditioner();
  ~BlockTriangularPreconditioner();
  BlockTriangularPreconditioner(BlockTriangularPreconditioner&&) noexcept;
  BlockTriangularPreconditioner& operator=(BlockTriangularPreconditioner&&) noexcept;

  /// Factorises A and S^ of the flipped matrix `m` whose first `velocity_rows` rows are the
  /// velocity block. Throws NumericalError if either factorisation fails.
  void compute(const Eigen::SparseMatrix<double>& m, int velocity_rows, double schur_beta);

  /// P^-1 r.
  [[nodiscard]] Eigen::VectorXd solve(const Eigen::VectorXd& r) const;

  [[nodiscard]] Eigen::Index rows() const { return rows_; }

private:
  struct Factors;
  std::unique_ptr<Factors> f_;
  Eigen::Index rows_ = 0;
  int velocity_rows_ = 0;
};

} // namespace rbc::coupled
