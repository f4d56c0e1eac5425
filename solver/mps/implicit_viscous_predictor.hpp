#pragma once
// Implicit viscous predictor of the semi-implicit MPS step:
//   (rho_i / dt) u*_i - <div(mu grad u*)>_i + [K u*]_i = (rho_i / dt) u_i + f_i
// with the pairwise MPS viscous term
//   <div(mu grad u)>_i = 2d/(lambda n0) sum_j mu_ij (u_j - u_i) w_ij,  mu_ij = harmonic mean,
// on the viscosity kernel (r_e = 3.1 d0 by default, see ChannelFlowSettings). Unknowns are the
// mobile particles (fluid, membrane). Implicit because an explicit step at d0 = 0.4 um with
// mu = 5 mPa s would need dt ~ 1e-8 s (~1e6 steps per tank-treading period).
//
// Wall and dummy particles enter through the velocity they would need for no slip at the
// wall plane, extrapolated per pair as in Morris, Fox & Zhu (JCP 136:214, 1997):
//   u_j = u_w - (d_j / d_i) (u_i - u_w),   d = distance from the wall plane,
// so (u_j - u_i) = (1 + d_j/d_i)(u_w - u_i): the pair adds a positive term to the diagonal
// and a wall-velocity term to the right-hand side, the matrix stays symmetric positive
// definite, and a linear profile through the wall velocity is reproduced exactly (plane
// Couette to solver tolerance). Setting every wall layer to the wall speed instead leaves a
// 1.4-1.6 % slip error (notes, prototype).
//
// Extension points for the coupled model (membrane springs):
//  - force density f_i [N/m^3] per particle: explicit forces (body force, spring forces);
//  - add_coupled_block(): extra SPD entries on the 2 n_mobile interleaved unknowns
//    (x of mobile k at 2k, y at 2k+1), units kg/(m^3 s) like the rest of the matrix, e.g.
//    dt * (PSD-projected spring Hessian) / (particle volume). With such a block the two
//    components are solved together; without it, x and y share one matrix and preconditioner.
#include "solver/mps/channel_lattice.hpp"
#include "solver/mps/kernel.hpp"
#include "solver/mps/neighbour_search.hpp"
#include "solver/mps/particles.hpp"
#include "solver/mps/sparse_spd_solver.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <limits>
#include <vector>

namespace rbc::mps {

struct ViscousPredictorSettings {
  /// Two-level CG (Jacobi + an aggregation coarse level, TwoLevelPreconditioner) on layers one
  /// particle row high across the period (aggregate_* below), warm-started from u^k + the previous
  /// increment: 2.4-3.0 iterations per step (both components in one CG) from 2.9k to 100k
  /// particles, where Jacobi-CG needs 17 at 2.9k and grows with the domain side, and two-level CG
  /// on 4 d0 squares needs 6.6-7.7 (BENCHMARKS.md, "Layers as the coarse space"). CHOLMOD
  /// refactorisation every step is far slower.
  /// The tolerance is relative to the residual of u^k over both components (the force
  /// imbalance the step removes), so the step's change is solved to 0.1 % however small the
  /// step. Measured: at 1e-3 the start-up Couette errors agree with a 1e-6 solve to 4 digits
  /// and 1,000 shear steps give the same profile error and cross-flow noise; 1e-2 leaves
  /// ~3e-4 u0 of solver error in a 1,000-step transient; 1e-1 is visibly wrong.
  SpdSolverSettings solver{SpdSolverMethod::two_level_cg, 1.0e-3, 2000};
  /// d_i is floored at this fraction of d0 in the wall extrapolation (a fluid particle on
  /// the wall plane would otherwise divide by zero).
  double wall_distance_floor_over_d0 = 0.1;
  /// Start CG from u^k + (u* - u)_{previous step} instead of u^k (same particle numbering
  /// assumed; a change in the particle count falls back to u^k).
  bool extrapolate_warm_start = true;
  /// Solve x and y in one CG on blockdiag(A, A) (PairedComponentOperator: each matrix entry
  /// read once for both components) instead of one CG per component. The stopping bound is the
  /// same norm over both components; together it holds for their sum, so each component's
  /// residual is at most what the separate solves allowed it. Measured (BENCHMARKS.md, "x and y
  /// in one CG"): ~45 % fewer matrix passes per step at every size; the solve is 21 % cheaper
  /// with Jacobi-CG (2.9k particles), no cheaper with two-level CG, whose set-up leads.
  bool solve_components_together = true;
  /// Aggregates of two_level_cg: bins of the current positions, aggregate_length_over_d0 along x
  /// (infinity: one layer across the period) by aggregate_height_over_d0 along y. See
  /// PressureSolverSettings for why layers one row high: the same holds for the velocity, whose
  /// step change in a channel is mostly its x-average profile. 4 d0 squares (4 x 4) were the
  /// earlier default.
  double aggregate_length_over_d0 = std::numeric_limits<double>::infinity();
  double aggregate_height_over_d0 = 1.0;
};

struct ViscousSolveReport {
  SpdSolveReport component[2];  ///< x, y; [0] only when both are solved together or coupled
  bool components_together = false;
  double assembly_s = 0.0;
  bool coupled = false;
};

class ImplicitViscousPredictor {
public:
  ImplicitViscousPredictor(const KernelConstants& viscosity_kernel, const ChannelWalls& walls, double d0_m,
                           ViscousPredictorSettings settings = {});

  /// Builds the matrix on the current configuration and clears any coupled block.
  void assemble(const Particles& particles, const std::vector<NeighbourPair>& pairs, double dt_s);

  /// Adds SPD entries (row, col, value) on the interleaved 2 n_mobile unknowns; both (r,c)
  /// and (c,r) must be given. Call after assemble(), before solve().
  void add_coupled_block(const std::vector<Eigen::Triplet<double>>& entries);

  /// Returns u* for every particle (boundary particles keep their prescribed velocity).
  /// force_density_N_m3: explicit force per unit volume for each particle (2 x N).
  [[nodiscard]] Eigen::Matrix2Xd solve(const Particles& particles, const Eigen::Matrix2Xd& force_density_N_m3);

  /// Particle index -> unknown index (-1 for wall and dummy particles).
  [[nodiscard]] const std::vector<int>& unknown_of_particle() const { return unknown_; }
  [[nodiscard]] int unknown_count() const { return static_cast<int>(particle_of_unknown_.size()); }
  [[nodiscard]] const SymmetricCsrMatrix& matrix() const { return matrix_; }
  [[nodiscard]] const ViscousSolveReport& last_report() const { return report_; }
  [[nodiscard]] const KernelConstants& kernel() const { return kernel_; }

private:
  KernelConstants kernel_;
  ChannelWalls walls_;
  double d0_m_;
  ViscousPredictorSettings settings_;
  double dt_s_ = 0.0;
  std::vector<int> unknown_;
  std::vector<int> particle_of_unknown_;
  SymmetricPairAssembler assembler_;
  SymmetricCsrMatrix matrix_;
  Eigen::Matrix2Xd wall_rhs_;  ///< sum of wall-pair terms a_ij beta u_w, per unknown
  std::vector<Eigen::Triplet<double>> coupled_entries_;
  Eigen::Matrix2Xd last_increment_;
  SparseSpdSolver solver_;
  ViscousSolveReport report_;
};

} // namespace rbc::mps
