#include "reproduction/analysis/motion_metrics.hpp"

#include "reproduction/analysis/angle_unwrapping.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace rbc::analysis {

namespace {

constexpr double pi = std::numbers::pi;

CycleStatistic statistic(std::vector<double> values) {
  CycleStatistic s;
  s.per_cycle = std::move(values);
  const double n = static_cast<double>(s.per_cycle.size());
  for (double v : s.per_cycle) s.mean += v / n;
  if (s.per_cycle.size() > 1) {
    double sum = 0.0;
    for (double v : s.per_cycle) sum += (v - s.mean) * (v - s.mean);
    s.spread = std::sqrt(sum / (n - 1.0));
  }
  return s;
}

} // namespace

double time_average(const std::vector<double>& t, const std::vector<double>& u, double a, double b,
                    bool wrapped) {
  std::vector<double> pt{a};
  std::vector<double> pu{interpolate(t, u, a)};
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] > a && t[k] < b) {
      pt.push_back(t[k]);
      pu.push_back(u[k]);
    }
  }
  pt.push_back(b);
  pu.push_back(interpolate(t, u, b));
  double integral = 0.0;
  for (std::size_t k = 1; k < pt.size(); ++k) {
    const double t0 = pt[k - 1], t1 = pt[k], u0 = pu[k - 1], u1 = pu[k];
    if (!wrapped) {
      integral += 0.5 * (u0 + u1) * (t1 - t0);
      continue;
    }
    // Break points of the segment at the wrap levels π/2 + mπ it crosses.
    std::vector<double> cuts{0.0, 1.0};
    if (u1 != u0) {
      const double lo = std::min(u0, u1), hi = std::max(u0, u1);
      for (double level = pi / 2 + pi * std::ceil((lo - pi / 2) / pi); level < hi; level += pi)
        cuts.push_back((level - u0) / (u1 - u0));
      std::sort(cuts.begin(), cuts.end());
    }
    for (std::size_t c = 1; c < cuts.size(); ++c) {
      const double va = u0 + cuts[c - 1] * (u1 - u0), vb = u0 + cuts[c] * (u1 - u0);
      const double offset = 0.5 * (va + vb) - wrap_half_open(0.5 * (va + vb));
      integral += 0.5 * (va + vb - 2.0 * offset) * (cuts[c] - cuts[c - 1]) * (t1 - t0);
    }
  }
  return integral / (b - a);
}

namespace {

/// Centred moving average over a time window of the given width (all samples within ±width/2).
std::vector<double> moving_time_average(const std::vector<double>& t, const std::vector<double>& u,
                                        double width) {
  std::vector<double> out(u.size());
  std::size_t lo = 0, hi = 0;
  double sum = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    while (hi < u.size() && t[hi] <= t[k] + width / 2) sum += u[hi++];
    while (t[lo] < t[k] - width / 2) sum -= u[lo++];
    out[k] = sum / static_cast<double>(hi - lo);
  }
  return out;
}

/// Upward crossings of `level` that are confirmed by a swing from below level − band to
/// above level + band (noise near the level gives no spurious crossings).
std::vector<double> upward_crossings(const std::vector<double>& t, const std::vector<double>& s,
                                     double level, double band) {
  std::vector<double> crossings;
  bool armed = false;
  double last_crossing = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (s[k] < level - band) armed = true;
    if (k > 0 && s[k - 1] < level && s[k] >= level)
      last_crossing = t[k - 1] + (level - s[k - 1]) / (s[k] - s[k - 1]) * (t[k] - t[k - 1]);
    if (armed && s[k] >= level + band) {
      crossings.push_back(last_crossing);
      armed = false;
    }
  }
  return crossings;
}

double largest_step_in(const std::vector<double>& t, const std::vector<double>& u, double a, double b,
                       double& at) {
  double largest = 0.0;
  for (std::size_t k = 1; k < u.size(); ++k) {
    if (t[k] < a || t[k - 1] > b) continue;
    if (std::abs(u[k] - u[k - 1]) > largest) {
      largest = std::abs(u[k] - u[k - 1]);
      at = t[k];
    }
  }
  return largest;
}

std::string str(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

} // namespace

double wrap_half_open(double x) { return x - pi * std::ceil((x - pi / 2) / pi); }

