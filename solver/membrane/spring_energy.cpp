#include "solver/membrane/spring_energy.hpp"

#include <Eigen/Eigenvalues>

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rbc::membrane {

namespace {

void check_size(Eigen::Index expected, const Points& r, const char* what) {
  if (expected != r.cols())
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(expected) + " values for " +
                                std::to_string(r.cols()) + " particles");
}

// Projects a symmetric block onto the positive semi-definite cone by clamping its negative
// eigenvalues at zero: the nearest PSD matrix in the Frobenius norm. A Newton-type implicit
// step with this block never injects energy, which is what the coupled solver needs.
template <int Size> Eigen::Matrix<double, Size, Size> psd_projection(const Eigen::Matrix<double, Size, Size>& h) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, Size, Size>> eig(h);
  const Eigen::Matrix<double, Size, 1> clamped = eig.eigenvalues().cwiseMax(0.0);
  return eig.eigenvectors() * clamped.asDiagonal() * eig.eigenvectors().transpose();
}

template <int Size>
void scatter(const Eigen::Matrix<double, Size, Size>& block, const std::array<Eigen::Index, Size / 2>& particles,
             std::vector<Eigen::Triplet<double>>& triplets, int offset, double scale) {
  for (int a = 0; a < Size; ++a)
    for (int b = 0; b < Size; ++b) {
      const double v = scale * block(a, b);
      if (v == 0.0) continue;
      const int row = offset + 2 * static_cast<int>(particles[a / 2]) + a % 2;
      const int col = offset + 2 * static_cast<int>(particles[b / 2]) + b % 2;
      triplets.emplace_back(row, col, v);
    }
}

// Gradient and Hessian of the polar angle of a vector v: ∇φ = (−v_y, v_x)/|v|²,
// ∇²φ = [[2 v_x v_y, v_y² − v_x²], [v_y² − v_x², −2 v_x v_y]] / |v|⁴.
Eigen::Vector2d polar_angle_gradient(const Eigen::Vector2d& v) {
  return Eigen::Vector2d(-v.y(), v.x()) / v.squaredNorm();
}
Eigen::Matrix2d polar_angle_hessian(const Eigen::Vector2d& v) {
  const double q = v.squaredNorm();
  Eigen::Matrix2d h;
  h << 2.0 * v.x() * v.y(), v.y() * v.y() - v.x() * v.x(), v.y() * v.y() - v.x() * v.x(), -2.0 * v.x() * v.y();
  return h / (q * q);
}

// The turning angle at particle i, θ = φ(b) − φ(a) with a = r_i − r_{i−1}, b = r_{i+1} − r_i,
// differentiated with respect to the stacked (r_{i−1}, r_i, r_{i+1}).
struct TurningAngleDerivatives {
  Eigen::Matrix<double, 6, 1> gradient;
  Eigen::Matrix<double, 6, 6> hessian;
};
TurningAngleDerivatives turning_angle_derivatives(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ga = polar_angle_gradient(a);
  const Eigen::Vector2d gb = polar_angle_gradient(b);
  TurningAngleDerivatives d;
  // θ = φ(b) − φ(a): ∂θ/∂r_{i−1} = ∇φ(a), ∂θ/∂r_i = −∇φ(a) − ∇φ(b), ∂θ/∂r_{i+1} = ∇φ(b).
  d.gradient << ga, -ga - gb, gb;
  const Eigen::Matrix2d ha = polar_angle_hessian(a);
  const Eigen::Matrix2d hb = polar_angle_hessian(b);
  // a = sa·x and b = sb·x for the stacked x = (r_{i−1}, r_i, r_{i+1}).
  Eigen::Matrix<double, 2, 6> sa, sb;
  sa << -Eigen::Matrix2d::Identity(), Eigen::Matrix2d::Identity(), Eigen::Matrix2d::Zero();
  sb << Eigen::Matrix2d::Zero(), -Eigen::Matrix2d::Identity(), Eigen::Matrix2d::Identity();
  d.hessian = sb.transpose() * hb * sb - sa.transpose() * ha * sa;
  return d;
}

} // namespace

// ---------------------------------------------------------------- Eq. (1): stretch springs
double energy(const StretchSprings& springs, const Points& r) {
  check_size(springs.l0_m.size(), r, "StretchSprings::l0_m");
  const Eigen::VectorXd strain = (element_lengths(r) - springs.l0_m).cwiseQuotient(springs.l0_m);
  return 0.5 * springs.k_L_N * strain.squaredNorm(); // Eq. (1)
}

