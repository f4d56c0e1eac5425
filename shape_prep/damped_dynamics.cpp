#include "shape_prep/damped_dynamics.hpp"

#include "solver/common/error.hpp"

#include <cmath>

namespace rbc::shape_prep {

DampedDynamicsSettings DampedDynamicsSettings::for_model(const AppendixAModel& model, double soft_mode_ratio,
                                                         double courant) {
  constexpr double density_kg_m3 = 1.0e3; // blood plasma (Sec. II C)
  constexpr double thickness_m = 1.0;     // unit thickness h of the 2-D model
  DampedDynamicsSettings s;
  s.m_S_kg = density_kg_m3 * model.l0_m() * model.l0_m() * thickness_m;
  const double lambda_max = model.stiffness_bound_N_m();
  s.dt_s = courant / std::sqrt(lambda_max / s.m_S_kg);
  s.mu_S_kg_s = 2.0 * std::sqrt(s.m_S_kg * lambda_max / soft_mode_ratio);
  return s;
}

DampedDynamicsRelaxation::DampedDynamicsRelaxation(const AppendixAModel& model, const DampedDynamicsSettings& settings)
    : model_(model), settings_(settings) {}

RelaxationResult DampedDynamicsRelaxation::run(const membrane::Points& start) const {
  const double m = settings_.m_S_kg;
  const double mu = settings_.mu_S_kg_s;
  const double dt = settings_.dt_s;
  const double tolerance = model_.parameters().tolerance;
  const double force_scale = model_.force_scale_N();

  RelaxationResult result;
  result.method = "damped dynamics, Eq. (A1)";
  membrane::Points r = start;
  membrane::Points v = membrane::Points::Zero(2, r.cols());
  // Eq. (A1) by finite differences, the damping term centred in time:
  //   m (v^{n+1} − v^n)/Δt + μ (v^{n+1} + v^n)/2 = F(r^n),   r^{n+1} = r^n + Δt v^{n+1}.
  const double keep = (m / dt - 0.5 * mu) / (m / dt + 0.5 * mu);
  const double push = 1.0 / (m / dt + 0.5 * mu);
  long step = 0;
  while (true) {
    const membrane::Points force = -model_.gradient(r); // Eq. (A2)
    ++result.gradient_evaluations;
    const double residual = force.colwise().norm().maxCoeff() / force_scale;
    ensure_numerics(std::isfinite(residual), "damped dynamics diverged (non-finite force) at step ", step,
                    ": the membrane folded through a bending singularity (|θ − θ0| → π); a target area this far "
                    "below the swollen cell's is out of the model's reach");
    if (residual < tolerance) {
      result.converged = true;
      result.stop_reason = "max |F_i| below tolerance";
      break;
    }
    if (step >= model_.parameters().max_steps) {
      result.stop_reason = "step limit reached";
      break;
    }
    v = keep * v + push * force;
    r += dt * v;
    ++step;
  }
  result.r_m = r;
  result.steps = step;
  result.residual = model_.relative_residual(r);
  result.energy_J_m = model_.energy(r);
  return result;
}

} // namespace rbc::shape_prep
