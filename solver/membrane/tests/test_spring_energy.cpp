// Analytic gradients and Hessians of Eqs. (1), (2)/(5) and (A3) against central finite
// differences on randomly perturbed polygons, and the invariances every internal force obeys.
#include "solver/membrane/spring_energy.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace rbc::membrane;

namespace {

constexpr int n_particles = 16;
constexpr double radius_m = 3e-6;

// A circle with every particle moved by up to 15 % of the element length in a random
// direction: generic, non-symmetric, still simple and counter-clockwise.
Points perturbed_polygon(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double l = 2 * M_PI * radius_m / n_particles;
  Points r(2, n_particles);
  for (int i = 0; i < n_particles; ++i) {
    const double phi = 2 * M_PI * i / n_particles;
    r.col(i) = radius_m * Eigen::Vector2d(std::cos(phi), std::sin(phi)) +
               0.15 * l * Eigen::Vector2d(u(rng), u(rng));
  }
  return r;
}

struct Model {
  StretchSprings stretch;
  BendingSprings bending;
  AreaPenalty area;
};

// Reference lengths and angles away from the current ones, so every term is loaded; the
// reference angles are those of Eq. (5), α θ0, with α = 0.7 and a random θ0.
Model loaded_model(unsigned seed, double stretch_factor = 1.0) {
  std::mt19937 rng(seed + 1000);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double l = 2 * M_PI * radius_m / n_particles;
  Model m;
  m.stretch.k_L_N = 7.3e-11;
  m.stretch.l0_m.resize(n_particles);
  m.bending.k_B_N = 7.3e-12;
  m.bending.reference_angle_rad.resize(n_particles);
  for (int i = 0; i < n_particles; ++i) {
    m.stretch.l0_m(i) = stretch_factor * l * (1.0 + 0.2 * u(rng));
    m.bending.reference_angle_rad(i) = 0.7 * (2 * M_PI / n_particles) * (1.0 + 1.5 * u(rng));
  }
  m.area.k_A_N = 7.3e-8;
  m.area.s0_m2 = 0.7 * M_PI * radius_m * radius_m;
  return m;
}

template <class Term> Points analytic_gradient(const Term& term, const Points& r) {
  Points g = Points::Zero(2, r.cols());
  add_gradient(term, r, g);
  return g;
}

template <class Term> Points fd_gradient(const Term& term, const Points& r) {
  const double h = 1e-6 * radius_m;
  Points g(2, r.cols());
  for (Eigen::Index i = 0; i < r.cols(); ++i)
    for (int d = 0; d < 2; ++d) {
      Points p = r, m = r;
      p(d, i) += h;
      m(d, i) -= h;
      g(d, i) = (energy(term, p) - energy(term, m)) / (2 * h);
    }
  return g;
}

template <class Term> double relative_gradient_error(const Term& term, const Points& r) {
  const Points ga = analytic_gradient(term, r);
  return (ga - fd_gradient(term, r)).cwiseAbs().maxCoeff() / ga.cwiseAbs().maxCoeff();
}

Eigen::MatrixXd dense(const std::vector<Eigen::Triplet<double>>& t, Eigen::Index n) {
  Eigen::SparseMatrix<double> h(2 * n, 2 * n);
  h.setFromTriplets(t.begin(), t.end());
  return Eigen::MatrixXd(h);
}

template <class Term> Eigen::MatrixXd exact_hessian(const Term& term, const Points& r) {
  std::vector<Eigen::Triplet<double>> t;
  add_hessian(term, r, t);
  return dense(t, r.cols());
}
template <class Term> Eigen::MatrixXd psd_hessian(const Term& term, const Points& r) {
  std::vector<Eigen::Triplet<double>> t;
  add_psd_hessian(term, r, t);
  return dense(t, r.cols());
}

// Column 2i+d of the Hessian by central differences of the analytic gradient.
template <class Term> Eigen::MatrixXd fd_hessian(const Term& term, const Points& r) {
  const double h = 1e-6 * radius_m;
  const Eigen::Index n = r.cols();
  Eigen::MatrixXd out(2 * n, 2 * n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int d = 0; d < 2; ++d) {
      Points p = r, m = r;
      p(d, i) += h;
      m(d, i) -= h;
      const Points diff = (analytic_gradient(term, p) - analytic_gradient(term, m)) / (2 * h);
      out.col(2 * i + d) = Eigen::Map<const Eigen::VectorXd>(diff.data(), 2 * n);
    }
  return out;
}

double relative_matrix_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / a.cwiseAbs().maxCoeff();
}

void expect_no_net_force_or_torque(const Points& g, const Points& r) {
  const double scale = g.cwiseAbs().maxCoeff();
  EXPECT_LT(g.rowwise().sum().cwiseAbs().maxCoeff(), 1e-12 * scale * r.cols());
  double torque = 0.0;
  for (Eigen::Index i = 0; i < r.cols(); ++i) torque += r(0, i) * g(1, i) - r(1, i) * g(0, i);
  EXPECT_LT(std::abs(torque), 1e-12 * scale * radius_m * r.cols());
}

} // namespace

