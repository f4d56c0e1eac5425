#include "solver/common/atomic_file.hpp"
#include "solver/common/error.hpp"
#include "solver/common/output_directory.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {
fs::path fresh_dir(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("mps-rbc-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
} // namespace

TEST(AtomicFile, FailedWriteLeavesTheOldFileInPlace) {
  const auto dir = fresh_dir("atomic");
  fs::create_directories(dir);
  const auto target = dir / "a.txt";
  rbc::write_text_atomically(target, "good");
  EXPECT_THROW(rbc::write_atomically(target, [](const fs::path& tmp) {
                 std::ofstream(tmp) << "half";
                 throw std::runtime_error("crash mid-write");
               }),
               std::runtime_error);
  EXPECT_EQ(slurp(target), "good");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  fs::remove_all(dir);
}

TEST(OutputDirectory, RefusesExistingResultsUnlessForced) {
  const auto dir = fresh_dir("outdir");
  rbc::prepare_output_directory(dir, {"shape.csv"}, false);
  std::ofstream(dir / "shape.csv") << "x";
  try {
    rbc::prepare_output_directory(dir, {"shape.csv"}, false);
    FAIL() << "expected InputError";
  } catch (const rbc::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(rbc::prepare_output_directory(dir, {"shape.csv"}, true));
  fs::remove_all(dir);
}

TEST(OutputDirectory, NamesTheOptionWhenThePathIsAFile) {
  const auto dir = fresh_dir("notadir");
  std::ofstream(dir) << "x";
  try {
    rbc::prepare_output_directory(dir, {}, false, "--out");
    FAIL() << "expected InputError";
  } catch (const rbc::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--out"), std::string::npos) << e.what();
  }
  fs::remove(dir);
}
