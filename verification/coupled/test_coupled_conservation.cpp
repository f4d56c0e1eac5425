// Verification of the coupled model (issues 5 and 9) at the paper's resolution and the step the
// solver uses for production runs (Courant 1, dt = 4e-5 s), shortened for CI:
//  - cell at rest (walls still), uniform theta0 = 0, stiffest Ca_B = 0.05 (k_B = 2e-9 N):
//    enclosed area and inner-fluid mean number density within 0.5 % over 50 steps (2 ms; the
//    issue's 50 ms is the CoupledConservationFull case, label reproduction);
//  - shear, uniform theta0 = 0, Ca_B = 0.5, to gamma t = 4: area and perimeter within 1 %;
//  - in all: no fluid particle on the wrong side of the membrane in any step, and the local
//    number-density deviation |n - n0|/n0 of every inner-fluid particle below w(d0)/n0 (= 0.168
//    for r_e = 2.1 d0): no particle has lost or gained more than one nearest neighbour's worth
//    of number density — no voids, no clusters.
// The shape comes from the rbc_shape fixture (rbc-shape's shape.csv).
#include "solver/common/error.hpp"
#include "solver/rbc/case_reader.hpp"
#include "solver/rbc/coupled_run.hpp"
#include "solver/mps/kernel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <iterator>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

using namespace rbc::coupled;

namespace {

std::map<std::string, std::vector<double>> read_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string n; std::getline(header, n, ',');) names.push_back(n);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string v;
    for (std::size_t k = 0; k < names.size() && std::getline(row, v, ','); ++k) cols[names[k]].push_back(std::stod(v));
  }
  return cols;
}

std::map<std::string, std::vector<double>> run_case(const std::string& name, const std::vector<std::string>& set) {
  RunOptions o;
  o.parameters = read_case(std::nullopt, set);
  o.shape_file = RBC_SHAPE_FILE;
  o.out_dir = std::filesystem::path(RBC_OUT_DIR) / name;
  o.force = true;
  std::ostringstream terminal;
  run_coupled(o, terminal);
  std::cout << terminal.str().substr(terminal.str().rfind("done:")) ;
  return read_csv(o.out_dir / "angles.csv");
}

/// Largest relative drift of the inner-fluid mean number density from its value at the first
/// step (step 0 is written before any number density is computed).
double density_drift(const std::map<std::string, std::vector<double>>& c) {
  const auto& m = c.at("inner_density_mean_deviation");
  double worst = 0;
  for (std::size_t k = 1; k < m.size(); ++k) worst = std::max(worst, std::abs((1 + m[k]) / (1 + m[1]) - 1));
  return worst;
}

/// The stated bound on the local inner-fluid number-density deviation: one nearest neighbour's
/// weight, w(d0)/n0, of the number-density kernel.
double local_density_bound() {
  const rbc::coupled::CaseParameters p;
  const auto k = rbc::mps::KernelConstants::from_square_lattice(p.d0_m, p.re_pressure_over_d0);
  return k.weight(p.d0_m) / k.n0;
}

/// Area within area_bound of its initial value, no fluid particle on the wrong side, the local
/// density bound, and (at rest, where it is the criterion) the mean inner density within
/// density_bound of its first-step value. Under shear the mean is printed only: plasma passing
/// the membrane and the membrane's own particles enter and leave the inner particles'
/// neighbourhoods and move it by up to 0.6 % (theta0 = 0, Ca_B = 0.5) and 2.2 % (alpha = 3.5,
/// Ca_B = 5) over gamma_t = 200 (full-length runs of 2026-12-14).
void check_conservation(const std::map<std::string, std::vector<double>>& c, double area_bound, std::size_t steps,
                        std::optional<double> density_bound = std::nullopt) {
  const auto& area = c.at("area_m2");
  ASSERT_GE(area.size(), steps + 1); // more rows if a particle outran the walls and shortened dt
  double worst = 0, worst_local = 0;
  for (std::size_t k = 0; k < area.size(); ++k) {
    worst = std::max(worst, std::abs(area[k] / area[0] - 1));
    EXPECT_EQ(c.at("inner_particles_outside")[k], 0) << "step " << k;
    EXPECT_EQ(c.at("plasma_particles_inside")[k], 0) << "step " << k;
    EXPECT_EQ(c.at("fluid_beyond_walls")[k], 0) << "step " << k;
    if (k > 0) worst_local = std::max(worst_local, c.at("inner_density_max_deviation")[k]);
  }
  const double drift = density_drift(c), bound = local_density_bound();
  std::cout << "largest area drift " << 100 * worst << " %, largest inner mean density drift " << 100 * drift
            << " %, largest local inner |n - n0|/n0 " << worst_local << " (bound " << bound << ")\n";
  EXPECT_LT(worst, area_bound);
  if (density_bound) {
    EXPECT_LT(drift, *density_bound);
  }
  EXPECT_LT(worst_local, bound);
}

} // namespace

