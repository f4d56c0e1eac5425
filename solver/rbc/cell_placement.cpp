#include "solver/rbc/cell_placement.hpp"

#include "solver/common/error.hpp"
#include "solver/membrane/polygon.hpp"
#include "solver/rbc/cell_measurement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace rbc::coupled {

using mps::ParticleType;
using mps::Phase;

Eigen::Matrix2Xd CoupledState::membrane_positions(double period_m) const {
  Eigen::Matrix2Xd r(2, static_cast<Eigen::Index>(membrane.size()));
  for (std::size_t k = 0; k < membrane.size(); ++k) r.col(static_cast<Eigen::Index>(k)) = particles.position_m.col(membrane[k]);
  return unwrap_periodic(r, period_m);
}

std::string PlacementReport::text() const {
  std::ostringstream os;
  os << "placement: " << plasma << " plasma, " << inner << " inner fluid, " << membrane << " membrane, " << wall
     << " wall, " << dummy << " dummy particles; " << removed
     << " lattice sites left empty near the membrane (the cell's area holds " << inner_share
     << " inner particles)";
  if (std::abs(inner - inner_share) > 1.0)
    os << "; WARNING: the inner count is " << inner << ", more than one particle off its area's share "
       << "(sites tied in distance, or too few clear inner_min_distance_over_d0)";
  os << "; closest fluid particle to the membrane " << closest_fluid_to_membrane_m << " m";
  return os.str();
}

namespace {
int whole_multiple(double length, double d0, const char* key) {
  const double n = length / d0;
  const long rounded = std::lround(n);
  require(std::abs(n - static_cast<double>(rounded)) < 1e-6 && rounded >= 8, "case key '", key, "' = ", length,
          " must be a whole multiple (>= 8) of d0_m = ", d0, " (got ", n, " spacings)");
  return static_cast<int>(rounded);
}

struct Site {
  Eigen::Vector2d x;
  double distance_m; ///< to the nearest membrane particle
  bool inner;
  bool kept;
};

// Every lattice site with its distance to the nearest membrane particle, and whether it gets a
// fluid particle. Sets inner_share to the inner particles the cell's area holds.
std::vector<Site> choose_fluid_sites(const CaseParameters& p, const Eigen::Matrix2Xd& cell, double area_m2, int nx,
                                     int ny, double d0, double& inner_share) {
  std::vector<Site> sites;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Eigen::Vector2d x((i + 0.5) * d0, (j + 0.5) * d0);
      const double dist = (cell.colwise() - x).colwise().norm().minCoeff();
      sites.push_back({x, dist, inside_polygon(cell, x), false});
    }
  // Plasma: every site beyond the safe distance.
  for (Site& site : sites)
    if (!site.inner) site.kept = site.distance_m >= p.safe_distance_over_d0 * d0;
  // Inner fluid: its area's share of sites, the farthest from the membrane. Each particle stands
  // for d0^2 and the membrane's line for a band d0 wide centred on the polygon (P/d0 sites, about
  // one per membrane particle). A fixed distance cut leaves a shape-dependent surplus or deficit,
  // which the number density reads as compression or expansion of the inner fluid from t = 0 on.
  const double band_m2 = 0.5 * membrane::perimeter(cell) * d0;
  inner_share = (area_m2 - band_m2) / (d0 * d0);
  std::vector<std::size_t> inner_sites;
  for (std::size_t k = 0; k < sites.size(); ++k)
    if (sites[k].inner && sites[k].distance_m >= p.inner_min_distance_over_d0 * d0) inner_sites.push_back(k);
  std::stable_sort(inner_sites.begin(), inner_sites.end(),
                   [&](std::size_t a, std::size_t b) { return sites[a].distance_m > sites[b].distance_m; });
  // Sites at the same distance (mirror images in a symmetric cell) are kept or dropped together:
  // splitting such a group would start the run lopsided, on the strength of the shape file's last
  // digits. A group is taken while that brings the count closer to the share.
  const double same_distance_m = 1e-6 * d0;
  std::size_t kept = 0;
  while (kept < inner_sites.size()) {
    std::size_t end = kept + 1;
    while (end < inner_sites.size() &&
           sites[inner_sites[kept]].distance_m - sites[inner_sites[end]].distance_m < same_distance_m)
      ++end;
    if (static_cast<double>(kept) + 0.5 * static_cast<double>(end - kept) > inner_share) break;
    for (std::size_t k = kept; k < end; ++k) sites[inner_sites[k]].kept = true;
    kept = end;
  }
  require(kept > 0, "no inner fluid particle: the cell's area holds ", inner_share, " sites of d0_m = ", d0,
          " but none lies at least inner_min_distance_over_d0 = ", p.inner_min_distance_over_d0,
          " spacings from the membrane");
  return sites;
}
// The mobile particles of a placement, in the order they become particles.
struct ParticleList {
  std::vector<Eigen::Vector2d> pos;
  std::vector<ParticleType> type;
  std::vector<Phase> phase;
  std::vector<double> mu;
};

