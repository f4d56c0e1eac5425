// Unit tests of the shape_prep pieces: parameter checks, alignment, metrics, shape comparison.
#include "shape_prep/shape_comparison.hpp"
#include "shape_prep/shape_metrics.hpp"
#include "shape_prep/shape_parameters.hpp"
#include "solver/common/error.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>

using namespace rbc::shape_prep;
using rbc::membrane::Points;

namespace {
// Ellipse with semi-axes (a, b), N samples starting at phase φ_s, rotated by `angle` and moved.
Points ellipse(int n, double a, double b, double phase = 0.0, double angle = 0.0,
               Eigen::Vector2d shift = Eigen::Vector2d::Zero()) {
  Points r(2, n);
  const Eigen::Matrix2d q = Eigen::Rotation2Dd(angle).toRotationMatrix();
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * (i + phase) / n;
    r.col(i) = q * Eigen::Vector2d(a * std::cos(t), b * std::sin(t)) + shift;
  }
  return r;
}

void expect_option_named(const ShapeParameters& p, const std::string& option) {
  try {
    p.validate();
    FAIL() << "accepted an invalid " << option;
  } catch (const rbc::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(option), std::string::npos) << e.what();
  }
}
} // namespace

TEST(ShapeParameters, DefaultsAreThePapersAndValid) {
  const ShapeParameters p;
  EXPECT_EQ(p.diameter_m, 6.0e-6);
  EXPECT_EQ(p.n_particles, 48);
  EXPECT_EQ(p.area_fraction, 0.70);
  EXPECT_EQ(p.kl_over_kb, 10.0);
  EXPECT_EQ(p.ka_over_kb, 1.0e4);
  EXPECT_NO_THROW(p.validate());
}

TEST(ShapeParameters, InvalidValuesNameTheirOption) {
  ShapeParameters p;
  p.n_particles = 2;
  expect_option_named(p, "--n");
  p = {};
  p.area_fraction = 1.0;
  expect_option_named(p, "--area-fraction");
  p.area_fraction = 0.0;
  expect_option_named(p, "--area-fraction");
  p = {};
  p.kl_over_kb = -1.0;
  expect_option_named(p, "--kl-kb");
  p = {};
  p.ka_over_kb = 0.0;
  expect_option_named(p, "--ka-kb");
  p = {};
  p.diameter_m = 6.0; // micrometres given as metres
  expect_option_named(p, "--diameter-m");
  p.diameter_m = std::nan("");
  expect_option_named(p, "--diameter-m");
  p = {};
  p.tolerance = 0.0;
  expect_option_named(p, "--tolerance");
}

TEST(ShapeMetrics, AlignmentPutsTheLongAxisOnXAndKeepsOrientation) {
  const Points r = ellipse(48, 4e-6, 1.5e-6, 0.0, 0.7, Eigen::Vector2d(2e-6, -1e-6));
  const Points a = align_to_principal_axes(r);
  EXPECT_NEAR(rbc::membrane::centroid(a).norm(), 0.0, 1e-18);
  EXPECT_NEAR(a(0, 0), 4e-6, 1e-15); // particle 0 was on the long axis
  EXPECT_NEAR(a(1, 0), 0.0, 1e-15);
  EXPECT_GT(rbc::membrane::signed_area(a), 0.0);
  const ShapeMetrics m = measure_shape(a, ellipse(48, 3e-6, 3e-6), 6e-6);
  EXPECT_NEAR(m.length_m, 8e-6, 1e-15);
  EXPECT_NEAR(m.max_thickness_m, 3e-6, 1e-15);
  EXPECT_EQ(m.waist_crossings, 2);
  EXPECT_NEAR(m.concave_thickness_m, 3e-6, 1e-15); // particles 12 and 36 sit on the short axis
  EXPECT_FALSE(m.biconcave);                        // an ellipse is convex
  EXPECT_NEAR(m.area_ratio, 4.0 * 1.5 / 9.0, 1e-12);
}

TEST(ShapeMetrics, PeanutIsBiconcaveAndItsWaistIsMeasured) {
  // r(φ) = R (1 + 0.3 cos 2φ) is convex; (1 + 0.6 cos 2φ) has dimples at φ = ±π/2.
  const int n = 96;
  Points r(2, n);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    r.col(i) = 1e-6 * (1.0 + 0.6 * std::cos(2 * t)) * Eigen::Vector2d(std::cos(t), std::sin(t));
  }
  const ShapeMetrics m = measure_shape(align_to_principal_axes(r), r, 2e-6);
  EXPECT_TRUE(m.biconcave);
  EXPECT_LT(m.theta0_min_rad, 0.0);
  EXPECT_NEAR(m.concave_thickness_m, 2 * 0.4e-6, 1e-12);
  EXPECT_NEAR(m.length_m, 2 * 1.6e-6, 1e-12);
}

TEST(ShapeComparison, RecoversASlidingShiftOfTheParticles) {
  // The same ellipse sampled at a phase shifted by 0.37 particles, then rotated and moved:
  // rigid alignment alone sees a large difference, with the sliding shift it is ~0.
  const int n = 48;
  const Points a = ellipse(n, 4e-6, 1.5e-6);
  const Points b = ellipse(n, 4e-6, 1.5e-6, 0.37, 0.4, Eigen::Vector2d(1e-6, 0.5e-6));
  const ShapeComparison c = compare_shapes(a, b);
  const double l0 = rbc::membrane::perimeter(a) / n;
  EXPECT_GT(c.rigid_only_difference_m, 0.05 * l0);
  EXPECT_LT(c.max_vertex_difference_m, 1e-6 * l0);
  // An ellipse is symmetric under a half turn, i.e. a shift by N/2 particles: the shift is
  // determined modulo N/2.
  const double rem = std::remainder(c.sliding_shift_particles - 0.37, n / 2.0);
  EXPECT_NEAR(rem, 0.0, 1e-4) << c.sliding_shift_particles;
}

TEST(ShapeComparison, DifferentShapesStayDifferent) {
  const int n = 48;
  const ShapeComparison c = compare_shapes(ellipse(n, 4e-6, 1.5e-6), ellipse(n, 4e-6, 1.6e-6, 0.2));
  EXPECT_GT(c.max_vertex_difference_m, 0.04e-6);
}

TEST(ShapeComparison, ShiftedInterpolantIsExactAtWholeShifts) {
  const Points a = ellipse(12, 2.0, 1.0, 0.1);
  const Points s = shifted_along_membrane(a, 3.0);
  for (int i = 0; i < 12; ++i) EXPECT_NEAR((s.col(i) - a.col((i + 3) % 12)).norm(), 0.0, 1e-13);
}
