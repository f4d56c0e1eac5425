#include "solver/mps/time_step_control.hpp"

#include "solver/common/error.hpp"

#include <cmath>

namespace rbc::mps {

TimeStepControl::TimeStepControl(double d0_m, TimeStepSettings s) : d0_m_(d0_m), settings_(s) {
  rbc::require(d0_m > 0.0, "time step: d0_m must be > 0, got ", d0_m);
  rbc::require(s.courant > 0.0 && s.courant <= 2.0, "time step: courant must be in (0, 2], got ", s.courant);
  rbc::require(s.force_number > 0.0 && s.force_number <= 1.0, "time step: force_number must be in (0, 1], got ", s.force_number);
  rbc::require(s.viscous_number > 0.0 && s.viscous_number <= 0.5, "time step: viscous_number must be in (0, 0.5], got ",
               s.viscous_number);
  rbc::require(s.max_dt_s > 0.0, "time step: max_dt_s must be > 0, got ", s.max_dt_s);
  rbc::require(s.min_velocity_scale_m_s >= 0.0, "time step: min_velocity_scale_m_s must be >= 0, got ",
               s.min_velocity_scale_m_s);
}

TimeStepLimits TimeStepControl::compute(const Particles& p, double max_acceleration_m_s2) const {
  TimeStepLimits lim;
  double u_max = settings_.min_velocity_scale_m_s;
  double nu_max = 0.0;
  for (int k = 0; k < p.size(); ++k) {
    u_max = std::max(u_max, p.velocity_m_s.col(k).norm());
    if (is_mobile(p.type[static_cast<std::size_t>(k)])) nu_max = std::max(nu_max, p.viscosity_Pa_s[k] / p.density_kg_m3[k]);
  }
  rbc::ensure_numerics(std::isfinite(u_max), "time step: non-finite velocity");
  if (u_max > 0.0) lim.advective_s = settings_.courant * d0_m_ / u_max;                    // CFL
  if (max_acceleration_m_s2 > 0.0) lim.force_s = settings_.force_number * std::sqrt(d0_m_ / max_acceleration_m_s2);
  if (settings_.viscosity_explicit && nu_max > 0.0) lim.viscous_s = settings_.viscous_number * d0_m_ * d0_m_ / nu_max;
  lim.max_s = settings_.max_dt_s;
  lim.dt_s = lim.max_s;
  lim.limiting = "max_dt";
  auto take = [&](double v, const char* name) {
    if (v < lim.dt_s) {
      lim.dt_s = v;
      lim.limiting = name;
    }
  };
  take(lim.advective_s, "advective");
  take(lim.force_s, "force");
  take(lim.viscous_s, "viscous");
  rbc::require(std::isfinite(lim.dt_s), "time step: nothing limits dt (fluid at rest and max_dt_s infinite); set max_dt_s");
  return lim;
}

void TimeStepControl::log(std::ostream& os, const TimeStepLimits& l, long step, double t_s) {
  os << "step=" << step << " t_s=" << t_s << " dt_s=" << l.dt_s << " limiting=" << l.limiting
     << " advective_s=" << l.advective_s << " force_s=" << l.force_s << " viscous_s=" << l.viscous_s << '\n';
}

} // namespace rbc::mps
