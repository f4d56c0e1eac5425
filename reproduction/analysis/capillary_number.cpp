#include "reproduction/analysis/capillary_number.hpp"

#include "solver/common/error.hpp"

#include <numbers>

namespace rbc::analysis {

// l0 = perimeter / N of the swollen circle of diameter 6 µm with N = 48 springs (Sec. II C, App. A).
CapillaryConstants::CapillaryConstants() : l0_m(std::numbers::pi * 6.0e-6 / 48.0) {}

namespace {
/// The length scale that multiplies μ_out γ̇ to give k_B·Ca_B [m²].
double viscous_scale_m2(CapillaryMapping mapping, const CapillaryConstants& c) {
  switch (mapping) {
  case CapillaryMapping::paper_runs: return c.l_RBC_m * c.l_RBC_m;
  case CapillaryMapping::printed: return c.l_RBC_m * c.l_RBC_m * c.R_RBC_m / c.l0_m; // App. B
  }
  return 0.0;
}
} // namespace

double bending_constant_from_capillary(double ca_b, double shear_rate_1_s, CapillaryMapping mapping,
                                       const CapillaryConstants& c) {
  require(ca_b > 0.0, "Ca_B must be positive, got ", ca_b);
  return c.mu_out_Pa_s * viscous_scale_m2(mapping, c) * shear_rate_1_s / ca_b;
}

double capillary_from_bending_constant(double k_B_N, double shear_rate_1_s, CapillaryMapping mapping,
                                       const CapillaryConstants& c) {
  require(k_B_N > 0.0, "k_B must be positive, got ", k_B_N, " N");
  return c.mu_out_Pa_s * viscous_scale_m2(mapping, c) * shear_rate_1_s / k_B_N;
}

double shear_rate_from_capillary(double ca_b, double k_B_N, CapillaryMapping mapping,
                                 const CapillaryConstants& c) {
  return ca_b * k_B_N / (c.mu_out_Pa_s * viscous_scale_m2(mapping, c));
}

std::string to_string(CapillaryMapping mapping) {
  return mapping == CapillaryMapping::paper_runs ? "paper-runs" : "printed";
}

CapillaryMapping parse_capillary_mapping(const std::string& text, const std::string& option) {
  if (text == "paper-runs") return CapillaryMapping::paper_runs;
  if (text == "printed") return CapillaryMapping::printed;
  throw InputError(option + ": unknown Ca_B mapping '" + text + "' (use paper-runs or printed)");
}

} // namespace rbc::analysis
