#pragma once
// Reading the paper's quantitative statements from data_ref/*.json (schema: data_ref/README.md).
#include <nlohmann/json.hpp>

#include <fstream>
#include <stdexcept>
#include <string>

namespace rbc::verification {

inline nlohmann::json load_reference(const std::string& file) {
  const std::string path = std::string(RBC_DATA_REF_DIR) + "/" + file;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open reference data '" + path + "'");
  return nlohmann::json::parse(in);
}

inline const nlohmann::json& reference_entry(const nlohmann::json& ref, const std::string& id) {
  for (const auto& e : ref.at("entries"))
    if (e.at("id") == id) return e;
  throw std::runtime_error("no entry '" + id + "' in the reference data");
}

/// The allowed deviation of an entry: its "abs" tolerance, or "rel" times its value.
inline double allowed_deviation(const nlohmann::json& entry) {
  const auto& t = entry.at("tolerance");
  if (t.contains("abs")) return t.at("abs").get<double>();
  return t.at("rel").get<double>() * std::abs(entry.at("value").get<double>());
}

} // namespace rbc::verification
