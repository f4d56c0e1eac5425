#include "reproduction/analysis/shape_commands.hpp"

#include "reproduction/analysis/elastic_resistance.hpp"
#include "solver/common/atomic_file.hpp"
#include "solver/common/error.hpp"
#include "solver/common/output_directory.hpp"
#include "solver/membrane/shape_file.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace rbc::analysis {

namespace {

std::string mapping_formula(CapillaryMapping m) {
  return m == CapillaryMapping::paper_runs ? "Ca_B = mu_out l_RBC^2 gamma_dot / k_B"
                                           : "Ca_B = mu_out l_RBC^2 R_RBC gamma_dot / (k_B l0)";
}

std::string format_csv(const std::vector<std::string>& header, const std::vector<const std::vector<double>*>& columns) {
  std::ostringstream os;
  os.precision(12);
  for (std::size_t c = 0; c < header.size(); ++c) os << (c ? "," : "") << header[c];
  os << "\n";
  for (std::size_t r = 0; r < columns.front()->size(); ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const double v = (*columns[c])[r];
      os << (c ? "," : "");
      if (std::isfinite(v)) os << v;
      else os << "nan";
    }
    os << "\n";
  }
  return os.str();
}

void record_plots(CommandOutcome& outcome, bool requested, const std::string& script,
                  const std::vector<std::string>& arguments) {
  if (!requested) {
    outcome.plots = {false, "plots not requested (--no-plots)"};
    outcome.json["plots"] = {{"status", "skipped"}, {"message", outcome.plots.output}};
    return;
  }
  outcome.plots = run_plot_script(script, arguments);
  outcome.json["plots"] = {{"status", outcome.plots.ok ? "written" : "failed"}, {"message", outcome.plots.output}};
}

} // namespace

nlohmann::json elastic_force_sensitivity(const std::filesystem::path& shape_file, double ca_b, double alpha,
                                         double shear_rate_1_s, CapillaryMapping mapping) {
  const membrane::ShapeFile shape = membrane::read_shape_file(shape_file);
  const double k_B = bending_constant_from_capillary(ca_b, shear_rate_1_s, mapping);
  const double F_Fld = fluid_force_scale(1.0e-3, shear_rate_1_s);
  nlohmann::json runs = nlohmann::json::array();
  double lo = INFINITY, hi = -INFINITY;
  for (PeriodicKind kind : {PeriodicKind::cspline, PeriodicKind::akima}) {
    const ElasticResistance model(shape.r_m, shape.theta0_rad, alpha, k_B, kind);
    for (int samples : {250, 1000, 4000}) {
      const double f = resistance_curve(model, F_Fld, samples).F_star_max;
      runs.push_back({{"interpolation", to_string(kind)}, {"samples", samples}, {"F_star_max", f}});
      lo = std::min(lo, f);
      hi = std::max(hi, f);
    }
  }
  // No interpolation at all: shifts by whole particles and difference quotients of E_B.
  const double nodal = nodal_shift_resistance_curve(shape.r_m, shape.theta0_rad, alpha, k_B, F_Fld).F_star_max;
  return {{"runs", runs}, {"F_star_max_min", lo}, {"F_star_max_max", hi},
          {"relative_spread", (hi - lo) / (0.5 * (hi + lo))},
          {"nodal_shift_F_star_max", nodal},
          {"nodal_shift_note", "material shifted by whole particles, F_Mem as the difference quotient of E_B"}};
}

