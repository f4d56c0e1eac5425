#pragma once
// Inputs of the Appendix A shape-change simulation, Tsubota & Wada, PRE 81, 011910 (2010).
// Defaults are the paper's values.
#include <string>

namespace rbc::shape_prep {

struct ShapeParameters {
  double diameter_m = 6.0e-6;  ///< swollen circular RBC, φ = 6.0 µm (Appendix A)
  int n_particles = 48;        ///< membrane particles (Sec. II C)
  double area_fraction = 0.70; ///< s0 / area of the swollen model (70 %, Sec. II C)
  double kl_over_kb = 10.0;    ///< k_L : k_B = 10 : 1 (Appendix A)
  double ka_over_kb = 1.0e4;   ///< k_A : k_B = 10⁴ : 1 (Appendix A)
  /// Absolute bending constant. The final shape depends only on the ratios above (every
  /// energy scales with k_B), so this only sets the units of forces and time; we use the
  /// paper's quoted k_B = 7.3e-12 N (Sec. II C) so the forces in the outputs are of the size
  /// the coupled runs see.
  double k_B_N = 7.3e-12;
  /// Convergence: largest particle force below tolerance · k_B/l0 (the force one bending
  /// spring exerts at tan((θ−θ0)/2) = 1, the natural force unit of the membrane).
  double tolerance = 1e-9;
  long max_steps = 2'000'000;  ///< damped-dynamics step limit
  /// Symmetry-breaking perturbation of the initial circle: r = R (1 + ε cos 2φ). A perfect
  /// circle under the area penalty only shrinks uniformly (its forces are purely radial);
  /// the ε cos 2φ mode is the lowest buckling mode and seeds the two-fold (biconcave) shape
  /// deterministically. ε = 1e-3 is far below the final deformation, so it picks the mode
  /// without shaping the result.
  double perturbation = 1e-3;

  /// Throws InputError naming the command-line option of the first invalid value.
  void validate() const;
};

} // namespace rbc::shape_prep
