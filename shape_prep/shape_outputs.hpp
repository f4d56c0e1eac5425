#pragma once
// The three result files of rbc-shape, each written atomically:
//   shape.csv  the contract with the solver (solver/membrane/shape_file.hpp)
//   shape.vtp  VTK XML closed polyline for ParaView (θ0 and index per particle, metrics as field data)
//   shape.json parameters, both relaxations' residuals and steps, and the metrics
#include "shape_prep/relaxation_result.hpp"
#include "shape_prep/shape_comparison.hpp"
#include "shape_prep/shape_metrics.hpp"
#include "shape_prep/shape_parameters.hpp"
#include "shape_prep/damped_dynamics.hpp"
#include "solver/membrane/shape_file.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace rbc::shape_prep {

inline const std::vector<std::string> shape_result_files = {"shape.csv", "shape.vtp", "shape.json"};

struct ShapeReport {
  ShapeParameters parameters;
  DampedDynamicsSettings dynamics;
  double l0_m = 0.0;
  double s0_m2 = 0.0;
  RelaxationResult damped;
  RelaxationResult bfgs2;
  ShapeComparison methods;              ///< damped dynamics vs BFGS2 (shape_comparison.hpp)
  ShapeMetrics metrics;
};

void write_shape_vtp(const std::filesystem::path& path, const membrane::ShapeFile& shape, const ShapeReport& report);
void write_shape_json(const std::filesystem::path& path, const ShapeReport& report);

} // namespace rbc::shape_prep
