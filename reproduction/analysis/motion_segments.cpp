#include "reproduction/analysis/motion_segments.hpp"

#include "reproduction/analysis/angle_unwrapping.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace rbc::analysis {

namespace {
constexpr double pi = std::numbers::pi;

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}
} // namespace

MotionSegments segment_motion(const AngleSeries& series, const SegmentSettings& settings) {
  MotionSegments out;
  const std::vector<double>& t = series.gamma_t;
  if (series.size() < 3 || t.back() <= settings.transient_gamma_t) {
    out.reason = "the series ends before the transient of gamma_t = " + fmt(settings.transient_gamma_t) + " is over";
    return out;
  }
  const UnwrappedAngle mem = unwrap_modulo_pi(series.phi_Mem_rad);
  const UnwrappedAngle la = unwrap_modulo_pi(series.phi_LA_rad);
  // Unwrapping modulo π is only unambiguous if the angles move little between samples.
  const double max_step = settings.max_unwrap_step_over_pi * pi;
  for (const auto* u : {&mem.phi_rad, &la.phi_rad}) {
    for (std::size_t k = 1; k < t.size(); ++k) {
      if (t[k] < settings.transient_gamma_t || std::abs((*u)[k] - (*u)[k - 1]) <= max_step) continue;
      out.reason = std::string("sampling too coarse to unwrap: ") + (u == &mem.phi_rad ? "phi_Mem" : "phi_LA") +
                   " moves " + fmt(std::abs((*u)[k] - (*u)[k - 1]) / pi) + " pi between samples at gamma_t = " + fmt(t[k]);
      return out;
    }
  }
  const double mem_turn = mem.phi_rad.back() - interpolate(t, mem.phi_rad, settings.transient_gamma_t);
  if (std::abs(mem_turn) < pi) {
    out.reason = "phi_Mem turns by only " + fmt(mem_turn / pi) + " pi after the transient: no half membrane cycle";
    return out;
  }
  const int sense = mem_turn < 0 ? -1 : 1;
  std::vector<double> wraps = level_passage_times(t, mem.phi_rad, sense);
  std::erase_if(wraps, [&](double w) { return w < settings.transient_gamma_t; });
  for (std::size_t k = 1; k < wraps.size(); ++k) {
    MotionSegment s;
    s.start_gamma_t = wraps[k - 1];
    s.end_gamma_t = wraps[k];
    s.LA_turn_over_pi = sense * (interpolate(t, la.phi_rad, s.end_gamma_t) - interpolate(t, la.phi_rad, s.start_gamma_t)) / pi;
    s.mode = s.LA_turn_over_pi >= settings.turning_min_over_pi                  ? 'T'
             : std::abs(s.LA_turn_over_pi) <= settings.bounded_max_over_pi ? 'B'
                                                                              : 'm';
    out.segments.push_back(s);
    out.modes.push_back(s.mode);
  }
  if (out.segments.size() < 2) {
    out.reason = "only " + std::to_string(out.segments.size()) + " half membrane cycle(s) after the transient; 2 needed";
    return out;
  }
  char last = 0;
  bool turning = false, bounded = false;
  for (char c : out.modes) {
    if (c == 'm') continue;
    if (last != 0 && c != last) ++out.mode_switches;
    last = c;
    (c == 'T' ? turning : bounded) = true;
  }
  out.both_modes = turning && bounded;
  out.determined = true;
  out.reason = out.both_modes ? "both modes occur: " + std::to_string(out.mode_switches) +
                                    " switch(es) between turning (T) and bounded (B) half membrane cycles"
                              : std::string("one mode throughout: ") + (turning ? "turning" : bounded ? "bounded" : "neither") +
                                    " (" + out.modes + ")";
  return out;
}

nlohmann::json to_json(const MotionSegments& c, const SegmentSettings& settings) {
  nlohmann::json segments = nlohmann::json::array();
  for (const auto& s : c.segments)
    segments.push_back({{"start_gamma_t", s.start_gamma_t},
                        {"end_gamma_t", s.end_gamma_t},
                        {"LA_turn_over_pi", s.LA_turn_over_pi},
                        {"mode", std::string(1, s.mode)}});
  return {{"determined", c.determined},
          {"reason", c.reason},
          {"modes", c.modes},
          {"mode_switches", c.mode_switches},
          {"both_modes", c.both_modes},
          {"segments", segments},
          {"legend", "one letter per half membrane cycle (phi_Mem turning by pi): T = phi_LA turned with it by at least "
                     "turning_min_over_pi, B = |phi_LA turn| at most bounded_max_over_pi, m = in between"},
          {"rules", "reproduction/analysis/CLASSIFICATION.md (Mode census)"},
          {"settings",
           {{"transient_gamma_t", settings.transient_gamma_t},
            {"turning_min_over_pi", settings.turning_min_over_pi},
            {"bounded_max_over_pi", settings.bounded_max_over_pi},
            {"max_unwrap_step_over_pi", settings.max_unwrap_step_over_pi}}}};
}

} // namespace rbc::analysis
