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
//
// The lumped S^ misses one mode badly: a uniform pressure. B A^-1 B^T nearly annihilates it (only
// the lopsided neighbourhoods at the membrane and walls feel it, studies finding 12), while the
// lumped diagonal charges it like any other mode, so S^-1 S has one eigenvalue of ~0.003 (the
// canonical matrix; the rest lie in 0.4-9.6). `deflate_uniform_pressure` corrects S^ in that mode
// alone: with v the normalised uniform pressure and lambda = v^T S v / v^T S^ v (one A solve),
//   S' = S^ + (lambda - 1) S^ v v^T S^ / (v^T S^ v)
// satisfies S' v = lambda S^ v ~ S v and equals S^ on the S^-orthogonal complement of v, and by
// Sherman-Morrison S'^-1 r = S^-1 r + (1 - lambda) / (lambda v^T S^ v) (v^T r) v: one dot product
// per application. This is deflation of a known near-null vector (Nicolaides, SIAM J. Numer.
// Anal. 24:355, 1987; Frank & Vuik, SIAM J. Sci. Comput. 23:442, 2001) applied to the Schur
// approximation.
#include "solver/rbc/velocity_block_factor.hpp"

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
  /// velocity block. If `uniform_pressure_rows` > 0, the next that many unknowns are the particle
  /// pressures whose uniform mode is deflated (any further unknown, the area multiplier, is left
  /// out of it); the mode is left undeflated if v^T S v is not positive, or below 1e-12 v^T S^ v
  /// (possible only for the non-symmetric gradient variants, or without a gauge compressibility).
  /// `velocity` chooses how A is factorised (velocity_block_factor.hpp). Throws NumericalError if
  /// either factorisation fails.
  void compute(const Eigen::SparseMatrix<double>& m, int velocity_rows, double schur_beta,
               int uniform_pressure_rows = 0, FactorOrdering ordering = FactorOrdering::metis,
               VelocityFactorKind velocity = VelocityFactorKind::vector);

  /// P^-1 r.
  [[nodiscard]] Eigen::VectorXd solve(const Eigen::VectorXd& r) const;

  [[nodiscard]] Eigen::Index rows() const { return rows_; }

  /// Particles the velocity block's factor left to its dense Schur complement
  /// (VelocityBlockFactor::coupled_particles; -1 before a factorisation).
  [[nodiscard]] int velocity_coupled_particles() const;

  /// lambda = v^T S v / v^T S^ v of the deflated uniform pressure mode (0 if not deflated).
  [[nodiscard]] double uniform_pressure_eigenvalue() const { return lambda_; }

private:
  struct Factors;
  std::unique_ptr<Factors> f_;
  Eigen::Index rows_ = 0;
  int velocity_rows_ = 0;
  int uniform_rows_ = 0;
  double lambda_ = 0;     ///< v^T S v / v^T S^ v
  double deflation_ = 0;  ///< (1 - lambda) / (lambda v^T S^ v), 0 without deflation
};

} // namespace rbc::coupled
