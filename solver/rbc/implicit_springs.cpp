#include "solver/rbc/implicit_springs.hpp"

#include "solver/membrane/polygon.hpp"

#include <cmath>

namespace rbc::coupled {

void add_stretch_gauss_newton_hessian(const membrane::StretchSprings& springs, const membrane::Points& r,
                                      std::vector<Eigen::Triplet<double>>& triplets, int offset, double scale) {
  const Eigen::Index n = r.cols();
  for (Eigen::Index e = 0; e < n; ++e) {
    const Eigen::Index j = (e + 1) % n;
    const Eigen::Vector2d u = (r.col(j) - r.col(e)).normalized();
    const double l0 = springs.l0_m(e);
    const Eigen::Matrix2d h = scale * springs.k_L_N / (l0 * l0) * (u * u.transpose()); // Eq. (1), d2E/dl2
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        const int ea = offset + 2 * static_cast<int>(e) + a, eb = offset + 2 * static_cast<int>(e) + b;
        const int ja = offset + 2 * static_cast<int>(j) + a, jb = offset + 2 * static_cast<int>(j) + b;
        triplets.emplace_back(ea, eb, h(a, b));
        triplets.emplace_back(ja, jb, h(a, b));
        triplets.emplace_back(ea, jb, -h(a, b));
        triplets.emplace_back(ja, eb, -h(a, b));
      }
  }
}

namespace {
/// d(polar angle of v)/dv.
Eigen::Vector2d polar_gradient(const Eigen::Vector2d& v) { return Eigen::Vector2d(-v.y(), v.x()) / v.squaredNorm(); }
} // namespace

void add_bending_gauss_newton_hessian(const membrane::BendingSprings& springs, const membrane::Points& r,
                                      std::vector<Eigen::Triplet<double>>& triplets, int offset, double scale) {
  const Eigen::Index n = r.cols();
  const Eigen::VectorXd theta = membrane::turning_angles(r);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index h = (i + n - 1) % n, j = (i + 1) % n;
    // theta_i = polar(b) - polar(a), a = r_i - r_h, b = r_j - r_i.
    const Eigen::Vector2d ga = polar_gradient(r.col(i) - r.col(h)), gb = polar_gradient(r.col(j) - r.col(i));
    Eigen::Matrix<double, 6, 1> g;
    g << ga, -ga - gb, gb; // d theta_i / d(r_h, r_i, r_j)
    const double half = 0.5 * (theta(i) - springs.reference_angle_rad(i));
    const double sec2 = 1.0 / (std::cos(half) * std::cos(half)), tan_half = std::tan(half);
    const double f2 = 0.5 * sec2 * sec2 + tan_half * tan_half * sec2; // f''(x), f = tan^2(x/2)
    const Eigen::Matrix<double, 6, 6> block = scale * 0.5 * springs.k_B_N * f2 * (g * g.transpose());
    const Eigen::Index particle[3] = {h, i, j};
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 6; ++b)
        triplets.emplace_back(offset + 2 * static_cast<int>(particle[a / 2]) + a % 2,
                              offset + 2 * static_cast<int>(particle[b / 2]) + b % 2, block(a, b));
  }
}

} // namespace rbc::coupled