CycleStatistic scaled(CycleStatistic s, double factor) {
  s.mean *= factor;
  s.spread *= std::abs(factor);
  for (double& v : s.per_cycle) v *= factor;
  return s;
}

MotionSummary analyse_motion(const AngleSeries& series, const MotionSettings& settings) {
  MotionSummary out;
  out.transient_gamma_t = settings.transient_gamma_t;
  auto undetermined = [&out](const std::string& why) {
    out.motion = "undetermined";
    out.reason = why;
    return out;
  };
  const std::vector<double>& t = series.gamma_t;
  if (series.size() < 3) return undetermined("only " + std::to_string(series.size()) + " samples");
  if (t.back() <= settings.transient_gamma_t)
    return undetermined("the series ends at gamma_t = " + str(t.back()) +
                        ", before the transient of " + str(settings.transient_gamma_t) + " is over");

  const std::vector<double> mem = unwrap_modulo_pi(series.phi_Mem_rad).phi_rad;
  const std::vector<double> la = unwrap_modulo_pi(series.phi_LA_rad).phi_rad;

  // 1. The membrane must rotate: its sense is that of its net turn after the transient.
  const double mem_turn = mem.back() - interpolate(t, mem, settings.transient_gamma_t);
  if (std::abs(mem_turn) < pi / 2)
    return undetermined("phi_Mem turns by only " + str(mem_turn / pi) + " pi after gamma_t = " +
                        str(settings.transient_gamma_t) + ": no membrane rotation to measure");
  out.membrane_sense = mem_turn < 0 ? -1 : 1;

  // 2. Whole membrane cycles: a 2π turn is two π-wraps of the written angle.
  std::vector<double> wraps = level_passage_times(t, mem, out.membrane_sense);
  std::erase_if(wraps, [&](double w) { return w < settings.transient_gamma_t; });
  out.cycles_Mem = wraps.empty() ? 0 : static_cast<int>((wraps.size() - 1) / 2);
  if (out.cycles_Mem < settings.min_cycles)
    return undetermined("only " + std::to_string(out.cycles_Mem) +
                        " whole membrane rotations (2 pi) after gamma_t = " +
                        str(settings.transient_gamma_t) + "; at least " +
                        std::to_string(settings.min_cycles) + " are needed");
  const double ta = wraps.front();
  const double tb = wraps[2 * static_cast<std::size_t>(out.cycles_Mem)];
  out.transient_gamma_t = ta;
  out.window_end_gamma_t = tb;

  // 3. Unwrapping modulo π is only unambiguous if the angles move little between samples.
  double step_at = 0.0;
  const double max_step = settings.max_unwrap_step_over_pi * pi;
  for (const auto* u : {&mem, &la}) {
    const double step = largest_step_in(t, *u, ta, tb, step_at);
    if (step > max_step)
      return undetermined("sampling too coarse to unwrap: " + std::string(u == &mem ? "phi_Mem" : "phi_LA") +
                          " moves " + str(step / pi) + " pi between samples at gamma_t = " + str(step_at) +
                          " (limit " + str(settings.max_unwrap_step_over_pi) + " pi)");
  }

  std::vector<double> periods;
  for (int k = 0; k < out.cycles_Mem; ++k)
    periods.push_back(wraps[2 * static_cast<std::size_t>(k) + 2] - wraps[2 * static_cast<std::size_t>(k)]);
  out.gammaT_Mem = statistic(periods);

  // 4. How φ_LA moves over the same whole membrane cycles.
  out.LA_to_Mem_rotation_ratio =
      (interpolate(t, la, tb) - interpolate(t, la, ta)) / (interpolate(t, mem, tb) - interpolate(t, mem, ta));
  const std::vector<double> la_smooth =
      moving_time_average(t, la, settings.smoothing_fraction_of_T_Mem * out.gammaT_Mem->mean);
  double raw_min = interpolate(t, la, ta), raw_max = raw_min;
  double smooth_min = interpolate(t, la_smooth, ta), smooth_max = smooth_min;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < ta || t[k] > tb) continue;
    raw_min = std::min(raw_min, la[k]);
    raw_max = std::max(raw_max, la[k]);
    smooth_min = std::min(smooth_min, la_smooth[k]);
    smooth_max = std::max(smooth_max, la_smooth[k]);
  }
  out.LA_range_over_pi = (raw_max - raw_min) / pi;
  out.LA_half_peak_to_peak_over_pi = 0.5 * (smooth_max - smooth_min) / pi;
  const double r = out.LA_to_Mem_rotation_ratio;

  if (std::abs(r - 1.0) <= settings.locked_ratio_tolerance) {
    // 5a. Tumbling: the long axis turns with the membrane; T_LA from its own π-wraps.
    std::vector<double> la_wraps = level_passage_times(t, la, out.membrane_sense);
    std::erase_if(la_wraps, [&](double w) { return w < ta; });
    out.cycles_LA = la_wraps.empty() ? 0 : static_cast<int>((la_wraps.size() - 1) / 2);
    if (out.cycles_LA < settings.min_cycles)
      return undetermined("phi_LA turns with the membrane (r = " + str(r) + ") but completes only " +
                          std::to_string(out.cycles_LA) + " whole rotations; at least " +
                          std::to_string(settings.min_cycles) + " are needed");
    std::vector<double> la_periods, la_means;
    for (int k = 0; k < out.cycles_LA; ++k) {
      const double a = la_wraps[2 * static_cast<std::size_t>(k)], b = la_wraps[2 * static_cast<std::size_t>(k) + 2];
      la_periods.push_back(b - a);
      la_means.push_back(time_average(t, la, a, b, true));
    }
    out.gammaT_LA = statistic(la_periods);
    out.Phi_LA_over_pi = scaled(statistic(la_means), 1.0 / pi);
    out.motion = "tumbling";
    out.reason = "phi_LA turns with the membrane: r = dPhi_LA/dPhi_Mem = " + str(r) + " within " +
                 str(settings.locked_ratio_tolerance) + " of 1";
    return out;
  }

  if (std::abs(r) > settings.bounded_ratio_tolerance || out.LA_range_over_pi >= 1.0)
    return undetermined("phi_LA neither bounded nor turning with the membrane: r = dPhi_LA/dPhi_Mem = " +
                        str(r) + ", range of phi_LA = " + str(out.LA_range_over_pi) + " pi");

  // 5b. Bounded φ_LA: the mean inclination over each membrane cycle, in (−π/2, π/2].
  std::vector<double> cycle_means;
  for (int k = 0; k < out.cycles_Mem; ++k)
    cycle_means.push_back(time_average(t, la, wraps[2 * static_cast<std::size_t>(k)],
                                       wraps[2 * static_cast<std::size_t>(k) + 2], false));
  const double window_mean = time_average(t, la, ta, tb, false);
  const double shift = window_mean - wrap_half_open(window_mean);
  for (double& m : cycle_means) m -= shift;
  out.Phi_LA_over_pi = scaled(statistic(cycle_means), 1.0 / pi);

  if (out.LA_half_peak_to_peak_over_pi < settings.tank_treading_max_amplitude_over_pi) {
    out.motion = "tank-treading";
    out.reason = "phi_LA bounded (r = " + str(r) + ") with half peak-to-peak " +
                 str(out.LA_half_peak_to_peak_over_pi) + " pi below " +
                 str(settings.tank_treading_max_amplitude_over_pi) + " pi";
    return out;
  }

  // 5c. Rotational oscillation: periods between confirmed upward crossings of the mean.
  const double amplitude = 0.5 * (smooth_max - smooth_min);
  std::vector<double> crossings =
      upward_crossings(t, la_smooth, window_mean, settings.hysteresis_fraction * amplitude);
  std::erase_if(crossings, [&](double c) { return c < ta; });
  out.cycles_LA = crossings.empty() ? 0 : static_cast<int>(crossings.size() - 1);
  if (out.cycles_LA < settings.min_cycles)
    return undetermined("phi_LA is bounded but varies by +-" + str(out.LA_half_peak_to_peak_over_pi) +
                        " pi without " + std::to_string(settings.min_cycles) +
                        " whole oscillation cycles (found " + std::to_string(out.cycles_LA) + ")");
  std::vector<double> la_periods, amplitudes;
  for (int k = 0; k < out.cycles_LA; ++k) {
    const double a = crossings[static_cast<std::size_t>(k)], b = crossings[static_cast<std::size_t>(k) + 1];
    la_periods.push_back(b - a);
    double lo = interpolate(t, la_smooth, a), hi = lo;
    for (std::size_t j = 0; j < t.size(); ++j) {
      if (t[j] < a || t[j] > b) continue;
      lo = std::min(lo, la_smooth[j]);
      hi = std::max(hi, la_smooth[j]);
    }
    amplitudes.push_back(0.5 * (hi - lo));
  }
  out.gammaT_LA = statistic(la_periods);
  out.Phi_OA_over_pi = scaled(statistic(amplitudes), 1.0 / pi);
  out.motion = "rotational-oscillation";
  out.reason = "phi_LA bounded (r = " + str(r) + ") and oscillating by +-" +
               str(out.Phi_OA_over_pi->mean) + " pi over " + std::to_string(out.cycles_LA) + " whole cycles";
  return out;
}

