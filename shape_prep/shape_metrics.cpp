#include "shape_prep/shape_metrics.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <vector>

namespace rbc::shape_prep {

namespace {
Eigen::Matrix2d rotation(double angle) {
  Eigen::Matrix2d q;
  q << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return q;
}
} // namespace

membrane::Points align_to_principal_axes(const membrane::Points& r) {
  const Eigen::Index n = r.cols();
  const membrane::Points c = r.colwise() - membrane::centroid(r);
  // Second moments of area ∫x², ∫y², ∫xy over the enclosed region (Green's theorem per edge).
  double ixx = 0.0, iyy = 0.0, ixy = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index j = (i + 1) % n;
    const double xi = c(0, i), yi = c(1, i), xj = c(0, j), yj = c(1, j);
    const double k = xi * yj - xj * yi;
    ixx += k * (xi * xi + xi * xj + xj * xj);
    iyy += k * (yi * yi + yi * yj + yj * yj);
    ixy += k * (xi * yj + 2.0 * xi * yi + 2.0 * xj * yj + xj * yi);
  }
  ixx /= 12.0;
  iyy /= 12.0;
  ixy /= 24.0;
  // The direction maximising ∫(x cos a + y sin a)² is a = atan2(2 ixy, ixx − iyy)/2.
  const double a = 0.5 * std::atan2(2.0 * ixy, ixx - iyy);
  membrane::Points aligned = rotation(-a) * c;
  if (aligned(0, 0) < 0.0) aligned = -aligned; // rotation by π
  return aligned;
}

double max_vertex_difference_after_alignment(const membrane::Points& a, const membrane::Points& b) {
  const Eigen::Vector2d ca = a.rowwise().mean();
  const Eigen::Vector2d cb = b.rowwise().mean();
  const membrane::Points pa = a.colwise() - ca;
  const membrane::Points pb = b.colwise() - cb;
  // Kabsch: the rotation q minimising Σ |pa_i − q pb_i|² from the SVD of pa pbᵀ.
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(pa * pb.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix2d d = Eigen::Matrix2d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) d(1, 1) = -1.0;
  const Eigen::Matrix2d q = svd.matrixU() * d * svd.matrixV().transpose();
  return (pa - q * pb).colwise().norm().maxCoeff();
}

ShapeMetrics measure_shape(const membrane::Points& r, const membrane::Points& swollen, double diameter_m) {
  const Eigen::Index n = r.cols();
  ShapeMetrics m;
  m.length_m = r.row(0).maxCoeff() - r.row(0).minCoeff();
  m.max_thickness_m = r.row(1).maxCoeff() - r.row(1).minCoeff();
  // The waist: where the membrane crosses the short axis x = 0 through the centroid.
  std::vector<double> crossings;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index j = (i + 1) % n;
    const double xi = r(0, i), xj = r(0, j);
    if ((xi < 0.0 && xj >= 0.0) || (xi >= 0.0 && xj < 0.0)) {
      const double t = xi / (xi - xj);
      crossings.push_back(r(1, i) + t * (r(1, j) - r(1, i)));
    }
  }
  m.waist_crossings = static_cast<int>(crossings.size());
  if (!crossings.empty())
    m.concave_thickness_m = *std::max_element(crossings.begin(), crossings.end()) -
                            *std::min_element(crossings.begin(), crossings.end());
  const Eigen::VectorXd theta = membrane::turning_angles(r);
  m.theta0_min_rad = theta.minCoeff();
  m.theta0_max_rad = theta.maxCoeff();
  bool concave_above = false, concave_below = false;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (theta(i) >= 0.0) continue;
    (r(1, i) > 0.0 ? concave_above : concave_below) = true;
  }
  m.biconcave = concave_above && concave_below;
  m.area_m2 = membrane::signed_area(r);
  m.perimeter_m = membrane::perimeter(r);
  m.area_ratio = m.area_m2 / membrane::signed_area(swollen);
  m.perimeter_ratio = m.perimeter_m / membrane::perimeter(swollen);
  m.area_ratio_to_circle = m.area_m2 / (0.25 * M_PI * diameter_m * diameter_m);
  m.perimeter_ratio_to_circle = m.perimeter_m / (M_PI * diameter_m);
  return m;
}

} // namespace rbc::shape_prep
