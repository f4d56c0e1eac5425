#pragma once
// Initial particle arrangement of a wall-bounded channel, periodic in x: a square lattice of
// spacing d0 with fluid between y = 0 and y = H, and below/above it `wall_layers` wall layers
// (pressure unknowns, prescribed velocity) followed by `dummy_layers` dummy layers (only
// complete the number density of the wall particles). Particle rows sit at half-integer
// multiples of d0, so each wall plane lies half a spacing from the first fluid and the first
// wall row, and a fluid particle sees the same lattice across the wall as in the interior.
#include "solver/mps/particles.hpp"

#include <Eigen/Core>

#include <algorithm>

namespace rbc::mps {

/// The two wall planes and their prescribed velocities (bottom at y = 0, top at y = H).
struct ChannelWalls {
  double bottom_y_m = 0.0;
  double top_y_m = 0.0;
  Eigen::Vector2d bottom_velocity_m_s = Eigen::Vector2d::Zero();
  Eigen::Vector2d top_velocity_m_s = Eigen::Vector2d::Zero();

  [[nodiscard]] bool below_middle(double y_m) const { return y_m < 0.5 * (bottom_y_m + top_y_m); }
  /// Velocity of the wall on the side of y.
  [[nodiscard]] const Eigen::Vector2d& velocity_near(double y_m) const {
    return below_middle(y_m) ? bottom_velocity_m_s : top_velocity_m_s;
  }
  /// Distance from y to the nearer wall plane, positive inside the fluid, negative beyond it.
  [[nodiscard]] double distance_into_fluid(double y_m) const {
    return below_middle(y_m) ? y_m - bottom_y_m : top_y_m - y_m;
  }
  /// No-slip factor of a pair of a mobile particle at y_mobile and a wall or dummy particle at
  /// y_boundary (Morris, Fox & Zhu, JCP 136:214, 1997): the boundary particle takes the velocity
  /// u_b = u_w - (d_b / d_f)(u_f - u_w) that puts zero slip on the wall plane, so the pair's
  /// viscous term (u_b - u_f) becomes beta (u_w - u_f) with beta = 1 + d_b / d_f. d_f is floored at
  /// floor_m (a mobile particle on the wall plane would divide by zero).
  [[nodiscard]] double no_slip_factor(double y_mobile_m, double y_boundary_m, double floor_m) const {
    const double d_f = std::max(floor_m, distance_into_fluid(y_mobile_m));
    const double d_b = std::max(0.0, -distance_into_fluid(y_boundary_m));
    return 1.0 + d_b / d_f;
  }
};

struct ChannelSpec {
  double d0_m = 0.4e-6;         ///< lattice spacing
  int cells_x = 50;             ///< particles per row; periodic length L = cells_x d0
  int fluid_layers = 50;        ///< fluid rows; gap H = fluid_layers d0
  int wall_layers = 2;          ///< rows per wall with pressure unknowns
  int dummy_layers = 2;         ///< further rows that only complete the number density
  Eigen::Vector2d bottom_wall_velocity_m_s = Eigen::Vector2d::Zero();
  Eigen::Vector2d top_wall_velocity_m_s = Eigen::Vector2d::Zero();
  double density_kg_m3 = 1000.0;
  double viscosity_Pa_s = 1.0e-3;
};

class ChannelLattice {
public:
  /// Checks the spec (InputError naming the field on bad values).
  explicit ChannelLattice(const ChannelSpec& spec);

  /// Fluid rows first (row-major from the bottom), then wall and dummy rows of both walls.
  /// Fluid and walls get the spec's density and viscosity; wall particles their wall velocity.
  [[nodiscard]] Particles build() const;

  [[nodiscard]] double periodic_length_m() const { return spec_.cells_x * spec_.d0_m; }
  [[nodiscard]] double gap_m() const { return spec_.fluid_layers * spec_.d0_m; }
  [[nodiscard]] ChannelWalls walls() const;
  [[nodiscard]] const ChannelSpec& spec() const { return spec_; }

private:
  ChannelSpec spec_;
};

} // namespace rbc::mps
