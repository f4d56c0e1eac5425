// Placement of the cell in the channel (counts, safe distance, phases), the angle measurement
// on rotated ellipses, and the spring model built from a shape file.
#include "solver/common/error.hpp"
#include "solver/membrane/polygon.hpp"
#include "solver/rbc/cell_measurement.hpp"
#include "solver/rbc/cell_placement.hpp"
#include "solver/rbc/coupled_step.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

using namespace rbc::coupled;
constexpr double pi = std::numbers::pi;

namespace {
Eigen::Matrix2Xd ellipse(double a, double b, double angle, int n = 48, Eigen::Vector2d c = {0, 0}) {
  Eigen::Matrix2Xd r(2, n);
  for (int k = 0; k < n; ++k) {
    const double t = 2 * pi * k / n;
    const Eigen::Vector2d q(a * std::cos(t), b * std::sin(t));
    r.col(k) = c + Eigen::Rotation2Dd(angle) * q;
  }
  return r;
}
rbc::membrane::ShapeFile shape_of(const Eigen::Matrix2Xd& r) {
  return {r, rbc::membrane::turning_angles(r)};
}
} // namespace

TEST(LineAngle, MapsIntoHalfOpenInterval) {
  EXPECT_NEAR(line_angle(0.3), 0.3, 1e-15);
  EXPECT_NEAR(line_angle(pi / 2), pi / 2, 1e-15);
  EXPECT_NEAR(line_angle(-pi / 2), pi / 2, 1e-15);
  EXPECT_NEAR(line_angle(2.0), 2.0 - pi, 1e-15);
  EXPECT_NEAR(line_angle(-2.0), pi - 2.0, 1e-15);
  EXPECT_NEAR(line_angle(7 * pi + 0.1), 0.1, 1e-12);
}

TEST(CellMeasurement, LongitudinalAxisOfRotatedEllipses) {
  for (double phi : {0.0, 0.3, -0.7, 1.2, -1.5, 2.5, pi / 2 - 1e-3, -pi / 2 + 1e-3}) {
    const auto r = ellipse(3.8e-6, 1.3e-6, phi, 48, {1e-5, 2e-5});
    EXPECT_NEAR(longitudinal_axis_angle(r), line_angle(phi), 1e-10) << phi;
  }
}

TEST(CellMeasurement, TaylorDeformationOfEllipsesAndCircle) {
  // Exact for an ellipse at any angle and place; a 48-gon's moments are those of the ellipse
  // through its vertices to O(1/N^2), which moves D far less than the tolerance below.
  for (double phi : {0.0, 0.4, -1.3, pi / 2}) {
    EXPECT_NEAR(taylor_deformation(ellipse(3.8e-6, 1.3e-6, phi, 480, {1e-5, -2e-5})), (3.8 - 1.3) / (3.8 + 1.3), 1e-4)
        << phi;
    EXPECT_NEAR(taylor_deformation(ellipse(1.3e-6, 3.8e-6, phi, 480)), (3.8 - 1.3) / (3.8 + 1.3), 1e-4) << phi;
  }
  EXPECT_NEAR(taylor_deformation(ellipse(2e-6, 2e-6, 0.3, 48)), 0.0, 1e-12);
  // A 4 x 2 rectangle: second moments 2*64/12 and 4*8/12, ratio 4, so a/b = 2 and D = 1/3.
  Eigen::Matrix2Xd rect(2, 4);
  rect << 0, 4, 4, 0, 0, 0, 2, 2;
  EXPECT_NEAR(taylor_deformation(rect), 1.0 / 3.0, 1e-12);
}

TEST(CellMeasurement, SecondMomentOfRectangle) {
  Eigen::Matrix2Xd r(2, 4);
  r << 0, 4, 4, 0, 0, 0, 2, 2; // 4 x 2, counter-clockwise
  const Eigen::Matrix2d m = central_second_moment(r);
  EXPECT_NEAR(m(0, 0), 2.0 * 64 / 12, 1e-12); // ∫x'^2 dA = h b^3 / 12
  EXPECT_NEAR(m(1, 1), 4.0 * 8 / 12, 1e-12);
  EXPECT_NEAR(m(0, 1), 0.0, 1e-12);
}

TEST(CellMeasurement, MarkerAngleFollowsRotation) {
  for (double phi : {0.1, 0.4, 1.4, 2.0, -2.9}) {
    const auto r = ellipse(3.0e-6, 1.0e-6, phi);
    EXPECT_NEAR(marker_angle(r, 0), line_angle(phi), 1e-12) << phi; // particle 0 at the end of the long axis
    EXPECT_NEAR(marker_angle(r, 12), line_angle(phi + pi / 2), 1e-12) << phi;
  }
}

