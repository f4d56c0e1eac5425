// libFuzzer target: the rbc-run case-file reader (solver/rbc/case_reader.cpp) on arbitrary bytes.
// The bytes are written to a file and read with read_case(), exactly as rbc-run reads a case file;
// the same bytes are also tried as one `--set key=value` override. Every outcome except an
// InputError is a bug: a crash, a sanitizer report, another exception type, or an accepted case
// whose effective case.toml does not read back to the same case (same case hash).
#include "solver/common/error.hpp"
#include "solver/rbc/case_reader.hpp"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

const std::filesystem::path& scratch_file() {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("rbc-fuzz-case-" + std::to_string(::getpid()) + ".toml");
  return path;
}

void check_round_trip(const rbc::coupled::CaseParameters& p) {
  const std::string text = rbc::coupled::effective_case_text(p);
  const auto back = rbc::coupled::read_case_text(text, "effective case.toml");
  if (rbc::coupled::case_hash(back) != rbc::coupled::case_hash(p)) {
    std::fprintf(stderr, "effective case text does not read back to the same case:\n%s\n", text.c_str());
    std::abort();
  }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  {
    std::ofstream out(scratch_file(), std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  try {
    check_round_trip(rbc::coupled::read_case(scratch_file(), {}));
  } catch (const rbc::InputError&) {
    // refused with a message: the expected outcome for bad input
  }
  if (size < 256 && bytes.find('\n') == std::string::npos) {
    try {
      check_round_trip(rbc::coupled::read_case(std::nullopt, {bytes}));
    } catch (const rbc::InputError&) {
    }
  }
  return 0;
}
