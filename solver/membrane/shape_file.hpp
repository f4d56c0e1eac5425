#pragma once
// shape.csv — the membrane shape handed from rbc-shape (Appendix A) to the solver and the
// analysis: header `i,x_m,y_m,theta0_rad`, one row per membrane particle in counter-clockwise
// order, SI units. θ0 is the natural (reference) turning angle of each bending spring, Eq. (5).
#include "solver/membrane/polygon.hpp"

#include <filesystem>
#include <string>

namespace rbc::membrane {

struct ShapeFile {
  Points r_m;                  ///< particle positions [m], one column per particle
  Eigen::VectorXd theta0_rad;  ///< reference turning angle θ0_i [rad] per particle
};

inline constexpr const char* shape_csv_header = "i,x_m,y_m,theta0_rad";

/// Reads and validates a shape file. Throws rbc::InputError naming the file (and line and value
/// where there is one) if the file is missing, empty, binary, has the wrong header, a
/// non-numeric/NaN/Inf value, fewer than 3 points, non-consecutive indices, duplicate points,
/// coordinates that are not in metres (|x| or |y| > 1e-3 m), or is self-intersecting or clockwise.
ShapeFile read_shape_file(const std::filesystem::path& path);

/// Parses the text of a shape file; `name` is used in the error messages.
ShapeFile parse_shape_csv(const std::string& text, const std::string& name);

/// The CSV text of a shape (shortest round-trip decimal form, so reading it back is exact).
std::string format_shape_csv(const ShapeFile& shape);

/// Writes the shape atomically (a crash never leaves a half-written shape.csv).
void write_shape_file(const std::filesystem::path& path, const ShapeFile& shape);

/// The checks `read_shape_file` applies to the geometry, for shapes built in memory.
void validate_shape(const ShapeFile& shape, const std::string& name);

} // namespace rbc::membrane