// The gradients run every time step of the coupled solver and of the Appendix A relaxation;
// they work on the raw 2xN column-major arrays (x_i at 2i, y_i at 2i+1) so that they stay
// cheap in unoptimised sanitizer builds too.
void add_gradient(const StretchSprings& springs, const Points& r, Points& gradient) {
  check_size(springs.l0_m.size(), r, "StretchSprings::l0_m");
  check_size(gradient.cols(), r, "gradient");
  const Eigen::Index n = r.cols();
  const double* x = r.data();
  double* g = gradient.data();
  for (Eigen::Index e = 0; e < n; ++e) {
    const Eigen::Index j = (e + 1) % n;
    const double dx = x[2 * j] - x[2 * e];
    const double dy = x[2 * j + 1] - x[2 * e + 1];
    const double l = std::sqrt(dx * dx + dy * dy);
    const double l0 = springs.l0_m(e);
    // ∂E/∂l = k_L (l − l0)/l0², directed along the element.
    const double c = springs.k_L_N * (l - l0) / (l0 * l0 * l);
    g[2 * j] += c * dx;
    g[2 * j + 1] += c * dy;
    g[2 * e] -= c * dx;
    g[2 * e + 1] -= c * dy;
  }
}

namespace {
void add_stretch_hessian(const StretchSprings& springs, const Points& r,
                         std::vector<Eigen::Triplet<double>>& triplets, int offset, double scale, bool project) {
  check_size(springs.l0_m.size(), r, "StretchSprings::l0_m");
  const Eigen::Index n = r.cols();
  for (Eigen::Index e = 0; e < n; ++e) {
    const Eigen::Index j = (e + 1) % n;
    const Eigen::Vector2d d = r.col(j) - r.col(e);
    const double l = d.norm();
    const double l0 = springs.l0_m(e);
    const Eigen::Vector2d u = d / l;
    const Eigen::Matrix2d uu = u * u.transpose();
    // ∂²E/∂d² = E''(l) u uᵀ + E'(l)/l (I − u uᵀ): the transverse part is negative in compression.
    const Eigen::Matrix2d h = springs.k_L_N / (l0 * l0) * uu +
                              springs.k_L_N * (l - l0) / (l0 * l0 * l) * (Eigen::Matrix2d::Identity() - uu);
    Eigen::Matrix4d block;
    block << h, -h, -h, h;
    scatter<4>(project ? psd_projection<4>(block) : block, {e, j}, triplets, offset, scale);
  }
}
} // namespace

void add_psd_hessian(const StretchSprings& springs, const Points& r,
                     std::vector<Eigen::Triplet<double>>& triplets, int offset, double scale) {
  add_stretch_hessian(springs, r, triplets, offset, scale, true);
}
void add_hessian(const StretchSprings& springs, const Points& r, std::vector<Eigen::Triplet<double>>& triplets,
                 int offset, double scale) {
  add_stretch_hessian(springs, r, triplets, offset, scale, false);
}

// ------------------------------------------------------- Eqs. (2) and (5): bending springs
double energy(const BendingSprings& springs, const Points& r) {
  check_size(springs.reference_angle_rad.size(), r, "BendingSprings::reference_angle_rad");
  const Eigen::VectorXd theta = turning_angles(r);
  double e = 0.0;
  for (Eigen::Index i = 0; i < theta.size(); ++i) {
    const double t = std::tan(0.5 * (theta(i) - springs.reference_angle_rad(i)));
    e += t * t;
  }
  return 0.5 * springs.k_B_N * e; // Eq. (2) / Eq. (5) with reference α θ0
}

void add_gradient(const BendingSprings& springs, const Points& r, Points& gradient) {
  check_size(springs.reference_angle_rad.size(), r, "BendingSprings::reference_angle_rad");
  check_size(gradient.cols(), r, "gradient");
  const Eigen::Index n = r.cols();
  const double* x = r.data();
  double* g = gradient.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index prev = (i + n - 1) % n;
    const Eigen::Index next = (i + 1) % n;
    const double ax = x[2 * i] - x[2 * prev], ay = x[2 * i + 1] - x[2 * prev + 1];  // element i−1
    const double bx = x[2 * next] - x[2 * i], by = x[2 * next + 1] - x[2 * i + 1];  // element i
    const double theta = std::atan2(ax * by - ay * bx, ax * bx + ay * by);
    const double t = std::tan(0.5 * (theta - springs.reference_angle_rad(i)));
    // dE/dθ = k_B/2 · tan(u) sec²(u), u = (θ − θ_ref)/2; ∇φ(v) = (−v_y, v_x)/|v|².
    const double de_dtheta = 0.5 * springs.k_B_N * t * (1.0 + t * t);
    const double ca = de_dtheta / (ax * ax + ay * ay);
    const double cb = de_dtheta / (bx * bx + by * by);
    const double gax = -ay * ca, gay = ax * ca;
    const double gbx = -by * cb, gby = bx * cb;
    g[2 * prev] += gax;
    g[2 * prev + 1] += gay;
    g[2 * i] -= gax + gbx;
    g[2 * i + 1] -= gay + gby;
    g[2 * next] += gbx;
    g[2 * next + 1] += gby;
  }
}

