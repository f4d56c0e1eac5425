#pragma once
// One time step of the coupled fluid-membrane model: Tsubota & Wada 2010, Eq. (4) — MPS
// (Koshizuka & Oka 1996) fluid with the membrane spring force h F_i / m_i on the membrane
// particles — solved as one sparse system for velocity and pressure, because a separate
// density-based MPS projection at a flow-limited step is too weak against the membrane's
// elastic stress (see /work/shared/notes/mps-reference.md, last section, and issue 9):
//
//   [ A    G     -a ] [u]   [b]      A = rho/dt I - L_mu + (dt/d0^2) H   (viscous Laplacian with
//   [ D    C      0 ] [p] = [s]          pairwise harmonic-mean viscosity, PSD spring Hessian H)
//   [ a^T  0      0 ] [P]   [g]      D = MPS divergence, G = MPS pressure gradient (Koshizuka &
//                                        Oka's difference form, -D^T, or -D^T in the fluid's
//                                        rows and the difference form in the membrane's:
//                                        `pressure_gradient`)
//                                    C = -(tau/rho) L_p (stabiliser, tau in units of rho d0^2/mu_out)
//                                        + a small compressibility that fixes the pressure level,
//                                    s = gamma (n - n0)/(n0 dt)
//                                    a = grad(enclosed area)/d0^2, g = a.(A0 - A)/dt-row
//
// Wall and dummy particles lend L_mu either their prescribed velocity or, with wall_velocity =
// "no_slip_extrapolated", the no-slip extrapolation of Morris, Fox & Zhu (JCP 136:214, 1997)
// that the MPS core's predictor uses (mps::ChannelWalls::no_slip_factor).
//
// P, the area row's multiplier, is a uniform transmural pressure on the membrane [Pa]. After
// the solve: a collision model (pairs closer than c d0 lose part of their approach velocity),
// the explicit position update, and particle shifting of fluid particles (Xu, Stansby &
// Laurence, JCP 228:6703, 2009), because the adjoint gradient has no short-range repulsion.
#include "solver/rbc/case_parameters.hpp"
#include "solver/rbc/coupled_state.hpp"
#include "solver/mps/channel_lattice.hpp"
#include "solver/mps/kernel.hpp"
#include "solver/mps/neighbour_search.hpp"

#include <Eigen/Sparse>

#include <memory>
#include <string>

namespace rbc::coupled {

class BackgroundFactorisation;
class BlockTriangularPreconditioner;
struct FactorSource;
struct FactorSources;

/// What one step measured (written to angles.csv and the log).
struct StepDiagnostics {
  double dt_s = 0;
  double solve_ms = 0;
  double step_ms = 0;
  double residual = 0;            ///< relative residual of the linear solve
  double transmural_pressure_Pa = 0;
  double inner_density_mean_deviation = 0; ///< mean (n - n0)/n0 of inner fluid, at the step start
  double inner_density_max_deviation = 0;  ///< max |n - n0|/n0 of inner fluid
  int collisions = 0;
  int factorisations = 0;   ///< preconditioner factorisations this step (0: GMRES with kept factors)
  bool background_failed = false; ///< the background factors for this step would not factorise
  int iterations = 0;       ///< GMRES iterations (summed over a retry)
  int pairs_closer_than_0_6_d0 = 0;
  double min_pair_distance_m = 0;
  double max_speed_m_s = 0;
};

/// What the initial packing did.
struct PackingReport {
  long iterations = 0;
  double largest_last_shift_m = 0;     ///< largest shift computed in the last sweep (applied or refused)
  double inner_max_deviation_before = 0; ///< max |n - n0|/n0 of inner fluid before packing
  double inner_max_deviation_after = 0;
  double inner_mean_deviation_after = 0; ///< mean (n - n0)/n0 of inner fluid after packing
  double min_pair_distance_before_m = 0, min_pair_distance_after_m = 0; ///< pairs with a fluid particle
  int refused_moves = 0;               ///< shifts not applied because they crossed the membrane or a wall
  [[nodiscard]] std::string text() const;
};

class CoupledStep {
public:
  /// The sparse LDL^T factor of the coupled matrix (CHOLMOD, defined in coupled_step.cpp so
  /// that users of this header need no SuiteSparse include path).
  class Factor;

  CoupledStep(const CaseParameters& p, const Channel& channel, const MembraneModel& model);
  ~CoupledStep();
  CoupledStep(const CoupledStep&) = delete;
  CoupledStep& operator=(const CoupledStep&) = delete;

  /// Time step from the flow: courant d0 / max(u0, largest particle speed).
  [[nodiscard]] double time_step(const CoupledState& s) const;

  /// Advances the state by one step of length dt. Throws NumericalError on NaN or solver failure.
  StepDiagnostics advance(CoupledState& s, double dt);

  /// Initial particle packing (Colagrossi, Bouscasse, Antuono & Marrone, Comput. Phys. Commun.
  /// 183:1641, 2012, in the shifting form used in every step): the fluid particles are shifted
  /// `iterations` times with the membrane and the walls frozen; a shift that would carry a
  /// particle across the membrane or beyond a wall plane (y = 0, y = D) is not applied. The lattice with
  /// the particles near the membrane removed has gaps (n below n0) and close pairs; relaxing
  /// them before t = 0 keeps that start-up transient out of the density and area records.
  PackingReport pack(CoupledState& s, long iterations);

  [[nodiscard]] int unknowns() const { return unknowns_; }

  /// v^T S v / v^T S^ v of the uniform pressure mode at the block preconditioner's last
  /// factorisation (block_preconditioner.hpp); 0 before one, or if the mode is not deflated.
  [[nodiscard]] double uniform_pressure_eigenvalue() const;

