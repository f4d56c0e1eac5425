#pragma once
// The benchmark case: a periodic plane-shear channel at the paper's resolution and fluid
// (d0 = 0.4 um, rho = 1000 kg/m^3, mu = 1 mPa s, walls at +-1e-2 m/s, Courant 1, particle
// shifting on as in production), square (L = H) with `side` fluid particles per direction,
// 2 wall + 2 dummy rows per wall: side 50 -> 2,900 particles (the paper's 20 x 20 um
// domain), 100 -> 10,800, 200 -> 41,600, 316 -> 102,344.
#include "solver/mps/channel_flow.hpp"

namespace rbc::mps::bench {

inline ChannelFlowSettings shear_channel(int side) {
  ChannelFlowSettings s;
  s.channel.d0_m = 0.4e-6;
  s.channel.cells_x = side;
  s.channel.fluid_layers = side;
  s.channel.bottom_wall_velocity_m_s = Eigen::Vector2d(1e-2, 0.0);
  s.channel.top_wall_velocity_m_s = Eigen::Vector2d(-1e-2, 0.0);
  s.shifting = ShiftingSettings{0.1, 0.05};
  return s;
}

/// Steps a fresh channel past its start-up (the first steps from rest need more iterations).
inline void warm_up(ChannelFlow& flow, int steps = 30) {
  for (int i = 0; i < steps; ++i) flow.step();
}

} // namespace rbc::mps::bench
