#pragma once
// Shared set-up of the MPS verification cases: the paper's physical parameters (d0 = 0.4 um,
// rho = 1000 kg/m^3, mu = 1 mPa s, wall speed u0 = 1e-2 m/s, gap 20 um) on a narrow periodic
// strip (the flows are uniform in x, 12 d0 is the shortest period the 3.1 d0 search allows
// with margin), and the L2 error of u_x(y) of the fluid particles against a profile.
#include "solver/mps/channel_flow.hpp"

#include <cmath>
#include <functional>

namespace rbc::mps::verification {

inline constexpr double paper_d0_m = 0.4e-6;
inline constexpr double paper_gap_m = 20e-6;
inline constexpr double paper_u0_m_s = 1.0e-2;
inline constexpr double paper_mu_Pa_s = 1.0e-3;
inline constexpr double paper_rho_kg_m3 = 1000.0;

inline ChannelFlowSettings paper_channel(int fluid_layers = 50, int cells_x = 12) {
  ChannelFlowSettings s;
  s.channel.d0_m = paper_gap_m / fluid_layers;
  s.channel.cells_x = cells_x;
  s.channel.fluid_layers = fluid_layers;
  s.channel.density_kg_m3 = paper_rho_kg_m3;
  s.channel.viscosity_Pa_s = paper_mu_Pa_s;
  s.time_step.courant = 1.0;
  return s;
}

struct ProfileError {
  double l2 = 0.0;    ///< sqrt(mean (u - u_exact)^2) over fluid particles
  double max = 0.0;   ///< max |u - u_exact|
  double max_abs_vy = 0.0;
};

inline ProfileError profile_error(const Particles& p, const std::function<double(double)>& exact) {
  ProfileError e;
  double sum = 0.0;
  int n = 0;
  for (int k = 0; k < p.size(); ++k) {
    if (!is_mobile(p.type[static_cast<std::size_t>(k)])) continue;
    const double d = p.velocity_m_s(0, k) - exact(p.position_m(1, k));
    sum += d * d;
    e.max = std::max(e.max, std::abs(d));
    e.max_abs_vy = std::max(e.max_abs_vy, std::abs(p.velocity_m_s(1, k)));
    ++n;
  }
  e.l2 = std::sqrt(sum / n);
  return e;
}

} // namespace rbc::mps::verification
