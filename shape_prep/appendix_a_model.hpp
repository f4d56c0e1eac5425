#pragma once
// The energy minimised in the shape-change simulation of Appendix A, Tsubota & Wada (2010):
// W + Γ_A = E_L (Eq. 1) + E_B (Eq. 2, θ0 = 0) + Γ_A (Eq. A3), for a swollen circular cell
// whose area target is reduced to a fraction of the circle's.
#include "shape_prep/shape_parameters.hpp"
#include "solver/membrane/spring_energy.hpp"

namespace rbc::shape_prep {

class AppendixAModel {
public:
  explicit AppendixAModel(const ShapeParameters& parameters);

  /// The swollen model: N particles equally spaced on the circle of diameter φ.
  const membrane::Points& swollen_circle() const { return circle_; }
  /// The start of the relaxation: the circle with the ε cos 2φ symmetry-breaking perturbation.
  membrane::Points initial_shape() const;

  double energy(const membrane::Points& r) const;
  /// ∂(W + Γ_A)/∂r; the force of Eq. (A2) is minus this.
  membrane::Points gradient(const membrane::Points& r) const;
  /// max_i |F_i| / (k_B / l0): the convergence measure.
  double relative_residual(const membrane::Points& r) const;

  double l0_m() const { return l0_m_; }
  double s0_m2() const { return area_.s0_m2; }
  double k_B_N() const { return bending_.k_B_N; }
  /// k_B / l0 [N]: the force unit of the residual.
  double force_scale_N() const { return bending_.k_B_N / l0_m_; }
  /// Bound on the largest stiffness eigenvalue of W + Γ_A near the circle [N/m]
  /// (stretch 4k_L/l0², bending 4k_B/l0², area k_A |∇s|²/s0²), for the time step.
  double stiffness_bound_N_m() const;
  const ShapeParameters& parameters() const { return parameters_; }

private:
  ShapeParameters parameters_;
  membrane::Points circle_;
  double l0_m_ = 0.0;
  membrane::StretchSprings stretch_;
  membrane::BendingSprings bending_;
  membrane::AreaPenalty area_;
};

} // namespace rbc::shape_prep
