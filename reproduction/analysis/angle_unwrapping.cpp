#include "reproduction/analysis/angle_unwrapping.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rbc::analysis {

UnwrappedAngle unwrap_modulo_pi(const std::vector<double>& phi_rad) {
  UnwrappedAngle out;
  out.phi_rad.resize(phi_rad.size());
  if (phi_rad.empty()) return out;
  out.phi_rad[0] = phi_rad[0];
  for (std::size_t k = 1; k < phi_rad.size(); ++k) {
    double step = phi_rad[k] - phi_rad[k - 1];
    step -= std::numbers::pi * std::round(step / std::numbers::pi); // now in [−π/2, π/2]
    out.phi_rad[k] = out.phi_rad[k - 1] + step;
    if (std::abs(step) > out.largest_step_rad) {
      out.largest_step_rad = std::abs(step);
      out.largest_step_index = k;
    }
  }
  return out;
}

std::vector<double> level_passage_times(const std::vector<double>& time,
                                        const std::vector<double>& phi_rad, int sense) {
  std::vector<double> passages;
  if (phi_rad.size() < 2) return passages;
  const double s = sense >= 0 ? 1.0 : -1.0;
  const double pi = std::numbers::pi;
  // First level strictly beyond the starting value, on the grid s·π/2 + m·π.
  double level = s * pi / 2 + s * pi * std::floor((s * phi_rad[0] - pi / 2) / pi + 1.0);
  for (std::size_t k = 1; k < phi_rad.size(); ++k) {
    while (s * (phi_rad[k] - level) >= 0.0) {
      const double a = phi_rad[k - 1], b = phi_rad[k];
      // The previous sample may already be past the level if it was passed earlier by noise;
      // then the passage is placed at this sample's predecessor interval start.
      const double w = (b != a) ? std::clamp((level - a) / (b - a), 0.0, 1.0) : 1.0;
      passages.push_back(time[k - 1] + w * (time[k] - time[k - 1]));
      level += s * pi;
    }
  }
  return passages;
}

double interpolate(const std::vector<double>& time, const std::vector<double>& value, double t) {
  if (t <= time.front()) return value.front();
  if (t >= time.back()) return value.back();
  const auto it = std::upper_bound(time.begin(), time.end(), t);
  const std::size_t k = static_cast<std::size_t>(it - time.begin());
  const double w = (t - time[k - 1]) / (time[k] - time[k - 1]);
  return value[k - 1] + w * (value[k] - value[k - 1]);
}

} // namespace rbc::analysis
