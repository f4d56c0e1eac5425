#include "solver/rbc/case_reader.hpp"

#include "solver/common/error.hpp"

#include <toml++/toml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <string_view>

namespace rbc::coupled {
namespace {

/// Shortest decimal text that reads back to v (what the user typed, not 17 digits).
std::string shortest(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string describe(const toml::node& node) {
  std::ostringstream os;
  if (node.is_string()) os << "string \"" << node.as_string()->get() << '"';
  else if (node.is_integer()) os << "integer " << node.as_integer()->get();
  else if (node.is_floating_point()) os << "number " << shortest(node.as_floating_point()->get());
  else if (node.is_boolean()) os << "boolean " << (node.as_boolean()->get() ? "true" : "false");
  else if (node.is_table()) os << "a table";
  else if (node.is_array()) os << "an array";
  else os << "a date/time";
  return os.str();
}

std::string range_text(const KeyInfo& k) {
  std::ostringstream os;
  os << std::setprecision(6) << (k.min_open ? "(" : "[") << k.min << ", " << k.max << "]";
  return os.str();
}

/// Case files are ASCII outside comments (every key and valid value is). toml++ 3.3 reaches
/// __builtin_unreachable (undefined behaviour) on some non-ASCII characters where it expects
/// whitespace or a key (marzer/tomlplusplus#190, #295; found by verification/fuzz), so such
/// bytes are refused before the text reaches it. Comments are safe and may hold any UTF-8.
void require_ascii_outside_comments(std::string_view text, const std::string& source) {
  // A '#' inside a multi-line string is no comment: with those, every byte must be ASCII.
  const bool multiline_strings = text.find("\"\"\"") != std::string_view::npos ||
                                 text.find("'''") != std::string_view::npos;
  std::size_t line = 1, column = 0;
  char quote = 0; // inside "..." or '...' on this line
  bool comment = false, escaped = false;
  for (const char ch : text) {
    ++column;
    if (ch == '\n') {
      ++line, column = 0, quote = 0, comment = false, escaped = false;
      continue;
    }
    if (comment && !multiline_strings) continue;
    require(static_cast<unsigned char>(ch) < 0x80, source, ": non-ASCII byte at line ", line, ", column ", column,
            " (case keys and values are ASCII; non-ASCII text is allowed only in # comments)");
    if (quote) {
      if (escaped) escaped = false;
      else if (quote == '"' && ch == '\\') escaped = true;
      else if (ch == quote) quote = 0;
    } else if (ch == '"' || ch == '\'') {
      quote = ch;
    } else if (ch == '#') {
      comment = true;
    }
  }
}

/// Assigns one TOML value to the key's member after checking type, finiteness and range.
void assign(const KeyInfo& k, const toml::node& node, const std::string& where, CaseParameters& p) {
  const std::string who = "case key '" + k.name + "' (" + where + ")";
  switch (k.kind) {
  case KeyKind::real: {
    require(node.is_floating_point() || node.is_integer(), who, ": expected a number [", k.unit, "], got ",
            describe(node));
    const double v = node.is_integer() ? static_cast<double>(node.as_integer()->get())
                                       : node.as_floating_point()->get();
    require(std::isfinite(v), who, ": value ", shortest(v), " is not finite");
    const bool above_min = k.min_open ? v > k.min : v >= k.min;
    require(above_min && v <= k.max, who, ": value ", shortest(v), " is out of range ", range_text(k), " [", k.unit,
            "]");
    p.*std::get<double CaseParameters::*>(k.member) = v;
    break;
  }
  case KeyKind::integer: {
    require(node.is_integer(), who, ": expected an integer, got ", describe(node));
    const auto v = node.as_integer()->get();
    require(static_cast<double>(v) >= k.min && static_cast<double>(v) <= k.max, who, ": value ", v,
            " is out of range ", range_text(k));
    p.*std::get<long CaseParameters::*>(k.member) = static_cast<long>(v);
    break;
  }
  case KeyKind::text: {
    require(node.is_string(), who, ": expected a string, got ", describe(node));
    const std::string v = node.as_string()->get();
    bool ok = false;
    std::string list;
    for (const auto& c : k.choices) {
      ok = ok || c == v;
      list.append(" \"").append(c).append("\"");
    }
    require(ok, who, ": value \"", v, "\" is not one of", list);
    p.*std::get<std::string CaseParameters::*>(k.member) = v;
    break;
  }
  case KeyKind::boolean:
    require(node.is_boolean(), who, ": expected true or false, got ", describe(node));
    p.*std::get<bool CaseParameters::*>(k.member) = node.as_boolean()->get();
    break;
  }
}

const KeyInfo& known_key(const std::string& name, const std::string& where) {
  const KeyInfo* k = find_key(name);
  require(k != nullptr, "unknown case key '", name, "' (", where, "); did you mean '", nearest_key(name),
          "'? (rbc-run --help-keys lists all keys)");
  return *k;
}

void apply_table(const toml::table& table, const std::string& where, CaseParameters& p,
                 std::set<std::string>& given) {
  for (const auto& [key, node] : table) {
    const std::string name(key.str());
    const KeyInfo& k = known_key(name, where);
    assign(k, node, where, p);
    given.insert(name);
  }
}

void apply_override(const std::string& text, CaseParameters& p, std::set<std::string>& given) {
  const auto eq = text.find('=');
  require(eq != std::string::npos && eq > 0, "--set '", text, "': expected key=value");
  std::string name = text.substr(0, eq);
  while (!name.empty() && name.back() == ' ') name.pop_back();
  const std::string value = text.substr(eq + 1);
  const std::string where = "--set " + text;
  const KeyInfo& k = known_key(name, where);
  require_ascii_outside_comments(value, "case key '" + k.name + "' (" + where + ")");
  toml::table parsed;
  bool parsed_ok = false;
  try {
    std::string snippet = "v = ";
    snippet.append(value);
    parsed = toml::parse(snippet);
    parsed_ok = parsed.size() == 1 && parsed.contains("v");
  } catch (const toml::parse_error&) {
    parsed_ok = false;
  }
  if (!parsed_ok) {
    // Bare words are text values: --set natural_state=uniform.
    require(k.kind == KeyKind::text, "case key '", k.name, "' (", where, "): value '", value,
            "' is not a valid ", k.kind == KeyKind::boolean ? "boolean (true|false)" : "number");
    parsed = toml::table{{"v", value}};
  }
  assign(k, *parsed.get("v"), where, p);
  given.insert(k.name);
}

/// A key set away from its default where the chosen model never reads it would be a silent
/// no-op (a sweep over alpha at natural_state = "uniform" would run one case many times). The
/// default value itself is accepted: the effective case file echoes every key and is read back.
void refuse_keys_without_effect(const CaseParameters& p) {
  const CaseParameters defaults;
  require(p.natural_state != "uniform" || p.alpha == defaults.alpha, "case key 'alpha' = ", shortest(p.alpha),
          " has no effect with natural_state = \"uniform\" (alpha scales the shape file's reference angles, "
          "Eq. (5)): remove it, or use natural_state = \"shape\"");
  require(p.natural_state != "shape" || p.theta0_uniform_rad == defaults.theta0_uniform_rad,
          "case key 'theta0_uniform_rad' = ", shortest(p.theta0_uniform_rad),
          " has no effect with natural_state = \"shape\" (the reference angles come from the shape file): "
          "remove it, or use natural_state = \"uniform\"");
  require(p.coupled_preconditioner != "ldlt" || p.schur_beta == defaults.schur_beta, "case key 'schur_beta' = ",
          shortest(p.schur_beta), " has no effect with coupled_preconditioner = \"ldlt\" (it scales the Schur "
          "approximation of \"block_triangular\"): remove it, or use coupled_preconditioner = \"block_triangular\"");
  require(p.coupled_preconditioner != "ldlt" || p.background_refactor_every_steps == 0,
          "case key 'background_refactor_every_steps' = ", p.background_refactor_every_steps, " has no effect with "
          "coupled_preconditioner = \"ldlt\" (it factorises the \"block_triangular\" preconditioner): remove it, or "
          "use coupled_preconditioner = \"block_triangular\"");
  require(p.background_refactor_every_steps == 0 || p.refactor_every_steps == defaults.refactor_every_steps,
          "case key 'refactor_every_steps' = ", p.refactor_every_steps, " has no effect with "
          "background_refactor_every_steps = ", p.background_refactor_every_steps, " (the factors are then renewed "
          "every background_refactor_every_steps steps): remove one of them");
  require(p.packing_iterations > 0 || p.packing_shifting_beta == defaults.packing_shifting_beta,
          "case key 'packing_shifting_beta' = ", shortest(p.packing_shifting_beta),
          " has no effect with packing_iterations = 0: remove one of them");
  if (p.shifting_reference_dt_s > 0.0) {
    // The step never exceeds dt_max_s, so this bounds the scaled per-step values of every step.
    const ShiftingStrength largest = shifting_strength(p, p.dt_max_s);
    require(largest.beta <= 1.0 && largest.cap_m <= 0.5 * p.d0_m, "case keys 'shifting_beta' = ",
            shortest(p.shifting_beta), " and 'shifting_cap_over_d0' = ", shortest(p.shifting_cap_over_d0),
            " at 'shifting_reference_dt_s' = ", shortest(p.shifting_reference_dt_s), " become ",
            shortest(largest.beta), " and ", shortest(largest.cap_m / p.d0_m), " at the largest step 'dt_max_s' = ",
            shortest(p.dt_max_s), ", beyond their ranges [0, 1] and [0, 0.5]: lower dt_max_s or raise the reference step");
  }
}

/// Cross-key rules: exclusive pairs, and sizes that make a channel at all.
void resolve(CaseParameters& p, const std::set<std::string>& given) {
  require(!(given.count("ca_b") && given.count("k_b_N")),
          "case keys 'ca_b' and 'k_b_N' are mutually exclusive: give one of them");
  require(!(given.count("reynolds") && given.count("wall_speed_m_s")),
          "case keys 'reynolds' and 'wall_speed_m_s' are mutually exclusive: give one of them");
  if (given.count("reynolds")) {
    p.wall_speed_m_s = p.reynolds * p.mu_out_Pa_s / (p.density_kg_m3 * p.channel_height_m);
    p.reynolds = 0.0;
  }
  require(p.wall_speed_m_s > 0.0 || p.k_b_N > 0.0,
          "case key 'wall_speed_m_s' = 0 (walls at rest) needs 'k_b_N': Ca_B is undefined without shear");
  require(p.channel_height_m >= 8.0 * p.d0_m, "case keys 'channel_height_m' = ", p.channel_height_m,
          " and 'd0_m' = ", p.d0_m, ": the channel must be at least 8 particle spacings high");
  require(p.channel_length_m >= 8.0 * p.d0_m, "case keys 'channel_length_m' = ", p.channel_length_m,
          " and 'd0_m' = ", p.d0_m, ": the channel must be at least 8 particle spacings long");
  require(static_cast<double>(p.wall_layers) * p.d0_m >= p.re_viscosity_over_d0 * p.d0_m - 1e-12 * p.d0_m,
          "case key 'wall_layers' = ", p.wall_layers, " is thinner than the viscous radius re_viscosity_over_d0 = ",
          p.re_viscosity_over_d0);
  refuse_keys_without_effect(p);
}

CaseParameters read_table(const std::optional<toml::table>& table, const std::string& where,
                          const std::vector<std::string>& overrides) {
  CaseParameters p;
  std::set<std::string> given;
  if (table) apply_table(*table, where, p, given);
  for (const auto& o : overrides) apply_override(o, p, given);
  resolve(p, given);
  return p;
}

/// Round-trip precision: the echoed case and the restart hash must reproduce every double.
std::string value_text(const KeyInfo& k, const CaseParameters& p) { return format_value(k, p, 17); }

} // namespace

CaseParameters read_case_text(const std::string& toml_text, const std::string& source,
                              const std::vector<std::string>& overrides) {
  require_ascii_outside_comments(toml_text, "case file '" + source + "'");
  toml::table table;
  try {
    table = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << "case file '" << source << "': malformed TOML at line " << e.source().begin.line << ", column "
       << e.source().begin.column << ": " << e.description();
    throw InputError(os.str());
  }
  return read_table(table, "case file " + source, overrides);
}

CaseParameters read_case(const std::optional<std::filesystem::path>& case_file,
                         const std::vector<std::string>& overrides) {
  if (!case_file) return read_table(std::nullopt, "", overrides);
  std::error_code ec;
  require(std::filesystem::is_regular_file(*case_file, ec), "case file '", case_file->string(),
          "' does not exist or is not a regular file");
  std::ifstream in(*case_file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  require_ascii_outside_comments(text.str(), "case file '" + case_file->string() + "'");
  toml::table table;
  try {
    table = toml::parse(text.str(), case_file->string());
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << "case file '" << case_file->string() << "': malformed TOML at line " << e.source().begin.line
       << ", column " << e.source().begin.column << ": " << e.description();
    throw InputError(os.str());
  }
  return read_table(table, "case file " + case_file->string(), overrides);
}

std::string effective_case_text(const CaseParameters& p) {
  std::ostringstream os;
  os << std::setprecision(17);
  os << "# Effective case of this run (rbc-run); rbc-run reads it back unchanged.\n"
     << "# Derived: shear_rate = " << shear_rate_1_s(p) << " 1/s, k_B = " << bending_constant_N(p)
     << " N, k_L = " << stretch_constant_N(p) << " N, mu_in = " << mu_in_Pa_s(p)
     << " Pa s, Re = " << p.density_kg_m3 * p.wall_speed_m_s * p.channel_height_m / p.mu_out_Pa_s << "\n\n";
  for (const auto& k : case_keys()) {
    os << "# [" << k.unit << "] " << k.description << "\n";
    const bool derived = (k.name == "k_b_N" && p.k_b_N <= 0.0) || (k.name == "reynolds") ||
                         (k.name == "ca_b" && p.k_b_N > 0.0);
    if (derived) os << "# (derived, not set) ";
    if (k.name == "reynolds")
      os << "reynolds = " << p.density_kg_m3 * p.wall_speed_m_s * p.channel_height_m / p.mu_out_Pa_s << "\n";
    else if (k.name == "k_b_N" && derived)
      os << "k_b_N = " << bending_constant_N(p) << "\n";
    else if (k.name == "ca_b" && derived)
      os << "ca_b = " << capillary_number_from_k_b(p, p.k_b_N) << "\n";
    else
      os << k.name << " = " << value_text(k, p) << "\n";
  }
  return os.str();
}

std::uint64_t case_hash(const CaseParameters& p) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const std::string& s) {
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  };
  for (const auto& k : case_keys())
    if (k.affects_state && (k.unhashed_value.empty() || value_text(k, p) != k.unhashed_value))
      mix(k.name + "=" + value_text(k, p) + ";");
  return h;
}

} // namespace rbc::coupled
