#pragma once
// Files of a run directory, written as the run goes so that a killed run leaves readable
// results up to its last output: angles.csv (one row per step, flushed), membrane.pvd + .vtp
// and fluid.pvd + .vtu series (each snapshot and each rewritten .pvd via write_atomically).
#include "solver/rbc/coupled_state.hpp"
#include "solver/rbc/coupled_step.hpp"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace rbc::coupled {

/// One row of angles.csv.
struct AngleRow {
  double t_s, gamma_t, phi_la_rad, phi_mem_rad, area_m2, perimeter_m, stretch_energy_J_per_m, bending_energy_J_per_m;
  int inner_particles_outside, plasma_particles_inside, fluid_beyond_walls;
  double min_pair_distance_m, inner_density_mean_deviation, inner_density_max_deviation, transmural_pressure_Pa, dt_s;
  double taylor_deformation;
};

inline constexpr const char* angles_header =
    "t_s,gamma_t,phi_LA_rad,phi_Mem_rad,area_m2,perimeter_m,stretch_energy_J_per_m,bending_energy_J_per_m,"
    "inner_particles_outside,plasma_particles_inside,fluid_beyond_walls,min_pair_distance_m,"
    "inner_density_mean_deviation,inner_density_max_deviation,transmural_pressure_Pa,dt_s,taylor_deformation";

/// The header before taylor_deformation was added (2026-12-21). A run started then is resumed
/// in its own format, without the column, so that one file never mixes the two.
inline constexpr const char* angles_header_without_deformation =
    "t_s,gamma_t,phi_LA_rad,phi_Mem_rad,area_m2,perimeter_m,stretch_energy_J_per_m,bending_energy_J_per_m,"
    "inner_particles_outside,plasma_particles_inside,fluid_beyond_walls,min_pair_distance_m,"
    "inner_density_mean_deviation,inner_density_max_deviation,transmural_pressure_Pa,dt_s";

/// One snapshot listed in a .pvd collection.
struct Snapshot {
  double time_s;
  std::string file; ///< the membrane file; the fluid file has the same number
};

class RunOutput {
public:
  /// Opens (or, on restart, truncates to `angles_bytes` and reopens) angles.csv in `dir`. On
  /// restart the file's header decides the columns written: angles_header, or the older
  /// angles_header_without_deformation; any other header is refused (InputError).
  RunOutput(std::filesystem::path dir, bool restart, std::uintmax_t angles_bytes,
            std::vector<Snapshot> snapshots);

  void append_angles(const AngleRow& row);
  /// Writes membrane_NNNNN.vtp and fluid_NNNNN.vtu and rewrites both .pvd files.
  void write_snapshot(const CoupledState& s, const MembraneModel& model, double period_m);

  [[nodiscard]] std::uintmax_t angles_bytes();
  [[nodiscard]] const std::vector<Snapshot>& snapshots() const { return snapshots_; }
  /// False for a resumed run whose angles.csv predates the taylor_deformation column.
  [[nodiscard]] bool writes_deformation() const { return with_deformation_; }

private:
  void write_pvd(const std::string& name, const std::string& prefix) const;
  std::filesystem::path dir_;
  std::ofstream angles_;
  std::vector<Snapshot> snapshots_;
  bool with_deformation_ = true;
};

} // namespace rbc::coupled
