#include "solver/mps/channel_lattice.hpp"

#include "solver/common/error.hpp"

#include <cmath>

namespace rbc::mps {

ChannelLattice::ChannelLattice(const ChannelSpec& spec) : spec_(spec) {
  rbc::require(spec.d0_m > 0.0 && std::isfinite(spec.d0_m), "channel: d0_m must be > 0, got ", spec.d0_m);
  rbc::require(spec.cells_x >= 4, "channel: cells_x must be >= 4, got ", spec.cells_x);
  rbc::require(spec.fluid_layers >= 2, "channel: fluid_layers must be >= 2, got ", spec.fluid_layers);
  rbc::require(spec.wall_layers >= 1, "channel: wall_layers must be >= 1, got ", spec.wall_layers);
  rbc::require(spec.dummy_layers >= 0, "channel: dummy_layers must be >= 0, got ", spec.dummy_layers);
  rbc::require(spec.density_kg_m3 > 0.0, "channel: density_kg_m3 must be > 0, got ", spec.density_kg_m3);
  rbc::require(spec.viscosity_Pa_s > 0.0, "channel: viscosity_Pa_s must be > 0, got ", spec.viscosity_Pa_s);
  rbc::require(spec.bottom_wall_velocity_m_s.allFinite() && spec.top_wall_velocity_m_s.allFinite(),
               "channel: wall velocities must be finite");
  rbc::require(spec.bottom_wall_velocity_m_s.y() == 0.0 && spec.top_wall_velocity_m_s.y() == 0.0,
               "channel: wall velocities must be tangential (y component 0)");
}

ChannelWalls ChannelLattice::walls() const {
  ChannelWalls w;
  w.bottom_y_m = 0.0;
  w.top_y_m = gap_m();
  w.bottom_velocity_m_s = spec_.bottom_wall_velocity_m_s;
  w.top_velocity_m_s = spec_.top_wall_velocity_m_s;
  return w;
}

Particles ChannelLattice::build() const {
  const int nx = spec_.cells_x;
  const int boundary_rows = spec_.wall_layers + spec_.dummy_layers;
  const int n = nx * (spec_.fluid_layers + 2 * boundary_rows);
  Particles p;
  p.resize(n);
  const double d0 = spec_.d0_m;
  int k = 0;
  auto add_row = [&](double y, ParticleType type, const Eigen::Vector2d& velocity) {
    for (int i = 0; i < nx; ++i, ++k) {
      p.position_m.col(k) = Eigen::Vector2d((i + 0.5) * d0, y);
      p.velocity_m_s.col(k) = velocity;
      p.type[static_cast<std::size_t>(k)] = type;
      p.phase[static_cast<std::size_t>(k)] = type == ParticleType::fluid ? Phase::plasma : Phase::solid;
      p.density_kg_m3[k] = spec_.density_kg_m3;
      p.viscosity_Pa_s[k] = spec_.viscosity_Pa_s;
    }
  };
  for (int j = 0; j < spec_.fluid_layers; ++j) add_row((j + 0.5) * d0, ParticleType::fluid, Eigen::Vector2d::Zero());
  for (int layer = 0; layer < boundary_rows; ++layer) {
    const ParticleType type = layer < spec_.wall_layers ? ParticleType::wall : ParticleType::dummy;
    add_row(-(layer + 0.5) * d0, type, spec_.bottom_wall_velocity_m_s);
    add_row(gap_m() + (layer + 0.5) * d0, type, spec_.top_wall_velocity_m_s);
  }
  return p;
}

} // namespace rbc::mps