TEST(CellMeasurement, InsidePolygonAndUnwrap) {
  const auto r = ellipse(2.0, 1.0, 0.0);
  EXPECT_TRUE(inside_polygon(r, {0.0, 0.0}));
  EXPECT_TRUE(inside_polygon(r, {1.9, 0.0}));
  EXPECT_FALSE(inside_polygon(r, {2.1, 0.0}));
  EXPECT_FALSE(inside_polygon(r, {0.0, 1.05}));
  Eigen::Matrix2Xd wrapped = ellipse(2.0, 1.0, 0.0, 48, {9.5, 5.0});
  for (Eigen::Index k = 0; k < wrapped.cols(); ++k) wrapped(0, k) = std::fmod(wrapped(0, k), 10.0);
  const auto un = unwrap_periodic(wrapped, 10.0);
  EXPECT_NEAR(rbc::membrane::signed_area(un), pi * 2.0, 0.05);
}

TEST(CellPlacement, CountsPhasesAndSafeDistance) {
  CaseParameters p;
  const Channel c = make_channel(p);
  const auto shape = shape_of(ellipse(3.8e-6, 1.3e-6, 0.0));
  PlacementReport rep;
  const CoupledState s = place_cell(p, c, shape, rep);
  EXPECT_EQ(rep.membrane, 48);
  EXPECT_EQ(rep.plasma + rep.inner + rep.removed, 50 * 50); // every lattice site accounted for
  EXPECT_EQ(rep.wall, 2 * 2 * 50);
  EXPECT_EQ(rep.dummy, 2 * 2 * 50);
  EXPECT_EQ(s.particles.size(), rep.plasma + rep.inner + rep.membrane + rep.wall + rep.dummy);
  EXPECT_GE(rep.closest_fluid_to_membrane_m, p.inner_min_distance_over_d0 * p.d0_m);
  const double area = pi * 3.8e-6 * 1.3e-6;
  EXPECT_LE(rep.inner, area / (p.d0_m * p.d0_m));
  EXPECT_GE(rep.inner, area / (p.d0_m * p.d0_m) - rep.removed);
  const auto cell = s.membrane_positions(c.length_m);
  EXPECT_NEAR(rbc::membrane::centroid(cell).x(), 10e-6, 1e-12);
  EXPECT_NEAR(rbc::membrane::centroid(cell).y(), 10e-6, 1e-12);
  int inner = 0;
  for (int i = 0; i < s.particles.size(); ++i) {
    if (s.particles.type[static_cast<std::size_t>(i)] != rbc::mps::ParticleType::fluid) continue;
    const bool in = inside_polygon(cell, s.particles.position_m.col(i));
    EXPECT_EQ(in, s.particles.phase[static_cast<std::size_t>(i)] == rbc::mps::Phase::inner);
    EXPECT_DOUBLE_EQ(s.particles.viscosity_Pa_s(i), in ? 5e-3 : 1e-3);
    inner += in;
    EXPECT_GE((cell.colwise() - s.particles.position_m.col(i)).colwise().norm().minCoeff(), 0.6 * p.d0_m);
  }
  EXPECT_EQ(inner, rep.inner);
  EXPECT_EQ(s.inner_count, rep.inner);
  EXPECT_DOUBLE_EQ(s.particles.viscosity_Pa_s(s.membrane[0]), 3e-3); // arithmetic mean of 1 and 5 mPa s
  EXPECT_NEAR(s.area0_m2, rbc::membrane::signed_area(shape.r_m), 1e-24);
}

TEST(CellPlacement, CellThatDoesNotFitIsRefused) {
  CaseParameters p;
  p.channel_height_m = 4e-6;
  const Channel c = make_channel(p);
  PlacementReport rep;
  try {
    place_cell(p, c, shape_of(ellipse(3.8e-6, 2.5e-6, 0.0)), rep);
    FAIL() << "accepted a cell higher than the channel";
  } catch (const rbc::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not fit"), std::string::npos);
  }
}

TEST(CellPlacement, ChannelMustBeWholeMultipleOfSpacing) {
  CaseParameters p;
  p.channel_length_m = 20.1e-6;
  EXPECT_THROW(make_channel(p), rbc::InputError);
}

TEST(MembraneModel, ReferenceLengthsAndAnglesFromTheFile) {
  CaseParameters p;
  const auto r = ellipse(3.8e-6, 1.3e-6, 0.0);
  const auto shape = shape_of(r);
  p.alpha = 0.5;
  MembraneModel m = make_membrane_model(p, shape);
  EXPECT_NEAR((m.stretch.l0_m - rbc::membrane::element_lengths(r)).norm(), 0.0, 1e-20);
  EXPECT_NEAR((m.bending.reference_angle_rad - 0.5 * shape.theta0_rad).norm(), 0.0, 1e-15); // Eq. (5)
  EXPECT_NEAR(m.stretch.k_L_N, 10 * m.bending.k_B_N, 1e-22);
  p.natural_state = "uniform";
  p.theta0_uniform_rad = 2 * pi / 48;
  m = make_membrane_model(p, shape);
  EXPECT_NEAR(m.bending.reference_angle_rad.maxCoeff(), 2 * pi / 48, 1e-15);
  EXPECT_NEAR(m.bending.reference_angle_rad.minCoeff(), 2 * pi / 48, 1e-15);
}

