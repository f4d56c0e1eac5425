// background_refactor_every_steps (background_factorisation.hpp): the step uses exactly the factors of
// the state predicted N steps earlier, its results do not depend on how fast the second thread runs,
// the prediction moves only mobile particles, and a checkpoint carries the predicted state.
#include "solver/membrane/polygon.hpp"
#include "solver/rbc/background_factorisation.hpp"
#include "solver/rbc/block_preconditioner.hpp"
#include "solver/rbc/cell_placement.hpp"
#include "solver/rbc/checkpoint.hpp"
#include "solver/rbc/coupled_step.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <thread>

using namespace rbc::coupled;

namespace {
rbc::membrane::ShapeFile ellipse() {
  Eigen::Matrix2Xd r(2, 48);
  for (int k = 0; k < 48; ++k) {
    const double t = 2 * std::numbers::pi * k / 48;
    r.col(k) = Eigen::Vector2d(3.8e-6 * std::cos(t), 1.3e-6 * std::sin(t));
  }
  return {r, rbc::membrane::turning_angles(r)};
}

CaseParameters background_case(long every) {
  CaseParameters p;
  p.background_refactor_every_steps = every;
  return p;
}

/// The canonical channel with a packed 3.8 x 1.3 um ellipse (a cell that turns, so the factors age).
CoupledState packed_state(const CaseParameters& p) {
  const auto shape = ellipse();
  PlacementReport report;
  CoupledState s = place_cell(p, make_channel(p), shape, report);
  CoupledStep(p, make_channel(p), make_membrane_model(p, shape)).pack(s, 50);
  return s;
}

bool same_bits(const Eigen::Matrix2Xd& a, const Eigen::Matrix2Xd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}
} // namespace

TEST(BackgroundFactorisation, StepUsesTheFactorsOfTheStatePredictedTwoStepsEarlier) {
  const CaseParameters p = background_case(2);
  const auto shape = ellipse();
  const Channel channel = make_channel(p);
  const MembraneModel model = make_membrane_model(p, shape);
  CoupledState s = packed_state(p);
  CoupledStep step(p, channel, model);
  // The run starts at rest, so the prediction made at step 0 moves nothing: compare the factors
  // launched at step 2, from a state that moves, and taken at step 4.
  CoupledState s2;
  double dt2 = 0;
  int factorised[5] = {};
  for (int k = 0; k < 5; ++k) {
    const double dt = step.time_step(s);
    if (k == 2) {
      s2 = s;
      dt2 = dt;
    }
    factorised[k] = step.advance(s, dt).factorisations;
  }
  // Step 0 has no background factors yet and makes its own; the later steps make none.
  EXPECT_EQ(factorised[0], 1);
  for (int k = 1; k < 5; ++k) EXPECT_EQ(factorised[k], 0) << "step " << k;
  // Step 4 took the factors launched at step 2 and launched those for step 6, from its own state.
  ASSERT_NE(step.pending_factorisation(), nullptr);
  EXPECT_EQ(step.pending_factorisation()->state.step, 4);

  // The same factors, made here from s2 advanced two steps: lambda of the deflated uniform pressure
  // mode, a number of the whole factorisation, agrees to the last bit.
  CaseParameters q = p;
  q.background_refactor_every_steps = 0;
  CoupledStep reference(q, channel, model);
  const PredictedState predicted = BackgroundFactorisation(p, channel, model).predict(s2, dt2, 2);
  CoupledState work = predicted.state;
  const double expected = reference.factorise_block(reference.flipped_system(work, dt2))->uniform_pressure_eigenvalue();
  CoupledState unadvanced = s2;
  const double of_s2 = reference.factorise_block(reference.flipped_system(unadvanced, dt2))->uniform_pressure_eigenvalue();
  std::printf("lambda of the step's factors %.17g, of the predicted state's %.17g, of the unadvanced state's %.17g\n",
              step.uniform_pressure_eigenvalue(), expected, of_s2);
  EXPECT_EQ(step.uniform_pressure_eigenvalue(), expected);
  EXPECT_NE(of_s2, expected); // the prediction changed the matrix, so this test can tell them apart
}

