#pragma once
// Semi-implicit pressure Poisson equation with the mixed source term of Tanaka & Masunaga
// (J. Comput. Phys. 229:4279, 2010):
//   <lap p>_i = (rho_i/dt) <div u*>_i - gamma (rho_i/dt^2) (n_i - n0)/n0
// (the velocity-divergence term keeps the pressure smooth, the small density term keeps the
// number density from drifting). The stock source -(rho/dt^2)(n* - n0)/n0 alone gives a noisy
// pressure in closed low-Re domains (issue 4). n_i and <div u*> are taken on the current
// configuration, the same one the predictor and the gradient use.
//
// Unknowns: fluid, membrane and wall particles (dummy layers carry no pressure). With no free
// surface the Neumann-type operator has the constants as null space. It is handled by
// (1) projecting the right-hand side onto zero mean (the solvability condition),
// (2) adding a tiny relative compressibility epsilon * a_ii to the diagonal (default 1e-8:
//     makes the matrix SPD for CG and CHOLMOD without changing any non-constant mode
//     noticeably — a pressure mode of wavelength l is shifted by ~epsilon (l/d0)^2), and
// (3) fixing the gauge: mean pressure over the unknowns = 0.
// The CG solvers work on the singular system directly (it is consistent after (1)), so
// epsilon = 0 is allowed for them; CHOLMOD and incomplete Cholesky need epsilon > 0.
// Correction: u = u* - (dt/rho) <grad p>, with the repulsive gradient (p_hat = local min).
#include "solver/mps/kernel.hpp"
#include "solver/mps/neighbour_search.hpp"
#include "solver/mps/particles.hpp"
#include "solver/mps/sparse_spd_solver.hpp"

#include <Eigen/Core>

#include <limits>
#include <vector>

namespace rbc::mps {

struct PressureSolverSettings {
  /// Weight gamma of the density-deviation term; Tanaka & Masunaga use 0.01-0.05.
  double density_source_weight = 0.02;
  /// Relative diagonal compressibility epsilon (see the header comment).
  double relative_compressibility = 1.0e-8;
  /// Two-level CG (Jacobi + an aggregation coarse level) on layers one particle row high,
  /// warm-started from the previous pressure: ~7 iterations per step from 2.9k to 100k particles,
  /// where Jacobi-CG needs 28 at 2.9k and grows with the domain side (29 -> 55 -> 108 -> 169),
  /// and two-level CG on 4.2 d0 squares stays at 27-30; see BENCHMARKS.md. Relative residual 1e-6: the
  /// iteration count hardly depends on it (28.6 at 1e-6, 26 at 1e-4 with Jacobi-CG), and the
  /// MPS projection itself leaves ~1/12 of a divergence in place (its Laplacian and gradient
  /// are not each other's adjoint), so it is not the accuracy bottleneck.
  SpdSolverSettings solver{SpdSolverMethod::two_level_cg, 1.0e-6, 20000};
  /// Aggregates of two_level_cg: bins of the current positions, aggregate_length_over_d0 along x
  /// (infinity: one layer across the whole period) by aggregate_height_over_d0 along y. Any
  /// aggregation gives a valid SPD preconditioner; this one sets its quality. In the sheared
  /// channel the source is dominated by its x-average: the sliding rows next to each wall
  /// drive a pressure that depends on y alone. An eigen-decomposition of the Jacobi-scaled PPE
  /// at 2,900 particles put half of the right-hand side's norm on one such mode (eigenvalue
  /// 4.7e-3 of a spectrum reaching 1.5), which Jacobi-CG needs ~20 iterations to resolve. A
  /// coarse space of layers holds every function of y exactly when a layer is one particle row;
  /// 2, 4 and 8 d0 layers needed 13, 21 and 35 iterations instead of 8, and 4.2 d0 squares,
  /// whose piecewise-constant interpolation jumps across every square, 27 (BENCHMARKS.md).
  double aggregate_length_over_d0 = std::numeric_limits<double>::infinity();
  double aggregate_height_over_d0 = 1.0;
};

class PressureSolver {
public:
  PressureSolver(const KernelConstants& pressure_kernel, PressureSolverSettings settings = {});

  /// Assembles and solves the PPE; writes particles.pressure_Pa (warm start from its old value).
  void solve(Particles& particles, const Eigen::Matrix2Xd& u_star, const std::vector<NeighbourPair>& pairs, double dt_s);

  /// u = u* - dt/rho <grad p> on mobile particles; boundary particles keep u*.
  [[nodiscard]] Eigen::Matrix2Xd corrected_velocity(const Particles& particles, const Eigen::Matrix2Xd& u_star,
                                                    const std::vector<NeighbourPair>& pairs, double dt_s) const;

  [[nodiscard]] const SpdSolveReport& last_report() const { return report_; }
  [[nodiscard]] double last_assembly_s() const { return assembly_s_; }
  [[nodiscard]] const KernelConstants& kernel() const { return kernel_; }
  [[nodiscard]] const SymmetricCsrMatrix& matrix() const { return matrix_; }

private:
  KernelConstants kernel_;
  PressureSolverSettings settings_;
  SymmetricPairAssembler assembler_;
  SymmetricCsrMatrix matrix_;
  SparseSpdSolver solver_;
  SpdSolveReport report_;
  double assembly_s_ = 0.0;
};

} // namespace rbc::mps
