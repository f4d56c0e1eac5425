#pragma once
// Comparing two relaxed membranes that may differ by where the particles sit along the same
// curve. With uniform l0 and θ0 = 0, sliding all particles along the membrane changes the
// energy of the Appendix A model only by a Peierls–Nabarro-type barrier that is exponentially
// small in (feature size / l0): at the N = 48 biconcave minimum the Hessian has, besides the three
// rigid-body modes, a fourth eigenvalue ~1e-16 k_B/l0² against 1.6e-3 k_B/l0² for the next. So
// the minimum is a one-parameter family of particle placements on one shape, and two correct
// minimisers may land on different members. The shape is compared after removing that gauge.
#include "solver/membrane/polygon.hpp"

namespace rbc::shape_prep {

struct ShapeComparison {
  double max_vertex_difference_m = 0.0;       ///< after rigid alignment and the best sliding shift
  double rigid_only_difference_m = 0.0;       ///< after rigid alignment with particle i ↔ i
  double sliding_shift_particles = 0.0;       ///< the shift σ applied to `a` (in particle spacings)
};

/// Trigonometric (Fourier) interpolation of the closed polygon at fractional particle index
/// i + σ: exact at σ = 0 and spectrally accurate for samples of a smooth closed curve.
membrane::Points shifted_along_membrane(const membrane::Points& r, double sigma);

/// Finds the shift σ ∈ [−N/2, N/2) of `a` along itself and the rigid motion that best overlay
/// `a` on `b`, and reports the largest remaining particle distance.
ShapeComparison compare_shapes(const membrane::Points& a, const membrane::Points& b);

} // namespace rbc::shape_prep
