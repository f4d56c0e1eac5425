#pragma once
// Bending capillary number Ca_B <-> bending spring constant k_B (Sec. II C, Appendix B of
// Tsubota & Wada, PRE 81, 011910 (2010)).
//
// The paper prints Ca_B = μ_out l_RBC² R_RBC γ̇ / (k_B l0), but its runs (k_B = 2.0e-11 N at
// Ca_B = 5 ... 2.0e-9 N at Ca_B = 0.05, γ̇ = 1000 1/s) and its "γ̇ = 366 ... 3.66 1/s at
// k_B = 7.3e-12 N" equivalence follow Ca_B = μ_out l_RBC² γ̇ / k_B instead (the printed form
// gives Ca_B ≈ 32 for k_B = 2e-11 N). Both are offered; `paper_runs` is the default everywhere.
#include <string>

namespace rbc::analysis {

enum class CapillaryMapping {
  paper_runs, ///< Ca_B = μ_out l_RBC² γ̇ / k_B — reproduces the paper's k_B values
  printed     ///< Ca_B = μ_out l_RBC² R_RBC γ̇ / (k_B l0) — Sec. II C / App. B as printed
};

/// Constants of Sec. II C and Appendix B (SI).
struct CapillaryConstants {
  double mu_out_Pa_s = 1.0e-3;   ///< plasma viscosity
  double l_RBC_m = 10.0e-6;      ///< characteristic length of the RBC
  double R_RBC_m = 2.5e-6;       ///< characteristic radius of curvature
  double l0_m = 0.0;             ///< spring reference length; default π·6 µm / 48 (set in ctor)
  CapillaryConstants();
};

/// k_B [N] for a given Ca_B and shear rate γ̇ [1/s].
double bending_constant_from_capillary(double ca_b, double shear_rate_1_s, CapillaryMapping mapping,
                                       const CapillaryConstants& c = {});
/// Ca_B for a given k_B [N] and γ̇ [1/s].
double capillary_from_bending_constant(double k_B_N, double shear_rate_1_s, CapillaryMapping mapping,
                                       const CapillaryConstants& c = {});
/// γ̇ [1/s] giving Ca_B with k_B [N].
double shear_rate_from_capillary(double ca_b, double k_B_N, CapillaryMapping mapping,
                                 const CapillaryConstants& c = {});

std::string to_string(CapillaryMapping mapping);
/// "paper-runs" or "printed"; throws InputError naming `option` otherwise.
CapillaryMapping parse_capillary_mapping(const std::string& text, const std::string& option);

} // namespace rbc::analysis
