// The deformation measures of summary.json on synthetic series with known answers: the window
// average of D, and where a tumbling cell is most compressed, in its own and the paper's frame.
#include "reproduction/analysis/cell_deformation.hpp"
#include "synthetic_series.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

using namespace rbc::analysis;
using rbc::analysis::testing::synthetic;
constexpr double pi = std::numbers::pi;

namespace {
// Jeffery-like tumbling, clockwise (sense −1): the long axis turns through 2π in T.
double tumbling_axis(double g, double T) {
  const double w = 2 * pi * g / T;
  return -(w - 0.35 * std::sin(2 * w));
}
// D = 0.4 − 0.1 cos²(ψ − c): least (0.3) when the continuous axis angle ψ ≡ c (mod π).
void add_deformation(AngleSeries& s, const std::function<double(double)>& axis, double c) {
  for (double g : s.gamma_t) s.taylor_deformation.push_back(0.4 - 0.1 * std::pow(std::cos(axis(g) - c), 2));
}
AngleSeries tumbling(double sense, double compression_rad) {
  const double T = 40.0;
  const auto axis = [T, sense](double g) { return -sense * tumbling_axis(g, T); };
  const auto mem = [axis](double g) { return axis(g) + 0.4; }; // marker fixed on the body
  AngleSeries s = synthetic(axis, mem, 200.0, 0.05);
  add_deformation(s, axis, compression_rad);
  return s;
}
} // namespace

TEST(CellDeformation, ClockwiseTumblerIsFoundCompressedWhereTheSeriesSaysSo) {
  const AngleSeries s = tumbling(-1, -0.4 * pi);
  const MotionSummary m = analyse_motion(s);
  ASSERT_EQ(m.motion, "tumbling") << m.reason;
  const auto d = measure_deformation(s, m);
  ASSERT_TRUE(d.has_value());
  ASSERT_TRUE(d->compression_phi_LA_over_pi.has_value());
  // The axis moves ≤ 0.005 π between samples at this rate: the least sampled D lies that close.
  EXPECT_NEAR(d->compression_phi_LA_over_pi->mean, -0.4, 0.005);
  EXPECT_LT(d->compression_phi_LA_over_pi->spread, 0.005);
  EXPECT_GE(d->compression_phi_LA_over_pi->per_cycle.size(), 2u * static_cast<std::size_t>(m.cycles_LA) - 1);
  EXPECT_NEAR(d->min, 0.3, 1e-4);
  EXPECT_NEAR(d->max, 0.4, 1e-4);
  const nlohmann::json j = to_json(d, m);
  EXPECT_NEAR(j["paper_frame"]["compression_phi_LA_over_pi"].get<double>(), -0.4, 0.005); // not mirrored
}

TEST(CellDeformation, CounterClockwiseRunIsMirroredIntoThePapersFrame) {
  const AngleSeries s = tumbling(+1, +0.4 * pi); // the mirror image of the clockwise case
  const MotionSummary m = analyse_motion(s);
  ASSERT_EQ(m.motion, "tumbling") << m.reason;
  ASSERT_EQ(m.membrane_sense, 1);
  const nlohmann::json j = to_json(measure_deformation(s, m), m);
  EXPECT_NEAR(j["compression_phi_LA_over_pi"].get<double>(), 0.4, 0.005);
  EXPECT_NEAR(j["paper_frame"]["compression_phi_LA_over_pi"].get<double>(), -0.4, 0.005);
}

TEST(CellDeformation, CompressionAcrossTheWrapOfTheWrittenAngleKeepsItsMean) {
  // Least D at ψ ≡ −0.49π: the written angle is −0.49π on one side, +0.51π ≡ −0.49π on the other.
  const AngleSeries s = tumbling(-1, -0.49 * pi);
  const MotionSummary m = analyse_motion(s);
  ASSERT_EQ(m.motion, "tumbling") << m.reason;
  const auto d = measure_deformation(s, m);
  ASSERT_TRUE(d && d->compression_phi_LA_over_pi);
  EXPECT_NEAR(d->compression_phi_LA_over_pi->mean, -0.49, 0.005);
  EXPECT_LT(d->compression_phi_LA_over_pi->spread, 0.005);
}

TEST(CellDeformation, TankTreaderHasAWindowMeanAndNoCompressionAngle) {
  const double T = 67.0;
  const auto mem = [T](double g) { return 0.3 - 2 * pi * g / T; };
  AngleSeries s = synthetic([](double) { return 0.11 * pi; }, mem, 300.0, 0.1);
  for (double g : s.gamma_t) s.taylor_deformation.push_back(0.5 + 0.02 * std::sin(4 * pi * g / T));
  const MotionSummary m = analyse_motion(s);
  ASSERT_EQ(m.motion, "tank-treading") << m.reason;
  const auto d = measure_deformation(s, m);
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(d->mean, 0.5, 1e-4); // whole membrane cycles hold whole periods of the wobble
  EXPECT_NEAR(d->max - d->min, 0.04, 1e-3);
  EXPECT_FALSE(d->compression_phi_LA_over_pi.has_value());
  EXPECT_TRUE(to_json(d, m)["compression_phi_LA_over_pi"].is_null());
}

TEST(CellDeformation, NoColumnOrNoWindowGivesNull) {
  const auto mem = [](double g) { return 0.3 - 2 * pi * g / 67.0; };
  AngleSeries s = synthetic([](double) { return 0.11 * pi; }, mem, 300.0, 0.1);
  MotionSummary m = analyse_motion(s);
  EXPECT_FALSE(measure_deformation(s, m).has_value()); // run without the column
  EXPECT_TRUE(to_json(measure_deformation(s, m), m).is_null());
  for (std::size_t k = 0; k < s.size(); ++k) s.taylor_deformation.push_back(0.5);
  m.motion = "undetermined";
  EXPECT_FALSE(measure_deformation(s, m).has_value());
}
