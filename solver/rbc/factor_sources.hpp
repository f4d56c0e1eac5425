#pragma once
// What the coupled solve's kept factors were made from, so that a checkpoint can hold it and a
// restart can make the same factors again: the same state and time step assemble the same matrix,
// and its factorisation is deterministic (cholmod_analysis_lock.hpp).
#include "solver/rbc/coupled_state.hpp"

#include <optional>

namespace rbc::coupled {

/// A state (the step's own, or one advanced by prediction: background_factorisation.hpp) and the
/// time step its matrix is assembled with.
struct FactorSource {
  CoupledState state;
  double dt_s = 0.0;
};

struct FactorSources {
  std::optional<FactorSource> pending; ///< of the background factorisation in progress
  std::optional<FactorSource> block;   ///< of the block preconditioner in use
  std::optional<FactorSource> ldlt;    ///< of the kept LDL^T factor (the "ldlt" route or the fallback)
};

} // namespace rbc::coupled
