// Classification rules of CLASSIFICATION.md on synthetic series with known answers.
#include "reproduction/analysis/motion_metrics.hpp"
#include "reproduction/analysis/run_directory.hpp"
#include "synthetic_series.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <numbers>

using namespace rbc::analysis;
using rbc::analysis::testing::synthetic;
constexpr double pi = std::numbers::pi;

namespace {
// Clockwise membrane rotation with period T (a 2π turn) and a non-uniform rate, as a material
// point on an elongated cell moves faster along the flat parts.
auto membrane(double T, double phase = 0.3) {
  return [T, phase](double g) { return phase - 2 * pi * g / T + 0.1 * std::sin(4 * pi * g / T); };
}
// Jeffery-like tumbling: the long axis turns clockwise through 2π in T, slowly near the flow.
auto tumbling_axis(double T) {
  return [T](double g) {
    const double w = 2 * pi * g / T; // 0..2π per period
    return -(w - 0.35 * std::sin(2 * w));
  };
}
} // namespace

TEST(MotionClassification, PureTankTreading) {
  const auto s = synthetic([](double) { return 0.11 * pi; }, membrane(67.0), 300.0, 0.1);
  const MotionSummary m = analyse_motion(s);
  ASSERT_EQ(m.motion, "tank-treading") << m.reason;
  EXPECT_EQ(m.membrane_sense, -1);
  EXPECT_NEAR(m.gammaT_Mem->mean, 67.0, 1e-3);
  EXPECT_LT(m.gammaT_Mem->spread, 1e-3);
  EXPECT_NEAR(m.Phi_LA_over_pi->mean, 0.11, 1e-9);
  EXPECT_FALSE(m.gammaT_LA.has_value());
  EXPECT_FALSE(m.Phi_OA_over_pi.has_value());
  EXPECT_GE(m.cycles_Mem, 4);
}

TEST(MotionClassification, RotationalOscillationAtHalfTheMembranePeriod) {
  const double T = 50.0;
  const auto la = [T](double g) { return 0.05 * pi + 0.1 * pi * std::sin(4 * pi * g / T); };
  const auto s = synthetic(la, membrane(T), 260.0, 0.05);
  const MotionSummary m = analyse_motion(s);
  ASSERT_EQ(m.motion, "rotational-oscillation") << m.reason;
  EXPECT_NEAR(m.gammaT_Mem->mean, T, 1e-3);
  EXPECT_NEAR(m.gammaT_LA->mean, T / 2, 0.01);
  EXPECT_NEAR(m.gammaT_LA->mean / m.gammaT_Mem->mean, 0.5, 1e-3);
  EXPECT_NEAR(m.Phi_LA_over_pi->mean, 0.05, 1e-3);
  // Smoothing over 2 % of T_Mem attenuates a T_Mem/2 oscillation by < 0.3 %.
  EXPECT_NEAR(m.Phi_OA_over_pi->mean, 0.1, 0.001);
  EXPECT_GE(m.cycles_LA, 8);
}

TEST(MotionClassification, OscillationAroundTheWrapBoundaryKeepsItsMean) {
  // Mean inclination −0.45π with ±0.1π swings: the written angle jumps across ±π/2.
  const double T = 40.0;
  const auto la = [T](double g) { return -0.45 * pi + 0.1 * pi * std::sin(4 * pi * g / T); };
  const MotionSummary m = analyse_motion(synthetic(la, membrane(T), 200.0, 0.05));
  ASSERT_EQ(m.motion, "rotational-oscillation") << m.reason;
  EXPECT_NEAR(m.Phi_LA_over_pi->mean, -0.45, 1e-3);
  EXPECT_NEAR(m.Phi_OA_over_pi->mean, 0.1, 0.001);
}

TEST(MotionClassification, TumblingWithTheMembrane) {
  const double T = 40.0;
  const auto axis = tumbling_axis(T);
  // The marker is fixed on the body: φ_Mem = φ_LA + const.
  const auto mem = [axis](double g) { return axis(g) + 0.4; };
  const MotionSummary m = analyse_motion(synthetic(axis, mem, 200.0, 0.05));
  ASSERT_EQ(m.motion, "tumbling") << m.reason;
  EXPECT_NEAR(m.gammaT_Mem->mean, T, 1e-3);
  EXPECT_NEAR(m.gammaT_LA->mean, T, 1e-3);
  EXPECT_NEAR(m.LA_to_Mem_rotation_ratio, 1.0, 1e-9);
  EXPECT_GE(m.cycles_LA, 3);
}

TEST(MotionClassification, NoisySeriesKeepTheirClassAndPeriods) {
  const double noise = 0.01 * pi; // 1.8° per sample on both angles
  {
    const MotionSummary m = analyse_motion(synthetic([](double) { return 0.11 * pi; }, membrane(67.0), 300.0, 0.05, noise, 7));
    ASSERT_EQ(m.motion, "tank-treading") << m.reason;
    EXPECT_NEAR(m.gammaT_Mem->mean, 67.0, 0.67);
    EXPECT_NEAR(m.Phi_LA_over_pi->mean, 0.11, 0.005);
  }
  {
    const double T = 50.0;
    const auto la = [T](double g) { return 0.05 * pi + 0.1 * pi * std::sin(4 * pi * g / T); };
    const MotionSummary m = analyse_motion(synthetic(la, membrane(T), 260.0, 0.05, noise, 8));
    ASSERT_EQ(m.motion, "rotational-oscillation") << m.reason;
    EXPECT_NEAR(m.gammaT_LA->mean, T / 2, 0.25);
    EXPECT_NEAR(m.Phi_OA_over_pi->mean, 0.1, 0.01);
    EXPECT_GT(m.gammaT_LA->spread, 0.0); // noise shows as a spread over cycles
  }
  {
    const auto axis = tumbling_axis(40.0);
    const MotionSummary m =
        analyse_motion(synthetic(axis, [axis](double g) { return axis(g) + 0.4; }, 200.0, 0.05, noise, 9));
    ASSERT_EQ(m.motion, "tumbling") << m.reason;
    EXPECT_NEAR(m.gammaT_LA->mean, 40.0, 0.4);
  }
}