  /// The coupled matrix of the current state with its constraint rows negated (symmetric with
  /// pressure_gradient = "adjoint"), for solver experiments and tests.
  Eigen::SparseMatrix<double> flipped_system(CoupledState& s, double dt);

  /// Factorises the block preconditioner of `flipped`, a matrix this step assembled last
  /// (flipped_system or advance): the unknowns' layout is that assembly's.
  [[nodiscard]] std::unique_ptr<BlockTriangularPreconditioner>
  factorise_block(const Eigen::SparseMatrix<double>& flipped) const;

  /// Whether step `step` starts a new life of the preconditioner's factors: every
  /// refactor_every_steps-th step, or every background_refactor_every_steps-th. Checkpoints are
  /// written only there, so that a restart repeats the same solves.
  [[nodiscard]] bool starts_factor_life(long step) const;

  /// What the kept factors and a background factorisation in progress were made from (for a
  /// checkpoint: factor_sources.hpp).
  [[nodiscard]] FactorSources factor_sources() const;
  /// On a restart at step `step`: makes the factors of `sources` again, so the next steps solve
  /// exactly as the run that wrote the checkpoint would have (the block factors only where `step`
  /// does not start a new factor life anyway), and restarts the background factorisation.
  void restore_factors(const FactorSources& sources, long step);

private:
  void find_neighbours(const CoupledState& s);
  void compute_number_density(CoupledState& s, StepDiagnostics& d) const;
  Eigen::Matrix2Xd membrane_forces(const CoupledState& s, std::vector<Eigen::Triplet<double>>& hessian,
                                   double dt) const;
  /// Per particle, the particle whose pressure its momentum rows' gradient is taken against
  /// (itself unless pressure_gradient = "difference_min").
  [[nodiscard]] std::vector<int> pressure_reference_particles(const CoupledState& s) const;
  /// The flipped system (constraint rows negated, see solve()) as triplets and right-hand side;
  /// `t` holds the spring Hessian's entries on entry.
  void assemble(const CoupledState& s, const Eigen::Matrix2Xd& force, std::vector<Eigen::Triplet<double>>& t,
                Eigen::VectorXd& rhs, double dt) const;
  /// Installs the factors for this step if it starts a factor life: those made in the background
  /// for it, and starts the next ones. True if this step must factorise its own matrix instead.
  bool renew_factors(const CoupledState& s, double dt, StepDiagnostics& d);
  void solve(const Eigen::SparseMatrix<double>& flipped, const Eigen::VectorXd& b, const Eigen::VectorXd& guess,
             Eigen::VectorXd& x, StepDiagnostics& d, bool refactor_step);
  /// The coupled_preconditioner = "block_triangular" route; false if even a fresh factor failed.
  bool solve_block_triangular(const Eigen::SparseMatrix<double>& flipped, const Eigen::VectorXd& b,
                              const Eigen::VectorXd& guess, Eigen::VectorXd& x, StepDiagnostics& d, bool refactor_step);
  /// factor_ = the LDL^T factor of `flipped`; throws NumericalError if CHOLMOD fails.
  void factorise_ldlt(const Eigen::SparseMatrix<double>& flipped);
  /// The LDL^T route (and the fallback of the block one).
  void solve_ldlt(const Eigen::SparseMatrix<double>& flipped, const Eigen::VectorXd& b, const Eigen::VectorXd& guess,
                  Eigen::VectorXd& x, StepDiagnostics& d, bool refactor_step);
  /// GMRES's start: the step's initial velocities, pressures and transmural pressure for
  /// coupled_gmres = "right_preconditioned", zero for "left_preconditioned".
  [[nodiscard]] Eigen::VectorXd initial_guess(const CoupledState& s) const;
  int apply_collisions(CoupledState& s) const;
  /// Returns the largest shift applied [m].
  double shift_fluid_particles(CoupledState& s, ShiftingStrength strength, bool sees_membrane) const;
  void wrap_periodic(CoupledState& s) const;
  [[nodiscard]] double min_fluid_pair_distance(const CoupledState& s) const;

  CaseParameters p_;
  Channel channel_;
  MembraneModel model_;
  mps::KernelConstants viscous_, pressure_; ///< n0 and lambda from the square lattice (MPS core)
  mps::ChannelWalls walls_;                 ///< wall planes y = 0, H and their velocities
  mps::NeighbourSearch search_;             ///< cell list over the larger of the two radii
  std::vector<mps::NeighbourPair> pairs_;   ///< this step's pairs, sorted by (i, j)
  std::vector<mps::NeighbourPair> pair_scratch_; ///< work space of the counting sort (capacity kept)
  std::vector<Eigen::Triplet<double>> triplets_; ///< this step's matrix entries (capacity kept)
  std::vector<int> velocity_index_; ///< per particle: first velocity unknown, or -1
  std::vector<int> pressure_index_; ///< per particle: pressure unknown, or -1
  int area_index_ = -1;
  int velocity_rows_ = 0;
  std::unique_ptr<Factor> factor_;
  std::unique_ptr<BlockTriangularPreconditioner> block_; ///< coupled_preconditioner = "block_triangular"
  std::unique_ptr<BackgroundFactorisation> background_;   ///< background_refactor_every_steps > 0
  std::unique_ptr<FactorSource> block_source_, ldlt_source_; ///< what block_ and factor_ were made from
  const CoupledState* solving_state_ = nullptr; ///< during advance(): the state whose step is solved
  double solving_dt_s_ = 0;
  int unknowns_ = 0;
  int first_membrane_ = -1; ///< particle index of the first membrane particle (-1: no cell)
};

} // namespace rbc::coupled
