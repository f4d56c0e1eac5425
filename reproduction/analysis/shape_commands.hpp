#pragma once
// `rbc-analyze elastic-force` and `rbc-analyze transition-lines`: Sec. III D on a shape file.
#include "reproduction/analysis/capillary_number.hpp"
#include "reproduction/analysis/periodic_interpolation.hpp"
#include "reproduction/analysis/python_plot.hpp"
#include "reproduction/analysis/transition_lines.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>

namespace rbc::analysis {

struct ElasticForceRequest {
  std::filesystem::path shape_file;
  std::filesystem::path out_dir;
  double ca_b = 1.0;
  double alpha = 1.0;
  double shear_rate_1_s = 1000.0;
  CapillaryMapping mapping = CapillaryMapping::paper_runs;
  PeriodicKind interpolation = PeriodicKind::cspline;
  int samples = 2000;
  bool force = false;
  bool plots = true;
};

struct CommandOutcome {
  nlohmann::json json; ///< the JSON written next to the CSV
  PlotOutcome plots;
};

/// Fig. 6 for one (Ca_B, α): elastic_force.csv, elastic_force.json (F_star_max, the mapping
/// used, and how F*_Max moves with the interpolation and the sample count), elastic_force.png.
CommandOutcome run_elastic_force(const ElasticForceRequest& request);

/// F*_Max of one (Ca_B, α) for each interpolation × sample count, to show its sensitivity.
nlohmann::json elastic_force_sensitivity(const std::filesystem::path& shape_file, double ca_b, double alpha,
                                         double shear_rate_1_s, CapillaryMapping mapping);

struct TransitionLinesRequest {
  std::filesystem::path shape_file;
  std::filesystem::path out_dir;
  TransitionLineSettings settings;
  bool force = false;
  bool plots = true;
};

/// Fig. 5's lines: transition_lines.csv, transition_lines.json, transition_lines.png.
CommandOutcome run_transition_lines(const TransitionLinesRequest& request);

} // namespace rbc::analysis