TEST(MotionClassification, TooShortSeriesAreUndetermined) {
  // 1.5 membrane turns of tank-treading, and one turn of tumbling: no guess.
  const MotionSummary tt = analyse_motion(synthetic([](double) { return 0.11 * pi; }, membrane(67.0), 100.0, 0.1));
  EXPECT_EQ(tt.motion, "undetermined");
  EXPECT_NE(tt.reason.find("whole membrane rotations"), std::string::npos) << tt.reason;
  const auto axis = tumbling_axis(40.0);
  const MotionSummary tu = analyse_motion(synthetic(axis, [axis](double g) { return axis(g) + 0.4; }, 45.0, 0.05));
  EXPECT_EQ(tu.motion, "undetermined") << tu.reason;
  // No rotation at all.
  const MotionSummary still = analyse_motion(synthetic([](double) { return 0.1; }, [](double) { return 0.2; }, 100.0, 0.1));
  EXPECT_EQ(still.motion, "undetermined");
  EXPECT_NE(still.reason.find("no membrane rotation"), std::string::npos) << still.reason;
}

TEST(MotionClassification, TransientIsDiscarded) {
  // Tumbling for γ̇t < 60, then tank-treading: with the transient cut the class is tank-treading.
  const auto la = [](double g) { return g < 60 ? -2 * pi * g / 30 : -4 * pi + 0.11 * pi; };
  const auto s = synthetic(la, membrane(67.0), 400.0, 0.1);
  EXPECT_EQ(analyse_motion(s).motion, "undetermined"); // the mixed series cannot be classified
  MotionSettings settings;
  settings.transient_gamma_t = 70.0;
  const MotionSummary m = analyse_motion(s, settings);
  ASSERT_EQ(m.motion, "tank-treading") << m.reason;
  EXPECT_GE(m.transient_gamma_t, 70.0);
  EXPECT_NEAR(m.Phi_LA_over_pi->mean, 0.11, 1e-9);
}

TEST(MotionClassification, HalfLockedAxisIsUndetermined) {
  // φ_LA turning at half the membrane rate is neither bounded nor tumbling.
  const auto mem = membrane(50.0);
  const auto s = synthetic([mem](double g) { return 0.5 * mem(g); }, mem, 300.0, 0.05);
  const MotionSummary m = analyse_motion(s);
  EXPECT_EQ(m.motion, "undetermined");
  EXPECT_NE(m.reason.find("neither bounded"), std::string::npos) << m.reason;
}

TEST(MotionClassification, TooCoarseSamplingIsUndetermined) {
  // A 2π tumble every 4 γ̇t sampled every 0.9 γ̇t: 0.45π per sample cannot be unwrapped mod π.
  const auto s = synthetic([](double g) { return -2 * pi * g / 4.0; }, [](double g) { return -2 * pi * g / 4.0 + 0.3; },
                           100.0, 0.9);
  const MotionSummary m = analyse_motion(s);
  EXPECT_EQ(m.motion, "undetermined");
  EXPECT_NE(m.reason.find("too coarse"), std::string::npos) << m.reason;
}

TEST(RunDirectory, SummaryIsWrittenEvenWhenPlottingFails) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("rbc-analysis-run-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    const auto s = synthetic([](double) { return 0.11 * pi; }, membrane(67.0), 300.0, 0.5);
    std::ofstream out(dir / "angles.csv");
    out.precision(17);
    out << "t_s,gamma_t,phi_LA_rad,phi_Mem_rad,area_m2\n";
    for (std::size_t k = 0; k < s.size(); ++k)
      out << s.t_s[k] << "," << s.gamma_t[k] << "," << s.phi_LA_rad[k] << "," << s.phi_Mem_rad[k] << ",1e-11\n";
  }
  ::setenv("RBC_ANALYSIS_PYTHON", "/nonexistent/python3", 1);
  const RunAnalysis r = analyse_run_directory(dir, {});
  ::unsetenv("RBC_ANALYSIS_PYTHON");
  EXPECT_FALSE(r.plots.ok);
  std::ifstream in(dir / "summary.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["motion"], "tank-treading");
  EXPECT_NEAR(j["gammaT_Mem"].get<double>(), 67.0, 0.01);
  EXPECT_EQ(j["plots"]["status"], "failed");
  fs::remove_all(dir);
}

TEST(MotionClassification, CounterClockwiseRunIsReportedWithItsMirrorImage) {
  // The mirror image (y -> -y) of clockwise tank-treading at +0.11π.
  const auto mem = membrane(67.0);
  const auto s = synthetic([](double) { return -0.11 * pi; }, [mem](double g) { return -mem(g); }, 300.0, 0.1);
  const MotionSummary m = analyse_motion(s);
  ASSERT_EQ(m.motion, "tank-treading") << m.reason;
  EXPECT_EQ(m.membrane_sense, 1);
  EXPECT_NEAR(m.gammaT_Mem->mean, 67.0, 1e-3);
  EXPECT_NEAR(m.Phi_LA_over_pi->mean, -0.11, 1e-9);
  const auto j = to_json(m, {});
  EXPECT_TRUE(j["paper_frame"]["mirrored"].get<bool>());
  EXPECT_NEAR(j["paper_frame"]["Phi_LA_over_pi"].get<double>(), 0.11, 1e-9);
}
