// The case-key table: every kind of bad input gives an InputError that names the key and value;
// defaults are the paper's canonical case; the effective case file reads back to the same case.
#include "solver/common/error.hpp"
#include "solver/rbc/case_parameters.hpp"
#include "solver/rbc/case_reader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace rbc::coupled;

namespace {
/// The InputError message for this TOML text, or "" if it was accepted.
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    read_case_text(text, "test.toml", overrides);
  } catch (const rbc::InputError& e) {
    return e.what();
  }
  return "";
}
void expect_error(const std::string& text, const std::vector<std::string>& overrides,
                  const std::vector<std::string>& fragments) {
  const std::string msg = error_of(text, overrides);
  ASSERT_FALSE(msg.empty()) << "accepted: " << text;
  for (const auto& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
}
} // namespace

TEST(CaseParameters, DefaultsAreThePapersCanonicalCase) {
  const CaseParameters p = read_case_text("", "empty");
  EXPECT_DOUBLE_EQ(p.ca_b, 1.0);
  EXPECT_DOUBLE_EQ(p.alpha, 1.0);
  EXPECT_EQ(p.natural_state, "shape");
  EXPECT_DOUBLE_EQ(p.channel_height_m, 20e-6);
  EXPECT_DOUBLE_EQ(p.channel_length_m, 20e-6);
  EXPECT_DOUBLE_EQ(p.d0_m, 0.4e-6);
  EXPECT_DOUBLE_EQ(p.viscosity_ratio, 5.0);
  EXPECT_NEAR(shear_rate_1_s(p), 1000.0, 1e-9);
  EXPECT_NEAR(p.density_kg_m3 * p.wall_speed_m_s * p.channel_height_m / p.mu_out_Pa_s, 0.2, 1e-12);
  EXPECT_NEAR(bending_constant_N(p), 1e-10, 1e-22);
  EXPECT_NEAR(stretch_constant_N(p), 1e-9, 1e-21);
}

TEST(CaseParameters, CapillaryNumberMappingReproducesThePapersSpringConstants) {
  // Sec. II C: k_B = 2.0e-11 N at Ca_B = 5 ... 2.0e-9 N at Ca_B = 0.05, gamma_dot = 1000 1/s.
  CaseParameters p;
  p.ca_b = 5.0;
  EXPECT_NEAR(bending_constant_N(p) / 2.0e-11, 1.0, 1e-12);
  p.ca_b = 0.05;
  EXPECT_NEAR(bending_constant_N(p) / 2.0e-9, 1.0, 1e-12);
  EXPECT_NEAR(capillary_number_from_k_b(p, 2.0e-9), 0.05, 1e-14);
  // The formula as printed (with R_RBC = 2.5 um and l0 = pi 6 um / 48 = 0.3927 um, the element
  // length of the swollen circle) is R_RBC/l0 = 20/pi = 6.366 times larger at these k_B.
  const double l0 = 3.14159265358979323846 * 6e-6 / 48;
  const double printed = printed_capillary_number(1e-3, 10e-6, 2.5e-6, 1000.0, 2.0e-11, l0);
  EXPECT_NEAR(printed, 5.0 * 20 / 3.14159265358979323846, 1e-9); // 31.83, as data_ref/capillary_number.json
  EXPECT_GT(std::abs(printed - 5.0), 1.0);
}

TEST(CaseParameters, ReynoldsSetsWallSpeed) {
  const CaseParameters p = read_case_text("reynolds = 0.4\n", "t");
  EXPECT_NEAR(p.wall_speed_m_s, 2e-2, 1e-15);
}

TEST(CaseParameters, UnknownKeySuggestsNearest) {
  expect_error("alpah = 1.0\n", {}, {"alpah", "alpha"});
  expect_error("", {"viscosity_ratoi=3"}, {"viscosity_ratoi", "viscosity_ratio"});
}

TEST(CaseParameters, WrongTypeNamesKeyAndValue) {
  expect_error("alpha = \"big\"\n", {}, {"alpha", "big", "expected a number"});
  expect_error("natural_state = 3\n", {}, {"natural_state", "expected a string"});
  expect_error("wall_layers = 4.5\n", {}, {"wall_layers", "integer"});
  expect_error("area_constraint = 1\n", {}, {"area_constraint", "true or false"});
  expect_error("", {"alpha=abc"}, {"alpha", "abc"});
}

