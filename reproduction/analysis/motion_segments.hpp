#pragma once
// Does the motion change mode during a run? The class of motion_metrics.hpp is one verdict for
// the whole analysis window; near the tank-treading/tumbling transition a run can tumble for a
// while and then oscillate (or the reverse). The paper reports no such intermittency ("not
// obtained in the present study", Sec. IV; data_ref motion.no_intermittency). This census
// makes the question answerable: every half membrane cycle after the transient (φ_Mem turning
// by π, one π-wrap of the written angle to the next) is classed by how far the long axis turned
// in the same time. Rules in CLASSIFICATION.md ("Mode census"); thresholds in SegmentSettings.
#include "reproduction/analysis/angle_series.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace rbc::analysis {

struct SegmentSettings {
  /// Segments start at the first π-wrap of φ_Mem at or after this γ̇t (as MotionSettings).
  double transient_gamma_t = 0.0;
  /// A half membrane cycle is "turning" if φ_LA turned, in the membrane's sense, by at least
  /// this [π rad]; a locked (tumbling) axis turns by ~π, i.e. r = ΔΦ_LA/ΔΦ_Mem ≈ 1.
  double turning_min_over_pi = 0.5;
  /// ... and "bounded" if |ΔΦ_LA| is at most this [π rad] (tank-treading or oscillation: the
  /// axis returns; an oscillation of half peak-to-peak a changes it by at most 2a).
  double bounded_max_over_pi = 0.25;
  /// Largest step between samples that unwrapping modulo π can trust [π rad].
  double max_unwrap_step_over_pi = 0.35;
};

struct MotionSegment {
  double start_gamma_t = 0.0;
  double end_gamma_t = 0.0;
  double LA_turn_over_pi = 0.0; ///< ΔΦ_LA/π, positive in the membrane's sense of rotation
  char mode = 'm';              ///< 'T' turning, 'B' bounded, 'm' in between
};

struct MotionSegments {
  bool determined = false; ///< false: too short, no membrane rotation or too coarse (see reason)
  std::string reason;
  std::vector<MotionSegment> segments;
  std::string modes;     ///< the segments' modes in order, e.g. "TTTTB"
  int mode_switches = 0; ///< changes between T and B, ignoring 'm' segments
  bool both_modes = false; ///< at least one T and one B segment after the transient
};

/// The census of one angle series. Never throws for a short or still series: it reports
/// determined = false with the reason instead.
MotionSegments segment_motion(const AngleSeries& series, const SegmentSettings& settings = {});

/// As written to RUN_DIR/motion_segments.json.
nlohmann::json to_json(const MotionSegments& census, const SegmentSettings& settings);

} // namespace rbc::analysis
