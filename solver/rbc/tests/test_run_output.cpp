// angles.csv across a restart: rows appended after the checkpoint's length, in the format the
// file was started in (a run begun before taylor_deformation existed stays 16 columns wide), and
// a file that rbc-run did not write, or that shrank, refused rather than resumed into.
#include "solver/common/error.hpp"
#include "solver/rbc/run_output.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

using namespace rbc::coupled;
namespace fs = std::filesystem;

namespace {
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("rbc_run_output_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
std::string read(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
AngleRow row(double t) { return {t, 1000 * t, 0.1, 0.2, 1e-11, 2e-5, 1e-12, 2e-12, 0, 0, 0, 1e-7, 1e-3, 2e-3, 5.0, 4e-5, 0.3}; }
std::size_t fields(const std::string& line) { return 1 + static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')); }
std::string line(const std::string& text, int k) {
  std::istringstream in(text);
  std::string l;
  for (int i = 0; i <= k; ++i) std::getline(in, l);
  return l;
}
} // namespace

TEST(RunOutput, FreshRunWritesTheDeformationColumn) {
  const fs::path d = fresh_dir("fresh");
  {
    RunOutput out(d, false, 0, {});
    EXPECT_TRUE(out.writes_deformation());
    out.append_angles(row(0.0));
  }
  const std::string text = read(d / "angles.csv");
  EXPECT_EQ(line(text, 0), angles_header);
  EXPECT_EQ(fields(line(text, 1)), fields(angles_header));
  EXPECT_EQ(line(text, 1).substr(line(text, 1).rfind(',') + 1), "0.3");
}

TEST(RunOutput, ResumeKeepsTheFormatTheFileWasStartedIn) {
  const fs::path d = fresh_dir("legacy");
  const std::string first = std::string(angles_header_without_deformation) + "\n0,0,0.1,0.2,1,2,3,4,0,0,0,5,6,7,8,9\n";
  { std::ofstream(d / "angles.csv") << first << "1,1,0.1,0.2,1,2,3,4,0,0,0,5,6,7,8,9\n"; } // a row past the checkpoint
  {
    RunOutput out(d, true, first.size(), {});
    EXPECT_FALSE(out.writes_deformation());
    out.append_angles(row(0.5));
  }
  const std::string text = read(d / "angles.csv");
  EXPECT_EQ(text.substr(0, first.size()), first);
  EXPECT_EQ(fields(line(text, 2)), fields(angles_header_without_deformation));
  EXPECT_EQ(line(text, 3), "");
}

TEST(RunOutput, ResumeRefusesAForeignHeaderAndAShrunkenFile) {
  const fs::path d = fresh_dir("foreign");
  { std::ofstream(d / "angles.csv") << "t_s,gamma_t,phi_LA_rad,phi_Mem_rad\n0,0,0,0\n"; }
  EXPECT_THROW(RunOutput(d, true, 10, {}), rbc::InputError);
  const std::string header = std::string(angles_header) + "\n";
  { std::ofstream(d / "angles.csv") << header; }
  EXPECT_THROW(RunOutput(d, true, header.size() + 100, {}), rbc::InputError);
}
