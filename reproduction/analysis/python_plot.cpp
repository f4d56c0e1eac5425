#include "reproduction/analysis/python_plot.hpp"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <sys/wait.h>

namespace rbc::analysis {

namespace {
// Single-quoted for /bin/sh, so paths with spaces or quotes reach the script unchanged.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q.append("'\\''");
    else q.push_back(c);
  }
  q.push_back('\'');
  return q;
}
} // namespace

std::string plotting_python() {
  if (const char* env = std::getenv("RBC_ANALYSIS_PYTHON"); env != nullptr && *env != '\0') return env;
  return RBC_ANALYSIS_PYTHON;
}

PlotOutcome run_plot_script(const std::string& script, const std::vector<std::string>& arguments) {
  PlotOutcome outcome;
  const std::filesystem::path script_path = std::filesystem::path(RBC_ANALYSIS_PLOT_DIR) / script;
  const std::string python = plotting_python();
  if (python.empty() || python.find("NOTFOUND") != std::string::npos) {
    outcome.output = "no Python found (set RBC_ANALYSIS_PYTHON to a python3 with matplotlib)";
    return outcome;
  }
  std::string command = shell_quote(python);
  command.append(" ").append(shell_quote(script_path.string()));
  for (const auto& a : arguments) command.append(" ").append(shell_quote(a));
  command.append(" 2>&1");
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) {
    outcome.output = "could not start " + python;
    return outcome;
  }
  std::array<char, 512> buffer{};
  while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe) != nullptr) outcome.output += buffer.data();
  const int status = ::pclose(pipe);
  outcome.ok = status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!outcome.ok) {
    std::string prefix = python;
    prefix.append(" ").append(script).append(" failed");
    if (status != -1 && WIFEXITED(status)) prefix.append(" (exit ").append(std::to_string(WEXITSTATUS(status))).append(")");
    outcome.output = prefix.append(": ").append(outcome.output);
  }
  return outcome;
}

} // namespace rbc::analysis
