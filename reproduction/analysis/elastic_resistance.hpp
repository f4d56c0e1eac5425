#pragma once
// Elastic resistance force against tank-treading, Sec. III D of Tsubota & Wada, PRE 81,
// 011910 (2010), Eqs. (6)–(7), Figs. 5–6.
//
// The membrane material is moved by L along the fixed (relaxed) shape in the tank-treading
// sense (clockwise, i.e. towards decreasing counter-clockwise arc length s). Material point j
// carries its reference angle α·θ0_j (Eq. 5) to the arc position s_j − L, where the shape's own
// turning angle θ(s_j − L) — a smooth periodic interpolation of the nodal turning angles — is
// imposed on it. Then
//   E_B(L) = k_B/2 Σ_j tan²((θ(s_j − L) − α θ0_j)/2)          Eq. (5)
//   F_Mem(L) = dE_B/dL  (only bending contributes, Sec. III D)  Eq. (6)
//   F_Fld = μ_out γ̇ l_RBC                                      Eq. (7)
// and F* = F_Mem/F_Fld, F*_Max = max over one full turn 0 ≤ L < L_P.
#include "reproduction/analysis/periodic_interpolation.hpp"
#include "solver/membrane/polygon.hpp"

#include <Eigen/Core>

#include <vector>

namespace rbc::analysis {

/// Fluid force scale of Eq. (7) [N/m]; defaults are the paper's (μ_out, γ̇, l_RBC).
double fluid_force_scale(double mu_out_Pa_s = 1.0e-3, double shear_rate_1_s = 1000.0, double l_RBC_m = 10.0e-6);

class ElasticResistance {
public:
  /// `shape` is the fixed closed counter-clockwise polygon; `theta0_rad` the natural turning
  /// angle per particle (shape.csv), scaled by α as in Eq. (5).
  ElasticResistance(const membrane::Points& shape, const Eigen::VectorXd& theta0_rad, double alpha,
                    double k_B_N, PeriodicKind interpolation);

  double perimeter_m() const { return perimeter_; }
  /// E_B [N] after the material has moved by L [m], Eq. (5).
  double bending_energy(double L_m) const;
  /// F_Mem = dE_B/dL [N/m], Eq. (6), from the spline's exact derivative.
  double resistance_force(double L_m) const;

private:
  std::vector<double> arc_position_m_;   // s_j of particle j along the shape
  std::vector<double> reference_rad_;    // α θ0_j
  double k_B_;
  double perimeter_;
  PeriodicInterpolation theta_; // θ(s) of the fixed shape
};

/// F*(L*) over one full turn, sampled at L*_k = k / samples.
struct ResistanceCurve {
  std::vector<double> L_star, L_m, E_B_N, F_Mem_N_per_m, F_star;
  double F_star_max = 0.0;
  double L_star_at_max = 0.0;
  double F_star_min = 0.0; ///< most negative F* (driving force)
};

ResistanceCurve resistance_curve(const ElasticResistance& model, double fluid_force_N_per_m, int samples);

/// The interpolation-free variant: the material is shifted by whole particles (L = k·L_P/N,
/// material point j onto node j − k, with the node's own turning angle), E_B(k) from Eq. (5)
/// and F_Mem = ΔE_B/ΔL between consecutive shifts (Eq. 6 as a difference quotient), placed at
/// L* = (k + ½)/N. A cross-check of the spline-based curve, with no interpolation at all.
ResistanceCurve nodal_shift_resistance_curve(const membrane::Points& shape, const Eigen::VectorXd& theta0_rad,
                                             double alpha, double k_B_N, double fluid_force_N_per_m);

/// max over the same samples of F_Mem [N/m] only (no energies, no storage): for level searches.
double max_resistance_force(const ElasticResistance& model, int samples);

} // namespace rbc::analysis