class SpringEnergy : public ::testing::TestWithParam<unsigned> {};

TEST_P(SpringEnergy, StretchGradientMatchesFiniteDifferences) {
  const Points r = perturbed_polygon(GetParam());
  EXPECT_LT(relative_gradient_error(loaded_model(GetParam()).stretch, r), 1e-6);
}

TEST_P(SpringEnergy, BendingGradientMatchesFiniteDifferences) {
  const Points r = perturbed_polygon(GetParam());
  const Model m = loaded_model(GetParam());
  EXPECT_LT(relative_gradient_error(m.bending, r), 1e-6);
  BendingSprings flat = m.bending; // Eq. (2) with θ0 = 0 (α = 0 in Eq. 5)
  flat.reference_angle_rad.setZero();
  EXPECT_LT(relative_gradient_error(flat, r), 1e-6);
}

TEST_P(SpringEnergy, AreaPenaltyGradientMatchesFiniteDifferences) {
  const Points r = perturbed_polygon(GetParam());
  EXPECT_LT(relative_gradient_error(loaded_model(GetParam()).area, r), 1e-6);
}

TEST_P(SpringEnergy, ForcesSumToZeroAndExertNoTorque) {
  const Points r = perturbed_polygon(GetParam());
  const Model m = loaded_model(GetParam());
  expect_no_net_force_or_torque(analytic_gradient(m.stretch, r), r);
  expect_no_net_force_or_torque(analytic_gradient(m.bending, r), r);
  expect_no_net_force_or_torque(analytic_gradient(m.area, r), r);
}

TEST_P(SpringEnergy, HessiansMatchFiniteDifferencesOfTheGradient) {
  const Points r = perturbed_polygon(GetParam());
  const Model m = loaded_model(GetParam());
  EXPECT_LT(relative_matrix_error(exact_hessian(m.stretch, r), fd_hessian(m.stretch, r)), 1e-6);
  EXPECT_LT(relative_matrix_error(exact_hessian(m.bending, r), fd_hessian(m.bending, r)), 1e-6);
  EXPECT_LT(relative_matrix_error(hessian(m.area, r), fd_hessian(m.area, r)), 1e-6);
}

TEST_P(SpringEnergy, ProjectedHessiansArePositiveSemiDefinite) {
  const Points r = perturbed_polygon(GetParam());
  const Model m = loaded_model(GetParam()); // mixed tension and compression: exact blocks indefinite
  for (const Eigen::MatrixXd& h : {psd_hessian(m.stretch, r), psd_hessian(m.bending, r)}) {
    EXPECT_LT((h - h.transpose()).cwiseAbs().maxCoeff(), 1e-12 * h.cwiseAbs().maxCoeff());
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(h).eigenvalues();
    EXPECT_GE(ev.minCoeff(), -1e-10 * ev.maxCoeff());
  }
  const Eigen::VectorXd ev_exact =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(exact_hessian(m.stretch, r)).eigenvalues();
  EXPECT_LT(ev_exact.minCoeff(), 0.0) << "the test case should exercise the projection";
}

TEST_P(SpringEnergy, ProjectionLeavesPositiveBlocksUnchanged) {
  // Every spring stretched (l > l0): each stretch block is already PSD, so the projection is exact.
  const Points r = perturbed_polygon(GetParam());
  const Model m = loaded_model(GetParam(), 0.5);
  EXPECT_LT(relative_matrix_error(exact_hessian(m.stretch, r), psd_hessian(m.stretch, r)), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(RandomPolygons, SpringEnergy, ::testing::Values(1u, 2u, 3u, 4u, 5u));

TEST(SpringEnergyValues, CircleBendingEnergyIsTheTan2Sum) {
  // Eq. (2) on a regular N-gon with θ0 = 0: E_B = k_B/2 · N tan²(π/N).
  const int n = 48;
  Points r(2, n);
  for (int i = 0; i < n; ++i) r.col(i) = 3e-6 * Eigen::Vector2d(std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n));
  BendingSprings b{7.3e-12, Eigen::VectorXd::Zero(n)};
  EXPECT_NEAR(energy(b, r), 0.5 * 7.3e-12 * n * std::pow(std::tan(M_PI / n), 2), 1e-12 * energy(b, r));
  StretchSprings s{1.0, rbc::membrane::element_lengths(r) * 0.5};
  EXPECT_NEAR(energy(s, r), 0.5 * n, 1e-12 * n); // every strain is exactly 1
  AreaPenalty a{2.0, 0.5 * rbc::membrane::signed_area(r)};
  EXPECT_NEAR(energy(a, r), 1.0, 1e-12);
}
