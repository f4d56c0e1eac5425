#include "solver/common/output_directory.hpp"

#include "solver/common/error.hpp"

#include <fstream>
#include <unistd.h>

namespace rbc {

void prepare_output_directory(const std::filesystem::path& dir,
                              const std::vector<std::string>& result_files, bool force,
                              const std::string& option_name) {
  namespace fs = std::filesystem;
  require(!dir.empty(), option_name, ": the output directory must not be empty");
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    require(fs::is_directory(dir, ec), option_name, ": '", dir.string(), "' exists and is not a directory");
  } else {
    fs::create_directories(dir, ec);
    require(!ec, option_name, ": cannot create directory '", dir.string(), "': ", ec.message());
  }
  // A probe file tells writability reliably (access() is wrong for root on read-only mounts).
  const fs::path probe = dir / (".write-probe-" + std::to_string(::getpid()));
  {
    std::ofstream out(probe);
    require(static_cast<bool>(out), option_name, ": directory '", dir.string(), "' is not writable");
  }
  fs::remove(probe, ec);
  if (force) return;
  for (const auto& name : result_files) {
    require(!fs::exists(dir / name, ec), option_name, ": '", (dir / name).string(),
            "' already holds results; pass --force to overwrite them");
  }
}

} // namespace rbc
