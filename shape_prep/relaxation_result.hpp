#pragma once
#include "solver/membrane/polygon.hpp"

#include <string>

namespace rbc::shape_prep {

/// Outcome of one relaxation method.
struct RelaxationResult {
  std::string method;
  membrane::Points r_m;     ///< final particle positions [m]
  long steps = 0;           ///< time steps (dynamics) or iterations (minimiser)
  long gradient_evaluations = 0;
  int restarts = 0;         ///< minimiser restarts (BFGS2 only)
  double residual = 0.0;    ///< max_i |F_i| / (k_B/l0) at r_m
  double energy_J_m = 0.0;  ///< W + Γ_A at r_m [N·m per m thickness]
  bool converged = false;   ///< residual below the tolerance
  std::string stop_reason;
};

} // namespace rbc::shape_prep
