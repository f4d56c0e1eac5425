// The elastic-force and transition-lines commands end to end on a synthetic shape file, and the
// run-directory command with the real plotting Python (skipped if it is not installed).
#include "reproduction/analysis/elastic_resistance.hpp"
#include "reproduction/analysis/run_directory.hpp"
#include "reproduction/analysis/shape_commands.hpp"
#include "solver/common/error.hpp"
#include "solver/membrane/shape_file.hpp"
#include "synthetic_series.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace rbc::analysis;

namespace {
fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("rbc-analysis-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}
fs::path write_dimpled_shape(const fs::path& dir) {
  rbc::membrane::ShapeFile shape;
  shape.r_m.resize(2, 48);
  for (int i = 0; i < 48; ++i) {
    const double t = 2 * std::numbers::pi * i / 48;
    const double rho = 3.0e-6 * (1.0 - 0.25 * std::cos(2 * t));
    shape.r_m(0, i) = 1.3 * rho * std::cos(t);
    shape.r_m(1, i) = 0.8 * rho * std::sin(t);
  }
  shape.theta0_rad = rbc::membrane::turning_angles(shape.r_m);
  const fs::path file = dir / "shape.csv";
  rbc::membrane::write_shape_file(file, shape);
  return file;
}
} // namespace

TEST(ShapeCommands, ElasticForceWritesCsvAndJsonAndRefusesToOverwrite) {
  const fs::path dir = fresh_dir("ef");
  ElasticForceRequest q;
  q.shape_file = write_dimpled_shape(dir);
  q.out_dir = dir / "out";
  q.ca_b = 5.0;
  q.alpha = 3.5;
  q.samples = 400;
  q.plots = false;
  const CommandOutcome out = run_elastic_force(q);
  const auto shape = rbc::membrane::read_shape_file(q.shape_file);
  const ElasticResistance model(shape.r_m, shape.theta0_rad, 3.5, 2e-11, PeriodicKind::cspline);
  EXPECT_DOUBLE_EQ(out.json["F_star_max"].get<double>(), resistance_curve(model, 1e-5, 400).F_star_max);
  EXPECT_EQ(out.json["mapping"], "paper-runs");
  EXPECT_DOUBLE_EQ(out.json["k_B_N"].get<double>(), 2e-11);
  EXPECT_TRUE(out.json["sensitivity"].contains("nodal_shift_F_star_max"));
  std::ifstream csv(q.out_dir / "elastic_force.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "L_star,L_m,E_B_N,F_Mem_N_per_m,F_star");
  EXPECT_THROW(run_elastic_force(q), rbc::InputError); // results exist, no --force
  q.alpha = -1.0;
  q.force = true;
  EXPECT_THROW(run_elastic_force(q), rbc::InputError);
  fs::remove_all(dir);
}

TEST(ShapeCommands, TransitionLinesTable) {
  const fs::path dir = fresh_dir("tl");
  TransitionLinesRequest q;
  q.shape_file = write_dimpled_shape(dir);
  q.out_dir = dir / "out";
  q.settings.ca_b_points = 2;
  q.settings.samples = 200;
  q.settings.alpha_max = 2.0;
  q.plots = false;
  run_transition_lines(q);
  std::ifstream csv(q.out_dir / "transition_lines.csv");
  std::string header, row;
  std::getline(csv, header);
  EXPECT_EQ(header, "ca_b,alpha_at_F_star_1.17,alpha_at_F_star_1.33");
  int rows = 0;
  while (std::getline(csv, row)) ++rows;
  EXPECT_EQ(rows, 2);
  fs::remove_all(dir);
}

TEST(ShapeCommands, RunDirectoryPlotsWithThePlottingPython) {
  if (!fs::exists(plotting_python())) GTEST_SKIP() << "no " << plotting_python();
  const fs::path dir = fresh_dir("plots");
  {
    const auto s = rbc::analysis::testing::synthetic([](double) { return 0.3; }, [](double g) { return -2 * std::numbers::pi * g / 40; },
                                      130.0, 0.5);
    std::ofstream out(dir / "angles.csv");
    out.precision(17);
    out << "t_s,gamma_t,phi_LA_rad,phi_Mem_rad\n";
    for (std::size_t k = 0; k < s.size(); ++k)
      out << s.t_s[k] << "," << s.gamma_t[k] << "," << s.phi_LA_rad[k] << "," << s.phi_Mem_rad[k] << "\n";
  }
  const RunAnalysis r = analyse_run_directory(dir, {});
  EXPECT_TRUE(r.plots.ok) << r.plots.output;
  EXPECT_TRUE(fs::exists(dir / "angles.png"));
  EXPECT_EQ(r.json["plots"]["status"], "written");
  EXPECT_NE(r.plots.output.find("no membrane.pvd"), std::string::npos) << r.plots.output;
  fs::remove_all(dir);
}
