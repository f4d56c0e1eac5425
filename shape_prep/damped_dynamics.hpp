#pragma once
// Damped particle dynamics of Appendix A, Eq. (A1): m_S r̈_i + μ_S ṙ_i = F_i with the force of
// Eq. (A2), integrated by finite differences until the forces vanish.
#include "shape_prep/appendix_a_model.hpp"
#include "shape_prep/relaxation_result.hpp"

namespace rbc::shape_prep {

/// Constants of Eq. (A1). m_S and μ_S set the path of the shape change, not the final shape
/// (Appendix A), so they are chosen for a fast, stable approach to the minimum.
struct DampedDynamicsSettings {
  double m_S_kg = 0.0;     ///< representative particle mass (per unit thickness h = 1 m)
  double mu_S_kg_s = 0.0;  ///< representative viscosity (drag coefficient)
  double dt_s = 0.0;       ///< time step

  /// m_S = ρ l0² h with ρ = 1.0e3 kg/m³ and h = 1 m, the mass a membrane particle carries in
  /// the coupled model (Eq. 4 with d0 = l0). Δt = courant / ω_max, ω_max² = λ_max/m_S with
  /// λ_max the model's stiffness bound (73 k_B/l0² for the paper's case); courant = 1 is half
  /// the explicit stability limit 2/ω_max of the stiffest mode. μ_S = 2 √(m_S λ_max / ratio)
  /// critically damps a mode `ratio` times softer than the stiffest. The softest shape mode at
  /// the minimum is ~4e4 times softer (1.6e-3 k_B/l0²), but damping that little lets the
  /// initial collapse (area strain 43 %) overshoot and fold the membrane. Measured for the
  /// paper's case (courant 1): ratios 400 … 12800 converge (87k … 10k steps) to the same shape,
  /// up to where the particles sit along it; with courant 1.5 ratio 12800 folds and diverges;
  /// for a 50 % area target, ratio 1600 already folds at courant 1 while 400 converges. The
  /// defaults take the robust end.
  static DampedDynamicsSettings for_model(const AppendixAModel& model, double soft_mode_ratio = 400.0,
                                          double courant = 1.0);
};

class DampedDynamicsRelaxation {
public:
  DampedDynamicsRelaxation(const AppendixAModel& model, const DampedDynamicsSettings& settings);
  /// Integrates from rest at `start` until the residual is below the model's tolerance or
  /// max_steps are taken.
  RelaxationResult run(const membrane::Points& start) const;
  const DampedDynamicsSettings& settings() const { return settings_; }

private:
  const AppendixAModel& model_;
  DampedDynamicsSettings settings_;
};

} // namespace rbc::shape_prep
