#include "shape_prep/appendix_a_model.hpp"

#include <cmath>

namespace rbc::shape_prep {

namespace {
membrane::Points circle_polygon(int n, double radius_m, double epsilon) {
  membrane::Points r(2, n);
  for (int i = 0; i < n; ++i) {
    const double phi = 2.0 * M_PI * i / n;
    r.col(i) = radius_m * (1.0 + epsilon * std::cos(2.0 * phi)) * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  }
  return r;
}
} // namespace

AppendixAModel::AppendixAModel(const ShapeParameters& parameters) : parameters_(parameters) {
  parameters_.validate();
  const int n = parameters_.n_particles;
  circle_ = circle_polygon(n, 0.5 * parameters_.diameter_m, 0.0);
  // The swollen polygon is stress free in stretch (l0 = its element length, so its perimeter
  // is the reference) and θ0 = 0 during the relaxation (Appendix A). The area target is the
  // fraction of the swollen polygon's area: the discrete model's own "circle".
  l0_m_ = membrane::perimeter(circle_) / n;
  const double k_B = parameters_.k_B_N;
  stretch_ = {parameters_.kl_over_kb * k_B, Eigen::VectorXd::Constant(n, l0_m_)};
  bending_ = {k_B, Eigen::VectorXd::Zero(n)};
  area_ = {parameters_.ka_over_kb * k_B, parameters_.area_fraction * membrane::signed_area(circle_)};
}

membrane::Points AppendixAModel::initial_shape() const {
  return circle_polygon(parameters_.n_particles, 0.5 * parameters_.diameter_m, parameters_.perturbation);
}

double AppendixAModel::energy(const membrane::Points& r) const {
  return membrane::energy(stretch_, r) + membrane::energy(bending_, r) + membrane::energy(area_, r);
}

membrane::Points AppendixAModel::gradient(const membrane::Points& r) const {
  membrane::Points g = membrane::Points::Zero(2, r.cols());
  membrane::add_gradient(stretch_, r, g);
  membrane::add_gradient(bending_, r, g);
  membrane::add_gradient(area_, r, g);
  return g;
}

double AppendixAModel::relative_residual(const membrane::Points& r) const {
  return gradient(r).colwise().norm().maxCoeff() / force_scale_N();
}

double AppendixAModel::stiffness_bound_N_m() const {
  const double l2 = l0_m_ * l0_m_;
  const double grad_s2 = membrane::signed_area_gradient(circle_).squaredNorm();
  return 4.0 * stretch_.k_L_N / l2 + 4.0 * bending_.k_B_N / l2 + area_.k_A_N * grad_s2 / (area_.s0_m2 * area_.s0_m2);
}

} // namespace rbc::shape_prep
