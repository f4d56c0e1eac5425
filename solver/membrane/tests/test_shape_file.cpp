// shape.csv: round trip, and every refusal names the file and what is wrong with it.
#include "solver/common/error.hpp"
#include "solver/membrane/shape_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <unistd.h>

namespace fs = std::filesystem;
using rbc::membrane::ShapeFile;

namespace {

fs::path test_dir() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("mps-rbc-shape-file-" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = test_dir() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

ShapeFile square_shape() {
  ShapeFile s;
  s.r_m.resize(2, 4);
  s.r_m << -1e-6, 1e-6, 1e-6, -1e-6,
           -1e-6, -1e-6, 1e-6, 1e-6;
  s.theta0_rad = Eigen::VectorXd::Constant(4, M_PI / 2);
  return s;
}

const std::string good_rows = "0,-1e-6,-1e-6,0.1\n1,1e-6,-1e-6,0.1\n2,1e-6,1e-6,0.1\n3,-1e-6,1e-6,0.1\n";
const std::string header = "i,x_m,y_m,theta0_rad\n";

// Expects read_shape_file to refuse the file with an InputError containing the file name and
// every one of `fragments`.
void expect_refused(const fs::path& p, std::initializer_list<std::string> fragments) {
  try {
    rbc::membrane::read_shape_file(p);
    FAIL() << "accepted " << p;
  } catch (const rbc::InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
    for (const auto& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
  }
}

} // namespace

TEST(ShapeFile, RoundTripIsExact) {
  ShapeFile s;
  const int n = 48;
  s.r_m.resize(2, n);
  s.theta0_rad.resize(n);
  for (int i = 0; i < n; ++i) {
    const double phi = 2 * M_PI * i / n;
    s.r_m.col(i) = Eigen::Vector2d(4e-6 * std::cos(phi), 1.3e-6 * std::sin(phi));
    s.theta0_rad(i) = 0.01 * std::sin(3 * phi) + 1.0 / 3.0;
  }
  const fs::path p = test_dir() / "roundtrip.csv";
  rbc::membrane::write_shape_file(p, s);
  const ShapeFile back = rbc::membrane::read_shape_file(p);
  EXPECT_EQ(back.r_m, s.r_m);
  EXPECT_EQ(back.theta0_rad, s.theta0_rad);
}

TEST(ShapeFile, AcceptsCrlfAndTrailingNewlines) {
  std::string text = header + good_rows + "\n\n";
  std::string crlf;
  for (char c : text) crlf += (c == '\n') ? std::string("\r\n") : std::string(1, c);
  const ShapeFile s = rbc::membrane::read_shape_file(write("crlf.csv", crlf));
  EXPECT_EQ(s.r_m.cols(), 4);
  EXPECT_DOUBLE_EQ(s.theta0_rad(2), 0.1);
}

TEST(ShapeFile, RefusesMissingFile) { expect_refused(test_dir() / "nope.csv", {"does not exist"}); }
TEST(ShapeFile, RefusesEmptyFile) {
  expect_refused(write("empty.csv", ""), {"empty"});
  expect_refused(write("blank.csv", "\n  \n"), {"empty"});
}
TEST(ShapeFile, RefusesBinaryFile) {
  expect_refused(write("binary.csv", header + std::string("0,1e-6,\0\x01\x02", 10) + "\n"), {"binary"});
}
TEST(ShapeFile, RefusesWrongHeader) {
  expect_refused(write("header.csv", "i,x,y,theta0\n" + good_rows), {"line 1", "header", "i,x,y,theta0"});
}
TEST(ShapeFile, RefusesNonNumericValue) {
  expect_refused(write("text.csv", header + "0,-1e-6,-1e-6,0.1\n1,abc,-1e-6,0.1\n2,1e-6,1e-6,0\n"),
                 {"line 3", "x_m", "'abc'", "not a number"});
  expect_refused(write("partial.csv", header + "0,-1e-6,-1e-6,0.1\n1,1e-6x,-1e-6,0.1\n2,1e-6,1e-6,0\n"),
                 {"line 3", "'1e-6x'"});
}
TEST(ShapeFile, RefusesNanAndInf) {
  expect_refused(write("nan.csv", header + "0,-1e-6,-1e-6,0.1\n1,1e-6,nan,0.1\n2,1e-6,1e-6,0\n"),
                 {"line 3", "y_m", "'nan'", "NaN"});
  expect_refused(write("inf.csv", header + "0,-1e-6,-1e-6,inf\n1,1e-6,-1e-6,0.1\n2,1e-6,1e-6,0\n"),
                 {"line 2", "theta0_rad", "'inf'"});
}
TEST(ShapeFile, RefusesWrongColumnCount) {
  expect_refused(write("columns.csv", header + "0,-1e-6,-1e-6\n"), {"line 2", "3 columns"});
}
TEST(ShapeFile, RefusesFewerThanThreePoints) {
  expect_refused(write("two.csv", header + "0,-1e-6,-1e-6,0.1\n1,1e-6,-1e-6,0.1\n"), {"2 points", "at least 3"});
  expect_refused(write("none.csv", header), {"0 points"});
}
TEST(ShapeFile, RefusesNonConsecutiveIndex) {
  expect_refused(write("index.csv", header + "0,-1e-6,-1e-6,0.1\n2,1e-6,-1e-6,0.1\n3,1e-6,1e-6,0\n"),
                 {"line 3", "i = 2", "expected 1"});
  expect_refused(write("index1.csv", header + "1,-1e-6,-1e-6,0.1\n2,1e-6,-1e-6,0.1\n3,1e-6,1e-6,0\n"),
                 {"line 2", "i = 1", "expected 0"});
}
TEST(ShapeFile, RefusesSelfIntersection) {
  expect_refused(write("bowtie.csv", header + "0,0,0,0\n1,1e-6,1e-6,0\n2,1e-6,0,0\n3,0,1e-6,0\n"),
                 {"intersects itself"});
}
TEST(ShapeFile, RefusesClockwiseOrder) {
  expect_refused(write("cw.csv", header + "0,-1e-6,-1e-6,0\n1,-1e-6,1e-6,0\n2,1e-6,1e-6,0\n3,1e-6,-1e-6,0\n"),
                 {"clockwise"});
}
TEST(ShapeFile, RefusesMicrometresInMetreColumns) {
  expect_refused(write("um.csv", header + "0,-3,-1,0.1\n1,3,-1,0.1\n2,3,1,0.1\n3,-3,1,0.1\n"),
                 {"line 2", "1e-3 m", "metres"});
}
TEST(ShapeFile, RefusesDegreesInRadianColumn) {
  expect_refused(write("deg.csv", header + "0,-1e-6,-1e-6,90\n1,1e-6,-1e-6,90\n2,1e-6,1e-6,90\n"),
                 {"line 2", "theta0_rad", "radians"});
}
TEST(ShapeFile, RefusesDuplicatePoints) {
  expect_refused(write("dup.csv", header + "0,-1e-6,-1e-6,0\n1,1e-6,-1e-6,0\n2,1e-6,-1e-6,0\n3,1e-6,1e-6,0\n"),
                 {"i = 1", "i = 2", "coincide"});
}
TEST(ShapeFile, RefusesEmptyLineInsideData) {
  expect_refused(write("gap.csv", header + "0,-1e-6,-1e-6,0\n\n1,1e-6,-1e-6,0\n2,1e-6,1e-6,0\n"),
                 {"line 3", "empty line"});
}
TEST(ShapeFile, WriterRefusesAnInvalidShape) {
  ShapeFile s = square_shape();
  s.r_m = s.r_m.rowwise().reverse().eval();
  EXPECT_THROW(rbc::membrane::write_shape_file(test_dir() / "never.csv", s), rbc::InputError);
  EXPECT_FALSE(fs::exists(test_dir() / "never.csv"));
}
