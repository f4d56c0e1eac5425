// libFuzzer target: the shape.csv reader (solver/membrane/shape_file.cpp) on arbitrary bytes.
// The bytes are written to a file and read with read_shape_file(), as rbc-run and rbc-analyze
// read a shape. Every outcome except an InputError is a bug: a crash, a sanitizer report,
// another exception type, or an accepted shape that is not a valid membrane (fewer than 3 points,
// non-finite, clockwise) or does not survive a write/read round trip bit for bit.
#include "solver/common/error.hpp"
#include "solver/membrane/polygon.hpp"
#include "solver/membrane/shape_file.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

const std::filesystem::path& scratch_file() {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("rbc-fuzz-shape-" + std::to_string(::getpid()) + ".csv");
  return path;
}

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "accepted shape violates the contract: %s\n", what);
  std::abort();
}

void check_accepted(const rbc::membrane::ShapeFile& s) {
  if (s.r_m.cols() < 3) fail("fewer than 3 points");
  if (s.theta0_rad.size() != s.r_m.cols()) fail("theta0 count differs from point count");
  if (!s.r_m.allFinite() || !s.theta0_rad.allFinite()) fail("non-finite value");
  if (!(rbc::membrane::signed_area(s.r_m) > 0.0)) fail("not counter-clockwise");
  const auto back = rbc::membrane::parse_shape_csv(rbc::membrane::format_shape_csv(s), "round trip");
  if (back.r_m != s.r_m || back.theta0_rad != s.theta0_rad) fail("write/read round trip changed values");
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(scratch_file(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    check_accepted(rbc::membrane::read_shape_file(scratch_file()));
  } catch (const rbc::InputError&) {
    // refused with a message: the expected outcome for bad input
  }
  return 0;
}