nlohmann::json to_json(const MotionSummary& s, const MotionSettings& settings) {
  nlohmann::json j;
  j["motion"] = s.motion;
  j["reason"] = s.reason;
  auto put = [&j](const std::string& name, const std::optional<CycleStatistic>& v) {
    if (v) {
      j[name] = v->mean;
      j[name + "_spread"] = v->spread;
      j[name + "_per_cycle"] = v->per_cycle;
    } else {
      j[name] = nullptr;
      j[name + "_spread"] = nullptr;
      j[name + "_per_cycle"] = nlohmann::json::array();
    }
  };
  put("gammaT_Mem", s.gammaT_Mem);
  put("gammaT_LA", s.gammaT_LA);
  put("Phi_LA_over_pi", s.Phi_LA_over_pi);
  put("Phi_OA_over_pi", s.Phi_OA_over_pi);
  j["T_LA_over_T_Mem"] = (s.gammaT_LA && s.gammaT_Mem) ? nlohmann::json(s.gammaT_LA->mean / s.gammaT_Mem->mean)
                                                       : nlohmann::json(nullptr);
  j["membrane_sense"] = s.membrane_sense < 0 ? "clockwise" : (s.membrane_sense > 0 ? "counter-clockwise" : "none");
  // The paper's figures show clockwise tank-treading with Φ_LA > 0 (Sec. III A). A run that turns
  // counter-clockwise (e.g. the walls of Sec. II C taken literally in a y-up frame) is its mirror
  // image under y -> -y: periods and amplitudes are unchanged, angles change sign.
  const bool mirrored = s.membrane_sense > 0;
  j["paper_frame"] = {{"mirrored", mirrored},
                      {"Phi_LA_over_pi", s.Phi_LA_over_pi ? nlohmann::json((mirrored ? -1.0 : 1.0) * s.Phi_LA_over_pi->mean)
                                                          : nlohmann::json(nullptr)},
                      {"note", "angles as in the paper's clockwise frame: sign of Phi_LA flipped if the membrane "
                               "turned counter-clockwise; periods and Phi_OA are unaffected"}};
  j["transient_discarded_gamma_t"] = s.transient_gamma_t;
  j["window_gamma_t"] = {s.transient_gamma_t, s.window_end_gamma_t};
  j["cycles_Mem"] = s.cycles_Mem;
  j["cycles_LA"] = s.cycles_LA;
  j["LA_to_Mem_rotation_ratio"] = s.LA_to_Mem_rotation_ratio;
  j["LA_range_over_pi"] = s.LA_range_over_pi;
  j["LA_half_peak_to_peak_over_pi"] = s.LA_half_peak_to_peak_over_pi;
  j["uncertainty"] = "*_spread: sample standard deviation over the whole cycles listed in *_per_cycle";
  j["rules"] = "reproduction/analysis/CLASSIFICATION.md";
  j["settings"] = {{"transient_gamma_t", settings.transient_gamma_t},
                   {"min_cycles", settings.min_cycles},
                   {"locked_ratio_tolerance", settings.locked_ratio_tolerance},
                   {"bounded_ratio_tolerance", settings.bounded_ratio_tolerance},
                   {"tank_treading_max_amplitude_over_pi", settings.tank_treading_max_amplitude_over_pi},
                   {"smoothing_fraction_of_T_Mem", settings.smoothing_fraction_of_T_Mem},
                   {"hysteresis_fraction", settings.hysteresis_fraction},
                   {"max_unwrap_step_over_pi", settings.max_unwrap_step_over_pi}};
  return j;
}

} // namespace rbc::analysis