TEST(CaseParameters, OutOfRangeNamesKeyAndValue) {
  expect_error("d0_m = 0.0\n", {}, {"d0_m", "out of range"});
  expect_error("d0_m = -4e-7\n", {}, {"d0_m", "-4e-07"});
  expect_error("mu_out_Pa_s = 0\n", {}, {"mu_out_Pa_s", "out of range"});
  expect_error("alpha = -0.5\n", {}, {"alpha", "-0.5"});
  expect_error("ca_b = 0\n", {}, {"ca_b", "out of range"});
  expect_error("end_gamma_t = 0\n", {}, {"end_gamma_t", "out of range"});
  expect_error("natural_state = \"flat\"\n", {}, {"natural_state", "flat", "uniform"});
  expect_error("", {"courant=5"}, {"courant", "5"});
}

TEST(CaseParameters, NonFiniteRefused) {
  expect_error("alpha = nan\n", {}, {"alpha", "not finite"});
  expect_error("", {"ca_b=inf"}, {"ca_b", "not finite"});
  expect_error("", {"viscosity_ratio=-inf"}, {"viscosity_ratio", "not finite"});
}

TEST(CaseParameters, MalformedTomlGivesLine) {
  expect_error("alpha = 1.0\nca_b = = 2\n", {}, {"test.toml", "malformed", "line 2"});
}

TEST(CaseParameters, ExclusivePairsRefused) {
  expect_error("ca_b = 1\nk_b_N = 1e-10\n", {}, {"ca_b", "k_b_N", "exclusive"});
  expect_error("", {"reynolds=0.2", "wall_speed_m_s=0.01"}, {"reynolds", "wall_speed_m_s"});
}

TEST(CaseParameters, OverrideWithoutEqualsRefused) { expect_error("", {"alpha"}, {"--set", "alpha"}); }

TEST(CaseParameters, OverridesApplyAfterFile) {
  const CaseParameters p = read_case_text("alpha = 2.0\nnatural_state = \"shape\"\n", "t",
                                          {"alpha=3.5", "natural_state=uniform", "alpha=1"});
  EXPECT_DOUBLE_EQ(p.alpha, 1.0) << "the last --set of a key wins";
  EXPECT_EQ(p.natural_state, "uniform");
}

TEST(CaseParameters, KeysWithoutEffectRefused) {
  expect_error("natural_state = \"uniform\"\nalpha = 2\n", {}, {"'alpha' = 2", "no effect", "uniform"});
  expect_error("", {"alpha=0.5", "natural_state=uniform"}, {"'alpha' = 0.5", "no effect"});
  expect_error("theta0_uniform_rad = 0.1\n", {}, {"'theta0_uniform_rad' = 0.1", "no effect", "shape"});
  expect_error("", {"coupled_preconditioner=ldlt", "schur_beta=2"}, {"'schur_beta' = 2", "no effect", "ldlt"});
  // The default value is no request: the effective case file echoes every key.
  EXPECT_NO_THROW(read_case_text("natural_state = \"uniform\"\nalpha = 1.0\n", "t"));
  EXPECT_NO_THROW(read_case_text("theta0_uniform_rad = 0.0\n", "t"));
  EXPECT_NO_THROW(read_case_text("alpha = 0.3\n", "t", {"theta0_uniform_rad=0.2", "natural_state=uniform", "alpha=1"}));
}

TEST(CaseParameters, ShiftingKeysOutsideTheirRangeAtTheLargestStepRefused) {
  // beta 0.6 at a reference of 2e-5 s is 1.2 at dt_max_s = 4e-5 s
  const std::string beta = error_of("", {"shifting_reference_dt_s=2e-5", "shifting_beta=0.6"});
  for (const char* f : {"'shifting_beta' = 0.6", "shifting_reference_dt_s", "dt_max_s", "1.2"})
    EXPECT_NE(beta.find(f), std::string::npos) << f << " not in: " << beta;
  const std::string cap = error_of("", {"shifting_reference_dt_s=1e-5", "shifting_cap_over_d0=0.2"});
  EXPECT_NE(cap.find("0.8"), std::string::npos) << cap;
  EXPECT_EQ(error_of("", {"shifting_reference_dt_s=4e-5", "courant=0.5", "dt_max_s=2e-5"}), "");
  const std::string packing = error_of("", {"packing_iterations=0", "packing_shifting_beta=0.2"});
  for (const char* f : {"'packing_shifting_beta' = 0.2", "packing_iterations = 0", "no effect"})
    EXPECT_NE(packing.find(f), std::string::npos) << f << " not in: " << packing;
}

