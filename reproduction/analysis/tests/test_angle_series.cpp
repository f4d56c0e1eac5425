// angles.csv reading: what is accepted and how malformed input is reported.
#include "reproduction/analysis/angle_series.hpp"
#include "reproduction/analysis/angle_unwrapping.hpp"
#include "solver/common/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <unistd.h>

namespace fs = std::filesystem;
using rbc::analysis::read_angle_series;

namespace {
fs::path write_csv(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("rbc-angles-" + name + "-" + std::to_string(::getpid()) + ".csv");
  std::ofstream(p) << text;
  return p;
}
std::string error_of(const fs::path& p) {
  try {
    read_angle_series(p);
  } catch (const rbc::InputError& e) {
    fs::remove(p);
    return e.what();
  }
  fs::remove(p);
  return "<no error>";
}
const std::string header = "t_s,gamma_t,phi_LA_rad,phi_Mem_rad,area_m2,check\n";
} // namespace

TEST(AngleSeries, ReadsTheFourLeadingColumnsAndToleratesMore) {
  const auto p = write_csv("ok", header + "0,0,0.1,-0.2,1e-11,ok\n0.001,1,0.3,1.5707963267948966,1e-11,ok\n");
  const auto s = read_angle_series(p);
  fs::remove(p);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s.gamma_t[1], 1.0);
  EXPECT_DOUBLE_EQ(s.phi_LA_rad[0], 0.1);
  EXPECT_DOUBLE_EQ(s.phi_Mem_rad[1], std::numbers::pi / 2);
}

TEST(AngleSeries, ReadsTheDeformationColumnWhereTheRunWroteIt) {
  const auto without = write_csv("nodef", header + "0,0,0.1,-0.2,1e-11,ok\n");
  EXPECT_TRUE(read_angle_series(without).taylor_deformation.empty());
  fs::remove(without);
  const std::string with = "t_s,gamma_t,phi_LA_rad,phi_Mem_rad,dt_s,taylor_deformation\n";
  const auto p = write_csv("def", with + "0,0,0.1,-0.2,4e-5,0.41\n0.001,1,0.3,0.2,4e-5,0.43\n");
  const auto s = read_angle_series(p);
  fs::remove(p);
  ASSERT_EQ(s.taylor_deformation.size(), 2u);
  EXPECT_DOUBLE_EQ(s.taylor_deformation[1], 0.43);
  EXPECT_NE(error_of(write_csv("defbad", with + "0,0,0.1,-0.2,4e-5,1.2\n")).find(":2:6: column 'taylor_deformation' is not a number in [0, 1): '1.2'"),
            std::string::npos);
  EXPECT_NE(error_of(write_csv("defnan", with + "0,0,0.1,-0.2,4e-5,x\n")).find("taylor_deformation"), std::string::npos);
}

TEST(AngleSeries, MalformedInputNamesFileLineAndColumn) {
  EXPECT_NE(error_of(write_csv("hdr", "t_s,gamma_t,phi_Mem_rad,phi_LA_rad\n0,0,0,0\n")).find(":1:3: header column 3 must be 'phi_LA_rad'"),
            std::string::npos);
  EXPECT_NE(error_of(write_csv("num", header + "0,0,0.1,0.2,1,a\n0.1,1,abc,0.2,1,a\n")).find(":3:3: column 'phi_LA_rad' is not a finite number: 'abc'"),
            std::string::npos);
  EXPECT_NE(error_of(write_csv("nan", header + "0,0,nan,0.2,1,a\n")).find(":2:3:"), std::string::npos);
  EXPECT_NE(error_of(write_csv("fields", header + "0,0,0.1,0.2\n")).find(":2: expected 6 fields"), std::string::npos);
  EXPECT_NE(error_of(write_csv("range", header + "0,0,0.1,-1.6,1,a\n")).find(":2:4: phi_Mem_rad = -1.6"),
            std::string::npos);
  EXPECT_NE(error_of(write_csv("time", header + "0,1,0.1,0.2,1,a\n0.1,1,0.1,0.2,1,a\n")).find(":3:2: gamma_t must increase"),
            std::string::npos);
  EXPECT_NE(error_of(write_csv("empty", "")).find("empty"), std::string::npos);
  EXPECT_NE(error_of(fs::path("/nonexistent/angles.csv")).find("cannot open"), std::string::npos);
}

TEST(AngleUnwrapping, TwoPiWrapsMakeOneFullTurn) {
  // A clockwise full turn written in (−π/2, π/2]: two jumps of +π in the written series.
  std::vector<double> t, phi;
  for (int k = 0; k <= 100; ++k) {
    const double a = 0.2 - 2 * std::numbers::pi * k / 100.0;
    t.push_back(k);
    phi.push_back(a - std::numbers::pi * std::ceil((a - std::numbers::pi / 2) / std::numbers::pi));
  }
  const auto u = rbc::analysis::unwrap_modulo_pi(phi);
  EXPECT_NEAR(u.phi_rad.back() - u.phi_rad.front(), -2 * std::numbers::pi, 1e-12);
  const auto wraps = rbc::analysis::level_passage_times(t, u.phi_rad, -1);
  ASSERT_EQ(wraps.size(), 2u);
  // Passages of −π/2 and −3π/2 at k = 100 (0.2 + π/2)/(2π) and that + 50.
  EXPECT_NEAR(wraps[0], 100 * (0.2 + std::numbers::pi / 2) / (2 * std::numbers::pi), 1e-9);
  EXPECT_NEAR(wraps[1] - wraps[0], 50.0, 1e-9);
}
