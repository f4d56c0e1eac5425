#pragma once
// The velocity block A of the coupled system (coupled_step.hpp), factorised for the block
// preconditioner (block_preconditioner.hpp). Its unknowns come in pairs, a particle's x and y
// velocity. A = rho/dt I - L_mu + (dt/d0^2) H: the inertia and the viscous Laplacian are one and
// the same scalar operator for the x and the y component, and only the spring Hessian H, on the
// membrane particles, couples the components with each other. Two factorisations:
//  - `vector`: one CHOLMOD LL^T of all of A;
//  - `scalar`: the particles whose rows break that structure (the "coupled set", found from A's
//    entries: the membrane's 48) are eliminated last. The scalar operator on all other particles,
//    A_ff, gets one LL^T, solved for both components at once, and the coupled set's unknowns a
//    dense Schur complement S = A_MM - (A_mf A_ff^-1 A_fm) (x) I_2 (block Gaussian elimination,
//    e.g. Saad, "Iterative Methods for Sparse Linear Systems", 2nd ed., SIAM 2003, Sec. 14.2). The
//    same A^-1 to roundoff, from a factor of half the size: on the canonical matrix (4,980 velocity
//    unknowns) it is made in 20.9 ms against 33.3 and applied in 0.336 ms against 0.383
//    (solver/rbc/BENCHMARKS.md). It keeps W = A_ff^-1 A_fm (dense, unknowns x coupled set), so
//    that a solve needs one sparse solve, not two.
// A is taken as symmetric: A_ff's factor reads its lower triangle; A_fm and A_mf are read from the
// columns they sit in.
#include <Eigen/Sparse>

#include <memory>

namespace rbc::coupled {

/// Fill-reducing ordering of the block preconditioner's sparse factors. On the canonical matrix
/// (4,980 velocity unknowns) both give the same factor and solve costs, and AMD's analysis takes
/// 3.4 ms against METIS's 31 (1.6 against 10.6 for S^). At x4 particles (19,904) AMD's analysis
/// and factor together are still cheaper (380 against 421 ms), but METIS's solve is 7 % faster,
/// which outweighs that over a kept factor's ~290 applications: solver/rbc/BENCHMARKS.md.
enum class FactorOrdering { metis, amd };

enum class VelocityFactorKind { vector, scalar };

class VelocityBlockFactor {
public:
  /// Above this many particles in the coupled set the `scalar` route's dense part costs more than
  /// the smaller sparse factor saves (on a 2,500-particle grid its application costs as much as the
  /// vector factor's at ~100 coupled particles: solver/rbc/BENCHMARKS.md); it then factorises all of
  /// A as `vector` does, and so it does if every particle is in the set.
  static constexpr int max_coupled_particles = 100;

  VelocityBlockFactor();
  ~VelocityBlockFactor();
  VelocityBlockFactor(VelocityBlockFactor&&) noexcept;
  VelocityBlockFactor& operator=(VelocityBlockFactor&&) noexcept;

  /// Factorises the SPD matrix `a` (both triangles stored; unknowns 2k and 2k + 1 are particle
  /// k's x and y). Throws NumericalError if it is not positive definite.
  void compute(const Eigen::SparseMatrix<double>& a, VelocityFactorKind kind, FactorOrdering ordering);

  /// A^-1 r.
  [[nodiscard]] Eigen::VectorXd solve(const Eigen::VectorXd& r) const;

  /// Particles the `scalar` route left to the dense Schur complement (-1 if it factorised all
  /// of A: the `vector` route, more than max_coupled_particles, or all of them).
  [[nodiscard]] int coupled_particles() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace rbc::coupled
