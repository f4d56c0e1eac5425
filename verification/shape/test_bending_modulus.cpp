// k_B <-> B, Eq. (A4): comparing the discrete bending energy Eq. (2) of the swollen circle
// (N = 48, θ_I = 2π/N, θ0 = 0) with the continuum E'_B = 2πB/φ gives k_B. The suite checks our
// arithmetic against the closed form and says plainly whether the paper's 7.3e-12 N follows.
#include "reference_data.hpp"
#include "solver/membrane/spring_energy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace {
constexpr double diameter_m = 6.0e-6;
constexpr int n = 48;

rbc::membrane::Points circle() {
  rbc::membrane::Points r(2, n);
  for (int i = 0; i < n; ++i)
    r.col(i) = 0.5 * diameter_m * Eigen::Vector2d(std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n));
  return r;
}

// k_B such that Eq. (2) on the circle equals Eq. (A4): the energy is linear in k_B.
double k_B_from_B(double B_N_m) {
  const double continuum = 2.0 * B_N_m * M_PI / diameter_m; // Eq. (A4)
  const rbc::membrane::BendingSprings unit{1.0, Eigen::VectorXd::Zero(n)};
  return continuum / rbc::membrane::energy(unit, circle()); // Eq. (2), θ0 = 0
}
} // namespace

TEST(BendingModulus, DiscreteEnergyMappingMatchesTheClosedForm) {
  const nlohmann::json ref = rbc::verification::load_reference("bending_modulus.json");
  const double B = rbc::verification::reference_entry(ref, "bending.B").at("value").get<double>();
  const double closed_form = 4.0 * M_PI * B / (diameter_m * n * std::pow(std::tan(M_PI / n), 2));
  EXPECT_NEAR(k_B_from_B(B), closed_form, 1e-12 * closed_form);
  // The small-angle limit k_B ≈ 4B/l0 with l0 = πφ/N agrees to O((π/N)²).
  EXPECT_NEAR(k_B_from_B(B), 4.0 * B / (M_PI * diameter_m / n), 0.01 * closed_form);
}

TEST(BendingModulus, PapersQuotedValueAgainstOurs) {
  const nlohmann::json ref = rbc::verification::load_reference("bending_modulus.json");
  const double B = rbc::verification::reference_entry(ref, "bending.B").at("value").get<double>();
  const auto& entry = rbc::verification::reference_entry(ref, "bending.k_B_from_B");
  const double paper = entry.at("value").get<double>();
  const double tol = rbc::verification::allowed_deviation(entry);
  const double ours = k_B_from_B(B);
  const bool reproduced = std::abs(ours - paper) <= tol;
  std::printf("k_B from B = %.2e N m: ours %.4e N, paper %.1e N, ratio paper/ours = %.4f -> the paper's figure is %s\n",
              B, ours, paper, paper / ours, reproduced ? "REPRODUCED" : "NOT REPRODUCED (paper inconsistency)");
  // data_ref records what this computation gives; the record must stay true.
  EXPECT_NEAR(entry.at("computed_value").get<double>(), ours, 1e-9 * ours);
  EXPECT_NEAR(entry.at("ratio_paper_over_computed").get<double>(), paper / ours, 1e-9);
  EXPECT_EQ(entry.at("reproduced").get<bool>(), reproduced);
}

TEST(BendingModulus, AFactorFourInTheDiscreteEnergyGivesThePapersValue) {
  // The conventions named in data_ref/bending_modulus.json: each reproduces 7.3e-12 N to the
  // quoted digits (prefactor k_B/8 instead of k_B/2, tan²(θ/4) instead of tan²(θ/2), N = 192).
  const nlohmann::json ref = rbc::verification::load_reference("bending_modulus.json");
  const double B = rbc::verification::reference_entry(ref, "bending.B").at("value").get<double>();
  const auto& entry = rbc::verification::reference_entry(ref, "bending.k_B_from_B");
  const double paper = entry.at("value").get<double>();
  const double tol = rbc::verification::allowed_deviation(entry);
  const double e_cont = 2.0 * M_PI * B / diameter_m;
  const double prefactor_eighth = 4.0 * k_B_from_B(B);
  const double quarter_angle = 2.0 * e_cont / (n * std::pow(std::tan(M_PI / (2 * n)), 2));
  const double n192 = 2.0 * e_cont / (192 * std::pow(std::tan(M_PI / 192), 2));
  std::printf("k_B/8 prefactor: %.4e N, tan^2(theta/4): %.4e N, N = 192: %.4e N\n", prefactor_eighth, quarter_angle, n192);
  EXPECT_NEAR(prefactor_eighth, paper, tol);
  EXPECT_NEAR(quarter_angle, paper, tol);
  EXPECT_NEAR(n192, paper, tol);
}
