// Ca_B <-> k_B (Sec. II C, App. B): the arithmetic that shows which formula the paper's runs
// follow, checked against data_ref/capillary_number.json.
#include "reproduction/analysis/capillary_number.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <numbers>

using namespace rbc::analysis;

namespace {
nlohmann::json data_ref() {
  std::ifstream in(std::string(RBC_DATA_REF_DIR) + "/capillary_number.json");
  return nlohmann::json::parse(in);
}
double entry(const nlohmann::json& j, const std::string& id) {
  for (const auto& e : j["entries"])
    if (e["id"] == id) return e["value"].get<double>();
  ADD_FAILURE() << "no data_ref entry " << id;
  return NAN;
}
} // namespace

TEST(CapillaryNumber, PaperRunsMappingReproducesTheQuotedSpringConstants) {
  const auto ref = data_ref();
  // μ_out l_RBC² γ̇ = 1e-3 Pa s · (1e-5 m)² · 1000 1/s = 1e-10 N, so k_B = 1e-10 N / Ca_B.
  const double k5 = bending_constant_from_capillary(5.0, 1000.0, CapillaryMapping::paper_runs);
  const double k005 = bending_constant_from_capillary(0.05, 1000.0, CapillaryMapping::paper_runs);
  EXPECT_NEAR(k5 * 5.0, 1.0e-10, 1e-22);
  EXPECT_NEAR(k5, entry(ref, "ca_b.k_B_at_Ca_B_5"), 1e-12 * k5);
  EXPECT_NEAR(k005, entry(ref, "ca_b.k_B_at_Ca_B_0.05"), 1e-12 * k005);
  // γ̇ = Ca_B k_B / (μ_out l_RBC²) = 5 · 7.3e-12 / 1e-13 = 365 1/s (paper: 366) and 3.65 (3.66).
  const double g5 = shear_rate_from_capillary(5.0, 7.3e-12, CapillaryMapping::paper_runs);
  const double g005 = shear_rate_from_capillary(0.05, 7.3e-12, CapillaryMapping::paper_runs);
  EXPECT_NEAR(g5, 365.0, 1e-9);
  EXPECT_NEAR(g005, 3.65, 1e-12);
  EXPECT_NEAR(g5, entry(ref, "ca_b.equivalent_shear_rate_at_Ca_B_5"), 0.005 * 366.0);
  EXPECT_NEAR(g005, entry(ref, "ca_b.equivalent_shear_rate_at_Ca_B_0.05"), 0.005 * 3.66);
  EXPECT_NEAR(ref["mappings"]["paper_runs"]["Ca_B_at_k_B_2e-11_N"].get<double>(),
              capillary_from_bending_constant(2e-11, 1000.0, CapillaryMapping::paper_runs), 1e-12);
}

TEST(CapillaryNumber, PrintedFormulaDoesNotGiveThePapersNumbers) {
  const auto ref = data_ref();
  // l0 = π · 6 µm / 48 = 0.3927 µm; R_RBC / l0 = 2.5 / 0.3927 = 20/π = 6.366.
  const CapillaryConstants c;
  EXPECT_NEAR(c.l0_m, 3.9269908169872414e-7, 1e-20);
  // Ca_B = 1e-3 · 1e-10 · 2.5e-6 · 1000 / (2e-11 · 3.927e-7) = 2.5e-16 / 7.854e-18 = 31.83, not 5.
  const double ca = capillary_from_bending_constant(2e-11, 1000.0, CapillaryMapping::printed);
  EXPECT_NEAR(ca, 80.0 / (std::numbers::pi * 0.8), 1e-9); // = 100/π
  EXPECT_NEAR(ca, ref["mappings"]["printed"]["Ca_B_at_k_B_2e-11_N"].get<double>(), 1e-9);
  EXPECT_GT(std::abs(ca - 5.0), 1.0);
  EXPECT_NEAR(ca / capillary_from_bending_constant(2e-11, 1000.0, CapillaryMapping::paper_runs), 20.0 / std::numbers::pi,
              1e-12);
  // And the γ̇ equivalence: 5 · 7.3e-12 · 3.927e-7 / (1e-3 · 1e-10 · 2.5e-6) = 57.3 1/s, not 366.
  EXPECT_NEAR(shear_rate_from_capillary(5.0, 7.3e-12, CapillaryMapping::printed), 57.33406592801371, 1e-9);
}

TEST(CapillaryNumber, BendingModulusToSpringConstantIsOffByFour) {
  // Eq. (A4): E'_B = 2πB/φ on the 6 µm circle; Eq. (2) with θ0 = 0, N = 48, θ = 2π/48 each.
  const double B = 1.8e-19, phi = 6.0e-6, N = 48.0;
  const double E = 2.0 * std::numbers::pi * B / phi;
  const double k_B = E / (0.5 * N * std::pow(std::tan(std::numbers::pi / N), 2));
  EXPECT_NEAR(k_B, 1.828e-12, 0.001e-12);
  const double quoted = entry(data_ref(), "ca_b.k_B_from_bending_modulus");
  EXPECT_NEAR(quoted / k_B, 4.0, 0.03); // the finding recorded in data_ref
  // Half the turning angle in Eq. (2) reproduces the quoted value.
  EXPECT_NEAR(E / (0.5 * N * std::pow(std::tan(std::numbers::pi / (2 * N)), 2)), quoted, 0.01 * quoted);
}

TEST(CapillaryNumber, MappingNamesAreParsedStrictly) {
  EXPECT_EQ(parse_capillary_mapping("printed", "--mapping"), CapillaryMapping::printed);
  EXPECT_THROW(parse_capillary_mapping("paper", "--mapping"), std::runtime_error);
  EXPECT_THROW(bending_constant_from_capillary(0.0, 1000.0, CapillaryMapping::paper_runs), std::runtime_error);
}
