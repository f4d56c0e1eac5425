#include "solver/membrane/shape_file.hpp"

#include "solver/common/atomic_file.hpp"
#include "solver/common/error.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string_view>
#include <vector>

namespace rbc::membrane {

namespace {

// Coordinates beyond 1 mm cannot be a cell; they are almost surely micrometres written into
// a metre column.
constexpr double max_coordinate_m = 1e-3;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line, char sep) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t pos = line.find(sep, start);
    parts.push_back(trim(line.substr(start, pos == std::string_view::npos ? std::string_view::npos : pos - start)));
    if (pos == std::string_view::npos) break;
    start = pos + 1;
  }
  return parts;
}

double parse_double(std::string_view field, const std::string& where, const char* column) {
  double v = 0.0;
  const char* begin = field.data();
  const char* end = field.data() + field.size();
  if (!field.empty() && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  require(ec == std::errc() && ptr == end && !field.empty(), where, ": column ", column, " value '",
          std::string(field), "' is not a number");
  require(std::isfinite(v), where, ": column ", column, " value '", std::string(field),
          "' is not finite (NaN or Inf)");
  return v;
}

long parse_index(std::string_view field, const std::string& where) {
  long v = 0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  require(ec == std::errc() && ptr == field.data() + field.size() && !field.empty(), where,
          ": column i value '", std::string(field), "' is not an integer");
  return v;
}

} // namespace

ShapeFile parse_shape_csv(const std::string& text, const std::string& name) {
  const std::string file = "shape file '" + name + "'";
  require(trim(text).find_first_not_of("\n\r \t") != std::string_view::npos, file, " is empty");
  for (std::size_t k = 0; k < text.size(); ++k) {
    const auto c = static_cast<unsigned char>(text[k]);
    require(!(c < 0x20 && c != '\n' && c != '\r' && c != '\t') && c != 0x7f, file,
            " is not a text CSV file (binary byte 0x", [c] {
              std::ostringstream os;
              os << std::hex << static_cast<int>(c);
              return os.str();
            }(), " at offset ", k, ")");
  }

  std::vector<std::string_view> lines = split(text, '\n');
  while (!lines.empty() && lines.back().empty()) lines.pop_back(); // trailing newlines
  // A non-blank character was required above, so a non-empty line remains (require() throws,
  // which cppcheck does not see).
  // cppcheck-suppress containerOutOfBounds
  require(lines.front() == shape_csv_header, file, " line 1: header is '", std::string(lines.front()),
          "', expected '", shape_csv_header, "'");

  std::vector<double> x, y, theta0;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const std::string where = file + " line " + std::to_string(k + 1);
    require(!lines[k].empty(), where, ": empty line inside the data");
    const auto fields = split(lines[k], ',');
    require(fields.size() == 4, where, ": ", fields.size(), " columns, expected 4 (", shape_csv_header, ")");
    const long i = parse_index(fields[0], where);
    require(i == static_cast<long>(k - 1), where, ": index i = ", i, ", expected ", k - 1,
            " (indices must run 0, 1, 2, ... in order)");
    x.push_back(parse_double(fields[1], where, "x_m"));
    y.push_back(parse_double(fields[2], where, "y_m"));
    theta0.push_back(parse_double(fields[3], where, "theta0_rad"));
    require(std::abs(x.back()) <= max_coordinate_m && std::abs(y.back()) <= max_coordinate_m, where,
            ": coordinate (", x.back(), ", ", y.back(), ") exceeds 1e-3 m in magnitude; x_m and y_m must be ",
            "in metres (micrometre values in a metre column?)");
    require(std::abs(theta0.back()) < M_PI, where, ": theta0_rad value ", theta0.back(),
            " is outside (-pi, pi) (angles must be in radians)");
  }

  ShapeFile shape;
  const auto n = static_cast<Eigen::Index>(x.size());
  shape.r_m.resize(2, n);
  shape.theta0_rad.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    shape.r_m(0, i) = x[static_cast<std::size_t>(i)];
    shape.r_m(1, i) = y[static_cast<std::size_t>(i)];
    shape.theta0_rad(i) = theta0[static_cast<std::size_t>(i)];
  }
  validate_shape(shape, name);
  return shape;
}

void validate_shape(const ShapeFile& shape, const std::string& name) {
  const std::string file = "shape file '" + name + "'";
  const Points& r = shape.r_m;
  const Eigen::Index n = r.cols();
  require(n >= 3, file, ": ", n, " points, a closed membrane needs at least 3");
  require(shape.theta0_rad.size() == n, file, ": ", shape.theta0_rad.size(), " theta0 values for ", n, " points");
  const double size = (r.rowwise().maxCoeff() - r.rowwise().minCoeff()).norm();
  require(size > 0.0, file, ": all points coincide");
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j)
      require((r.col(i) - r.col(j)).norm() > 1e-9 * size, file, ": points i = ", i, " and i = ", j,
              " coincide at (", r(0, i), ", ", r(1, i), ") m");
  require(is_simple(r), file, ": the membrane polygon intersects itself");
  const double area = signed_area(r);
  require(area > 0.0, file, ": the points run clockwise (signed area ", area,
          " m^2); the membrane must be listed counter-clockwise");
}

std::string format_shape_csv(const ShapeFile& shape) {
  std::string out = shape_csv_header;
  out += '\n';
  char buf[64];
  const auto append = [&](double v) {
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, res.ptr);
  };
  for (Eigen::Index i = 0; i < shape.r_m.cols(); ++i) {
    out += std::to_string(i);
    out += ',';
    append(shape.r_m(0, i));
    out += ',';
    append(shape.r_m(1, i));
    out += ',';
    append(shape.theta0_rad(i));
    out += '\n';
  }
  return out;
}

ShapeFile read_shape_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  require(std::filesystem::exists(path, ec), "shape file '", name, "' does not exist");
  require(std::filesystem::is_regular_file(path, ec), "shape file '", name, "' is not a regular file");
  std::ifstream in(path, std::ios::binary);
  require(static_cast<bool>(in), "shape file '", name, "' cannot be opened for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_shape_csv(ss.str(), name);
}

void write_shape_file(const std::filesystem::path& path, const ShapeFile& shape) {
  validate_shape(shape, path.string());
  write_text_atomically(path, format_shape_csv(shape));
}

} // namespace rbc::membrane
