#pragma once
// A whole coupled run (rbc-run): set up the cell in the channel (or continue a checkpoint),
// step it to the end time, measure and write as it goes.
#include "solver/rbc/case_parameters.hpp"

#include <filesystem>
#include <optional>
#include <ostream>

namespace rbc::coupled {

struct RunOptions {
  CaseParameters parameters;
  std::filesystem::path shape_file;
  std::filesystem::path out_dir;
  std::optional<std::filesystem::path> restart_dir;
  bool force = false;
  bool check_only = false; ///< validate case and shape, place the cell, report, write nothing
};

/// The result files a run writes into its directory (refused over unless --force).
const std::vector<std::string>& run_result_files();

/// Hash of case and shape file that guards restarts.
std::uint64_t run_hash(const CaseParameters& p, const std::filesystem::path& shape_file);

/// Runs the case. InputError for bad input (before anything is written), NumericalError if the
/// numerics fail (after writing a final output and the diagnostic to the log). With check_only,
/// stops after the input checks and the cell placement and prints the placement.
/// Returns 0 when the run reached end_gamma_t (or with check_only), or the number of the signal
/// (SIGTERM, SIGINT) that stopped it early, after a checkpoint to continue from was written.
int run_coupled(const RunOptions& options, std::ostream& terminal);

} // namespace rbc::coupled
