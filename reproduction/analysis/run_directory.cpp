#include "reproduction/analysis/run_directory.hpp"

#include "reproduction/analysis/angle_series.hpp"
#include "reproduction/analysis/cell_deformation.hpp"
#include "solver/common/atomic_file.hpp"
#include "solver/common/error.hpp"

namespace rbc::analysis {

namespace {
std::filesystem::path angles_file_of(const std::filesystem::path& run_dir) {
  namespace fs = std::filesystem;
  require(fs::is_directory(run_dir), "RUN_DIR: '", run_dir.string(), "' is not a directory");
  const fs::path angles = run_dir / "angles.csv";
  require(fs::exists(angles), "RUN_DIR: '", run_dir.string(), "' holds no angles.csv");
  return angles;
}

MotionSegments write_census(const std::filesystem::path& run_dir, const std::filesystem::path& angles,
                            const AngleSeries& series, const SegmentSettings& settings) {
  MotionSegments census = segment_motion(series, settings);
  nlohmann::json j = to_json(census, settings);
  j["source"] = angles.string();
  j["samples"] = series.size();
  write_text_atomically(run_dir / "motion_segments.json", j.dump(2) + "\n");
  return census;
}

SegmentSettings census_settings(const MotionSettings& motion) {
  SegmentSettings s;
  s.transient_gamma_t = motion.transient_gamma_t;
  s.max_unwrap_step_over_pi = motion.max_unwrap_step_over_pi;
  return s;
}
} // namespace

MotionSegments write_motion_segments(const std::filesystem::path& run_dir, const SegmentSettings& settings) {
  const std::filesystem::path angles = angles_file_of(run_dir);
  return write_census(run_dir, angles, read_angle_series(angles), settings);
}

RunAnalysis analyse_run_directory(const std::filesystem::path& run_dir, const RunAnalysisOptions& options) {
  namespace fs = std::filesystem;
  const fs::path angles = angles_file_of(run_dir);

  RunAnalysis result;
  const AngleSeries series = read_angle_series(angles);
  result.summary = analyse_motion(series, options.motion);
  result.json = to_json(result.summary, options.motion);
  result.json["taylor_deformation"] = to_json(measure_deformation(series, result.summary), result.summary);
  result.json["source"] = angles.string();
  result.json["samples"] = series.size();
  result.json["gamma_t_range"] = {series.gamma_t.empty() ? 0.0 : series.gamma_t.front(),
                                  series.gamma_t.empty() ? 0.0 : series.gamma_t.back()};

  result.segments = write_census(run_dir, angles, series, census_settings(options.motion));

  // The summary is the result: it is on disk before any plotting is attempted.
  const fs::path summary_file = run_dir / "summary.json";
  result.json["plots"] = {{"status", "pending"}};
  write_text_atomically(summary_file, result.json.dump(2) + "\n");

  if (!options.plots) {
    result.plots = {false, "plots not requested (--no-plots)"};
    result.json["plots"] = {{"status", "skipped"}, {"message", result.plots.output}};
  } else {
    result.plots = run_plot_script("plot_motion.py", {run_dir.string(), summary_file.string()});
    result.json["plots"] = {{"status", result.plots.ok ? "written" : "failed"}, {"message", result.plots.output}};
  }
  write_text_atomically(summary_file, result.json.dump(2) + "\n");
  return result;
}

} // namespace rbc::analysis
