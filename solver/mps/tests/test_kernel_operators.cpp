// Lattice constants against the reference table, and the exactness properties of the MPS
// operators on the lattice that the constants are computed from.
#include "solver/mps/channel_lattice.hpp"
#include "solver/mps/kernel.hpp"
#include "solver/mps/neighbour_search.hpp"
#include "solver/mps/operators.hpp"

#include "solver/common/error.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace rbc::mps;

namespace {
constexpr double d0 = 0.4e-6;

struct LatticeFixture {
  ChannelSpec spec;
  Particles p;
  NeighbourSearch search;
  explicit LatticeFixture(double cutoff_over_d0)
      : spec([] {
          ChannelSpec s;
          s.d0_m = d0;
          s.cells_x = 24;
          s.fluid_layers = 16;
          return s;
        }()),
        p(ChannelLattice(spec).build()), search(cutoff_over_d0 * d0, spec.cells_x * d0) {
    search.rebuild(p.position_m);
  }
  // Particles whose whole stencil lies away from the periodic seam and the outer dummy rows.
  [[nodiscard]] bool interior(int k, double re) const {
    const double x = p.position_m(0, k), y = p.position_m(1, k);
    const double length = spec.cells_x * d0;
    return x > re && x < length - re && y > -1.0 * d0 && y < (spec.fluid_layers + 1) * d0;
  }
};
} // namespace

TEST(KernelConstants, MatchReferenceTable) {
  const auto k21 = KernelConstants::from_square_lattice(1.0, 2.1);
  const auto k31 = KernelConstants::from_square_lattice(1.0, 3.1);
  const auto k40 = KernelConstants::from_square_lattice(1.0, 4.0);
  std::printf("r_e=2.1: n0=%.6f lambda=%.6f; r_e=3.1: n0=%.6f lambda=%.6f; r_e=4.0: n0=%.6f lambda=%.6f\n", k21.n0,
              k21.lambda_m2, k31.n0, k31.lambda_m2, k40.n0, k40.lambda_m2);
  EXPECT_NEAR(k21.n0, 6.5397, 5e-5);
  EXPECT_NEAR(k21.lambda_m2, 1.3884, 5e-5);
  EXPECT_NEAR(k31.n0, 18.9764, 5e-5);
  EXPECT_NEAR(k31.lambda_m2, 2.4485, 5e-5);
  EXPECT_NEAR(k40.n0, 35.6092, 5e-5);
  EXPECT_NEAR(k40.lambda_m2, 3.7071, 5e-5);
  // lambda scales with d0^2, n0 not at all.
  const auto k = KernelConstants::from_square_lattice(d0, 2.1);
  EXPECT_NEAR(k.n0, k21.n0, 1e-12);
  EXPECT_NEAR(k.lambda_m2 / (d0 * d0), k21.lambda_m2, 1e-9);
  // The continuum value r_e^2/6 is far off on the lattice (why it is not used).
  EXPECT_GT(std::abs(2.1 * 2.1 / 6.0 - k21.lambda_m2) / k21.lambda_m2, 0.4);
}

TEST(KernelConstants, RejectsBadInput) {
  EXPECT_THROW((void)KernelConstants::from_square_lattice(0.0, 2.1), rbc::InputError);
  EXPECT_THROW((void)KernelConstants::from_square_lattice(d0, 0.9), rbc::InputError);
}

TEST(Operators, NumberDensityOfLatticeIsN0EverywhereUpToTheWalls) {
  LatticeFixture f(3.1);
  const auto k = KernelConstants::from_square_lattice(d0, 2.1);
  const auto n = number_density(f.p.size(), f.search.pairs(), k);
  double worst = 0.0;
  for (int i = 0; i < f.p.size(); ++i)
    if (f.p.type[static_cast<std::size_t>(i)] != ParticleType::dummy) worst = std::max(worst, std::abs(n[i] - k.n0) / k.n0);
  std::printf("max |n - n0|/n0 over fluid and wall particles of the initial lattice: %.3e\n", worst);
  EXPECT_LT(worst, 1e-12);
}

