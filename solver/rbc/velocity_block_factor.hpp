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
//    unknowns) it factorises in ~24 ms against ~33 and solves in ~0.35 ms against ~0.5
//    (solver/rbc/BENCHMARKS.md). It keeps W = A_ff^-1 A_fm (dense, unknowns x coupled set), so
//    that a solve needs one sparse solve, not two.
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
  /// Above this many particles in the coupled set the `scalar` route's dense Schur complement
  /// would cost more than it saves; it then factorises all of A as `vector` does.
  static constexpr int max_coupled_particles = 400;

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
  /// of A: the `vector` route, or more than max_coupled_particles).
  [[nodiscard]] int coupled_particles() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace rbc::coupled
