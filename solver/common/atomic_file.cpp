#include "solver/common/atomic_file.hpp"

#include "solver/common/error.hpp"

#include <fstream>
#include <unistd.h>

namespace rbc {

void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write) {
  namespace fs = std::filesystem;
  // The pid keeps concurrent writers (a sweep sharing a folder) from sharing a temporary name.
  std::string tmp_name = target.filename().string();
  tmp_name.insert(0, 1, '.');
  tmp_name.append(".tmp").append(std::to_string(::getpid()));
  const fs::path tmp = target.parent_path() / tmp_name;
  try {
    write(tmp);
    fs::rename(tmp, target);
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw;
  }
}

void write_text_atomically(const std::filesystem::path& target, const std::string& text) {
  write_atomically(target, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    require(static_cast<bool>(out), "cannot open '", tmp.string(), "' for writing");
    out << text;
    out.close();
    require(static_cast<bool>(out), "failed writing '", tmp.string(), "'");
  });
}

} // namespace rbc