// The particles of `list` followed by the wall and dummy rows (Fig. 1(c)): `wall_layers` rows below
// y = 0 and above y = H at half-integer multiples of d0, the first pressure_wall_rows of each with a
// pressure unknown, all moving at their wall's speed.
mps::Particles with_walls(const CaseParameters& p, const Channel& channel, ParticleList& list,
                          PlacementReport& report) {
  auto& [pos, type, phase, mu] = list;
  const double d0 = channel.d0_m;
  const int nx = static_cast<int>(std::lround(channel.length_m / d0));
  for (int layer = 0; layer < static_cast<int>(p.wall_layers); ++layer)
    for (int side = 0; side < 2; ++side)
      for (int i = 0; i < nx; ++i) {
        const double y = side == 0 ? -(layer + 0.5) * d0 : channel.height_m + (layer + 0.5) * d0;
        pos.emplace_back((i + 0.5) * d0, y);
        const bool with_pressure = layer < pressure_wall_rows;
        type.push_back(with_pressure ? ParticleType::wall : ParticleType::dummy);
        phase.push_back(Phase::solid);
        mu.push_back(p.mu_out_Pa_s);
        ++(with_pressure ? report.wall : report.dummy);
      }
  const int n = static_cast<int>(pos.size());
  mps::Particles q;
  q.position_m.resize(2, n);
  q.velocity_m_s.setZero(2, n);
  q.pressure_Pa.setZero(n);
  q.number_density.setZero(n);
  q.density_kg_m3.setConstant(n, p.density_kg_m3);
  q.viscosity_Pa_s.resize(n);
  q.type = type;
  q.phase = phase;
  for (int k = 0; k < n; ++k) {
    q.position_m.col(k) = pos[static_cast<std::size_t>(k)];
    q.viscosity_Pa_s(k) = mu[static_cast<std::size_t>(k)];
    if (type[static_cast<std::size_t>(k)] == ParticleType::wall || type[static_cast<std::size_t>(k)] == ParticleType::dummy)
      q.velocity_m_s(0, k) = q.position_m(1, k) < 0 ? channel.bottom_wall_speed_m_s : channel.top_wall_speed_m_s;
  }
  return q;
}

} // namespace

Channel make_channel(const CaseParameters& p) {
  Channel c;
  c.d0_m = p.d0_m;
  c.length_m = whole_multiple(p.channel_length_m, p.d0_m, "channel_length_m") * p.d0_m;
  c.height_m = whole_multiple(p.channel_height_m, p.d0_m, "channel_height_m") * p.d0_m;
  c.bottom_wall_speed_m_s = p.wall_speed_m_s;
  c.top_wall_speed_m_s = -p.wall_speed_m_s;
  return c;
}

MembraneModel make_membrane_model(const CaseParameters& p, const membrane::ShapeFile& shape) {
  MembraneModel m;
  m.stretch.k_L_N = stretch_constant_N(p);
  m.stretch.l0_m = membrane::element_lengths(shape.r_m);
  m.bending.k_B_N = bending_constant_N(p);
  if (p.natural_state == "shape")
    m.bending.reference_angle_rad = p.alpha * shape.theta0_rad; // Eq. (5)
  else
    m.bending.reference_angle_rad = Eigen::VectorXd::Constant(shape.theta0_rad.size(), p.theta0_uniform_rad);
  return m;
}

