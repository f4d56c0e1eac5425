#pragma once
// Everything a coupled run carries from one step to the next (and what a checkpoint holds):
// the particles (solver/mps/particles.hpp), which of them form the membrane and in what
// order, the spring model, and the run's clock.
#include "solver/membrane/spring_energy.hpp"
#include "solver/mps/particles.hpp"

#include <vector>

namespace rbc::coupled {

/// The channel of Fig. 1(c): fluid between y = 0 and y = H, periodic in x with length L, walls
/// below 0 and above H. The top wall moves at -u0 (to the left), the bottom at +u0 (Sec. II C).
struct Channel {
  double length_m = 0.0;
  double height_m = 0.0;
  double d0_m = 0.0;
  double bottom_wall_speed_m_s = 0.0; ///< x velocity of the bottom wall
  double top_wall_speed_m_s = 0.0;    ///< x velocity of the top wall
};

/// Springs of the membrane, Eqs. (1), (2), (5): per-element reference lengths from the shape
/// file, per-particle reference angles (alpha*theta0 or uniform).
struct MembraneModel {
  membrane::StretchSprings stretch;
  membrane::BendingSprings bending;
};

struct CoupledState {
  mps::Particles particles;
  std::vector<int> membrane;     ///< particle index of each membrane particle, counter-clockwise
  int marker = 0;                ///< position in `membrane` of the marker particle (phi_Mem)
  long step = 0;
  double time_s = 0.0;
  double area0_m2 = 0.0;         ///< enclosed area at t = 0, the target of the area row
  int inner_count = 0;           ///< number of inner-fluid particles (constant by construction)
  double transmural_pressure_Pa = 0.0; ///< multiplier of the area row in the last step

  /// Membrane positions in polygon order, unwrapped across the periodic seam.
  [[nodiscard]] Eigen::Matrix2Xd membrane_positions(double period_m) const;
};

} // namespace rbc::coupled
