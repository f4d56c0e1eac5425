#pragma once
// Motion metrics of Sec. II C / Figs. 2–4: the class of motion (tank-treading, rotational
// oscillation, tumbling), the periods γ̇T_Mem and γ̇T_LA of a full 2π rotation, the mean
// inclination Φ_LA and the mean oscillation amplitude Φ_OA. The rules are written down in
// reproduction/analysis/CLASSIFICATION.md; every threshold is a field of MotionSettings.
#include "reproduction/analysis/angle_series.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace rbc::analysis {

struct MotionSettings {
  /// Analysis starts at the first π-wrap of φ_Mem at or after this γ̇t (the transient before
  /// it, and the partial half-turn up to that wrap, are discarded).
  double transient_gamma_t = 0.0;
  /// Whole cycles (2π membrane rotations; for φ_LA whole oscillations or rotations) needed.
  int min_cycles = 2;
  /// φ_LA turns with the membrane (tumbling) if its net rotation over the membrane cycles is
  /// this close to the membrane's: |r − 1| ≤ tolerance, r = ΔΦ_LA/ΔΦ_Mem.
  double locked_ratio_tolerance = 0.15;
  /// φ_LA is bounded (tank-treading or oscillation) if |r| ≤ this and its range is < π.
  double bounded_ratio_tolerance = 0.15;
  /// Bounded φ_LA with a smoothed half peak-to-peak below this [π rad] is tank-treading.
  double tank_treading_max_amplitude_over_pi = 0.01;
  /// Width of the moving time average applied to φ_LA before extrema and mean crossings
  /// are taken, as a fraction of γ̇T_Mem (suppresses noise; attenuates a T_Mem/2
  /// oscillation's amplitude by < 0.3 %).
  double smoothing_fraction_of_T_Mem = 0.02;
  /// Hysteresis band of the mean-crossing detector, as a fraction of the amplitude.
  double hysteresis_fraction = 0.25;
  /// Largest step between samples that unwrapping modulo π can trust [π rad].
  double max_unwrap_step_over_pi = 0.35;
};

/// Mean over cycles and the standard deviation over cycles (the stated uncertainty).
struct CycleStatistic {
  double mean = 0.0;
  double spread = 0.0; ///< sample standard deviation over the cycles (0 for a single cycle)
  std::vector<double> per_cycle;
};

struct MotionSummary {
  std::string motion; ///< "tank-treading", "rotational-oscillation", "tumbling", "undetermined"
  std::string reason; ///< why "undetermined", or the rule that decided the class
  int membrane_sense = 0; ///< −1 clockwise (φ_Mem decreasing), +1 counter-clockwise, 0 none
  double transient_gamma_t = 0.0; ///< start of the analysis window (γ̇t)
  double window_end_gamma_t = 0.0;
  int cycles_Mem = 0;
  int cycles_LA = 0;
  double LA_to_Mem_rotation_ratio = 0.0; ///< r = ΔΦ_LA/ΔΦ_Mem over the membrane cycles
  double LA_range_over_pi = 0.0;         ///< max − min of unwrapped φ_LA in the window
  double LA_half_peak_to_peak_over_pi = 0.0; ///< of the smoothed φ_LA in the window
  std::optional<CycleStatistic> gammaT_Mem;
  std::optional<CycleStatistic> gammaT_LA;
  std::optional<CycleStatistic> Phi_LA_over_pi;
  std::optional<CycleStatistic> Phi_OA_over_pi;
};

/// x mapped into (−π/2, π/2], the convention of Fig. 1(d).
double wrap_half_open(double x);

/// Time average over [a, b] of the piecewise-linear curve through the samples (t, u). With
/// `wrapped`, the average is of the curve mapped into (−π/2, π/2]: segments are split where it jumps.
double time_average(const std::vector<double>& t, const std::vector<double>& u, double a, double b, bool wrapped);

/// s with its mean, spread and per-cycle values multiplied by `factor` (e.g. 1/π).
CycleStatistic scaled(CycleStatistic s, double factor);

/// Classifies the motion and measures its periods and angles.
/// Never guesses: anything the rules cannot decide is "undetermined" with the reason.
MotionSummary analyse_motion(const AngleSeries& series, const MotionSettings& settings = {});

/// The summary as written to summary.json (schema in CLASSIFICATION.md).
nlohmann::json to_json(const MotionSummary& summary, const MotionSettings& settings);

} // namespace rbc::analysis
