#pragma once
// Binary checkpoints of a coupled run: the full state in native doubles (so a restart
// continues bitwise-identically), the run's output bookkeeping, and the hash of the case and
// shape that produced it, so that a restart from another case is refused.
#include "solver/rbc/coupled_state.hpp"
#include "solver/rbc/factor_sources.hpp"
#include "solver/rbc/run_output.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

namespace rbc::coupled {

struct Checkpoint {
  std::uint64_t case_hash = 0;
  CoupledState state;
  long next_output = 0;      ///< index of the next VTK output (at next_output * output_every_gamma_t)
  long next_checkpoint = 0;
  std::uintmax_t angles_bytes = 0;
  std::vector<Snapshot> snapshots;
  /// What the kept factors, and a background factorisation in progress, were made from (format 3).
  /// A checkpoint of format 1 (every archived run's) has none: its restart makes the factors of its
  /// own first step, which is bitwise the uninterrupted run only where that step starts a new factor
  /// life and no LDL^T factor kept from an earlier fallback is needed later.
  FactorSources factors;
};

inline constexpr const char* checkpoint_file = "checkpoint.bin";

/// Writes DIR/checkpoint.bin atomically.
void write_checkpoint(const std::filesystem::path& dir, const Checkpoint& c);

/// Reads DIR/checkpoint.bin; InputError if missing, truncated, not a checkpoint, or written by
/// a case with another hash than `expected_hash`.
Checkpoint read_checkpoint(const std::filesystem::path& dir, std::uint64_t expected_hash);

} // namespace rbc::coupled
