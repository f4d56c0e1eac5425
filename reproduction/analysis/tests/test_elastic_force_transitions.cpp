// Verification of Sec. III D: F*_Max at the paper's simulated tank-treading/tumbling
// transitions, on the relaxed shape of the rbc_shape fixture, against data_ref/elastic_force.json.
// The verdict uses the Ca_B -> k_B mapping that reproduces the paper's runs (paper_runs,
// k_B = μ_out l_RBC² γ̇ / Ca_B) and the periodic cubic spline; the printed-formula mapping and
// the Akima spline are printed next to it.
//
// Usage: test_analysis_verification SHAPE_CSV [gtest options]
#include "reproduction/analysis/capillary_number.hpp"
#include "reproduction/analysis/elastic_resistance.hpp"
#include "solver/membrane/shape_file.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace rbc::analysis;

namespace {

std::filesystem::path g_shape_file;

nlohmann::json reference_entry(const std::string& id) {
  std::ifstream in(std::string(RBC_DATA_REF_DIR) + "/elastic_force.json");
  const auto j = nlohmann::json::parse(in);
  for (const auto& e : j["entries"])
    if (e["id"] == id) return e;
  ADD_FAILURE() << "data_ref/elastic_force.json has no entry " << id;
  return {};
}

double F_star_max(const rbc::membrane::ShapeFile& shape, double ca_b, double alpha, CapillaryMapping mapping,
                  PeriodicKind kind, int samples = 2000) {
  const double k_B = bending_constant_from_capillary(ca_b, 1000.0, mapping);
  const ElasticResistance model(shape.r_m, shape.theta0_rad, alpha, k_B, kind);
  return resistance_curve(model, fluid_force_scale(), samples).F_star_max;
}

struct Transition {
  double ca_b, alpha;
  std::string id;
};
const std::vector<Transition> transitions = {{5.0, 3.5, "elastic_force.F_star_max.transition_5_3.5"},
                                             {0.5, 0.5, "elastic_force.F_star_max.transition_0.5_0.5"},
                                             {0.05, 0.05, "elastic_force.F_star_max.transition_0.05_0.05"}};

rbc::membrane::ShapeFile load_shape() {
  if (!std::filesystem::exists(g_shape_file)) {
    ADD_FAILURE() << "shape file " << g_shape_file << " is missing: the rbc_shape fixture (FIXTURES_SETUP rbc_shape) "
                  << "must write it before this test";
    return {};
  }
  return rbc::membrane::read_shape_file(g_shape_file);
}

} // namespace

TEST(ElasticForceAtPaperTransitions, FluidForceScaleIsEq7) {
  const auto e = reference_entry("elastic_force.fluid_force_scale");
  EXPECT_NEAR(fluid_force_scale(), e["value"].get<double>(), 1e-12 * e["value"].get<double>());
}

