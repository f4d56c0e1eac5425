#include "solver/mps/channel_flow.hpp"

#include "solver/common/error.hpp"
#include "solver/mps/operators.hpp"

#include <chrono>
#include <cmath>

namespace rbc::mps {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

KernelConstants checked_kernel(const ChannelSpec& c, double radius_over_d0, const char* name) {
  rbc::require(radius_over_d0 > 1.0, "channel flow: ", name, " must be > 1, got ", radius_over_d0);
  // Rows sit at half-integer d0: the first fluid row at 0.5 d0 reaches radius - 0.5 d0 beyond
  // the wall plane, a wall row at depth (wall_layers - 0.5) d0 reaches radius beyond itself.
  const double rows = c.wall_layers + c.dummy_layers;
  rbc::require(rows >= radius_over_d0 - 0.5, "channel flow: ", name, " = ", radius_over_d0, " needs at least ",
               std::ceil(radius_over_d0 - 0.5), " wall + dummy layers, have ", rows);
  return KernelConstants::from_square_lattice(c.d0_m, radius_over_d0);
}
} // namespace

ChannelFlow::ChannelFlow(const ChannelFlowSettings& s)
    : settings_(s), lattice_(s.channel),
      pressure_kernel_(checked_kernel(s.channel, s.pressure_radius_over_d0, "pressure_radius_over_d0")),
      viscosity_kernel_(checked_kernel(s.channel, s.viscosity_radius_over_d0, "viscosity_radius_over_d0")),
      particles_(lattice_.build()),
      search_(std::max(pressure_kernel_.radius_m, viscosity_kernel_.radius_m), lattice_.periodic_length_m()),
      time_step_(s.channel.d0_m, s.time_step),
      predictor_(viscosity_kernel_, lattice_.walls(), s.channel.d0_m, s.viscous),
      pressure_(pressure_kernel_, s.pressure) {
  rbc::require(s.channel.wall_layers + 0.5 >= s.pressure_radius_over_d0 - 0.5,
               "channel flow: wall_layers = ", s.channel.wall_layers, " too few for the pressure radius ",
               s.pressure_radius_over_d0, " d0 (the gradient next to the wall needs wall pressures)");
  rbc::require(s.body_acceleration_m_s2.allFinite(), "channel flow: body_acceleration_m_s2 must be finite");
  rbc::require(s.output_interval_s >= 0.0, "channel flow: output_interval_s must be >= 0, got ", s.output_interval_s);
  // The pressure-kernel operators (number density, PPE, gradient, shifting) and the collision
  // pass (< d0) need only the pairs inside the pressure radius.
  search_.set_near_cutoff(std::min(pressure_kernel_.radius_m, viscosity_kernel_.radius_m));
  if (s.collision) collision_.emplace(s.channel.d0_m, *s.collision);
  if (s.shifting) shifting_.emplace(pressure_kernel_, s.channel.d0_m, *s.shifting);
  if (!s.output_dir.empty()) {
    std::filesystem::create_directories(s.output_dir);
    output_ = std::make_unique<ParticleVtkSeries>(s.output_dir, "fluid");
  }
  find_neighbours();
  update_number_density();
  if (output_) write_output();
}

void ChannelFlow::run(double end_time_s) {
  rbc::require(end_time_s >= time_s_, "channel flow: end time ", end_time_s, " s is before the current time ", time_s_, " s");
  set_step_end_limit(end_time_s);
  while (time_s_ < end_time_s * (1.0 - 1e-12)) step();
  if (output_ && output_->entries().back().first < time_s_) write_output();
}

double ChannelFlow::step() {
  const auto t_start = Clock::now();
  find_neighbours();
  update_number_density();
  choose_time_step();
  const Eigen::Matrix2Xd u_star = predict_viscous_velocity();
  solve_pressure(u_star);
  correct_and_advect(u_star);
  time_s_ += dt_s_;
  ++step_;
  timings_.total_s = since(t_start);
  if (settings_.log && settings_.log_every > 0 && step_ % settings_.log_every == 0)
    TimeStepControl::log(*settings_.log, limits_, step_, time_s_);
  if (output_ && settings_.output_interval_s > 0.0 && time_s_ >= next_output_s_ * (1.0 - 1e-12)) write_output();
  return dt_s_;
}

void ChannelFlow::find_neighbours() {
  const auto t0 = Clock::now();
  search_.rebuild(particles_.position_m);
  timings_.neighbours_s = since(t0);
}

void ChannelFlow::update_number_density() {
  const auto t0 = Clock::now();
  particles_.number_density = number_density(particles_.size(), search_.near_pairs(), pressure_kernel_);
  timings_.number_density_s = since(t0);
}

void ChannelFlow::choose_time_step() {
  limits_ = time_step_.compute(particles_, settings_.body_acceleration_m_s2.norm());
  dt_s_ = limits_.dt_s;
  if (time_s_ + dt_s_ > step_end_limit_s_) dt_s_ = step_end_limit_s_ - time_s_;
  if (dt_s_ <= 0.0) dt_s_ = limits_.dt_s;
}

Eigen::Matrix2Xd ChannelFlow::predict_viscous_velocity() {
  predictor_.assemble(particles_, search_.pairs(), dt_s_);
  Eigen::Matrix2Xd force = settings_.body_acceleration_m_s2 * particles_.density_kg_m3.transpose();
  const auto t0 = Clock::now();
  Eigen::Matrix2Xd u_star = predictor_.solve(particles_, force);
  const auto& r = predictor_.last_report();
  timings_.viscous_assembly_s = r.assembly_s;
  timings_.viscous_solve_s = since(t0);
  timings_.viscous_iterations = r.component[0].iterations + r.component[1].iterations;
  return u_star;
}

void ChannelFlow::solve_pressure(const Eigen::Matrix2Xd& u_star) {
  const auto t0 = Clock::now();
  pressure_.solve(particles_, u_star, search_.near_pairs(), dt_s_);
  timings_.pressure_assembly_s = pressure_.last_assembly_s();
  timings_.pressure_solve_s = since(t0) - timings_.pressure_assembly_s;
  timings_.pressure_iterations = pressure_.last_report().iterations;
}

void ChannelFlow::correct_and_advect(const Eigen::Matrix2Xd& u_star) {
  const auto t0 = Clock::now();
  particles_.velocity_m_s = pressure_.corrected_velocity(particles_, u_star, search_.near_pairs(), dt_s_);
  if (collision_) collision_->apply(particles_, search_.near_pairs());
  rbc::ensure_numerics(particles_.velocity_m_s.allFinite(), "channel flow: non-finite velocity at step ", step_);
  particles_.position_m += dt_s_ * particles_.velocity_m_s;
  if (shifting_) shifting_->apply(particles_, search_.near_pairs());
  const double length = lattice_.periodic_length_m();
  for (int k = 0; k < particles_.size(); ++k) {
    double& x = particles_.position_m(0, k);
    x = std::fmod(x, length);
    if (x < 0.0) x += length;
  }
  timings_.correction_s = since(t0);
}

void ChannelFlow::write_output() {
  output_->write(particles_, time_s_);
  next_output_s_ = time_s_ + settings_.output_interval_s;
}

} // namespace rbc::mps
