#include "shape_prep/shape_parameters.hpp"

#include "solver/common/error.hpp"

#include <cmath>

namespace rbc::shape_prep {

void ShapeParameters::validate() const {
  require(std::isfinite(diameter_m) && diameter_m > 0.0 && diameter_m <= 1e-3, "--diameter-m: value ", diameter_m,
          " must be a positive length in metres (at most 1e-3 m)");
  require(n_particles >= 3, "--n: value ", n_particles, " must be at least 3 particles");
  require(std::isfinite(area_fraction) && area_fraction > 0.0 && area_fraction < 1.0, "--area-fraction: value ",
          area_fraction, " must lie in (0, 1)");
  require(std::isfinite(kl_over_kb) && kl_over_kb > 0.0, "--kl-kb: value ", kl_over_kb, " must be positive");
  require(std::isfinite(ka_over_kb) && ka_over_kb > 0.0, "--ka-kb: value ", ka_over_kb, " must be positive");
  require(std::isfinite(tolerance) && tolerance > 0.0 && tolerance < 1.0, "--tolerance: value ", tolerance,
          " must lie in (0, 1)");
  require(max_steps > 0, "--max-steps: value ", max_steps, " must be positive");
  require(std::isfinite(perturbation) && perturbation >= 0.0 && perturbation < 0.1, "--perturbation: value ",
          perturbation, " must lie in [0, 0.1)");
  require(std::isfinite(k_B_N) && k_B_N > 0.0, "k_B: value ", k_B_N, " must be positive");
}

} // namespace rbc::shape_prep
