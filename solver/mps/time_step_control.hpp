#pragma once
// Time step from the stability limits of the semi-implicit step, computed every step and
// logged. Viscosity is implicit, so the limits are advective (Courant number on d0 with the
// largest particle or wall speed), optionally a force limit for explicit accelerations
// (dt <= C_f sqrt(d0 / |a|max), as in SPH/MPS practice), and an explicit viscous limit
// dt <= C_nu d0^2 / nu_max that is applied only when the caller says the viscous term is
// explicit. A user maximum (e.g. to resolve a transient) caps the result.
#include "solver/mps/particles.hpp"

#include <limits>
#include <ostream>
#include <string>

namespace rbc::mps {

struct TimeStepSettings {
  double courant = 1.0;            ///< C in dt = C d0 / u_max
  double force_number = 0.25;      ///< C_f in dt = C_f sqrt(d0/a_max)
  double viscous_number = 0.125;   ///< C_nu in dt = C_nu d0^2/nu (explicit viscosity only)
  bool viscosity_explicit = false;
  double max_dt_s = std::numeric_limits<double>::infinity();
  /// Floor of the velocity scale (e.g. the wall speed) so a fluid at rest does not get an
  /// unbounded step; if 0 and nothing moves, max_dt_s must be finite.
  double min_velocity_scale_m_s = 0.0;
};

struct TimeStepLimits {
  double advective_s = std::numeric_limits<double>::infinity();
  double force_s = std::numeric_limits<double>::infinity();
  double viscous_s = std::numeric_limits<double>::infinity();
  double max_s = std::numeric_limits<double>::infinity();
  double dt_s = 0.0;
  std::string limiting;  ///< "advective", "force", "viscous" or "max_dt"
};

class TimeStepControl {
public:
  TimeStepControl(double d0_m, TimeStepSettings settings);
  /// max_acceleration_m_s2: largest explicit acceleration (0 if none).
  TimeStepLimits compute(const Particles& particles, double max_acceleration_m_s2) const;
  /// One line "dt_s=... limiting=... advective_s=... force_s=... viscous_s=...".
  static void log(std::ostream& os, const TimeStepLimits& limits, long step, double t_s);

private:
  double d0_m_;
  TimeStepSettings settings_;
};

} // namespace rbc::mps