TEST(CoupledConservation, CellAtRestStiffestUniformFlatNaturalState) {
  const auto c = run_case("rest_ca0.05_theta0", {"natural_state=uniform", "theta0_uniform_rad=0", "wall_speed_m_s=0",
                                                 "k_b_N=2e-9", "dt_max_s=4e-5", "max_steps=50", "output_every_gamma_t=1"});
  check_conservation(c, 0.005, 50, 0.005);
}

TEST(CoupledConservation, ShearUniformFlatNaturalStateCaB05) {
  const auto c = run_case("shear_ca0.5_theta0", {"natural_state=uniform", "theta0_uniform_rad=0", "ca_b=0.5",
                                                 "end_gamma_t=4"});
  check_conservation(c, 0.01, 100);
  const auto& perimeter = c.at("perimeter_m");
  EXPECT_LT(std::abs(perimeter.back() / perimeter.front() - 1), 0.01);
}

TEST(CoupledConservation, AreaDriftBeyondTheStatedBoundStopsTheRun) {
  // The run checks the enclosed area every step against area_drift_bound (issue 5: "within a
  // stated bound"). A bound far under the first steps' drift (~1e-5) must stop it with an error,
  // and its log must name the key; the closing line of a run that ends reports the largest drift.
  RunOptions o;
  o.parameters = read_case(std::nullopt, {"ca_b=1", "max_steps=5", "area_drift_bound=1e-12"});
  o.shape_file = RBC_SHAPE_FILE;
  o.out_dir = std::filesystem::path(RBC_OUT_DIR) / "area_bound";
  o.force = true;
  std::ostringstream sink;
  EXPECT_THROW(run_coupled(o, sink), rbc::NumericalError);
  auto log_of = [](const std::filesystem::path& dir) {
    std::ifstream in(dir / "run.log");
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_NE(log_of(o.out_dir).find("area_drift_bound"), std::string::npos);
  o.parameters = read_case(std::nullopt, {"ca_b=1", "max_steps=5"});
  run_coupled(o, sink);
  EXPECT_NE(log_of(o.out_dir).find("largest area drift"), std::string::npos);
}

TEST(CoupledRestart, ContinuesBitwiseIdentically) {
  // Run A: 20 steps straight. Run B: 10 steps, then --restart to the same end. angles.csv must
  // agree byte for byte (same thread count, refactorisations on fixed step numbers).
  const std::vector<std::string> base{"ca_b=1", "checkpoint_every_gamma_t=0.4", "output_every_gamma_t=0.4"};
  auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.begin(), base.begin(), base.end());
    return extra;
  };
  const auto dir = std::filesystem::path(RBC_OUT_DIR);
  RunOptions a;
  a.parameters = read_case(std::nullopt, with({"end_gamma_t=0.8"}));
  a.shape_file = RBC_SHAPE_FILE;
  a.out_dir = dir / "restart_a";
  a.force = true;
  std::ostringstream sink;
  run_coupled(a, sink);
  RunOptions b = a;
  b.parameters = read_case(std::nullopt, with({"end_gamma_t=0.4"}));
  b.out_dir = dir / "restart_b";
  run_coupled(b, sink);
  b.parameters = read_case(std::nullopt, with({"end_gamma_t=0.8"}));
  b.restart_dir = b.out_dir;
  b.force = false;
  run_coupled(b, sink);
  auto slurp = [](const std::filesystem::path& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string ta = slurp(a.out_dir / "angles.csv"), tb = slurp(b.out_dir / "angles.csv");
  EXPECT_GT(std::count(ta.begin(), ta.end(), '\n'), 20);
  EXPECT_EQ(ta, tb);
  EXPECT_EQ(slurp(a.out_dir / "checkpoint.bin"), slurp(b.out_dir / "checkpoint.bin"));
  // A restart under another case is refused.
  RunOptions c = b;
  c.parameters = read_case(std::nullopt, with({"end_gamma_t=1.2", "alpha=0.5"}));
  EXPECT_THROW(run_coupled(c, sink), rbc::InputError);
}