namespace {
void add_bending_hessian(const BendingSprings& springs, const Points& r,
                         std::vector<Eigen::Triplet<double>>& triplets, int offset, double scale, bool project) {
  check_size(springs.reference_angle_rad.size(), r, "BendingSprings::reference_angle_rad");
  const Eigen::Index n = r.cols();
  const Eigen::VectorXd theta = turning_angles(r);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index prev = (i + n - 1) % n;
    const Eigen::Index next = (i + 1) % n;
    const double t = std::tan(0.5 * (theta(i) - springs.reference_angle_rad(i)));
    const double sec2 = 1.0 + t * t;
    const double de = 0.5 * springs.k_B_N * t * sec2;                      // dE/dθ
    const double d2e = 0.25 * springs.k_B_N * sec2 * (1.0 + 3.0 * t * t); // d²E/dθ²
    const auto d = turning_angle_derivatives(r.col(i) - r.col(prev), r.col(next) - r.col(i));
    const Eigen::Matrix<double, 6, 6> block = d2e * d.gradient * d.gradient.transpose() + de * d.hessian;
    scatter<6>(project ? psd_projection<6>(block) : block, {prev, i, next}, triplets, offset, scale);
  }
}
} // namespace

void add_psd_hessian(const BendingSprings& springs, const Points& r,
                     std::vector<Eigen::Triplet<double>>& triplets, int offset, double scale) {
  add_bending_hessian(springs, r, triplets, offset, scale, true);
}
void add_hessian(const BendingSprings& springs, const Points& r, std::vector<Eigen::Triplet<double>>& triplets,
                 int offset, double scale) {
  add_bending_hessian(springs, r, triplets, offset, scale, false);
}

// ------------------------------------------------------------- Eq. (A3): area penalty
double energy(const AreaPenalty& penalty, const Points& r) {
  const double strain = (signed_area(r) - penalty.s0_m2) / penalty.s0_m2;
  return 0.5 * penalty.k_A_N * strain * strain; // Eq. (A3)
}

void add_gradient(const AreaPenalty& penalty, const Points& r, Points& gradient) {
  check_size(gradient.cols(), r, "gradient");
  const Eigen::Index n = r.cols();
  const double s0 = penalty.s0_m2;
  const double c = penalty.k_A_N * (signed_area(r) - s0) / (s0 * s0);
  const double* x = r.data();
  double* g = gradient.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index prev = (i + n - 1) % n;
    const Eigen::Index next = (i + 1) % n;
    // ∂s/∂r_i = ((y_{i+1} − y_{i−1})/2, (x_{i−1} − x_{i+1})/2)
    g[2 * i] += 0.5 * c * (x[2 * next + 1] - x[2 * prev + 1]);
    g[2 * i + 1] += 0.5 * c * (x[2 * prev] - x[2 * next]);
  }
}

Eigen::MatrixXd hessian(const AreaPenalty& penalty, const Points& r) {
  const Eigen::Index n = r.cols();
  const double s0 = penalty.s0_m2;
  const Points ds = signed_area_gradient(r);
  const Eigen::Map<const Eigen::VectorXd> g(ds.data(), 2 * n); // unknown 2i+d, column-major
  Eigen::MatrixXd h = penalty.k_A_N / (s0 * s0) * g * g.transpose();
  // ∂²s/∂x_i∂y_{i+1} = 1/2, ∂²s/∂x_{i+1}∂y_i = −1/2 (and their symmetric partners).
  const double c = penalty.k_A_N * (signed_area(r) - s0) / (s0 * s0) * 0.5;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index j = (i + 1) % n;
    h(2 * i, 2 * j + 1) += c;
    h(2 * j + 1, 2 * i) += c;
    h(2 * j, 2 * i + 1) -= c;
    h(2 * i + 1, 2 * j) -= c;
  }
  return h;
}

} // namespace rbc::membrane
