// Verification of the Appendix A shape (issue 3):
//  - the damped dynamics of Eq. (A1) reaches its force tolerance;
//  - GSL BFGS2 from the same start finds the same shape (vertex positions within 1e-3 l0 after
//    rigid alignment and the sliding gauge, see shape_prep/shape_comparison.hpp);
//  - the shape's metrics against the paper's values in data_ref/shape.json.
#include "reference_data.hpp"
#include "shape_prep/shape_preparation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace rbc::shape_prep;

namespace {
// One relaxation for all tests (~1 s).
const PreparedShape& prepared() {
  static const PreparedShape shape = ShapePreparation(ShapeParameters{}).compute();
  return shape;
}

void compare_with_paper(const std::string& id, double ours, double unit, const char* unit_name) {
  static const nlohmann::json ref = rbc::verification::load_reference("shape.json");
  const auto& e = rbc::verification::reference_entry(ref, id);
  const double paper = e.at("value").get<double>();
  const double tol = rbc::verification::allowed_deviation(e);
  const bool ok = std::abs(ours - paper) <= tol;
  std::printf("%-28s ours %.4f %s, paper %.4f +- %.4f %s: %s\n", id.c_str(), ours / unit, unit_name, paper / unit,
              tol / unit, unit_name, ok ? "reproduced" : "NOT reproduced (recorded as a finding in data_ref/shape.json)");
  // An entry the paper and we disagree on carries "reproduced": false and our value, so the
  // finding is on record; the test then insists the record stays true in both directions.
  const bool recorded = e.value("reproduced", true);
  EXPECT_EQ(ok, recorded) << id << ": ours " << ours << ", paper " << paper << " +- " << tol
                          << (recorded ? " (expected to be reproduced)"
                                       : " (data_ref records a mismatch that is gone: update the record)");
}
} // namespace

// Both relaxations in one test case: each case is its own process under CTest, and the
// relaxation is the expensive part (about 1 s optimised, 15 s under the sanitizers).
TEST(AppendixAShape, DampedDynamicsConvergesAndBfgs2FindsTheSameShape) {
  const auto& r = prepared().report;
  std::printf("damped dynamics: %ld steps, residual max|F|/(k_B/l0) = %.3e (tolerance %.1e), dt = %.3e s, "
              "m_S = %.3e kg, mu_S = %.3e kg/s\n",
              r.damped.steps, r.damped.residual, r.parameters.tolerance, r.dynamics.dt_s, r.dynamics.m_S_kg,
              r.dynamics.mu_S_kg_s);
  EXPECT_TRUE(r.damped.converged) << r.damped.stop_reason;
  EXPECT_LT(r.damped.residual, r.parameters.tolerance);

  std::printf("GSL bfgs2: %ld iterations, %d restarts, residual %.3e (%s)\n", r.bfgs2.steps, r.bfgs2.restarts,
              r.bfgs2.residual, r.bfgs2.stop_reason.c_str());
  std::printf("max vertex difference: %.3e l0 (after rigid alignment and a sliding shift of %.4f particles; "
              "%.3e l0 with rigid alignment only)\n",
              r.methods.max_vertex_difference_m / r.l0_m, r.methods.sliding_shift_particles,
              r.methods.rigid_only_difference_m / r.l0_m);
  std::printf("energies: damped %.15e N, bfgs2 %.15e N\n", r.damped.energy_J_m, r.bfgs2.energy_J_m);
  // A stationary point: residual far below the force scale (1e-6: the displacement error it
  // allows, residual / smallest non-gauge stiffness 1.6e-3 k_B/l0^2, is < 1e-3 l0).
  EXPECT_LT(r.bfgs2.residual, 1e-6);
  EXPECT_LT(r.methods.max_vertex_difference_m, 1e-3 * r.l0_m);
  EXPECT_NEAR(r.bfgs2.energy_J_m, r.damped.energy_J_m, 1e-9 * r.damped.energy_J_m);

  const auto& m = r.metrics;
  EXPECT_TRUE(m.biconcave);
  EXPECT_EQ(m.waist_crossings, 2);
  EXPECT_LT(m.concave_thickness_m, m.max_thickness_m);
}

TEST(AppendixAShape, MetricsAgainstThePaper) {
  const auto& m = prepared().report.metrics;
  compare_with_paper("shape.longitudinal_length", m.length_m, 1e-6, "um");
  compare_with_paper("shape.concave_thickness", m.concave_thickness_m, 1e-6, "um");
  compare_with_paper("shape.theta0_min", m.theta0_min_rad, M_PI, "pi");
  compare_with_paper("shape.theta0_max", m.theta0_max_rad, M_PI, "pi");
  compare_with_paper("shape.area_ratio", m.area_ratio, 1.0, "");
  compare_with_paper("shape.perimeter_ratio", m.perimeter_ratio, 1.0, "");
}