CoupledState place_cell(const CaseParameters& p, const Channel& channel, const membrane::ShapeFile& shape,
                        PlacementReport& report) {
  const double d0 = channel.d0_m;
  const int nx = static_cast<int>(std::lround(channel.length_m / d0));
  const int ny = static_cast<int>(std::lround(channel.height_m / d0));
  // Centre of gravity of the cell at the centre of the channel.
  const Eigen::Vector2d centre(channel.length_m / 2, channel.height_m / 2);
  Eigen::Matrix2Xd cell = shape.r_m;
  cell.colwise() += centre - membrane::centroid(shape.r_m);
  const double clearance = d0; // one spacing from each wall plane, and across the seam
  require(cell.row(1).minCoeff() >= clearance && cell.row(1).maxCoeff() <= channel.height_m - clearance,
          "the cell (height ", cell.row(1).maxCoeff() - cell.row(1).minCoeff(),
          " m) does not fit between the walls: channel_height_m = ", channel.height_m);
  require(cell.row(0).maxCoeff() - cell.row(0).minCoeff() <= channel.length_m - 2 * clearance,
          "the cell (length ", cell.row(0).maxCoeff() - cell.row(0).minCoeff(),
          " m) does not fit in the periodic length: channel_length_m = ", channel.length_m);

  const double area_m2 = membrane::signed_area(cell);
  require(area_m2 > 0, "the cell polygon is clockwise or degenerate (signed area ", area_m2,
          " m^2): the membrane must run counter-clockwise");

  report = PlacementReport{};
  const std::vector<Site> sites = choose_fluid_sites(p, cell, area_m2, nx, ny, d0, report.inner_share);

  const double mu_out = p.mu_out_Pa_s, mu_in = mu_in_Pa_s(p);
  ParticleList list;
  auto& [pos, type, phase, mu] = list;
  report.closest_fluid_to_membrane_m = std::numeric_limits<double>::infinity();
  for (const Site& site : sites) {
    if (!site.kept) {
      ++report.removed;
      continue;
    }
    report.closest_fluid_to_membrane_m = std::min(report.closest_fluid_to_membrane_m, site.distance_m);
    pos.push_back(site.x);
    type.push_back(ParticleType::fluid);
    phase.push_back(site.inner ? Phase::inner : Phase::plasma);
    mu.push_back(site.inner ? mu_in : mu_out);
    ++(site.inner ? report.inner : report.plasma);
  }
  CoupledState s;
  for (Eigen::Index k = 0; k < cell.cols(); ++k) {
    s.membrane.push_back(static_cast<int>(pos.size()));
    pos.push_back(cell.col(k));
    type.push_back(ParticleType::membrane);
    phase.push_back(Phase::solid);
    mu.push_back(0.5 * (mu_in + mu_out));
    ++report.membrane;
  }
  s.particles = with_walls(p, channel, list, report);
  s.area0_m2 = membrane::signed_area(cell);
  s.inner_count = report.inner;
  return s;
}

CoupledState place_plain_channel(const CaseParameters& p, const Channel& channel, double inner_below_y_m) {
  const double d0 = channel.d0_m;
  const int nx = static_cast<int>(std::lround(channel.length_m / d0));
  const int ny = static_cast<int>(std::lround(channel.height_m / d0));
  ParticleList list;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Eigen::Vector2d x((i + 0.5) * d0, (j + 0.5) * d0);
      const bool inner = x.y() < inner_below_y_m;
      list.pos.push_back(x);
      list.type.push_back(ParticleType::fluid);
      list.phase.push_back(inner ? Phase::inner : Phase::plasma);
      list.mu.push_back(inner ? mu_in_Pa_s(p) : p.mu_out_Pa_s);
    }
  PlacementReport report;
  CoupledState s;
  s.particles = with_walls(p, channel, list, report);
  return s;
}

} // namespace rbc::coupled
