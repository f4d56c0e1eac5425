#pragma once
// Angles of Fig. 1(d) are defined modulo π (an axis, not a vector), in (−π/2, π/2]. A full
// 2π turn of the cell therefore shows as two jumps of π in the written series. Unwrapping
// removes those jumps so that rotation becomes a continuous, monotone-on-average curve.
#include <vector>

namespace rbc::analysis {

struct UnwrappedAngle {
  std::vector<double> phi_rad;   ///< continuous angle, same length as the input
  double largest_step_rad = 0.0; ///< largest |step| between samples after unwrapping (≤ π/2)
  std::size_t largest_step_index = 0;
};

/// Adds multiples of π so that consecutive samples differ by at most π/2. The result is only
/// trustworthy if the true motion between samples is well below π/2: see largest_step_rad.
UnwrappedAngle unwrap_modulo_pi(const std::vector<double>& phi_rad);

/// Times at which a continuous angle first passes the successive levels
/// level0, level0 + sense·π, level0 + 2·sense·π, ... (sense = ±1), linearly interpolated.
/// With level0 = sense·π/2 these are exactly the π-wraps of the written (−π/2, π/2] angle.
/// Only the first passage of each level counts, so noise around a level gives one event.
std::vector<double> level_passage_times(const std::vector<double>& time,
                                        const std::vector<double>& phi_rad, int sense);

/// Linear interpolation of (time, value) at t, clamped to the ends.
double interpolate(const std::vector<double>& time, const std::vector<double>& value, double t);

} // namespace rbc::analysis