// The inner fluid keeps its area's share of lattice sites, the membrane's line taking a band d0
// wide, whatever the plasma's safe distance; a fixed cut would keep 76 inner sites of this
// ellipse at 0.6 d0 and 64 at 0.8 d0, against the 75.5 its area holds.
struct LatticeSite {
  Eigen::Vector2d x;
  double distance_m;
  bool inside;
};
std::vector<LatticeSite> lattice_sites(const Channel& c, const Eigen::Matrix2Xd& cell) {
  std::vector<LatticeSite> sites;
  const int nx = static_cast<int>(std::lround(c.length_m / c.d0_m)), ny = static_cast<int>(std::lround(c.height_m / c.d0_m));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Eigen::Vector2d x((i + 0.5) * c.d0_m, (j + 0.5) * c.d0_m);
      sites.push_back({x, (cell.colwise() - x).colwise().norm().minCoeff(), inside_polygon(cell, x)});
    }
  return sites;
}

TEST(CellPlacement, InnerFluidTakesItsAreasShareFarthestFromTheMembrane) {
  CaseParameters p;
  const Channel c = make_channel(p);
  const auto r = ellipse(3.8e-6, 1.3e-6, 0.0);
  const auto shape = shape_of(r);
  const double band = 0.5 * rbc::membrane::perimeter(r) * p.d0_m;
  const double share = (rbc::membrane::signed_area(r) - band) / (p.d0_m * p.d0_m);
  for (const double safe : {0.6, 0.8}) {
    p.safe_distance_over_d0 = safe;
    PlacementReport rep;
    const CoupledState s = place_cell(p, c, shape, rep);
    EXPECT_NEAR(rep.inner_share, share, 1e-9);
    // 72 sites lie beyond 0.65 d0, then 4 mirror images at 0.6406 d0: taking all four (76) is
    // nearer the share (75.5) than taking none (72).
    EXPECT_EQ(rep.inner, 76) << "safe distance " << safe;
    const auto cell = s.membrane_positions(c.length_m);
    double nearest_inner = 1e9;
    std::vector<Eigen::Vector2d> inner;
    for (int i = 0; i < s.particles.size(); ++i) {
      if (s.particles.type[static_cast<std::size_t>(i)] != rbc::mps::ParticleType::fluid) continue;
      const Eigen::Vector2d x = s.particles.position_m.col(i);
      const double d = (cell.colwise() - x).colwise().norm().minCoeff();
      if (s.particles.phase[static_cast<std::size_t>(i)] == rbc::mps::Phase::inner) {
        nearest_inner = std::min(nearest_inner, d);
        inner.push_back(x);
      }
    }
    // Farthest first: every inside site left empty is nearer the membrane than every inner particle.
    int outside_kept = 0;
    for (const auto& site : lattice_sites(c, cell)) {
      if (!site.inside) {
        outside_kept += site.distance_m >= safe * p.d0_m;
        continue;
      }
      const bool used = std::any_of(inner.begin(), inner.end(), [&](const Eigen::Vector2d& x) { return x == site.x; });
      if (!used) {
        EXPECT_LT(site.distance_m, nearest_inner) << "empty inside site at " << site.x.transpose();
      }
    }
    EXPECT_GE(nearest_inner, p.inner_min_distance_over_d0 * p.d0_m);
    // Plasma: exactly the outside sites beyond the safe distance.
    EXPECT_EQ(rep.plasma, outside_kept) << "safe distance " << safe;
    // The ellipse is centred on a lattice vertex, so the inner fluid is mirror-symmetric.
    const Eigen::Vector2d centre(c.length_m / 2, c.height_m / 2);
    for (const auto& x : inner)
      for (const Eigen::Vector2d& m : {Eigen::Vector2d(2 * centre.x() - x.x(), x.y()), Eigen::Vector2d(x.x(), 2 * centre.y() - x.y())})
        EXPECT_TRUE(std::any_of(inner.begin(), inner.end(), [&](const Eigen::Vector2d& y) { return (y - m).norm() < 1e-12; }))
            << "no mirror image of the inner particle at " << x.transpose();
  }
  // A floor that leaves too few sites keeps every site that clears it.
  p.inner_min_distance_over_d0 = 0.95;
  PlacementReport sparse;
  const CoupledState s = place_cell(p, c, shape, sparse);
  int clear = 0;
  for (const auto& site : lattice_sites(c, s.membrane_positions(c.length_m)))
    clear += site.inside && site.distance_m >= 0.95 * p.d0_m;
  EXPECT_LT(clear, share);
  EXPECT_EQ(sparse.inner, clear);
  EXPECT_NE(sparse.text().find("WARNING"), std::string::npos);
  // A floor that leaves none is an input error naming the key.
  p.inner_min_distance_over_d0 = 1.0;
  const auto small = shape_of(ellipse(0.6e-6, 0.5e-6, 0.0, 12)); // no site 1 d0 from its membrane
  try {
    place_cell(p, c, small, sparse);
    ADD_FAILURE() << "a cell without inner sites was accepted";
  } catch (const rbc::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inner_min_distance_over_d0"), std::string::npos) << e.what();
  }
}

