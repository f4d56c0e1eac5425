// Elastic resistance force of Sec. III D on analytic shapes with known properties.
#include "reproduction/analysis/elastic_resistance.hpp"
#include "reproduction/analysis/transition_lines.hpp"
#include "solver/membrane/spring_energy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace rbc::analysis;
using rbc::membrane::Points;
constexpr double pi = std::numbers::pi;

namespace {
// Counter-clockwise ellipse, semi-axes a, b [m], N particles at equal parameter steps.
Points ellipse(double a, double b, int N) {
  Points r(2, N);
  for (int i = 0; i < N; ++i) {
    const double t = 2 * pi * i / N;
    r(0, i) = a * std::cos(t);
    r(1, i) = b * std::sin(t);
  }
  return r;
}
// A biconcave-like closed curve (Cassini-type dimple), counter-clockwise.
Points dimpled(int N) {
  Points r(2, N);
  for (int i = 0; i < N; ++i) {
    const double t = 2 * pi * i / N;
    const double rho = 3.0e-6 * (1.0 - 0.25 * std::cos(2 * t));
    r(0, i) = 1.3 * rho * std::cos(t);
    r(1, i) = 0.8 * rho * std::sin(t);
  }
  return r;
}
// The same curve with particles at equal arc-length steps, like a relaxed membrane (k_L >> k_B).
Points dimpled_equal_arc(int N) {
  const int M = 200 * N;
  const Points dense = dimpled(M);
  std::vector<double> s(M + 1, 0.0);
  for (int i = 0; i < M; ++i) s[i + 1] = s[i] + (dense.col((i + 1) % M) - dense.col(i)).norm();
  Points r(2, N);
  int i = 0;
  for (int k = 0; k < N; ++k) {
    const double target = s[M] * k / N;
    while (s[i + 1] < target) ++i;
    const double w = (target - s[i]) / (s[i + 1] - s[i]);
    r.col(k) = (1 - w) * dense.col(i) + w * dense.col((i + 1) % M);
  }
  return r;
}
} // namespace

TEST(ElasticResistance, CircleHasNoResistance) {
  const Points r = ellipse(3e-6, 3e-6, 48);
  const Eigen::VectorXd theta0 = rbc::membrane::turning_angles(r);
  const ElasticResistance model(r, theta0, 3.5, 2e-11, PeriodicKind::cspline);
  const auto curve = resistance_curve(model, fluid_force_scale(), 200);
  EXPECT_LT(std::abs(curve.F_star_max), 1e-9);
  EXPECT_LT(std::abs(curve.F_star_min), 1e-9);
}

TEST(ElasticResistance, EnergyAtRestMatchesTheMembraneLibrary) {
  const Points r = dimpled(48);
  const Eigen::VectorXd theta0 = rbc::membrane::turning_angles(r);
  for (double alpha : {0.0, 0.05, 1.0, 3.5}) {
    const ElasticResistance model(r, theta0, alpha, 2e-11, PeriodicKind::cspline);
    const rbc::membrane::BendingSprings springs{2e-11, alpha * theta0};
    EXPECT_NEAR(model.bending_energy(0.0), rbc::membrane::energy(springs, r), 1e-12 * 2e-11 + 1e-25) << alpha;
  }
  // α = 1: the natural state is the shape, E_B = 0 at rest and after a full turn.
  const ElasticResistance one(r, theta0, 1.0, 2e-11, PeriodicKind::akima);
  EXPECT_NEAR(one.bending_energy(0.0), 0.0, 1e-30);
  EXPECT_NEAR(one.bending_energy(one.perimeter_m()), 0.0, 1e-24);
}

TEST(ElasticResistance, ForceIsTheDerivativeOfTheEnergy) {
  const Points r = dimpled(48);
  const Eigen::VectorXd theta0 = rbc::membrane::turning_angles(r);
  for (PeriodicKind kind : {PeriodicKind::cspline, PeriodicKind::akima}) {
    const ElasticResistance model(r, theta0, 3.5, 2e-11, kind);
    const double h = 1e-5 * model.perimeter_m();
    for (double L_star : {0.03, 0.17, 0.31, 0.62, 0.9}) {
      const double L = L_star * model.perimeter_m();
      const double fd = (model.bending_energy(L + h) - model.bending_energy(L - h)) / (2 * h);
      EXPECT_NEAR(model.resistance_force(L), fd, 1e-5 * std::abs(fd) + 1e-12) << to_string(kind) << " L* " << L_star;
    }
  }
}