TEST(DynamicSimilarity, SameReAndCaBGiveTheSameMotionWhicheverDimensionalParametersSetThem) {
  // The model has two dimensionless groups besides the shape: Re = rho u0 D / mu_out and Ca_B
  // (with mu' and k_L/k_B). Re = 0.02, Ca_B = 5 set three ways must give the same motion against
  // gamma t, pressures scaling with mu_out * shear rate: a dimensional constant hidden anywhere
  // (a tolerance, a step, a stabiliser) would break it. The run at Re = 0.2 shows the motion does
  // depend on Re, so the test can see a difference of that kind.
  const std::vector<std::string> common{"ca_b=5", "end_gamma_t=0.4", "output_every_gamma_t=1",
                                        "checkpoint_every_gamma_t=10"};
  auto run = [&](const std::string& name, std::vector<std::string> set) {
    set.insert(set.end(), common.begin(), common.end());
    return run_case("similarity_" + name, set);
  };
  const auto by_wall_speed = run("u0", {"wall_speed_m_s=1e-3", "dt_max_s=4e-4"}); // shear rate 100 1/s
  const auto by_density = run("rho", {"density_kg_m3=100"});                       // shear rate 1000 1/s
  const auto by_viscosity = run("mu", {"mu_out_Pa_s=1e-2"});                       // shear rate 1000 1/s
  const auto at_re02 = run("re0.2", {});
  // Each run against the first, with its transmural pressure over mu_out * shear rate.
  struct Variant {
    const char* label;
    const std::map<std::string, std::vector<double>>& runs;
    double pressure_scale_Pa;
  };
  const double scale_a = 1e-3 * 100;
  for (const Variant& v : {Variant{"rho = 100 kg/m^3", by_density, 1e-3 * 1000},
                           Variant{"mu_out = 1e-2 Pa s", by_viscosity, 1e-2 * 1000}}) {
    const auto& a = by_wall_speed;
    const auto& b = v.runs;
    ASSERT_EQ(b.at("gamma_t").size(), a.at("gamma_t").size());
    double phi = 0, mem = 0, area = 0, pressure = 0;
    for (std::size_t k = 0; k < a.at("gamma_t").size(); ++k) {
      EXPECT_NEAR(b.at("gamma_t")[k], a.at("gamma_t")[k], 1e-12);
      phi = std::max(phi, std::abs(b.at("phi_LA_rad")[k] - a.at("phi_LA_rad")[k]));
      mem = std::max(mem, std::abs(b.at("phi_Mem_rad")[k] - a.at("phi_Mem_rad")[k]));
      area = std::max(area, std::abs(b.at("area_m2")[k] / a.at("area_m2")[k] - 1));
      pressure = std::max(pressure, std::abs(b.at("transmural_pressure_Pa")[k] / v.pressure_scale_Pa -
                                             a.at("transmural_pressure_Pa")[k] / scale_a));
    }
    std::cout << v.label << " against u0 = 1e-3 m/s: max |d phi_LA| " << phi << " rad, |d phi_Mem| " << mem
              << " rad, relative area " << area << ", scaled transmural pressure " << pressure << "\n";
    // Solver tolerances are relative (1e-11 GMRES, 1e-6 accepted): 1e-7 rad is far above their
    // effect over 10 steps and far below Re's (below).
    EXPECT_LT(phi, 1e-7);
    EXPECT_LT(mem, 1e-7);
    EXPECT_LT(area, 1e-9);
    EXPECT_LT(pressure, 1e-5);
  }
  const double re_effect = std::abs(at_re02.at("phi_LA_rad").back() - by_wall_speed.at("phi_LA_rad").back());
  std::cout << "Re = 0.2 against Re = 0.02 at gamma t = 0.4: |d phi_LA| " << re_effect << " rad\n";
  EXPECT_GT(re_effect, 1e-4);
}

