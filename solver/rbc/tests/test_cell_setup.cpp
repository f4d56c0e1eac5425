// Placement of the cell in the channel (counts, safe distance, phases), the angle measurement
// on rotated ellipses, and the spring model built from a shape file.
#include "solver/common/error.hpp"
#include "solver/membrane/polygon.hpp"
#include "solver/rbc/cell_measurement.hpp"
#include "solver/rbc/cell_placement.hpp"
#include "solver/rbc/coupled_step.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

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
// ellipse at 0.6 d0 and 64 at 0.8 d0, against the 75 its area holds.
TEST(CellPlacement, InnerFluidMatchesTheCellsArea) {
  CaseParameters p;
  const Channel c = make_channel(p);
  const auto r = ellipse(3.8e-6, 1.3e-6, 0.0);
  const auto shape = shape_of(r);
  const double band = 0.5 * rbc::membrane::perimeter(r) * p.d0_m;
  const long target = std::lround((rbc::membrane::signed_area(r) - band) / (p.d0_m * p.d0_m));
  for (const double safe : {0.6, 0.8}) {
    p.safe_distance_over_d0 = safe;
    PlacementReport rep;
    const CoupledState s = place_cell(p, c, shape, rep);
    EXPECT_EQ(rep.inner_target, target);
    EXPECT_EQ(rep.inner, target) << "safe distance " << safe;
    // Plasma keeps the safe distance; the inner fluid only the floor.
    const auto cell = s.membrane_positions(c.length_m);
    for (int i = 0; i < s.particles.size(); ++i) {
      if (s.particles.type[static_cast<std::size_t>(i)] != rbc::mps::ParticleType::fluid) continue;
      const double d = (cell.colwise() - s.particles.position_m.col(i)).colwise().norm().minCoeff();
      const bool inner = s.particles.phase[static_cast<std::size_t>(i)] == rbc::mps::Phase::inner;
      EXPECT_GE(d, (inner ? p.inner_min_distance_over_d0 : safe) * p.d0_m) << "particle " << i;
    }
  }
  // A floor that leaves too few sites keeps them all and no more.
  p.inner_min_distance_over_d0 = 0.95;
  PlacementReport sparse;
  place_cell(p, c, shape, sparse);
  EXPECT_LT(sparse.inner, target);
}

class InitialPacking : public ::testing::TestWithParam<bool> {};

// Packing counts the membrane as a neighbour whatever shifting_sees_membrane says for the steps
// (without it the sweeps piled fluid onto the membrane: max |n - n0|/n0 0.27 -> 0.79).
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
  // The removal near the membrane leaves inner particles with n far from n0 and close pairs:
  // packing must relax both, and converge (tiny last shifts).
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
