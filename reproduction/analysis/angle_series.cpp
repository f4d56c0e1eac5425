#include "reproduction/analysis/angle_series.hpp"

#include "solver/common/error.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <string>
#include <string_view>

namespace rbc::analysis {

namespace {

constexpr std::array<std::string_view, 4> required_columns = {"t_s", "gamma_t", "phi_LA_rad",
                                                              "phi_Mem_rad"};
// Angles are written with finite precision: allow this much outside (−π/2, π/2].
constexpr double angle_slack_rad = 1e-9;

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos
                                                                        : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

} // namespace

AngleSeries read_angle_series(const std::filesystem::path& csv_file) {
  std::ifstream in(csv_file);
  require(static_cast<bool>(in), "cannot open angle series '", csv_file.string(), "'");
  const std::string where = csv_file.string();

  std::string line;
  require(static_cast<bool>(std::getline(in, line)), where, ": file is empty (no header line)");
  const auto header = split_fields(line);
  for (std::size_t c = 0; c < required_columns.size(); ++c) {
    require(c < header.size() && trim(header[c]) == required_columns[c], where, ":1:", c + 1,
            ": header column ", c + 1, " must be '", required_columns[c], "' (header starts with ",
            "t_s,gamma_t,phi_LA_rad,phi_Mem_rad), found '",
            c < header.size() ? std::string(trim(header[c])) : std::string("<missing>"), "'");
  }

  std::size_t deformation_column = header.size(); // none
  for (std::size_t c = required_columns.size(); c < header.size(); ++c)
    if (trim(header[c]) == "taylor_deformation") deformation_column = c;

  AngleSeries series;
  std::array<std::vector<double>*, 4> targets = {&series.t_s, &series.gamma_t, &series.phi_LA_rad,
                                                 &series.phi_Mem_rad};
  std::size_t line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (trim(line).empty()) {
      // Only a trailing empty line is tolerated: anything after it is an error.
      std::string rest;
      while (std::getline(in, rest)) {
        ++line_number;
        require(trim(rest).empty(), where, ":", line_number, ": data after an empty line");
      }
      break;
    }
    const auto fields = split_fields(line);
    require(fields.size() == header.size(), where, ":", line_number, ": expected ", header.size(),
            " fields as in the header, found ", fields.size());
    for (std::size_t c = 0; c < required_columns.size(); ++c) {
      const std::string_view text = trim(fields[c]);
      double value = 0.0;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
      require(ec == std::errc() && end == text.data() + text.size() && !text.empty() &&
                  std::isfinite(value),
              where, ":", line_number, ":", c + 1, ": column '", required_columns[c],
              "' is not a finite number: '", std::string(text), "'");
      targets[c]->push_back(value);
    }
    if (deformation_column < header.size()) {
      const std::string_view text = trim(fields[deformation_column]);
      double d = -1.0;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), d);
      require(ec == std::errc() && end == text.data() + text.size() && !text.empty() && d >= 0.0 && d < 1.0,
              where, ":", line_number, ":", deformation_column + 1,
              ": column 'taylor_deformation' is not a number in [0, 1): '", std::string(text), "'");
      series.taylor_deformation.push_back(d);
    }
    const std::size_t n = series.size();
    for (std::size_t c = 2; c < 4; ++c) {
      const double phi = targets[c]->back();
      require(phi > -std::numbers::pi / 2 - angle_slack_rad && phi <= std::numbers::pi / 2 + angle_slack_rad,
              where, ":", line_number, ":", c + 1, ": ", required_columns[c], " = ", phi,
              " is outside (-pi/2, pi/2] (Fig. 1(d) convention)");
    }
    if (n > 1) {
      require(series.gamma_t[n - 1] > series.gamma_t[n - 2], where, ":", line_number,
              ":2: gamma_t must increase strictly (", series.gamma_t[n - 2], " then ",
              series.gamma_t[n - 1], ")");
      require(series.t_s[n - 1] > series.t_s[n - 2], where, ":", line_number,
              ":1: t_s must increase strictly (", series.t_s[n - 2], " then ", series.t_s[n - 1], ")");
    }
  }
  return series;
}

} // namespace rbc::analysis