TEST(BackgroundFactorisation, ResultsDoNotDependOnHowFastTheSecondThreadRuns) {
  // Once with the solver's thread waiting 50 ms before each step (the background factors are always
  // ready when taken), once without (they are often still being made): bitwise the same state.
  const CaseParameters p = background_case(2);
  const auto shape = ellipse();
  auto run = [&](bool wait) {
    CoupledState s = packed_state(p);
    CoupledStep step(p, make_channel(p), make_membrane_model(p, shape));
    for (int k = 0; k < 7; ++k) {
      if (wait) std::this_thread::sleep_for(std::chrono::milliseconds(50));
      step.advance(s, step.time_step(s));
    }
    return s;
  };
  const CoupledState fast = run(false), slow = run(true);
  EXPECT_TRUE(same_bits(fast.particles.position_m, slow.particles.position_m));
  EXPECT_TRUE(same_bits(fast.particles.velocity_m_s, slow.particles.velocity_m_s));
  EXPECT_EQ(fast.transmural_pressure_Pa, slow.transmural_pressure_Pa);
}

TEST(BackgroundFactorisation, PredictionMovesOnlyFluidAndMembraneParticlesWithinThePeriod) {
  const CaseParameters p = background_case(3);
  const Channel channel = make_channel(p);
  CoupledState s = packed_state(p);
  auto& P = s.particles;
  for (int i = 0; i < P.size(); ++i) P.velocity_m_s.col(i) = Eigen::Vector2d(2.0 + 1e-3 * i, -0.5);
  const double dt = 1e-6;
  const PredictedState out = BackgroundFactorisation(p, channel, make_membrane_model(p, ellipse())).predict(s, dt, 3);
  EXPECT_EQ(out.dt_s, dt);
  int moved = 0, wrapped = 0;
  for (int i = 0; i < P.size(); ++i) {
    const auto t = P.type[static_cast<std::size_t>(i)];
    const Eigen::Vector2d before = P.position_m.col(i), after = out.state.particles.position_m.col(i);
    if (t != rbc::mps::ParticleType::fluid && t != rbc::mps::ParticleType::membrane) {
      EXPECT_EQ(after, before) << "particle " << i;
      continue;
    }
    ++moved;
    double x = before.x() + 3 * dt * P.velocity_m_s(0, i);
    if (x >= channel.length_m) {
      x -= channel.length_m;
      ++wrapped;
    }
    EXPECT_NEAR(after.x(), x, 1e-12 * channel.length_m) << "particle " << i;
    EXPECT_GE(after.x(), 0.0);
    EXPECT_LT(after.x(), channel.length_m);
    EXPECT_NEAR(after.y(), before.y() + 3 * dt * -0.5, 1e-18) << "particle " << i;
  }
  EXPECT_GT(moved, 2000);
  EXPECT_GT(wrapped, 0); // 6 um to the right: the particles near the right end come in at the left
}

TEST(BackgroundFactorisation, CheckpointCarriesThePredictedState) {
  const CaseParameters p = background_case(2);
  const CoupledState s = packed_state(p);
  const PredictedState predicted =
      BackgroundFactorisation(p, make_channel(p), make_membrane_model(p, ellipse())).predict(s, 4e-5, 2);
  const auto dir = std::filesystem::temp_directory_path() / "rbc_background_checkpoint";
  std::filesystem::create_directories(dir);
  Checkpoint c;
  c.case_hash = 7;
  c.state = s;
  c.pending_factorisation = predicted;
  write_checkpoint(dir, c);
  const Checkpoint back = read_checkpoint(dir, 7);
  ASSERT_TRUE(back.pending_factorisation.has_value());
  EXPECT_EQ(back.pending_factorisation->dt_s, 4e-5);
  EXPECT_TRUE(same_bits(back.pending_factorisation->state.particles.position_m, predicted.state.particles.position_m));
  EXPECT_TRUE(same_bits(back.state.particles.position_m, s.particles.position_m));
  c.pending_factorisation.reset();
  write_checkpoint(dir, c);
  EXPECT_FALSE(read_checkpoint(dir, 7).pending_factorisation.has_value());

  // Format 1 (every archived run's checkpoint) is format 2 without the pending-state flag byte before
  // the trailer, with '1' in both magics: still read, with nothing pending.
  const auto file = dir / checkpoint_file;
  std::string bytes;
  {
    std::ifstream in(file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_GT(bytes.size(), 17u);
  ASSERT_EQ(bytes.substr(0, 8), "RBCCKPT2");
  ASSERT_EQ(bytes[bytes.size() - 9], '\0'); // the flag: nothing pending
  bytes.erase(bytes.size() - 9, 1);
  bytes[7] = '1';
  bytes[bytes.size() - 1] = '1';
  { std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes; }
  const Checkpoint old = read_checkpoint(dir, 7);
  EXPECT_FALSE(old.pending_factorisation.has_value());
  EXPECT_TRUE(same_bits(old.state.particles.position_m, s.particles.position_m));
  std::filesystem::remove_all(dir);
}
