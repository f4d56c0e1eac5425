#pragma once
// `rbc-analyze RUN_DIR`: reads RUN_DIR/angles.csv, classifies and measures the motion, writes
// RUN_DIR/summary.json and the mode census RUN_DIR/motion_segments.json, then draws the angle
// plot (Figs. 2–3 style) and membrane snapshots.
#include "reproduction/analysis/motion_metrics.hpp"
#include "reproduction/analysis/motion_segments.hpp"
#include "reproduction/analysis/python_plot.hpp"

#include <filesystem>

namespace rbc::analysis {

struct RunAnalysisOptions {
  MotionSettings motion;
  bool plots = true;
};

struct RunAnalysis {
  MotionSummary summary;
  nlohmann::json json;       ///< what summary.json holds
  MotionSegments segments;   ///< what motion_segments.json holds
  PlotOutcome plots;         ///< ok = false with the reason if plotting failed or was skipped
};

/// Analyses one run directory. Throws InputError for a missing directory or a malformed
/// angles.csv; a plot failure is recorded in summary.json ("plots") and returned, not thrown.
RunAnalysis analyse_run_directory(const std::filesystem::path& run_dir, const RunAnalysisOptions& options);

/// `rbc-analyze segments RUN_DIR`: only the mode census, written to RUN_DIR/motion_segments.json;
/// summary.json is left as it is (e.g. an archived run whose angles.csv was thinned afterwards:
/// the census, over half membrane cycles of ~30-50 gamma_t, does not depend on that sampling,
/// the periods of summary.json would).
MotionSegments write_motion_segments(const std::filesystem::path& run_dir, const SegmentSettings& settings);

} // namespace rbc::analysis
