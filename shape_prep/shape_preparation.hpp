#pragma once
// Stage 1 of mps-rbc: the initial biconcave RBC of Tsubota & Wada (2010), Appendix A. A swollen
// circular cell is shrunk to 70 % of its area by relaxing W + Γ_A with the damped dynamics of
// Eq. (A1); GSL BFGS2 from the same start cross-checks the minimum; the result is placed in
// the solver's frame and written as shape.csv / shape.vtp / shape.json.
#include "shape_prep/shape_outputs.hpp"

#include <filesystem>

namespace rbc::shape_prep {

struct PreparedShape {
  membrane::ShapeFile shape; ///< aligned, counter-clockwise, θ0 = own turning angles
  ShapeReport report;
};

class ShapePreparation {
public:
  explicit ShapePreparation(const ShapeParameters& parameters);
  /// Relaxes, cross-checks and measures; no files.
  PreparedShape compute() const;
  /// compute() and then write the three result files into `out_dir` (prepared beforehand).
  PreparedShape run(const std::filesystem::path& out_dir) const;

private:
  ShapeParameters parameters_;
};

} // namespace rbc::shape_prep
