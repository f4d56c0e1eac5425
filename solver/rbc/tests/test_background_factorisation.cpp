// background_refactor_every_steps (background_factorisation.hpp): the step uses exactly the factors of
// the state predicted N steps earlier, its results do not depend on how fast the second thread runs,
// METIS orderings on two threads at once are those of one thread, the prediction moves only mobile
// particles, and a checkpoint carries the factors' sources (factor_sources.hpp).
#include "solver/rbc/background_factorisation.hpp"
#include "solver/rbc/block_preconditioner.hpp"
#include "solver/rbc/cell_placement.hpp"
#include "solver/rbc/checkpoint.hpp"
#include "solver/rbc/coupled_step.hpp"
#include "solver/rbc/tests/ellipse_cell.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>
#include <vector>

using namespace rbc::coupled;
using rbc::coupled::test_cells::ellipse_shape;
using rbc::coupled::test_cells::same_bits;

namespace {
CaseParameters background_case(long every) {
  CaseParameters p;
  p.background_refactor_every_steps = every;
  return p;
}

/// The canonical channel with a packed 3.8 x 1.3 um ellipse (a cell that turns, so the factors age).
CoupledState packed_state(const CaseParameters& p) {
  const auto shape = ellipse_shape();
  PlacementReport report;
  CoupledState s = place_cell(p, make_channel(p), shape, report);
  CoupledStep(p, make_channel(p), make_membrane_model(p, shape)).pack(s, 50);
  return s;
}

} // namespace

TEST(BackgroundFactorisation, StepUsesTheFactorsOfTheStatePredictedTwoStepsEarlier) {
  const CaseParameters p = background_case(2);
  const auto shape = ellipse_shape();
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
  const FactorSources sources = step.factor_sources();
  ASSERT_TRUE(sources.pending.has_value());
  EXPECT_EQ(sources.pending->state.step, 4);
  ASSERT_TRUE(sources.block.has_value()); // the source of the factors in use: the prediction made at step 2
  EXPECT_EQ(sources.block->state.step, 2);
  EXPECT_FALSE(sources.ldlt.has_value());

  // The same factors, made here from s2 advanced two steps: lambda of the deflated uniform pressure
  // mode, a number of the whole factorisation, agrees to the last bit.
  CaseParameters q = p;
  q.background_refactor_every_steps = 0;
  CoupledStep reference(q, channel, model);
  const FactorSource predicted = BackgroundFactorisation(p, channel, model).predict(s2, dt2, 2);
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
  const auto shape = ellipse_shape();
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

TEST(BackgroundFactorisation, MetisOrderingsOnTwoThreadsAtOnceAreThoseOfOne) {
  // METIS draws from the process's one rand() state (cholmod_analysis_lock.hpp): without the lock,
  // two analyses at once interleave their draws and the orderings depend on timing. Lambda, a number
  // of the whole factorisation, must come out to the last bit as in a factorisation made alone.
  CaseParameters p;
  p.block_factor_ordering = "metis";
  CoupledState s = packed_state(p);
  CoupledStep step(p, make_channel(p), make_membrane_model(p, ellipse_shape()));
  const Eigen::SparseMatrix<double> m = step.flipped_system(s, step.time_step(s));
  const double alone = step.factorise_block(m)->uniform_pressure_eigenvalue();
  std::vector<double> together(8, 0.0);
  auto work = [&](std::size_t first) {
    for (std::size_t k = first; k < together.size(); k += 2) together[k] = step.factorise_block(m)->uniform_pressure_eigenvalue();
  };
  std::thread other(work, 1);
  work(0);
  other.join();
  for (std::size_t k = 0; k < together.size(); ++k) EXPECT_EQ(together[k], alone) << "factorisation " << k;
}

TEST(BackgroundFactorisation, PredictionMovesOnlyFluidAndMembraneParticlesWithinThePeriod) {
  const CaseParameters p = background_case(3);
  const Channel channel = make_channel(p);
  CoupledState s = packed_state(p);
  auto& P = s.particles;
  for (int i = 0; i < P.size(); ++i) P.velocity_m_s.col(i) = Eigen::Vector2d(2.0 + 1e-3 * i, -0.5);
  const double dt = 1e-6;
  const FactorSource out = BackgroundFactorisation(p, channel, make_membrane_model(p, ellipse_shape())).predict(s, dt, 3);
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

TEST(BackgroundFactorisation, CheckpointCarriesTheFactorSources) {
  const CaseParameters p = background_case(2);
  const CoupledState s = packed_state(p);
  const FactorSource predicted =
      BackgroundFactorisation(p, make_channel(p), make_membrane_model(p, ellipse_shape())).predict(s, 4e-5, 2);
  const auto dir = std::filesystem::temp_directory_path() / "rbc_background_checkpoint";
  std::filesystem::create_directories(dir);
  Checkpoint c;
  c.case_hash = 7;
  c.state = s;
  c.factors.pending = predicted;
  c.factors.ldlt = FactorSource{s, 3e-5};
  write_checkpoint(dir, c);
  const Checkpoint back = read_checkpoint(dir, 7);
  ASSERT_TRUE(back.factors.pending.has_value());
  EXPECT_FALSE(back.factors.block.has_value());
  ASSERT_TRUE(back.factors.ldlt.has_value());
  EXPECT_EQ(back.factors.pending->dt_s, 4e-5);
  EXPECT_EQ(back.factors.ldlt->dt_s, 3e-5);
  EXPECT_TRUE(same_bits(back.factors.pending->state.particles.position_m, predicted.state.particles.position_m));
  EXPECT_TRUE(same_bits(back.factors.ldlt->state.particles.position_m, s.particles.position_m));
  EXPECT_TRUE(same_bits(back.state.particles.position_m, s.particles.position_m));
  c.factors = {};
  write_checkpoint(dir, c);
  const Checkpoint none = read_checkpoint(dir, 7);
  EXPECT_FALSE(none.factors.pending || none.factors.block || none.factors.ldlt);

  // Older formats, made from this one: format 1 (every archived run's checkpoint) has no factor-source
  // flags before the trailer, format 2 (b30ee9f) only the pending one. Both are still read.
  const auto file = dir / checkpoint_file;
  auto bytes_of = [&] {
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  auto rewrite = [&](std::string bytes, std::size_t drop_flags, char format) {
    bytes.erase(bytes.size() - 8 - drop_flags, drop_flags);
    bytes[7] = format;
    bytes[bytes.size() - 1] = format;
    std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
  };
  const std::string without = bytes_of();
  ASSERT_EQ(without.substr(0, 8), "RBCCKPT3");
  ASSERT_EQ(without.substr(without.size() - 11, 3), std::string(3, '\0')); // the three flags: no sources
  rewrite(without, 3, '1');
  const Checkpoint old = read_checkpoint(dir, 7);
  EXPECT_FALSE(old.factors.pending || old.factors.block || old.factors.ldlt);
  EXPECT_TRUE(same_bits(old.state.particles.position_m, s.particles.position_m));
  c.factors.pending = predicted; // format 2 with a pending factorisation: its two later flags dropped
  write_checkpoint(dir, c);
  rewrite(bytes_of(), 2, '2');
  const Checkpoint format2 = read_checkpoint(dir, 7);
  ASSERT_TRUE(format2.factors.pending.has_value());
  EXPECT_FALSE(format2.factors.block || format2.factors.ldlt);
  EXPECT_TRUE(same_bits(format2.factors.pending->state.particles.position_m, predicted.state.particles.position_m));
  std::filesystem::remove_all(dir);
}
