#pragma once
// ParaView output of the particles: one .vtu per output step through VTK's
// vtkXMLUnstructuredGridWriter (points with vertex cells; point data velocity_m_s,
// pressure_Pa, number_density, type, viscosity_Pa_s, density_kg_m3, phase) and a .pvd
// collection indexing them. VTK 9.1 has no .pvd writer class, so the collection is built as
// a vtkXMLDataElement tree and printed by VTK; it is rewritten (atomically) after every .vtu,
// so an interrupted run still opens in ParaView up to its last output.
#include "solver/mps/particles.hpp"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace rbc::mps {

class ParticleVtkSeries {
public:
  enum class Selection { mobile, all };

  /// Files go to dir/<basename>.pvd and dir/<basename>_<index>.vtu. The directory must exist.
  ParticleVtkSeries(std::filesystem::path dir, std::string basename, Selection selection = Selection::mobile);

  /// Writes the next .vtu (atomically) and rewrites the .pvd; returns the .vtu path.
  std::filesystem::path write(const Particles& particles, double time_s);

  [[nodiscard]] std::filesystem::path pvd_path() const { return dir_ / (basename_ + ".pvd"); }
  [[nodiscard]] const std::vector<std::pair<double, std::string>>& entries() const { return entries_; }

private:
  std::filesystem::path dir_;
  std::string basename_;
  Selection selection_;
  std::vector<std::pair<double, std::string>> entries_;
};

} // namespace rbc::mps