CommandOutcome run_elastic_force(const ElasticForceRequest& q) {
  const std::vector<std::string> results = {"elastic_force.csv", "elastic_force.json", "elastic_force.png"};
  require(q.ca_b > 0.0 && std::isfinite(q.ca_b), "--ca-b must be positive, got ", q.ca_b);
  require(q.alpha >= 0.0 && std::isfinite(q.alpha), "--alpha must be >= 0, got ", q.alpha);
  // 1. The fixed shape and its natural state (Eq. 5's θ0 from the shape file), read before
  //    --out is created so that a bad shape leaves nothing behind.
  const membrane::ShapeFile shape = membrane::read_shape_file(q.shape_file);
  prepare_output_directory(q.out_dir, results, q.force);
  // 2. k_B from Ca_B with the chosen mapping; the fluid force scale of Eq. (7).
  const double k_B = bending_constant_from_capillary(q.ca_b, q.shear_rate_1_s, q.mapping);
  const double F_Fld = fluid_force_scale(1.0e-3, q.shear_rate_1_s);
  // 3. F_Mem = dE_B/dL over one full turn (Eq. 6) and its maximum relative to F_Fld.
  const ElasticResistance model(shape.r_m, shape.theta0_rad, q.alpha, k_B, q.interpolation);
  const ResistanceCurve curve = resistance_curve(model, F_Fld, q.samples);

  CommandOutcome outcome;
  outcome.json = {{"F_star_max", curve.F_star_max},
                  {"L_star_at_max", curve.L_star_at_max},
                  {"F_star_min", curve.F_star_min},
                  {"ca_b", q.ca_b},
                  {"alpha", q.alpha},
                  {"k_B_N", k_B},
                  {"mapping", to_string(q.mapping)},
                  {"mapping_formula", mapping_formula(q.mapping)},
                  {"shear_rate_1_s", q.shear_rate_1_s},
                  {"F_Fld_N_per_m", F_Fld},
                  {"interpolation", to_string(q.interpolation)},
                  {"samples", q.samples},
                  {"shape_file", q.shape_file.string()},
                  {"membrane_particles", shape.r_m.cols()},
                  {"perimeter_m", model.perimeter_m()},
                  {"direction", "L: material displacement in the tank-treading sense (clockwise)"},
                  {"sensitivity", elastic_force_sensitivity(q.shape_file, q.ca_b, q.alpha, q.shear_rate_1_s, q.mapping)}};
  write_text_atomically(q.out_dir / "elastic_force.csv",
                        format_csv({"L_star", "L_m", "E_B_N", "F_Mem_N_per_m", "F_star"},
                                   {&curve.L_star, &curve.L_m, &curve.E_B_N, &curve.F_Mem_N_per_m, &curve.F_star}));
  write_text_atomically(q.out_dir / "elastic_force.json", outcome.json.dump(2) + "\n");
  record_plots(outcome, q.plots, "plot_elastic_force.py", {(q.out_dir / "elastic_force.png").string(), q.out_dir.string()});
  write_text_atomically(q.out_dir / "elastic_force.json", outcome.json.dump(2) + "\n");
  return outcome;
}

CommandOutcome run_transition_lines(const TransitionLinesRequest& q) {
  const std::vector<std::string> results = {"transition_lines.csv", "transition_lines.json", "transition_lines.png"};
  const membrane::ShapeFile shape = membrane::read_shape_file(q.shape_file); // before --out is created
  prepare_output_directory(q.out_dir, results, q.force);
  const TransitionLines lines = transition_lines(shape.r_m, shape.theta0_rad, q.settings);

  std::vector<std::string> header{"ca_b"};
  std::vector<const std::vector<double>*> columns{&lines.ca_b};
  for (std::size_t t = 0; t < q.settings.thresholds.size(); ++t) {
    std::ostringstream name;
    name << "alpha_at_F_star_" << q.settings.thresholds[t];
    header.push_back(name.str());
    columns.push_back(&lines.alpha[t]);
  }
  CommandOutcome outcome;
  outcome.json = {{"thresholds", q.settings.thresholds},
                  {"mapping", to_string(q.settings.mapping)},
                  {"mapping_formula", mapping_formula(q.settings.mapping)},
                  {"interpolation", to_string(q.settings.interpolation)},
                  {"samples", q.settings.samples},
                  {"alpha_max", q.settings.alpha_max},
                  {"shear_rate_1_s", q.settings.shear_rate_1_s},
                  {"shape_file", q.shape_file.string()},
                  {"note", "alpha: smallest alpha with F*_Max >= threshold (nan: none up to alpha_max)"}};
  write_text_atomically(q.out_dir / "transition_lines.csv", format_csv(header, columns));
  write_text_atomically(q.out_dir / "transition_lines.json", outcome.json.dump(2) + "\n");
  record_plots(outcome, q.plots, "plot_transition_lines.py", {q.out_dir.string()});
  write_text_atomically(q.out_dir / "transition_lines.json", outcome.json.dump(2) + "\n");
  return outcome;
}

} // namespace rbc::analysis
