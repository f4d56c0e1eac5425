#pragma once
// Plots are drawn by small matplotlib scripts in reproduction/analysis/plots/, run with the
// Python that has numpy/matplotlib/vtk (Debian's /usr/bin/python3, found by CMake). A missing
// or broken Python never costs a result: callers write their data first and report the plot
// failure next to it.
#include <filesystem>
#include <string>
#include <vector>

namespace rbc::analysis {

struct PlotOutcome {
  bool ok = false;
  std::string output; ///< what the script printed (stdout and stderr), or why it did not run
};

/// The Python interpreter: $RBC_ANALYSIS_PYTHON if set, else the one CMake found.
std::string plotting_python();

/// Runs plots/<script> with the given arguments; never throws for a failing script.
PlotOutcome run_plot_script(const std::string& script, const std::vector<std::string>& arguments);

} // namespace rbc::analysis
