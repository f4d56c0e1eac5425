// rbc-analyze — stage 3 of mps-rbc: reads only files.
//   rbc-analyze RUN_DIR                       motion class and metrics -> RUN_DIR/summary.json
//                                             (and the mode census -> RUN_DIR/motion_segments.json)
//   rbc-analyze segments RUN_DIR              the mode census only (summary.json untouched)
//   rbc-analyze elastic-force --shape ...     F_Mem/F_Fld against L* (Sec. III D, Fig. 6)
//   rbc-analyze transition-lines --shape ...  F*_Max = 1.17 / 1.33 lines of Fig. 5
// Exit codes: 0 success (a plot failure is reported but does not fail the command),
// 2 bad input (message names the option, file or value), 1 anything else.
#include "reproduction/analysis/run_directory.hpp"
#include "reproduction/analysis/shape_commands.hpp"
#include "solver/common/error.hpp"

#include <CLI/CLI.hpp>

#include <iostream>

namespace {

void report_plots(const rbc::analysis::PlotOutcome& plots) {
  if (!plots.ok) std::cerr << "rbc-analyze: WARNING: plots not made: " << plots.output << "\n";
}

int run(int argc, char** argv) {
  using namespace rbc::analysis;
  CLI::App app{"rbc-analyze: motion metrics of a run directory, and the elastic resistance force of "
               "Tsubota & Wada, PRE 81, 011910 (2010), Sec. III D"};
  app.require_subcommand(0, 1);

  // --- default: a run directory ---
  std::string run_dir;
  RunAnalysisOptions run_options;
  bool no_plots = false;
  app.add_option("RUN_DIR", run_dir, "run directory with angles.csv (written by rbc-run)");
  app.add_option("--transient-gamma-t", run_options.motion.transient_gamma_t,
                 "discard the series before this normalised time gamma_t [-]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--min-cycles", run_options.motion.min_cycles, "whole cycles needed to decide [-]")
      ->check(CLI::Range(1, 1000));
  app.add_flag("--no-plots", no_plots, "write the JSON/CSV results only");

  // --- segments ---
  std::string seg_dir;
  SegmentSettings seg;
  auto* segments = app.add_subcommand("segments", "mode census only: RUN_DIR/motion_segments.json (summary.json untouched)");
  segments->add_option("RUN_DIR", seg_dir, "run directory with angles.csv")->required();
  segments->add_option("--transient-gamma-t", seg.transient_gamma_t,
                       "discard the series before this normalised time gamma_t [-]")
      ->check(CLI::NonNegativeNumber);

  // --- elastic-force ---
  ElasticForceRequest ef;
  std::string ef_mapping = "paper-runs", ef_interp = "cspline";
  auto* elastic = app.add_subcommand("elastic-force", "F_Mem/F_Fld against L* for one (Ca_B, alpha) (Fig. 6)");
  elastic->add_option("--shape", ef.shape_file, "shape.csv (rbc-shape)")->required();
  elastic->add_option("--ca-b", ef.ca_b, "bending capillary number Ca_B [-]")->required();
  elastic->add_option("--alpha", ef.alpha, "natural-state nonuniformity alpha of Eq. (5) [-]")->required();
  elastic->add_option("--out", ef.out_dir, "output directory")->required();
  elastic->add_option("--mapping", ef_mapping, "Ca_B -> k_B: paper-runs (default) or printed");
  elastic->add_option("--interpolation", ef_interp, "periodic spline of theta(s): cspline (default) or akima");
  elastic->add_option("--samples", ef.samples, "L samples over one turn [-]")->check(CLI::Range(8, 10000000));
  elastic->add_option("--shear-rate", ef.shear_rate_1_s, "shear rate gamma_dot [1/s]")->check(CLI::PositiveNumber);
  elastic->add_flag("--force", ef.force, "overwrite earlier results in --out");
  elastic->add_flag("--no-plots", no_plots, "write the JSON/CSV results only");

  // --- transition-lines ---
  TransitionLinesRequest tl;
  std::string tl_mapping = "paper-runs", tl_interp = "cspline";
  auto* lines = app.add_subcommand("transition-lines", "(Ca_B, alpha) lines of F*_Max = 1.17 and 1.33 (Fig. 5)");
  lines->add_option("--shape", tl.shape_file, "shape.csv (rbc-shape)")->required();
  lines->add_option("--out", tl.out_dir, "output directory (default: current directory)");
  lines->add_option("--thresholds", tl.settings.thresholds, "F*_Max levels [-]");
  lines->add_option("--ca-b-points", tl.settings.ca_b_points, "log-spaced Ca_B values in [0.05, 5] [-]")
      ->check(CLI::Range(2, 10000));
  lines->add_option("--alpha-max", tl.settings.alpha_max, "largest alpha searched [-]")->check(CLI::PositiveNumber);
  lines->add_option("--mapping", tl_mapping, "Ca_B -> k_B: paper-runs (default) or printed");
  lines->add_option("--interpolation", tl_interp, "periodic spline of theta(s): cspline (default) or akima");
  lines->add_flag("--force", tl.force, "overwrite earlier results in --out");
  lines->add_flag("--no-plots", no_plots, "write the JSON/CSV results only");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  if (*segments) {
    const MotionSegments census = write_motion_segments(seg_dir, seg);
    std::cout << "modes: " << (census.modes.empty() ? "-" : census.modes) << " (" << census.reason << ")\n"
              << "wrote " << (std::filesystem::path(seg_dir) / "motion_segments.json").string() << "\n";
    return 0;
  }
  if (*elastic) {
    ef.mapping = parse_capillary_mapping(ef_mapping, "--mapping");
    ef.interpolation = parse_periodic_kind(ef_interp, "--interpolation");
    ef.plots = !no_plots;
    const CommandOutcome outcome = run_elastic_force(ef);
    std::cout << "F*_Max = " << outcome.json["F_star_max"].get<double>() << " at L* = "
              << outcome.json["L_star_at_max"].get<double>() << " (Ca_B = " << ef.ca_b << ", alpha = " << ef.alpha
              << ", mapping " << ef_mapping << ", k_B = " << outcome.json["k_B_N"].get<double>() << " N)\n"
              << "wrote " << (ef.out_dir / "elastic_force.csv").string() << ", elastic_force.json\n";
    if (!no_plots) report_plots(outcome.plots);
    return 0;
  }
  if (*lines) {
    if (tl.out_dir.empty()) tl.out_dir = ".";
    tl.settings.mapping = parse_capillary_mapping(tl_mapping, "--mapping");
    tl.settings.interpolation = parse_periodic_kind(tl_interp, "--interpolation");
    tl.plots = !no_plots;
    const CommandOutcome outcome = run_transition_lines(tl);
    std::cout << "wrote " << (tl.out_dir / "transition_lines.csv").string() << ", transition_lines.json\n";
    if (!no_plots) report_plots(outcome.plots);
    return 0;
  }
  rbc::require(!run_dir.empty(), "RUN_DIR: give a run directory, or a subcommand (see --help)");
  run_options.plots = !no_plots;
  const RunAnalysis result = analyse_run_directory(run_dir, run_options);
  std::cout << "motion: " << result.summary.motion << " (" << result.summary.reason << ")\n";
  if (result.summary.gammaT_Mem)
    std::cout << "gammaT_Mem = " << result.summary.gammaT_Mem->mean << " +- " << result.summary.gammaT_Mem->spread
              << " over " << result.summary.cycles_Mem << " cycles\n";
  if (result.summary.gammaT_LA)
    std::cout << "gammaT_LA = " << result.summary.gammaT_LA->mean << " +- " << result.summary.gammaT_LA->spread
              << " over " << result.summary.cycles_LA << " cycles\n";
  std::cout << "modes: " << (result.segments.modes.empty() ? "-" : result.segments.modes) << " ("
            << result.segments.reason << ")\n";
  std::cout << "wrote " << (std::filesystem::path(run_dir) / "summary.json").string() << ", motion_segments.json\n";
  if (!no_plots) report_plots(result.plots);
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const rbc::InputError& e) {
    std::cerr << "rbc-analyze: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rbc-analyze: failed: " << e.what() << "\n";
    return 1;
  }
}
