#include "reproduction/analysis/transition_lines.hpp"

#include "reproduction/analysis/elastic_resistance.hpp"
#include "solver/common/error.hpp"

#include <cmath>
#include <limits>

namespace rbc::analysis {

namespace {
/// h(α) = max_L dÊ_B/dL [1/m] for unit k_B.
double unit_max_force(const membrane::Points& shape, const Eigen::VectorXd& theta0, double alpha,
                      const TransitionLineSettings& s) {
  const ElasticResistance model(shape, theta0, alpha, 1.0, s.interpolation);
  return max_resistance_force(model, s.samples);
}
} // namespace

double max_relative_resistance(const membrane::Points& shape, const Eigen::VectorXd& theta0_rad, double ca_b,
                               double alpha, const TransitionLineSettings& s) {
  const double k_B = bending_constant_from_capillary(ca_b, s.shear_rate_1_s, s.mapping);
  return k_B * unit_max_force(shape, theta0_rad, alpha, s) / fluid_force_scale(s.mu_out_Pa_s, s.shear_rate_1_s, s.l_RBC_m);
}

TransitionLines transition_lines(const membrane::Points& shape, const Eigen::VectorXd& theta0_rad,
                                 const TransitionLineSettings& s) {
  require(s.ca_b_min > 0.0 && s.ca_b_max > s.ca_b_min, "transition lines: need 0 < Ca_B min < Ca_B max");
  require(s.ca_b_points >= 2, "transition lines: need at least 2 Ca_B points");
  require(s.alpha_max > 0.0 && s.alpha_scan_step > 0.0, "transition lines: alpha range must be positive");
  const double F_Fld = fluid_force_scale(s.mu_out_Pa_s, s.shear_rate_1_s, s.l_RBC_m);

  // h(α) on the scan grid, computed once for all Ca_B and thresholds.
  std::vector<double> grid, h;
  for (double a = 0.0; a <= s.alpha_max + 1e-12; a += s.alpha_scan_step) {
    grid.push_back(a);
    h.push_back(unit_max_force(shape, theta0_rad, a, s));
  }

  TransitionLines lines;
  lines.alpha.assign(s.thresholds.size(), {});
  for (int c = 0; c < s.ca_b_points; ++c) {
    const double ca_b = s.ca_b_min * std::pow(s.ca_b_max / s.ca_b_min, static_cast<double>(c) / (s.ca_b_points - 1));
    lines.ca_b.push_back(ca_b);
    const double k_B = bending_constant_from_capillary(ca_b, s.shear_rate_1_s, s.mapping);
    for (std::size_t t = 0; t < s.thresholds.size(); ++t) {
      const double target = s.thresholds[t] * F_Fld / k_B; // h(α) that gives the threshold
      double alpha = std::numeric_limits<double>::quiet_NaN();
      for (std::size_t g = 1; g < grid.size(); ++g) {
        if (h[g - 1] < target && h[g] >= target) {
          double lo = grid[g - 1], hi = grid[g];
          for (int it = 0; it < 40 && hi - lo > 1e-4 * s.alpha_scan_step; ++it) {
            const double mid = 0.5 * (lo + hi);
            (unit_max_force(shape, theta0_rad, mid, s) >= target ? hi : lo) = mid;
          }
          alpha = 0.5 * (lo + hi);
          break;
        }
        if (g == 1 && h[0] >= target) { alpha = 0.0; break; }
      }
      lines.alpha[t].push_back(alpha);
    }
  }
  return lines;
}

} // namespace rbc::analysis
