// Particle shifting as a rate per unit time (shifting_reference_dt_s) and the initial packing's own
// strength (packing_shifting_beta): the scaled strength is what the step applies, bit for bit; the
// packing no longer follows shifting_beta once its own strength is set (the keys' refusals are in
// test_case_parameters.cpp).
#include "solver/rbc/case_reader.hpp"
#include "solver/rbc/cell_placement.hpp"
#include "solver/rbc/coupled_step.hpp"
#include "solver/rbc/tests/ellipse_cell.hpp"

#include <gtest/gtest.h>


using namespace rbc::coupled;
using rbc::coupled::test_cells::ellipse_shape;
using rbc::coupled::test_cells::same_bits;

namespace {
constexpr double dt_s = 4e-5;

CoupledState packed(const CaseParameters& p, PackingReport* report = nullptr) {
  PlacementReport placement;
  CoupledState s = place_cell(p, make_channel(p), ellipse_shape(), placement);
  const PackingReport r = CoupledStep(p, make_channel(p), make_membrane_model(p, ellipse_shape())).pack(s, 40);
  if (report) *report = r;
  return s;
}

/// The defaults with shifting in the run at 0.1, the default before 2026-12-23 (the run's default is 0).
CaseParameters shifted() {
  CaseParameters p;
  p.shifting_beta = 0.1;
  return p;
}

/// Positions after `steps` steps of dt_s under p, from the state the defaults pack.
Eigen::Matrix2Xd run(const CaseParameters& p, int steps) {
  CoupledState s = packed(CaseParameters{});
  CoupledStep step(p, make_channel(p), make_membrane_model(p, ellipse_shape()));
  for (int k = 0; k < steps; ++k) step.advance(s, dt_s);
  return s.particles.position_m;
}

} // namespace

TEST(ShiftingRate, StrengthScalesWithTheStepOnlyWhenAReferenceStepIsSet) {
  EXPECT_EQ(shifting_strength(CaseParameters{}, 1e-5).beta, 0.0) << "the run's shifting is off by default";
  CaseParameters p = shifted();
  const ShiftingStrength per_step = shifting_strength(p, 1e-5);
  EXPECT_DOUBLE_EQ(per_step.beta, 0.1);
  EXPECT_DOUBLE_EQ(per_step.cap_m, 0.05 * p.d0_m);
  p.shifting_reference_dt_s = 4e-5;
  const ShiftingStrength quarter = shifting_strength(p, 1e-5);
  EXPECT_DOUBLE_EQ(quarter.beta, 0.025);
  EXPECT_DOUBLE_EQ(quarter.cap_m, 0.0125 * p.d0_m);
  const ShiftingStrength twice = shifting_strength(p, 8e-5);
  EXPECT_DOUBLE_EQ(twice.beta, 0.2);
  EXPECT_DOUBLE_EQ(twice.cap_m, 0.1 * p.d0_m);
}

TEST(ShiftingRate, AStepAtHalfTheReferenceShiftsAsHalfTheStrengthPerStep) {
  // dt / reference = 0.5 exactly, and halving a double is exact: the two runs must agree bit for bit.
  CaseParameters scaled = shifted();
  scaled.shifting_reference_dt_s = 2 * dt_s;
  CaseParameters halved = shifted();
  halved.shifting_beta = 0.05;
  halved.shifting_cap_over_d0 = 0.025;
  const Eigen::Matrix2Xd a = run(scaled, 6);
  EXPECT_TRUE(same_bits(a, run(halved, 6)));
  // and the scaling did reach the step: the per-step strengths of the reference step differ
  EXPECT_FALSE(same_bits(a, run(shifted(), 6)));
}

TEST(ShiftingRate, PackingUsesItsOwnStrengthOnceSet) {
  CaseParameters off;
  off.shifting_beta = 0.0;
  off.packing_shifting_beta = 0.0;
  PackingReport none;
  const CoupledState unpacked = packed(off, &none);
  EXPECT_EQ(none.iterations, 0) << "with packing_shifting_beta = 0 the packing follows shifting_beta = 0";
  CaseParameters own = off;
  own.packing_shifting_beta = 0.1;
  PackingReport r;
  const CoupledState s = packed(own, &r);
  EXPECT_EQ(r.iterations, 40);
  EXPECT_TRUE(same_bits(s.particles.position_m, packed(CaseParameters{}).particles.position_m))
      << "packing at 0.1 must be the default packing whatever shifting_beta is";
  CaseParameters former = shifted();
  former.packing_shifting_beta = 0.0;
  EXPECT_TRUE(same_bits(s.particles.position_m, packed(former).particles.position_m))
      << "the default packing must be that of the runs made before 2026-12-23 (shifting_beta = 0.1 packed them)";
  EXPECT_FALSE(same_bits(s.particles.position_m, unpacked.particles.position_m));
}

TEST(ShiftingRate, NewKeysEnterTheHashOnlyAwayFromTheirDefaults) {
  // At their defaults they are out of it: HashOfTheArchivedRunsSolverIsThatOfTheirCheckpoints (test_rbc_case).

  // Checkpoints written before these keys existed stay resumable under the defaults.
  CaseParameters p;
  const auto base = case_hash(p);
  p.shifting_reference_dt_s = 4e-5;
  EXPECT_NE(case_hash(p), base);
  // packing_shifting_beta stays out of the hash at 0, its value before the key existed (since 2026-12-23 the
  // default is 0.1, so the default is hashed): 0 and 0.1 must hash apart
  CaseParameters q;
  q.packing_shifting_beta = 0.0;
  EXPECT_NE(case_hash(q), base);
}
