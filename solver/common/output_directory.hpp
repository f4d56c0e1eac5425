#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace rbc {

/// Makes sure `dir` exists and is writable before any result is computed, and refuses to run
/// over earlier results (any of `result_files` present) unless `force` is set. Throws
/// InputError naming the directory or the file that blocks the run.
void prepare_output_directory(const std::filesystem::path& dir,
                              const std::vector<std::string>& result_files, bool force,
                              const std::string& option_name = "--out");

} // namespace rbc