TEST(Operators, LaplacianOfQuadraticIsExactWithLatticeLambda) {
  for (double re : {2.1, 3.1}) {
    LatticeFixture f(re);
    const auto k = KernelConstants::from_square_lattice(d0, re);
    // phi = a x^2 + b x y + c y^2 + linear terms: lap phi = 2a + 2c.
    const double a = 3.0e12, b = -1.7e12, c = 0.9e12;
    Eigen::VectorXd phi(f.p.size());
    for (int i = 0; i < f.p.size(); ++i) {
      const double x = f.p.position_m(0, i), y = f.p.position_m(1, i);
      phi[i] = a * x * x + b * x * y + c * y * y + 2.0e6 * x - 1.0e6 * y + 5.0;
    }
    const auto lap = laplacian(phi, f.search.pairs(), k);
    double worst = 0.0;
    int checked = 0;
    for (int i = 0; i < f.p.size(); ++i) {
      if (!f.interior(i, k.radius_m)) continue;
      ++checked;
      worst = std::max(worst, std::abs(lap[i] - 2.0 * (a + c)) / (2.0 * (a + c)));
    }
    std::printf("r_e=%.1f: Laplacian of a quadratic, max relative error %.3e over %d particles\n", re, worst, checked);
    EXPECT_GT(checked, 100);
    EXPECT_LT(worst, 1e-9);
    // With the continuum lambda the same test is off by tens of percent.
    KernelConstants continuum = k;
    continuum.lambda_m2 = k.radius_m * k.radius_m / 6.0;
    const auto lap_c = laplacian(phi, f.search.pairs(), continuum);
    int probe = 0;
    while (!f.interior(probe, k.radius_m)) ++probe;
    EXPECT_GT(std::abs(lap_c[probe] - 2.0 * (a + c)) / (2.0 * (a + c)), 0.1);
  }
}

TEST(Operators, GradientOfLinearFieldIsExact) {
  LatticeFixture f(2.1);
  const auto k = KernelConstants::from_square_lattice(d0, 2.1);
  const Eigen::Vector2d g(2.5e6, -4.0e6);
  Eigen::VectorXd phi(f.p.size());
  for (int i = 0; i < f.p.size(); ++i) phi[i] = g.dot(f.p.position_m.col(i)) + 7.0;
  const auto plain = gradient(phi, f.search.pairs(), k);
  // Dummy particles carry no pressure: keep the test to particles that see none.
  const auto repulsive = pressure_gradient(phi, f.p.type, f.search.pairs(), k);
  double worst_plain = 0.0, worst_rep = 0.0;
  for (int i = 0; i < f.p.size(); ++i) {
    if (!f.interior(i, k.radius_m) || f.p.position_m(1, i) < 2.0 * d0 ||
        f.p.position_m(1, i) > (f.spec.fluid_layers - 2) * d0)
      continue;
    worst_plain = std::max(worst_plain, (plain.col(i) - g).norm() / g.norm());
    worst_rep = std::max(worst_rep, (repulsive.col(i) - g).norm() / g.norm());
  }
  std::printf("gradient of a linear field: max relative error plain %.3e, p_hat=min form %.3e\n", worst_plain, worst_rep);
  EXPECT_LT(worst_plain, 1e-9);
  EXPECT_LT(worst_rep, 1e-9);
}

TEST(Operators, DivergenceOfLinearFieldIsExact) {
  LatticeFixture f(2.1);
  const auto k = KernelConstants::from_square_lattice(d0, 2.1);
  Eigen::Matrix2Xd u(2, f.p.size());
  for (int i = 0; i < f.p.size(); ++i) {
    const double x = f.p.position_m(0, i), y = f.p.position_m(1, i);
    u.col(i) = Eigen::Vector2d(3.0e3 * x + 1.0e3 * y, 2.0e3 * x - 0.5e3 * y);
  }
  const auto div = divergence(u, f.search.pairs(), k);
  double worst = 0.0;
  for (int i = 0; i < f.p.size(); ++i)
    if (f.interior(i, k.radius_m)) worst = std::max(worst, std::abs(div[i] - 2.5e3) / 2.5e3);
  EXPECT_LT(worst, 1e-9);
}

TEST(Operators, PressureGradientRepelsForUniformPressure) {
  // A particle pushed towards a neighbour sees a gradient pointing at it even for a constant
  // pressure: p_hat = min makes each term non-negative along r_ij.
  Particles p;
  p.resize(3);
  p.position_m << 0.0, 1.0, 2.1, 0.0, 0.0, 0.0;
  p.position_m *= d0;
  p.type = {ParticleType::fluid, ParticleType::fluid, ParticleType::fluid};
  NeighbourSearch s(3.1 * d0, 20 * d0);
  s.rebuild(p.position_m);
  const auto k = KernelConstants::from_square_lattice(d0, 2.1);
  Eigen::VectorXd phi(3);
  phi << 1.0, 2.0, 1.0;
  const auto g = pressure_gradient(phi, p.type, s.pairs(), k);
  EXPECT_GT(g(0, 0), 0.0);   // particle 0 pushed away from the high-pressure neighbour (-x)
  EXPECT_LT(g(0, 2), 0.0);   // particle 2 pushed the other way
}

TEST(Operators, PairViscosityIsHarmonicMean) {
  EXPECT_DOUBLE_EQ(pair_viscosity(1e-3, 1e-3), 1e-3);
  EXPECT_NEAR(pair_viscosity(1e-3, 5e-3), 2.0 * 5e-6 / 6e-3, 1e-15);
  EXPECT_DOUBLE_EQ(pair_viscosity(1e-3, 5e-3), pair_viscosity(5e-3, 1e-3));
}