TEST(DynamicSimilarity, MotionConvergesToTheStokesLimitAtFirstOrderInRe) {
  // At Re << 1 the motion against gamma t must approach the Stokes limit with an O(Re) inertial
  // correction: Re = 0.2, 0.02, 0.002 (rho = 1000, 100, 10 kg/m^3) differ by d1 and d2 ~ d1/10.
  // Until the pressure gauge compressibility and the stabiliser were given in viscous units
  // (finding 12 of reproduction/report/full/studies/README.md) both scaled with rho/dt, and the
  // motion did not converge: phi_LA at gamma t = 4 was -0.173, -0.222, -0.269 rad (d2/d1 ~ 1).
  const std::vector<std::string> common{"ca_b=5", "end_gamma_t=0.4", "output_every_gamma_t=1",
                                        "checkpoint_every_gamma_t=10"};
  auto phi_la_at_end = [&](const std::string& rho) {
    std::vector<std::string> set{"density_kg_m3=" + rho};
    set.insert(set.end(), common.begin(), common.end());
    return run_case("stokes_limit_rho" + rho, set).at("phi_LA_rad").back();
  };
  const double re02 = phi_la_at_end("1000"), re002 = phi_la_at_end("100"), re0002 = phi_la_at_end("10");
  const double d1 = std::abs(re002 - re02), d2 = std::abs(re0002 - re002);
  std::cout << "phi_LA at gamma t = 0.4: Re 0.2 " << re02 << ", Re 0.02 " << re002 << ", Re 0.002 " << re0002
            << " rad; d1 = " << d1 << ", d2 = " << d2 << ", d2/d1 = " << d2 / d1 << "\n";
  // Measured 2026-12-18: d1 = 1.41e-3 rad, d2/d1 = 0.096. First order in Re gives 0.1; the
  // band admits a second-order part and no more.
  EXPECT_GT(d1, 1e-5); // Re is felt at all
  EXPECT_LT(d1, 5e-3);
  EXPECT_GT(d2 / d1, 0.05);
  EXPECT_LT(d2 / d1, 0.2);
}

// ---- Issue 9 at full length (label reproduction; 20-60 min each on this machine). ----
namespace {
void print_drift_curve(const std::map<std::string, std::vector<double>>& c) {
  // Drift curves next to the paper's assumption of a constant area (0 % drift).
  const auto& g = c.at("gamma_t");
  const auto& a = c.at("area_m2");
  const auto& m = c.at("inner_density_mean_deviation");
  const std::size_t every = std::max<std::size_t>(1, g.size() / 20);
  std::cout << "gamma_t, area drift %, inner density drift %, (paper: area constant)\n";
  for (std::size_t k = 1; k < g.size(); k += every)
    std::cout << g[k] << ", " << 100 * (a[k] / a[0] - 1) << ", " << 100 * ((1 + m[k]) / (1 + m[1]) - 1) << "\n";
}
} // namespace

TEST(CoupledConservationFull, RestStiffestFlatNaturalState50ms) {
  const auto c = run_case("full_rest", {"natural_state=uniform", "theta0_uniform_rad=0", "wall_speed_m_s=0",
                                        "k_b_N=2e-9", "dt_max_s=4e-5", "max_steps=1250", "output_every_gamma_t=0.01",
                                        "checkpoint_every_gamma_t=0.01"});
  print_drift_curve(c);
  check_conservation(c, 0.005, 1250, 0.005);
}

TEST(CoupledConservationFull, ShearFlatNaturalStateCaB05To200) {
  const auto c = run_case("full_shear_theta0_ca0.5", {"natural_state=uniform", "theta0_uniform_rad=0", "ca_b=0.5"});
  print_drift_curve(c);
  check_conservation(c, 0.01, 5000);
  const auto& perimeter = c.at("perimeter_m");
  for (double l : perimeter) EXPECT_LT(std::abs(l / perimeter.front() - 1), 0.01);
}

TEST(CoupledConservationFull, ShearAlpha35CaB5To200) {
  const auto c = run_case("full_shear_alpha3.5_ca5", {"alpha=3.5", "ca_b=5"});
  print_drift_curve(c);
  check_conservation(c, 0.01, 5000);
}

TEST(CoupledConservationFull, ShearAlpha1CaB005To200) {
  const auto c = run_case("full_shear_alpha1_ca0.05", {"alpha=1", "ca_b=0.05"});
  print_drift_curve(c);
  check_conservation(c, 0.01, 5000);
}
