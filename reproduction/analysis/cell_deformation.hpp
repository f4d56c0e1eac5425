#pragma once
// How much the cell deforms, for the statements the paper makes by eye (Tsubota & Wada 2010):
//  - Sec. III A, Fig. 2: with a uniform natural state "a greater Ca_B results in a more
//    elongated RBC shape" (tank-treading);
//  - Sec. III B, Fig. 3: a tumbling RBC "is compressed around -0.3 pi to -0.5 pi in the
//    longitudinal direction phi_LA", and "the degree of RBC deformation decreases with
//    decreasing Ca_B".
// The measure is the Taylor deformation D = (a - b)/(a + b) that rbc-run writes per step
// (angles.csv column taylor_deformation), taken over the same analysis window as the motion
// metrics (whole membrane cycles after the transient).
#include "reproduction/analysis/angle_series.hpp"
#include "reproduction/analysis/motion_metrics.hpp"

#include <nlohmann/json.hpp>

#include <optional>

namespace rbc::analysis {

struct DeformationSummary {
  double mean = 0.0; ///< time average of D over the window
  double min = 0.0;
  double max = 0.0;
  /// Tumbling only: φ_LA [π rad, the run's own frame] at the least D of each half turn, the
  /// half turns cut where the long axis passes the flow's extensional axis (−sense·π/4, the
  /// least compressed orientation), so that each compression lies inside one of them. Mean
  /// and spread of a line angle: circular, on 2φ.
  std::optional<CycleStatistic> compression_phi_LA_over_pi;
};

/// nullopt if the series has no taylor_deformation column or the motion is undetermined (no
/// window to average over).
std::optional<DeformationSummary> measure_deformation(const AngleSeries& series, const MotionSummary& motion);

/// The "taylor_deformation" object of summary.json (null for nullopt). The compression angle is
/// given in the paper's clockwise frame too (sign flipped for a counter-clockwise run, as
/// summary.json's paper_frame does for Φ_LA).
nlohmann::json to_json(const std::optional<DeformationSummary>& d, const MotionSummary& motion);

} // namespace rbc::analysis
