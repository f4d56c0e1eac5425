#include "solver/membrane/polygon.hpp"

#include <gtest/gtest.h>

#include <cmath>

using rbc::membrane::Points;

namespace {
Points regular_polygon(int n, double radius, Eigen::Vector2d centre = Eigen::Vector2d::Zero()) {
  Points r(2, n);
  for (int i = 0; i < n; ++i) {
    const double phi = 2.0 * M_PI * i / n;
    r.col(i) = centre + radius * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  }
  return r;
}
} // namespace

TEST(Polygon, RegularPolygonAreaPerimeterAngles) {
  const int n = 48;
  const double radius = 3e-6;
  const Points r = regular_polygon(n, radius, Eigen::Vector2d(1e-6, -2e-6));
  EXPECT_NEAR(rbc::membrane::signed_area(r), 0.5 * n * radius * radius * std::sin(2 * M_PI / n), 1e-12 * radius * radius);
  EXPECT_NEAR(rbc::membrane::perimeter(r), 2.0 * n * radius * std::sin(M_PI / n), 1e-12 * radius);
  const Eigen::VectorXd theta = rbc::membrane::turning_angles(r);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(theta(i), 2 * M_PI / n, 1e-12);
  EXPECT_NEAR(theta.sum(), 2 * M_PI, 1e-12);
  const Eigen::Vector2d c = rbc::membrane::centroid(r);
  EXPECT_NEAR(c.x(), 1e-6, 1e-18);
  EXPECT_NEAR(c.y(), -2e-6, 1e-18);
  EXPECT_TRUE(rbc::membrane::is_simple(r));
}

TEST(Polygon, ClockwiseHasNegativeAreaAndAngles) {
  const Points ccw = regular_polygon(10, 1.0);
  const Points cw = ccw.rowwise().reverse();
  EXPECT_NEAR(rbc::membrane::signed_area(cw), -rbc::membrane::signed_area(ccw), 1e-14);
  EXPECT_NEAR(rbc::membrane::turning_angles(cw).sum(), -2 * M_PI, 1e-12);
}

TEST(Polygon, ConcaveVertexHasNegativeTurningAngle) {
  Points r(2, 4); // arrowhead: vertex 2 is reflex
  r << 0, 2, 1, 0,
       0, 0, 0.5, 2;
  // (0,0) -> (2,0) -> (1,0.5) -> (0,2): at (1,0.5) the boundary turns right.
  const Eigen::VectorXd theta = rbc::membrane::turning_angles(r);
  EXPECT_LT(theta(2), 0.0);
  EXPECT_NEAR(theta.sum(), 2 * M_PI, 1e-12);
  EXPECT_TRUE(rbc::membrane::is_simple(r));
}

TEST(Polygon, ElementLengthsAndAreaGradient) {
  Points r(2, 3);
  r << 0, 3, 0,
       0, 0, 4;
  const Eigen::VectorXd l = rbc::membrane::element_lengths(r);
  EXPECT_DOUBLE_EQ(l(0), 3.0);
  EXPECT_DOUBLE_EQ(l(1), 5.0);
  EXPECT_DOUBLE_EQ(l(2), 4.0);
  EXPECT_DOUBLE_EQ(rbc::membrane::signed_area(r), 6.0);
  const Points g = rbc::membrane::signed_area_gradient(r);
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i)
    for (int d = 0; d < 2; ++d) {
      Points p = r, m = r;
      p(d, i) += h;
      m(d, i) -= h;
      EXPECT_NEAR(g(d, i), (rbc::membrane::signed_area(p) - rbc::membrane::signed_area(m)) / (2 * h), 1e-9);
    }
}

TEST(Polygon, FigureEightIsNotSimple) {
  Points r(2, 4);
  r << 0, 1, 1, 0,
       0, 1, 0, 1;
  EXPECT_FALSE(rbc::membrane::is_simple(r));
  Points fold(2, 4); // a spike that folds straight back on itself
  fold << 0, 2, 1, 0,
          0, 0, 0, 1;
  EXPECT_FALSE(rbc::membrane::is_simple(fold));
}
