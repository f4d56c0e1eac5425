#pragma once
// An independent route to the same minimum of W + Γ_A: GSL's vector BFGS2 quasi-Newton
// minimiser (Fletcher's line search), started from the same perturbed circle. Used to check
// that the damped dynamics of Eq. (A1) stopped at a true energy minimum.
//
// Its reach is limited by the energy, not the gradient: a residual force g along a stiff mode
// (stiffness λ ≈ 100 k_B/l0²) lowers the energy by g²/(2λ), which for g ≈ 1e-7 k_B/l0 is
// ≈ 5e-17 k_B, the rounding level of W + Γ_A ≈ 0.2 k_B. The line search then sees no decrease
// and GSL reports no progress near max|F| ≈ 1e-7 k_B/l0, whatever the line-search settings;
// the force-driven damped dynamics goes on to 1e-9.
#include "shape_prep/appendix_a_model.hpp"
#include "shape_prep/relaxation_result.hpp"

namespace rbc::shape_prep {

struct Bfgs2Settings {
  double first_step_l0 = 0.01;    ///< size of the first trial step, in units of l0
  double line_search_tol = 0.1;   ///< GSL's recommended value for BFGS
  long max_iterations = 200'000;
  int max_restarts = 50;          ///< restarts from steepest descent when GSL reports no progress
};

class Bfgs2Minimiser {
public:
  Bfgs2Minimiser(const AppendixAModel& model, const Bfgs2Settings& settings = {});
  /// Minimises from `start` until the residual is below the model's tolerance, the iteration
  /// limit, or GSL reports no further progress (then `converged` tells whether it got there).
  RelaxationResult run(const membrane::Points& start) const;

private:
  const AppendixAModel& model_;
  Bfgs2Settings settings_;
};

} // namespace rbc::shape_prep
