#include "reproduction/analysis/run_directory.hpp"

#include "reproduction/analysis/angle_series.hpp"
#include "solver/common/atomic_file.hpp"
#include "solver/common/error.hpp"

namespace rbc::analysis {

RunAnalysis analyse_run_directory(const std::filesystem::path& run_dir, const RunAnalysisOptions& options) {
  namespace fs = std::filesystem;
  require(fs::is_directory(run_dir), "RUN_DIR: '", run_dir.string(), "' is not a directory");
  const fs::path angles = run_dir / "angles.csv";
  require(fs::exists(angles), "RUN_DIR: '", run_dir.string(), "' holds no angles.csv");

  RunAnalysis result;
  const AngleSeries series = read_angle_series(angles);
  result.summary = analyse_motion(series, options.motion);
  result.json = to_json(result.summary, options.motion);
  result.json["source"] = angles.string();
  result.json["samples"] = series.size();
  result.json["gamma_t_range"] = {series.gamma_t.empty() ? 0.0 : series.gamma_t.front(),
                                  series.gamma_t.empty() ? 0.0 : series.gamma_t.back()};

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
