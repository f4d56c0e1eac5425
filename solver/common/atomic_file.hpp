#pragma once
// Files are written to a temporary name in the same directory and renamed into place, so a
// crash mid-write never leaves a truncated file where a good one stood (POSIX rename is atomic).
#include <filesystem>
#include <functional>
#include <string>

namespace rbc {

/// Calls `write(temporary_path)`, then renames the temporary file onto `target`.
/// If `write` throws, the temporary file is removed and `target` is untouched.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write);

/// Writes `text` to `target` atomically.
void write_text_atomically(const std::filesystem::path& target, const std::string& text);

} // namespace rbc
