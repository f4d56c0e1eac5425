#pragma once
// Per-particle data of the MPS model, kept apart from the algorithms that act on it
// (SPlisHSPlasH style): a plain struct of arrays, one entry per particle, SI units.
#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace rbc::mps {

enum class ParticleType : std::uint8_t {
  fluid = 0,    ///< moves with the flow (plasma or inner fluid, see `phase`)
  membrane = 1, ///< RBC membrane particle: fluid with an added spring force (Eq. 4)
  wall = 2,     ///< wall particle with prescribed velocity, takes part in the pressure solve
  dummy = 3,    ///< deeper wall layers that only complete the number density
};

/// Which fluid a fluid particle belongs to (for colouring, counting and viscosity).
enum class Phase : std::uint8_t { plasma = 0, inner = 1, solid = 2 };

struct Particles {
  Eigen::Matrix2Xd position_m;
  Eigen::Matrix2Xd velocity_m_s;
  Eigen::VectorXd pressure_Pa;
  Eigen::VectorXd number_density;  ///< MPS number density n_i (dimensionless)
  Eigen::VectorXd density_kg_m3;
  Eigen::VectorXd viscosity_Pa_s;
  std::vector<ParticleType> type;
  std::vector<Phase> phase;

  [[nodiscard]] int size() const { return static_cast<int>(type.size()); }
  /// Resizes every array to n particles (new entries zero / fluid / plasma); existing
  /// entries are kept.
  void resize(int n);
};

/// Moves with the flow and is an unknown of the implicit viscous solve.
[[nodiscard]] constexpr bool is_mobile(ParticleType t) {
  return t == ParticleType::fluid || t == ParticleType::membrane;
}
/// Carries a pressure unknown of the Poisson equation (everything except dummy layers).
[[nodiscard]] constexpr bool has_pressure(ParticleType t) { return t != ParticleType::dummy; }
/// Wall or dummy particle: velocity prescribed by its wall.
[[nodiscard]] constexpr bool is_boundary(ParticleType t) {
  return t == ParticleType::wall || t == ParticleType::dummy;
}

} // namespace rbc::mps
