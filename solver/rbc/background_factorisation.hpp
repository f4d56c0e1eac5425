#pragma once
// The block preconditioner's factors made on a second thread, for a state the run has not reached
// yet (case key background_refactor_every_steps = N >= 1).
//
// A kept factor loses quality with its age: the matrix drifts by ~10 % a step, as neighbours at the
// stencil edge move by 0.12 d0 (solver/rbc/BENCHMARKS.md), and GMRES needs ~15 iterations per step
// with factors 0-1 steps old, 25 over a life of 10 steps. Factorising on the solver's thread every
// step or two costs more than it saves. So at every N-th step k the state is copied, its mobile
// particles are advanced N steps by their velocities (the shear's drift is what makes the matrix
// move, and it is predictable), and a second thread assembles and factorises the matrix of that
// predicted state while the solver's thread goes on with the factors made at step k - N. At step
// k + N the solver takes the new factors and uses them for N steps. Canonical case, 200 steps: with
// N = 3, GMRES needs 21.3 iterations per step (25.0 with the same schedule and the factors of the
// unadvanced state) and a step takes 25-26 ms against 33-36 ms; with N = 2, 18.3 iterations, but the
// solver's thread waits for the second one. With two runs on two cores the second threads only
// compete (28 % slower): solver/rbc/BENCHMARKS.md.
//
// The schedule depends on step numbers only, never on how fast the threads run, so a run is bitwise
// reproducible (CHOLMOD's analyses run under one lock: cholmod_analysis_lock.hpp). A checkpoint
// stores the predicted state of the pending factorisation and the one the factors in use came from
// (factor_sources.hpp), and a restart factorises them again: the same matrix gives the same factors.
#include "solver/rbc/case_parameters.hpp"
#include "solver/rbc/factor_sources.hpp"

#include <future>
#include <memory>
#include <optional>
#include <utility>

namespace rbc::coupled {

class BlockTriangularPreconditioner;
class CoupledStep;

class BackgroundFactorisation {
public:
  /// `p` is the run's case; the assembling step made here never factorises in the background itself.
  BackgroundFactorisation(const CaseParameters& p, const Channel& channel, const MembraneModel& model);
  ~BackgroundFactorisation(); ///< waits for a factorisation in progress
  BackgroundFactorisation(const BackgroundFactorisation&) = delete;
  BackgroundFactorisation& operator=(const BackgroundFactorisation&) = delete;

  /// The state `s` with its fluid and membrane particles moved by steps_ahead * dt * velocity (and
  /// wrapped into the periodic channel).
  [[nodiscard]] FactorSource predict(const CoupledState& s, double dt, long steps_ahead) const;

  /// Starts assembling and factorising the matrix of `predicted` on the second thread.
  /// Precondition: nothing pending (take() it first).
  void launch(FactorSource predicted);

  [[nodiscard]] bool pending() const { return result_.valid(); }
  /// The predicted state of the pending factorisation (what a checkpoint stores), or nullptr.
  [[nodiscard]] const FactorSource* pending_state() const { return pending() ? &*predicted_ : nullptr; }

  /// Waits for the pending factorisation and returns its factors and the state they were made
  /// from. Rethrows its NumericalError.
  std::pair<std::unique_ptr<BlockTriangularPreconditioner>, FactorSource> take();

private:
  Channel channel_;
  std::unique_ptr<CoupledStep> assembler_;  ///< used only by the second thread while one is pending
  std::optional<FactorSource> predicted_;   ///< of the pending factorisation
  std::future<std::unique_ptr<BlockTriangularPreconditioner>> result_; ///< declared last: joined first
};

} // namespace rbc::coupled
