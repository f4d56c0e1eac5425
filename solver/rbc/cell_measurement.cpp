#include "solver/rbc/cell_measurement.hpp"

#include "solver/membrane/polygon.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rbc::coupled {

double line_angle(double angle_rad) {
  constexpr double pi = std::numbers::pi;
  double a = std::fmod(angle_rad, pi); // (-pi, pi)
  if (a <= -pi / 2) a += pi;
  if (a > pi / 2) a -= pi;
  return a;
}

Eigen::Matrix2d central_second_moment(const Eigen::Matrix2Xd& r) {
  const Eigen::Index n = r.cols();
  double area2 = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double xi = r(0, i), yi = r(1, i), xj = r(0, (i + 1) % n), yj = r(1, (i + 1) % n);
    const double a = xi * yj - xj * yi;
    area2 += a;
    sx += (xi + xj) * a;
    sy += (yi + yj) * a;
    sxx += (xi * xi + xi * xj + xj * xj) * a;
    syy += (yi * yi + yi * yj + yj * yj) * a;
    sxy += (xi * yj + 2 * xi * yi + 2 * xj * yj + xj * yi) * a;
  }
  const double area = area2 / 2;
  const double cx = sx / (3 * area2), cy = sy / (3 * area2);
  Eigen::Matrix2d m;
  m(0, 0) = sxx / 12 - area * cx * cx;
  m(1, 1) = syy / 12 - area * cy * cy;
  m(0, 1) = m(1, 0) = sxy / 24 - area * cx * cy;
  return m;
}

double longitudinal_axis_angle(const Eigen::Matrix2Xd& r) {
  const Eigen::Matrix2d m = central_second_moment(r);
  return line_angle(0.5 * std::atan2(2 * m(0, 1), m(0, 0) - m(1, 1)));
}

double taylor_deformation(const Eigen::Matrix2Xd& r) {
  const Eigen::Vector2d lambda = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(central_second_moment(r)).eigenvalues();
  // An ellipse's central second moments are pi a^3 b / 4 and pi a b^3 / 4: their ratio is (a/b)^2.
  const double a = std::sqrt(std::max(lambda(1), 0.0)), b = std::sqrt(std::max(lambda(0), 0.0));
  return (a - b) / (a + b);
}

double marker_angle(const Eigen::Matrix2Xd& r, int marker) {
  const Eigen::Vector2d d = r.col(marker) - membrane::centroid(r);
  return line_angle(std::atan2(d.y(), d.x()));
}

bool inside_polygon(const Eigen::Matrix2Xd& r, const Eigen::Vector2d& p) {
  bool inside = false;
  const Eigen::Index n = r.cols();
  for (Eigen::Index i = 0, j = n - 1; i < n; j = i++) {
    const double yi = r(1, i), yj = r(1, j);
    if ((yi > p.y()) != (yj > p.y())) {
      const double x_cross = r(0, j) + (p.y() - yj) * (r(0, i) - r(0, j)) / (yi - yj);
      if (p.x() < x_cross) inside = !inside;
    }
  }
  return inside;
}

bool inside_periodic_cell(const Eigen::Matrix2Xd& r, const Eigen::Vector2d& centre, double period_m,
                          Eigen::Vector2d p) {
  p.x() -= period_m * std::round((p.x() - centre.x()) / period_m);
  return inside_polygon(r, p);
}

Eigen::Matrix2Xd unwrap_periodic(const Eigen::Matrix2Xd& r, double period_m) {
  Eigen::Matrix2Xd out = r;
  for (Eigen::Index i = 1; i < r.cols(); ++i) {
    const double dx = out(0, i) - out(0, i - 1);
    out(0, i) -= period_m * std::round(dx / period_m);
  }
  return out;
}

} // namespace rbc::coupled