TEST(CaseParameters, EffectiveCaseReadsBackIdentically) {
  const CaseParameters p = read_case_text("k_b_N = 2e-9\ntheta0_uniform_rad = 0.37\nnatural_state = \"uniform\"\n", "t");
  const CaseParameters q = read_case_text(effective_case_text(p), "effective");
  EXPECT_EQ(case_hash(p), case_hash(q));
  EXPECT_DOUBLE_EQ(bending_constant_N(q), 2e-9);
  EXPECT_EQ(effective_case_text(p), effective_case_text(q));
  // and a non-default alpha, which only the shape natural state reads
  const CaseParameters a = read_case_text("alpha = 0.37\nnatural_state = \"shape\"\n", "t");
  const CaseParameters b = read_case_text(effective_case_text(a), "effective");
  EXPECT_DOUBLE_EQ(b.alpha, 0.37);
  EXPECT_EQ(case_hash(a), case_hash(b));
  EXPECT_EQ(effective_case_text(a), effective_case_text(b));
}

TEST(CaseParameters, HashOfTheArchivedRunsSolverIsThatOfTheirCheckpoints) {
  // Every checkpoint of the archived full tier made before session 27 (reproduction/report/full/runs
  // and, for a run in progress, runs_in_progress) was written under this hash: the defaults of before
  // 2026-12-22 with the block preconditioner of then (METIS ordering, no deflation). Since session 27
  // the tiers' runs also set shifting_beta = 0 and packing_shifting_beta = 0.1, which are hashed; since 2026-12-23 those
  // are the defaults, and the runs of before had shifting_beta = 0.1. A key added to the hash, or a
  // changed default, changes it and makes those checkpoints unresumable: change it only on purpose.
  CaseParameters archived;
  archived.shifting_beta = 0.1;
  archived.packing_shifting_beta = 0.0;
  archived.deflate_uniform_pressure = false;
  archived.block_factor_ordering = "metis";
  archived.coupled_gmres = "left_preconditioned";
  EXPECT_EQ(case_hash(archived), 2309193408029179188u) << "hash of the archived runs' defaults";
  // Since 2026-12-22 the defaults deflate the uniform pressure mode, order the factors by AMD and
  // run right-preconditioned GMRES from the step's initial state, which changes the GMRES iterates
  // (not the system solved), so a restart would not be bitwise that of the archived run: those
  // keys are in the hash at their new values. Session 23's study runs (deflated, AMD, left) have
  // the second hash.
  CaseParameters session23;
  session23.coupled_gmres = "left_preconditioned";
  session23.shifting_beta = 0.1;
  session23.packing_shifting_beta = 0.0;
  EXPECT_EQ(case_hash(session23), 10324451060965409956u) << "hash of session 23's defaults";
  CaseParameters session26;
  session26.shifting_beta = 0.1;
  session26.packing_shifting_beta = 0.0;
  EXPECT_EQ(case_hash(session26), 6523367438487022685u) << "hash of the defaults of 2026-12-22";
  // Since 2026-12-23 the defaults are the tiers' model, the defaults of 2026-12-22 with the tiers'
  // --set shifting_beta=0 --set packing_shifting_beta=0.1 (manifest tiers.<tier>.set)
  CaseParameters tiers = session26;
  tiers.shifting_beta = 0.0;
  tiers.packing_shifting_beta = 0.1;
  EXPECT_EQ(case_hash(CaseParameters{}), case_hash(tiers));
  EXPECT_EQ(case_hash(CaseParameters{}), 13097439393675188144u) << "hash of the defaults";
  CaseParameters undeflated, metis;
  undeflated.deflate_uniform_pressure = false;
  metis.block_factor_ordering = "metis";
  for (const CaseParameters& p : {undeflated, metis, session23, session26}) {
    EXPECT_NE(case_hash(p), case_hash(CaseParameters{}));
    EXPECT_NE(case_hash(p), case_hash(archived));
  }
  // wall_velocity and viscous_pairs_across_membrane (added later) stay out of the hash at the value
  // those runs had, and in it otherwise.
  CaseParameters no_slip = archived;
  no_slip.wall_velocity = "no_slip_extrapolated";
  EXPECT_NE(case_hash(no_slip), case_hash(archived));
  CaseParameters dropped = archived;
  dropped.viscous_pairs_across_membrane = "dropped";
  EXPECT_NE(case_hash(dropped), case_hash(archived));
}

TEST(CaseParameters, HashSeesPhysicsNotRunControl) {
  CaseParameters a, b;
  b.end_gamma_t = 400.0;
  EXPECT_EQ(case_hash(a), case_hash(b));
  b.alpha = 1.5;
  EXPECT_NE(case_hash(a), case_hash(b));
}

TEST(CaseParameters, EveryKeyIsDocumented) {
  const std::string help = keys_help_text();
  for (const auto& k : case_keys()) {
    EXPECT_NE(help.find(k.name), std::string::npos);
    EXPECT_FALSE(k.unit.empty()) << k.name;
    EXPECT_FALSE(k.description.empty()) << k.name;
  }
}