void check_transition(const Transition& t) {
  const auto shape = load_shape();
  if (shape.r_m.cols() == 0) return;
  const auto ref = reference_entry(t.id);
  const double lo = ref["min"].get<double>() - ref["tolerance"]["abs"].get<double>();
  const double hi = ref["max"].get<double>() + ref["tolerance"]["abs"].get<double>();
  const double ours = F_star_max(shape, t.ca_b, t.alpha, CapillaryMapping::paper_runs, PeriodicKind::cspline);
  const double akima = F_star_max(shape, t.ca_b, t.alpha, CapillaryMapping::paper_runs, PeriodicKind::akima);
  const double printed = F_star_max(shape, t.ca_b, t.alpha, CapillaryMapping::printed, PeriodicKind::cspline);
  const double coarse = F_star_max(shape, t.ca_b, t.alpha, CapillaryMapping::paper_runs, PeriodicKind::cspline, 500);
  const double fine = F_star_max(shape, t.ca_b, t.alpha, CapillaryMapping::paper_runs, PeriodicKind::cspline, 8000);
  const double nodal = nodal_shift_resistance_curve(shape.r_m, shape.theta0_rad, t.alpha,
                                                   bending_constant_from_capillary(t.ca_b, 1000.0, CapillaryMapping::paper_runs),
                                                   fluid_force_scale()).F_star_max;
  const bool pass = ours >= lo && ours <= hi;
  std::printf("shape: %s (%ld particles)\n", g_shape_file.c_str(), static_cast<long>(shape.r_m.cols()));
  std::printf("F*_Max(Ca_B = %g, alpha = %g):\n"
              "  paper-runs mapping (k_B = %.3g N), cspline, 2000 samples: %.5f  <- verdict: %s [%g, %g]\n"
              "  paper-runs, akima:                                   %.5f (%+.2f %%)\n"
              "  paper-runs, cspline, 500 / 8000 samples:             %.5f / %.5f\n"
              "  paper-runs, whole-particle shifts, no interpolation: %.5f\n"
              "  printed mapping (k_B = %.3g N), cspline:              %.5f\n",
              t.ca_b, t.alpha, bending_constant_from_capillary(t.ca_b, 1000.0, CapillaryMapping::paper_runs), ours,
              pass ? "PASS, inside" : "FAIL, outside", lo, hi, akima, 100.0 * (akima / ours - 1.0), coarse, fine, nodal,
              bending_constant_from_capillary(t.ca_b, 1000.0, CapillaryMapping::printed), printed);
  EXPECT_TRUE(pass) << "F*_Max(" << t.ca_b << ", " << t.alpha << ") = " << ours
                    << " (mapping paper-runs, cspline) is outside the paper's range [" << lo << ", " << hi
                    << "] (1.17-1.33 with tolerance); akima gives " << akima << ", the printed Ca_B formula "
                    << printed;
}

TEST(ElasticForceAtPaperTransitions, FStarMaxAtCaB5Alpha3p5InPapersRange) { check_transition(transitions[0]); }
TEST(ElasticForceAtPaperTransitions, FStarMaxAtCaB0p5Alpha0p5InPapersRange) { check_transition(transitions[1]); }
TEST(ElasticForceAtPaperTransitions, FStarMaxAtCaB0p05Alpha0p05InPapersRange) { check_transition(transitions[2]); }

// Two independent evaluations of Eq. (6) must agree: the spline-interpolated material shift and
// the interpolation-free shift by whole particles (a difference quotient of E_B over one element).
// 3 % covers the measured spline-choice spread (cspline vs akima: 1.4-2.9 %).
TEST(ElasticForceAtPaperTransitions, SplineAndWholeParticleShiftsAgree) {
  const auto shape = load_shape();
  if (shape.r_m.cols() == 0) return;
  for (const auto& t : transitions) {
    const double k_B = bending_constant_from_capillary(t.ca_b, 1000.0, CapillaryMapping::paper_runs);
    const double spline = F_star_max(shape, t.ca_b, t.alpha, CapillaryMapping::paper_runs, PeriodicKind::cspline);
    const double nodal =
        nodal_shift_resistance_curve(shape.r_m, shape.theta0_rad, t.alpha, k_B, fluid_force_scale()).F_star_max;
    std::printf("F*_Max(%g, %g): spline %.5f, whole-particle %.5f\n", t.ca_b, t.alpha, spline, nodal);
    EXPECT_NEAR(spline, nodal, 0.03 * nodal) << "Ca_B = " << t.ca_b << ", alpha = " << t.alpha;
  }
}

TEST(ElasticForceAtPaperTransitions, FStarMaxDecreasesWithCapillaryNumber) {
  const auto shape = load_shape();
  if (shape.r_m.cols() == 0) return;
  const double high_ca = F_star_max(shape, 5.0, 3.5, CapillaryMapping::paper_runs, PeriodicKind::cspline);
  const double low_ca = F_star_max(shape, 0.05, 0.05, CapillaryMapping::paper_runs, PeriodicKind::cspline);
  std::printf("F*_Max(5, 3.5) = %.5f < F*_Max(0.05, 0.05) = %.5f ?\n", high_ca, low_ca);
  EXPECT_LT(high_ca, low_ca) << "Sec. III D: F*_Max at the transition tends to decrease with Ca_B";
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  // Without SHAPE_CSV (e.g. when CTest lists the cases) the shape-based cases fail with a message.
  if (argc >= 2) g_shape_file = argv[1];
  return RUN_ALL_TESTS();
}
