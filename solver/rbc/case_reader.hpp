#pragma once
// Reading a case: the TOML case file, then `--set key=value` overrides, each value checked
// against the key table (type, range, finiteness, choices), then the mutually exclusive pairs
// (ca_b | k_b_N, wall_speed_m_s | reynolds) resolved. Every failure is an rbc::InputError that
// names the key, the value and where it came from.
#include "solver/rbc/case_parameters.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace rbc::coupled {

/// Reads `case_file` (if given) and applies `overrides` ("key=value", TOML value syntax; text
/// values may be given without quotes). Unknown keys are refused with the nearest valid key.
CaseParameters read_case(const std::optional<std::filesystem::path>& case_file,
                         const std::vector<std::string>& overrides);

/// Same, from TOML text (for tests); `source` names it in messages.
CaseParameters read_case_text(const std::string& toml_text, const std::string& source,
                              const std::vector<std::string>& overrides = {});

/// The effective case as a TOML file that read_case accepts and that reproduces `p`, with the
/// unit and description of each key, and the derived quantities as comments.
std::string effective_case_text(const CaseParameters& p);

/// Hash (FNV-1a, 64 bit) of every key that affects the computed state, so that a restart
/// from a checkpoint of another case is refused. Run-control keys (end time, output
/// intervals) are left out so a run can be extended.
std::uint64_t case_hash(const CaseParameters& p);

} // namespace rbc::coupled