TEST(ElasticResistance, FullTurnDoesNoNetWorkAndSymmetricShapesResistAsMuchAsTheyDrive) {
  const Points r = dimpled(48);
  const Eigen::VectorXd theta0 = rbc::membrane::turning_angles(r);
  const ElasticResistance model(r, theta0, 3.5, 2e-11, PeriodicKind::cspline);
  const auto curve = resistance_curve(model, fluid_force_scale(), 2000);
  double mean = 0.0;
  for (double f : curve.F_star) mean += f / static_cast<double>(curve.F_star.size());
  EXPECT_NEAR(mean, 0.0, 1e-6 * curve.F_star_max); // E_B periodic in L
  EXPECT_GT(curve.F_star_max, 0.0);
  // Mirror symmetry of the shape: E_B(−L) = E_B(L), so max F* = −min F*.
  EXPECT_NEAR(curve.F_star_max, -curve.F_star_min, 1e-3 * curve.F_star_max);
  // π symmetry: F* repeats after half a turn.
  EXPECT_NEAR(curve.F_star[100], curve.F_star[1100], 1e-6 * curve.F_star_max);
}

TEST(ElasticResistance, RelativeForceScalesWithInverseCapillaryNumber) {
  const Points r = dimpled(48);
  const Eigen::VectorXd theta0 = rbc::membrane::turning_angles(r);
  TransitionLineSettings s;
  s.samples = 500;
  const double f1 = max_relative_resistance(r, theta0, 1.0, 0.5, s);
  const double f2 = max_relative_resistance(r, theta0, 0.5, 0.5, s);
  EXPECT_NEAR(f2 / f1, 2.0, 1e-12);
  s.mapping = CapillaryMapping::printed;
  EXPECT_NEAR(max_relative_resistance(r, theta0, 1.0, 0.5, s) / f1, 20.0 / pi, 1e-9);
}

TEST(TransitionLines, LinesPassThroughTheirThresholds) {
  const Points r = dimpled(48);
  const Eigen::VectorXd theta0 = rbc::membrane::turning_angles(r);
  TransitionLineSettings s;
  s.samples = 400;
  s.ca_b_points = 3;
  s.alpha_max = 20.0;
  s.alpha_scan_step = 0.1;
  const TransitionLines lines = transition_lines(r, theta0, s);
  ASSERT_EQ(lines.ca_b.size(), 3u);
  for (std::size_t t = 0; t < s.thresholds.size(); ++t) {
    for (std::size_t c = 0; c < lines.ca_b.size(); ++c) {
      const double alpha = lines.alpha[t][c];
      if (std::isnan(alpha)) continue;
      if (alpha == 0.0) { // already above the threshold for a flat natural state
        EXPECT_GE(max_relative_resistance(r, theta0, lines.ca_b[c], 0.0, s), s.thresholds[t]);
        continue;
      }
      EXPECT_NEAR(max_relative_resistance(r, theta0, lines.ca_b[c], alpha, s), s.thresholds[t], 1e-4);
    }
    // More viscous forcing (larger Ca_B) tolerates more nonuniformity before the threshold.
    if (!std::isnan(lines.alpha[t][0]) && !std::isnan(lines.alpha[t][2])) {
      EXPECT_GT(lines.alpha[t][2], lines.alpha[t][0]);
    }
  }
}

TEST(ElasticResistance, WholeParticleShiftsAgreeWithTheSplineCurve) {
  // On a smooth, finely sampled shape the interpolation-free difference quotients follow the
  // spline curve closely (they differ by the sinc factor of a one-particle difference).
  const Points r = dimpled_equal_arc(192);
  const Eigen::VectorXd theta0 = rbc::membrane::turning_angles(r);
  const ElasticResistance model(r, theta0, 3.5, 2e-11, PeriodicKind::cspline);
  const double spline = resistance_curve(model, fluid_force_scale(), 4000).F_star_max;
  const double nodal = nodal_shift_resistance_curve(r, theta0, 3.5, 2e-11, fluid_force_scale()).F_star_max;
  EXPECT_NEAR(nodal / spline, 1.0, 0.01);
}
