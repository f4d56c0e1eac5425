// The Gauss-Newton stretch stiffness of the implicit step: equal to the exact Hessian when
// every element has its reference length, positive semi-definite, and blind to rigid rotation
// (the full Hessian of a stretched membrane is not, which locks rotation of stiff cells).
#include "solver/membrane/spring_energy.hpp"
#include "solver/rbc/implicit_springs.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace rbc;

namespace {
membrane::Points polygon(int n, double a, double b) {
  membrane::Points r(2, n);
  for (int k = 0; k < n; ++k) {
    const double t = 2 * std::numbers::pi * k / n;
    r.col(k) << a * std::cos(t), b * std::sin(t) + 0.1 * a * std::sin(3 * t);
  }
  return r;
}
Eigen::MatrixXd dense(int n, const std::vector<Eigen::Triplet<double>>& t) {
  Eigen::SparseMatrix<double> m(2 * n, 2 * n);
  m.setFromTriplets(t.begin(), t.end());
  return Eigen::MatrixXd(m);
}
Eigen::VectorXd rotation_field(const membrane::Points& r) {
  Eigen::VectorXd q(2 * r.cols());
  for (Eigen::Index k = 0; k < r.cols(); ++k) q.segment<2>(2 * k) << -r(1, k), r(0, k);
  return q;
}
} // namespace

TEST(ImplicitSprings, GaussNewtonEqualsExactHessianAtReferenceLengths) {
  const auto r = polygon(24, 3e-6, 1.2e-6);
  membrane::StretchSprings s{1e-9, membrane::element_lengths(r)};
  std::vector<Eigen::Triplet<double>> gn, exact;
  coupled::add_stretch_gauss_newton_hessian(s, r, gn, 0, 1.0);
  membrane::add_hessian(s, r, exact, 0, 1.0);
  const Eigen::MatrixXd a = dense(24, gn), b = dense(24, exact);
  EXPECT_LT((a - b).norm(), 1e-10 * b.norm());
}

TEST(ImplicitSprings, GaussNewtonIsPsdAndFreeOfRotationWhenStretched) {
  const auto r = polygon(24, 3e-6, 1.2e-6);
  membrane::StretchSprings s{2e-8, 0.98 * membrane::element_lengths(r)}; // every element 2 % stretched
  std::vector<Eigen::Triplet<double>> gn, full;
  coupled::add_stretch_gauss_newton_hessian(s, r, gn, 0, 1.0);
  membrane::add_psd_hessian(s, r, full, 0, 1.0);
  const Eigen::MatrixXd a = dense(24, gn), b = dense(24, full);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(a);
  EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-9 * eig.eigenvalues().maxCoeff());
  const Eigen::VectorXd q = rotation_field(r);
  EXPECT_LT((a * q).norm(), 1e-10 * a.norm() * q.norm());
  // The projected full Hessian resists the same rotation: the locking the Gauss-Newton form avoids.
  const double largest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(b).eigenvalues().maxCoeff();
  EXPECT_GT(q.dot(b * q), 1e-4 * largest * q.squaredNorm());
}

TEST(ImplicitSprings, BendingGaussNewtonEqualsExactHessianInTheNaturalState) {
  const auto r = polygon(24, 3e-6, 1.2e-6);
  membrane::BendingSprings s{1e-10, membrane::turning_angles(r)}; // theta = theta_ref: f' = 0
  std::vector<Eigen::Triplet<double>> gn, exact;
  coupled::add_bending_gauss_newton_hessian(s, r, gn, 0, 1.0);
  membrane::add_hessian(s, r, exact, 0, 1.0);
  const Eigen::MatrixXd a = dense(24, gn), b = dense(24, exact);
  EXPECT_LT((a - b).norm(), 1e-8 * b.norm());
}

TEST(ImplicitSprings, BendingGaussNewtonIsPsdAndFreeOfRotationUnderStress) {
  const auto r = polygon(24, 3e-6, 1.2e-6);
  membrane::BendingSprings s{2e-9, Eigen::VectorXd::Zero(24)}; // flat natural state: residual stress
  std::vector<Eigen::Triplet<double>> gn;
  coupled::add_bending_gauss_newton_hessian(s, r, gn, 0, 1.0);
  const Eigen::MatrixXd a = dense(24, gn);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(a);
  EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-9 * eig.eigenvalues().maxCoeff());
  const Eigen::VectorXd q = rotation_field(r);
  EXPECT_LT((a * q).norm(), 1e-9 * a.norm() * q.norm());
}
