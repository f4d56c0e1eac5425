#pragma once
// Driver of the semi-implicit MPS step for a wall-bounded channel periodic in x: plane
// Couette, body-force Poiseuille, layered fluids. run() reads as the algorithm:
//   neighbours -> number density -> time step -> implicit viscous predictor u*
//   -> pressure Poisson equation -> correction u = u* - dt/rho grad p
//   -> (collision) -> advection r += dt u -> (shifting) -> output.
// The coupled RBC step (solver/rbc) reuses the same units with membrane forces added.
#include "solver/mps/channel_lattice.hpp"
#include "solver/mps/implicit_viscous_predictor.hpp"
#include "solver/mps/kernel.hpp"
#include "solver/mps/neighbour_search.hpp"
#include "solver/mps/particle_regularisation.hpp"
#include "solver/mps/particles.hpp"
#include "solver/mps/pressure_solver.hpp"
#include "solver/mps/time_step_control.hpp"
#include "solver/mps/vtk_output.hpp"

#include <Eigen/Core>

#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>

namespace rbc::mps {

struct ChannelFlowSettings {
  ChannelSpec channel;
  /// r_e for number density, gradient and PPE: the usual 2.1 d0 (12 neighbours).
  double pressure_radius_over_d0 = 2.1;
  /// r_e for the viscous Laplacian: 3.1 d0 (28 neighbours). Wider than 2.1 d0 for a smoother
  /// viscous stencil on disordered particles (Souto-Iglesias et al. 2013: consistency needs a
  /// wider support), but not KO96's 4.0 d0 (44 neighbours, 1.6x the matrix entries and one
  /// more wall layer) — the implicit solve is the largest cost. 3 boundary rows suffice.
  double viscosity_radius_over_d0 = 3.1;
  Eigen::Vector2d body_acceleration_m_s2 = Eigen::Vector2d::Zero();
  TimeStepSettings time_step;
  ViscousPredictorSettings viscous;
  PressureSolverSettings pressure;
  std::optional<CollisionSettings> collision;   ///< off unless set
  std::optional<ShiftingSettings> shifting;     ///< off unless set
  std::filesystem::path output_dir;             ///< empty: no VTK output
  double output_interval_s = 0.0;               ///< 0: output only at t = 0 and the end
  std::ostream* log = nullptr;                  ///< time-step log (one line per log_every steps)
  long log_every = 100;
};

/// Wall-clock split of one step [s].
struct StepTimings {
  double neighbours_s = 0.0;
  double number_density_s = 0.0;
  double viscous_assembly_s = 0.0;
  double viscous_solve_s = 0.0;   ///< preconditioner setup + both component solves
  double pressure_assembly_s = 0.0;
  double pressure_solve_s = 0.0;
  double correction_s = 0.0;      ///< gradient, correction, advection, regularisation
  double total_s = 0.0;
  int viscous_iterations = 0;     ///< summed over components
  int pressure_iterations = 0;
};

class ChannelFlow {
public:
  explicit ChannelFlow(const ChannelFlowSettings& settings);

  /// Steps until end_time_s (the last step is shortened to land on it), writing output.
  void run(double end_time_s);
  /// One time step; returns its length.
  double step();

  [[nodiscard]] const Particles& particles() const { return particles_; }
  [[nodiscard]] Particles& particles() { return particles_; }
  [[nodiscard]] double time_s() const { return time_s_; }
  [[nodiscard]] long step_count() const { return step_; }
  [[nodiscard]] const ChannelLattice& lattice() const { return lattice_; }
  [[nodiscard]] const KernelConstants& pressure_kernel() const { return pressure_kernel_; }
  [[nodiscard]] const KernelConstants& viscosity_kernel() const { return viscosity_kernel_; }
  [[nodiscard]] const StepTimings& last_timings() const { return timings_; }
  [[nodiscard]] const TimeStepLimits& last_time_step() const { return limits_; }
  [[nodiscard]] const NeighbourSearch& neighbours() const { return search_; }
  /// Forces the next steps to end no later than this time (used by run()).
  void set_step_end_limit(double t_s) { step_end_limit_s_ = t_s; }

private:
  void find_neighbours();
  void update_number_density();
  void choose_time_step();
  Eigen::Matrix2Xd predict_viscous_velocity();
  void solve_pressure(const Eigen::Matrix2Xd& u_star);
  void correct_and_advect(const Eigen::Matrix2Xd& u_star);
  void write_output();

  ChannelFlowSettings settings_;
  ChannelLattice lattice_;
  KernelConstants pressure_kernel_;
  KernelConstants viscosity_kernel_;
  Particles particles_;
  NeighbourSearch search_;
  TimeStepControl time_step_;
  ImplicitViscousPredictor predictor_;
  PressureSolver pressure_;
  std::optional<CollisionModel> collision_;
  std::optional<ParticleShifting> shifting_;
  std::unique_ptr<ParticleVtkSeries> output_;
  double time_s_ = 0.0;
  double dt_s_ = 0.0;
  long step_ = 0;
  double next_output_s_ = 0.0;
  double step_end_limit_s_ = std::numeric_limits<double>::infinity();
  TimeStepLimits limits_;
  StepTimings timings_;
};

} // namespace rbc::mps
