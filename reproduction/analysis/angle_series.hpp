#pragma once
// The two angles of Fig. 1(d) as a run writes them (`angles.csv`, one row per output time).
// The four leading columns are read, and the elongation column taylor_deformation where the
// run wrote it (rbc-run since 2026-12-21); any further columns (area, perimeter, energies,
// checks) must be present in every row but are not interpreted here.
#include <filesystem>
#include <vector>

namespace rbc::analysis {

/// Time series of the longitudinal-axis angle φ_LA and the marker angle φ_Mem, both in
/// (−π/2, π/2] (Sec. II C, Fig. 1(d)), against time and normalised time γ̇t.
struct AngleSeries {
  std::vector<double> t_s;
  std::vector<double> gamma_t;
  std::vector<double> phi_LA_rad;
  std::vector<double> phi_Mem_rad;
  /// Taylor deformation D = (a − b)/(a + b) of the cell (rbc-run's cell_measurement), one per
  /// row; empty if angles.csv has no taylor_deformation column (runs before 2026-12-21).
  std::vector<double> taylor_deformation;

  std::size_t size() const { return gamma_t.size(); }
};

/// Reads `angles.csv`. Strict: the header must start with `t_s,gamma_t,phi_LA_rad,phi_Mem_rad`,
/// every row must have as many fields as the header, the four leading fields must be finite
/// numbers, time must increase strictly and both angles must lie in (−π/2, π/2] (to 1e-9 rad);
/// a taylor_deformation column, if present, must hold numbers in [0, 1).
/// Throws rbc::InputError naming file, line and column otherwise.
AngleSeries read_angle_series(const std::filesystem::path& csv_file);

} // namespace rbc::analysis
