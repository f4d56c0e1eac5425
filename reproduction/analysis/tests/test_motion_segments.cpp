// Mode census of motion_segments.hpp on synthetic series with known answers.
#include "reproduction/analysis/motion_segments.hpp"
#include "reproduction/analysis/run_directory.hpp"
#include "solver/common/error.hpp"
#include "synthetic_series.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <unistd.h>

using namespace rbc::analysis;
using rbc::analysis::testing::synthetic;
constexpr double pi = std::numbers::pi;

namespace {
auto membrane(double T) {
  return [T](double g) { return 0.3 - 2 * pi * g / T + 0.1 * std::sin(4 * pi * g / T); };
}
// Jeffery-like tumbling locked to the membrane: 2π clockwise per T, slowly near the flow.
double tumbling(double g, double T) {
  const double w = 2 * pi * g / T;
  return -(w - 0.35 * std::sin(2 * w));
}
double oscillation(double g, double T) { return 0.08 * pi + 0.06 * pi * std::sin(4 * pi * g / T); }
// Tumbles until gamma_t = switch_at, then oscillates about where it stopped (continuous).
auto tumble_then_oscillate(double T, double switch_at) {
  return [T, switch_at](double g) {
    if (g < switch_at) return tumbling(g, T);
    return tumbling(switch_at, T) + oscillation(g, T) - oscillation(switch_at, T);
  };
}
} // namespace

TEST(MotionSegments, LockedTumblingTurnsInEveryHalfCycle) {
  const double T = 90;
  const auto s = synthetic([T](double g) { return tumbling(g, T); }, membrane(T), 300, 0.04);
  const MotionSegments c = segment_motion(s, {.transient_gamma_t = 10});
  ASSERT_TRUE(c.determined) << c.reason;
  EXPECT_EQ(c.modes, std::string(c.segments.size(), 'T'));
  EXPECT_GE(c.segments.size(), 5u);
  for (const auto& seg : c.segments) EXPECT_NEAR(seg.LA_turn_over_pi, 1.0, 0.1);
  EXPECT_FALSE(c.both_modes);
  EXPECT_EQ(c.mode_switches, 0);
}

TEST(MotionSegments, OscillationStaysBounded) {
  const double T = 65;
  const auto s = synthetic([T](double g) { return oscillation(g, T); }, membrane(T), 300, 0.04);
  const MotionSegments c = segment_motion(s, {.transient_gamma_t = 10});
  ASSERT_TRUE(c.determined) << c.reason;
  EXPECT_EQ(c.modes, std::string(c.segments.size(), 'B'));
  EXPECT_FALSE(c.both_modes);
}

TEST(MotionSegments, ASwitchFromTumblingToOscillationIsFound) {
  const double T = 90;
  const auto s = synthetic(tumble_then_oscillate(T, 250), membrane(T), 300, 0.04);
  const MotionSegments c = segment_motion(s, {.transient_gamma_t = 10});
  ASSERT_TRUE(c.determined) << c.reason;
  EXPECT_TRUE(c.both_modes) << c.modes;
  EXPECT_EQ(c.mode_switches, 1) << c.modes;
  EXPECT_EQ(c.modes.front(), 'T');
  EXPECT_EQ(c.modes.back(), 'B');
}

TEST(MotionSegments, ThinnedSamplingGivesTheSameModes) {
  // The archive keeps every 10th row (0.4 gamma_t): the census must not depend on it.
  const double T = 90;
  const auto fine = segment_motion(synthetic(tumble_then_oscillate(T, 150), membrane(T), 300, 0.04), {.transient_gamma_t = 10});
  const auto thin = segment_motion(synthetic(tumble_then_oscillate(T, 150), membrane(T), 300, 0.4), {.transient_gamma_t = 10});
  ASSERT_TRUE(fine.determined && thin.determined) << fine.reason << " / " << thin.reason;
  EXPECT_EQ(fine.modes, thin.modes);
  EXPECT_TRUE(thin.both_modes);
}

TEST(MotionSegments, CounterClockwiseRunCountsTurnsInItsOwnSense) {
  const double T = 90;
  const auto s = synthetic([T](double g) { return -tumbling(g, T); }, [T](double g) { return -membrane(T)(g); }, 300, 0.04);
  const MotionSegments c = segment_motion(s, {.transient_gamma_t = 10});
  ASSERT_TRUE(c.determined) << c.reason;
  EXPECT_EQ(c.modes, std::string(c.segments.size(), 'T'));
}

TEST(MotionSegments, ShortStillOrCoarseSeriesAreNotDetermined) {
  const double T = 90;
  const auto short_run = segment_motion(synthetic([](double) { return 0.0; }, membrane(T), 40, 0.04), {.transient_gamma_t = 10});
  EXPECT_FALSE(short_run.determined);
  EXPECT_NE(short_run.reason.find("half membrane cycle"), std::string::npos) << short_run.reason;
  const auto still = segment_motion(synthetic([](double) { return 0.1; }, [](double) { return 0.2; }, 300, 0.1));
  EXPECT_FALSE(still.determined);
  EXPECT_NE(still.reason.find("turns by only"), std::string::npos) << still.reason;
  const auto coarse = segment_motion(synthetic([](double g) { return -2 * pi * g / 4.0; },
                                               [](double g) { return -2 * pi * g / 4.0 + 0.3; }, 100, 0.9));
  EXPECT_FALSE(coarse.determined);
  EXPECT_NE(coarse.reason.find("too coarse"), std::string::npos) << coarse.reason;
}

TEST(RunDirectory, SegmentsCommandWritesTheCensusAndLeavesTheSummary) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("rbc-analysis-segments-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const double T = 90;
  const auto s = synthetic(tumble_then_oscillate(T, 150), membrane(T), 300, 0.4);
  {
    std::ofstream out(dir / "angles.csv");
    out.precision(17);
    out << "t_s,gamma_t,phi_LA_rad,phi_Mem_rad\n";
    for (std::size_t k = 0; k < s.size(); ++k)
      out << s.t_s[k] << "," << s.gamma_t[k] << "," << s.phi_LA_rad[k] << "," << s.phi_Mem_rad[k] << "\n";
    std::ofstream(dir / "summary.json") << "{\"motion\": \"archived\"}\n";
  }
  const MotionSegments c = write_motion_segments(dir, {.transient_gamma_t = 10});
  EXPECT_TRUE(c.both_modes);
  std::ifstream in(dir / "motion_segments.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_TRUE(j["both_modes"].get<bool>());
  EXPECT_EQ(j["modes"].get<std::string>(), c.modes);
  EXPECT_EQ(j["segments"].size(), c.segments.size());
  std::ifstream summary(dir / "summary.json");
  EXPECT_EQ(nlohmann::json::parse(summary)["motion"], "archived");
  EXPECT_THROW(write_motion_segments(dir / "missing", {}), rbc::InputError);
  fs::remove_all(dir);
}