TEST(CellPlacement, ClockwisePolygonIsRefused) {
  CaseParameters p;
  const Channel c = make_channel(p);
  Eigen::Matrix2Xd r = ellipse(3.8e-6, 1.3e-6, 0.0);
  r = r.rowwise().reverse().eval();
  PlacementReport rep;
  EXPECT_THROW(place_cell(p, c, shape_of(r), rep), rbc::InputError);
}

// What the share is for: after packing, the inner fluid's mean number density sits at n0
// (measured +1.5 % with 76 particles for a share of 75.5), where a fixed cut at 0.8 d0 (64
// particles) leaves it 15 % low.
TEST(PackedPlacement, AreasShareStartsTheInnerFluidAtN0) {
  CaseParameters p;
  const Channel c = make_channel(p);
  const auto shape = shape_of(ellipse(3.8e-6, 1.3e-6, 0.0));
  const MembraneModel model = make_membrane_model(p, shape);
  const auto packed_mean_deviation = [&](const CaseParameters& q) {
    PlacementReport rep;
    CoupledState s = place_cell(q, c, shape, rep);
    CoupledStep step(q, c, model);
    return step.pack(s, 300).inner_mean_deviation_after;
  };
  EXPECT_LT(std::abs(packed_mean_deviation(p)), 0.02);
  CaseParameters fixed_cut = p;
  fixed_cut.inner_min_distance_over_d0 = 0.8;
  EXPECT_LT(packed_mean_deviation(fixed_cut), -0.10);
}

class InitialPacking : public ::testing::TestWithParam<bool> {};

// Packing counts the membrane as a neighbour whatever shifting_sees_membrane says for the steps
// (without it the sweeps piled fluid onto the membrane: max |n - n0|/n0 0.27 -> 0.79, measured
// with the fixed 0.6 d0 cut of the placement before 2026-12-14).
TEST_P(InitialPacking, RelaxesTheGapsWithoutMovingAnythingAcrossTheMembrane) {
  CaseParameters p;
  p.shifting_sees_membrane = GetParam();
  const Channel c = make_channel(p);
  const auto shape = shape_of(ellipse(3.8e-6, 1.3e-6, 0.0));
  PlacementReport rep;
  CoupledState s = place_cell(p, c, shape, rep);
  const CoupledState placed = s;
  const MembraneModel model = make_membrane_model(p, shape);
  CoupledStep step(p, c, model);
  const PackingReport r = step.pack(s, 300);
  // The sites left empty next to the membrane leave inner particles with n far from n0 and
  // close pairs: packing must relax both, and converge (tiny last shifts).
  EXPECT_GT(r.inner_max_deviation_before, 0.2);
  EXPECT_LT(r.inner_max_deviation_after, 0.5 * r.inner_max_deviation_before);
  EXPECT_GT(r.min_pair_distance_after_m, r.min_pair_distance_before_m);
  EXPECT_LT(r.largest_last_shift_m, 1e-2 * p.d0_m);
  const auto cell = s.membrane_positions(c.length_m);
  for (int i = 0; i < s.particles.size(); ++i) {
    const auto t = s.particles.type[static_cast<std::size_t>(i)];
    if (t != rbc::mps::ParticleType::fluid) {
      // Membrane, walls and dummies stay exactly where they were.
      EXPECT_EQ(s.particles.position_m.col(i), placed.particles.position_m.col(i)) << "particle " << i;
      continue;
    }
    const bool inner = s.particles.phase[static_cast<std::size_t>(i)] == rbc::mps::Phase::inner;
    EXPECT_EQ(inside_polygon(cell, s.particles.position_m.col(i)), inner) << "particle " << i;
    EXPECT_GE(s.particles.position_m(1, i), 0.0);
    EXPECT_LE(s.particles.position_m(1, i), c.height_m);
  }
  EXPECT_EQ(s.particles.velocity_m_s, placed.particles.velocity_m_s); // positions only
}
INSTANTIATE_TEST_SUITE_P(ShiftingSeesMembrane, InitialPacking, ::testing::Bool());
