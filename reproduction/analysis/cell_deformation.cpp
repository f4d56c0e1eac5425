#include "reproduction/analysis/cell_deformation.hpp"

#include "reproduction/analysis/angle_unwrapping.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rbc::analysis {

namespace {
constexpr double pi = std::numbers::pi;

/// Mean and sample spread of line angles (defined modulo π): circular statistics of 2φ.
CycleStatistic line_angle_statistic(const std::vector<double>& phi) {
  CycleStatistic s;
  s.per_cycle = phi;
  double c = 0, sn = 0;
  for (double p : phi) {
    c += std::cos(2 * p);
    sn += std::sin(2 * p);
  }
  s.mean = wrap_half_open(0.5 * std::atan2(sn, c));
  if (phi.size() > 1) {
    double ss = 0;
    for (double p : phi) ss += std::pow(wrap_half_open(p - s.mean), 2);
    s.spread = std::sqrt(ss / static_cast<double>(phi.size() - 1));
  }
  return s;
}
} // namespace

std::optional<DeformationSummary> measure_deformation(const AngleSeries& series, const MotionSummary& motion) {
  const std::vector<double>& t = series.gamma_t;
  const std::vector<double>& D = series.taylor_deformation;
  if (D.size() != t.size() || D.empty() || motion.motion == "undetermined") return std::nullopt;
  const double ta = motion.transient_gamma_t, tb = motion.window_end_gamma_t;

  DeformationSummary out;
  out.min = out.max = interpolate(t, D, ta);
  out.mean = time_average(t, D, ta, tb, false);
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= ta && t[k] <= tb) {
      out.min = std::min(out.min, D[k]);
      out.max = std::max(out.max, D[k]);
    }

  if (motion.motion == "tumbling") {
    const int sense = motion.membrane_sense;
    // Shift so that the level passages of level_passage_times (sense·π/2 + k·sense·π) fall where
    // the long axis lies along the extensional axis, −sense·π/4 + k·sense·π.
    std::vector<double> shifted = unwrap_modulo_pi(series.phi_LA_rad).phi_rad;
    for (double& p : shifted) p += 3 * sense * pi / 4;
    std::vector<double> cuts = level_passage_times(t, shifted, sense);
    std::erase_if(cuts, [&](double c) { return c < ta || c > tb; });
    std::vector<double> at_least_D;
    for (std::size_t h = 0; h + 1 < cuts.size(); ++h) {
      std::size_t best = t.size();
      for (std::size_t k = 0; k < t.size(); ++k)
        if (t[k] > cuts[h] && t[k] <= cuts[h + 1] && (best == t.size() || D[k] < D[best])) best = k;
      if (best < t.size()) at_least_D.push_back(series.phi_LA_rad[best]);
    }
    if (!at_least_D.empty()) out.compression_phi_LA_over_pi = scaled(line_angle_statistic(at_least_D), 1.0 / pi);
  }
  return out;
}

nlohmann::json to_json(const std::optional<DeformationSummary>& d, const MotionSummary& motion) {
  if (!d) return nullptr;
  nlohmann::json j = {{"mean", d->mean}, {"min", d->min}, {"max", d->max}, {"range", d->max - d->min},
                      {"definition", "D = (a - b)/(a + b) of the ellipse with the cell's second moment of area, "
                                     "over window_gamma_t"}};
  if (d->compression_phi_LA_over_pi) {
    const double f = motion.membrane_sense > 0 ? -1.0 : 1.0; // to the paper's clockwise frame
    const CycleStatistic& c = *d->compression_phi_LA_over_pi;
    j["compression_phi_LA_over_pi"] = c.mean;
    j["compression_phi_LA_over_pi_spread"] = c.spread;
    j["compression_phi_LA_over_pi_per_half_turn"] = c.per_cycle;
    j["paper_frame"] = {{"compression_phi_LA_over_pi", f * c.mean},
                        {"compression_phi_LA_over_pi_per_half_turn", scaled(c, f).per_cycle}};
    j["compression_note"] = "phi_LA at the least D of each half turn of a tumbling cell, half turns cut where "
                            "the long axis passes the extensional axis; circular mean and spread";
  } else {
    j["compression_phi_LA_over_pi"] = nullptr;
  }
  return j;
}

} // namespace rbc::analysis
