// Verification of the coupled step itself (solver/rbc/coupled_step.hpp, the solver rbc-run uses)
// on the plane flows that verify the MPS core (issue 4's cases 1, 2 and 4), in a channel with no
// cell: the monolithic velocity-pressure solve has its own viscous assembly, wall treatment and
// pressure gauge, so the core's verification (verification/mps) does not cover it.
//
// What it found (2026-12-21; numbers in verification/coupled/README.md):
//  - wall_velocity = "prescribed" (every wall layer at the wall speed, the archived full tier's
//    model) puts the effective no-slip plane beyond the wall plane: the bulk shear rate of plane
//    Couette flow is 2.8 % under 2 u0/D at the paper's d0 = 0.4 um, 2.1 % at 0.2985 um, 1.4 % at
//    0.2 um. "no_slip_extrapolated" (Morris, Fox & Zhu 1997, the core's treatment) removes it.
//  - with the default pressure_gauge_compressibility (2.5e-4) the pressure level is barely held:
//    with the adjoint gradient it pushes the sliding lattice rows about, the plain shear flow
//    carries cross-flow bursts of 10-11 % of u0 and its bulk shear rate swings by 3-4 % from step
//    to step at d0 = 0.4 and 0.2985 um, and at 0.2 um the level runs away (-441 Pa at the end of
//    this test, tens of kPa in longer runs). A level held near
//    zero (0.025) or a gradient that no level acts through ("difference") gives clean flows.
//
// Paper's fluid: rho = 1000 kg/m^3, mu_out = 1 mPa s, mu' = 5, walls at +-u0 = 1e-2 m/s, gap 20 um;
// a 12 d0 periodic strip, since the flows are uniform in x.
#include "solver/rbc/case_reader.hpp"
#include "solver/rbc/cell_placement.hpp"
#include "solver/rbc/coupled_step.hpp"
#include "verification/mps/analytic_channel_flows.hpp"
#include "verification/mps/channel_flow_fixture.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

using namespace rbc::coupled;
namespace analytic = rbc::mps::analytic;
using rbc::mps::verification::profile_error;

namespace {

/// The three lattices of Fig. 8 (x1, x1.8, x4 particles).
const double fig8_d0_m[] = {0.4e-6, 20e-6 / 67, 0.2e-6};

/// A plain-channel case: the defaults with `sets` (case-file syntax, as rbc-run --set takes them).
CaseParameters plain_channel_case(double d0_m, const std::vector<std::string>& sets) {
  CaseParameters p = read_case(std::nullopt, sets);
  p.d0_m = d0_m;
  p.channel_length_m = 12 * d0_m;
  return p;
}

const std::vector<std::string> quiet_no_slip = {"wall_velocity = \"no_slip_extrapolated\"",
                                                "pressure_gauge_compressibility = 0.025"};

double viscous_time_s(const CaseParameters& p) { // D^2 / nu
  return p.channel_height_m * p.channel_height_m * p.density_kg_m3 / p.mu_out_Pa_s;
}

/// The channel run from rest with the step the flow allows, with what a shear flow's quality is
/// judged by: the largest cross-flow speed, and the bulk shear rate once the start-up has decayed.
struct PlainChannelRun {
  CaseParameters p;
  Channel channel;
  CoupledState s;
  MembraneModel no_membrane;
  CoupledStep step;
  double max_abs_vy_m_s = 0;
  double shear_sum = 0, shear_sq = 0;
  long shear_samples = 0;

  PlainChannelRun(const CaseParameters& params, const Channel& ch, double inner_below_y_m)
      : p(params), channel(ch), s(place_plain_channel(p, channel, inner_below_y_m)), step(p, channel, no_membrane) {}

  void run_to(double t_end_s, double average_from_s) {
    while (s.time_s < t_end_s * (1 - 1e-12)) {
      step.advance(s, std::min(step.time_step(s), t_end_s - s.time_s));
      max_abs_vy_m_s = std::max(max_abs_vy_m_s, s.particles.velocity_m_s.row(1).cwiseAbs().maxCoeff());
      if (s.time_s >= average_from_s) {
        const double g = bulk_shear_ratio();
        shear_sum += g, shear_sq += g * g, ++shear_samples;
      }
    }
  }

  /// Shear rate of the middle half of the gap (least-squares slope of u_x(y) there) over the
  /// nominal (u_top - u_bottom) / D.
  [[nodiscard]] double bulk_shear_ratio() const {
    const auto& P = s.particles;
    double sy = 0, su = 0, syy = 0, syu = 0;
    int n = 0;
    for (int k = 0; k < P.size(); ++k) {
      const double y = P.position_m(1, k);
      if (P.type[static_cast<std::size_t>(k)] != rbc::mps::ParticleType::fluid || y < 0.25 * channel.height_m ||
          y > 0.75 * channel.height_m)
        continue;
      sy += y, su += P.velocity_m_s(0, k), syy += y * y, syu += y * P.velocity_m_s(0, k), ++n;
    }
    const double slope = (n * syu - sy * su) / (n * syy - sy * sy);
    return slope / ((channel.top_wall_speed_m_s - channel.bottom_wall_speed_m_s) / channel.height_m);
  }
  [[nodiscard]] double mean_shear_ratio() const { return shear_sum / static_cast<double>(shear_samples); }
  [[nodiscard]] double shear_ratio_std() const {
    const double m = mean_shear_ratio();
    return std::sqrt(std::max(0.0, shear_sq / static_cast<double>(shear_samples) - m * m));
  }
  [[nodiscard]] double mean_fluid_pressure_Pa() const {
    double sum = 0;
    int n = 0;
    for (int k = 0; k < s.particles.size(); ++k)
      if (s.particles.type[static_cast<std::size_t>(k)] == rbc::mps::ParticleType::fluid)
        sum += s.particles.pressure_Pa(k), ++n;
    return sum / n;
  }
};

struct SteadyCouette {
  double l2_of_u0, max_vy_of_u0, shear_ratio, shear_ratio_std, pressure_Pa;
};

/// Walls at +u0 (bottom) and -u0 (top) from t = 0, run to 20 D^2/nu; the shear rate is averaged over
/// the second half. The L2 error is that of the final profile against the linear one.
SteadyCouette steady_couette(double d0_m, const std::vector<std::string>& sets, const char* label) {
  const CaseParameters p = plain_channel_case(d0_m, sets);
  PlainChannelRun r(p, make_channel(p), -1.0);
  r.run_to(20 * viscous_time_s(p), 10 * viscous_time_s(p));
  const double H = r.channel.height_m, u0 = p.wall_speed_m_s;
  const auto e = profile_error(r.s.particles, [&](double y) { return analytic::couette_steady(y, H, u0, -u0); });
  const SteadyCouette c{e.l2 / u0, r.max_abs_vy_m_s / u0, r.mean_shear_ratio(), r.shear_ratio_std(),
                        r.mean_fluid_pressure_Pa()};
  std::printf("steady Couette, coupled step, %s, d0 = %.4g um, %ld steps: L2 error %.3e of u0, max |v_y| %.3e of u0, "
              "bulk shear rate / (2 u0/D) %.5f (std over steps %.5f), mean fluid pressure %.4g Pa\n",
              label, d0_m * 1e6, r.s.step, c.l2_of_u0, c.max_vy_of_u0, c.shear_ratio, c.shear_ratio_std, c.pressure_Pa);
  return c;
}

void expect_clean_couette(const SteadyCouette& c, double d0_m) {
  EXPECT_LT(c.l2_of_u0, 0.01) << "issue 4, case 1, d0 = " << d0_m;
  EXPECT_NEAR(c.shear_ratio, 1.0, 0.002) << "d0 = " << d0_m;
  EXPECT_LT(c.max_vy_of_u0, 0.01) << "d0 = " << d0_m;
}

} // namespace

TEST(CoupledPlaneFlows, SteadyCouetteNoSlipWallsQuietLevel) {
  for (double d0 : fig8_d0_m) expect_clean_couette(steady_couette(d0, quiet_no_slip, "no-slip walls, gauge 0.025"), d0);
}

TEST(CoupledPlaneFlows, SteadyCouetteNoSlipWallsDifferenceGradient) {
  const std::vector<std::string> sets = {"wall_velocity = \"no_slip_extrapolated\"", "pressure_gradient = \"difference\""};
  const double d0 = fig8_d0_m[0]; // the others as clean (2026-12-21), left out for CI time
  expect_clean_couette(steady_couette(d0, sets, "no-slip walls, difference gradient"), d0);
}

TEST(CoupledPlaneFlows, PrescribedWallSpeedLowersTheShearRate) {
  // With the level held quiet, the deficit is the wall treatment's alone. A 1-D reduction of the
  // MPS Laplacian on the lattice (rows at half-integer d0, r_e = 3.1 d0, 4 wall rows at the wall
  // speed) predicts 0.9739, 0.9804 and 0.9868; the particles measure 0.07-0.15 points less
  // (0.9724, 0.9793, 0.9861 on 2026-12-21).
  const double predicted[] = {0.9739, 0.9804, 0.9868};
  const std::vector<std::string> sets = {"wall_velocity = \"prescribed\"", "pressure_gauge_compressibility = 0.025"};
  for (int k = 0; k < 3; ++k) {
    const SteadyCouette c = steady_couette(fig8_d0_m[k], sets, "prescribed walls, gauge 0.025");
    EXPECT_NEAR(c.shear_ratio, predicted[k], 0.005) << "d0 = " << fig8_d0_m[k];
  }
}

TEST(CoupledPlaneFlows, KnownFailureDefaultsMissIssue4Bound) {
  // The defaults of the archived full tier. A strict known failure: the plain shear flow is not
  // clean with them, and this test fails when it becomes clean (the defaults changed: update
  // verification/coupled/README.md and case_parameters.cpp's descriptions).
  for (double d0 : {fig8_d0_m[0], fig8_d0_m[2]}) { // x1.8 alike (2026-12-21), left out for CI time
    const SteadyCouette c = steady_couette(d0, {}, "defaults");
    EXPECT_TRUE(c.l2_of_u0 > 0.01 || c.max_vy_of_u0 > 0.05) << "d0 = " << d0 << ": the defaults now give a clean flow";
  }
}

TEST(CoupledPlaneFlows, StartUpCouetteAgainstFourierSeries) {
  // Issue 4, case 2: bottom wall at rest, top wall at u0 from t = 0; dt = 1e-3 D^2/nu resolves the
  // transient (implicit Euler is first order in time).
  CaseParameters p = plain_channel_case(0.4e-6, quiet_no_slip);
  const double nu = p.mu_out_Pa_s / p.density_kg_m3, tau = viscous_time_s(p);
  p.dt_max_s = 1e-3 * tau;
  Channel channel = make_channel(p);
  channel.bottom_wall_speed_m_s = 0.0;
  channel.top_wall_speed_m_s = p.wall_speed_m_s;
  PlainChannelRun r(p, channel, -1.0);
  for (double f : {0.01, 0.03, 0.1, 0.3}) {
    r.run_to(f * tau, tau);
    const double t = r.s.time_s, u0 = p.wall_speed_m_s;
    const auto e = profile_error(r.s.particles, [&](double y) {
      return analytic::couette_startup(y, t, channel.height_m, u0, nu);
    });
    std::printf("start-up Couette, coupled step, no-slip walls, gauge 0.025, t = %.2f D^2/nu (%ld steps): L2 error "
                "%.3e of u0, max %.3e\n",
                f, r.s.step, e.l2 / u0, e.max / u0);
    EXPECT_LT(e.l2 / u0, 0.01) << "t = " << f << " D^2/nu";
  }
}

TEST(CoupledPlaneFlows, TwoLayerCouetteAtTheCellsViscosityRatio) {
  // Issue 4, case 4: inner fluid (mu' = 5) below mid-gap, plasma above; the pairwise harmonic-mean
  // viscosity carries the shear stress across the interface.
  const CaseParameters p = plain_channel_case(0.4e-6, quiet_no_slip);
  const Channel channel = make_channel(p);
  const double H = channel.height_m, u0 = p.wall_speed_m_s, mu_in = p.viscosity_ratio * p.mu_out_Pa_s;
  PlainChannelRun r(p, channel, 0.5 * H);
  r.run_to(10 * viscous_time_s(p), 10 * viscous_time_s(p));
  const auto e = profile_error(r.s.particles, [&](double y) {
    return analytic::two_layer_couette(y, H, 0.5 * H, mu_in, p.mu_out_Pa_s, u0, -u0);
  });
  std::printf("two-layer Couette mu' = %.3g, coupled step, no-slip walls, gauge 0.025: L2 error %.3e of u0, max %.3e, "
              "max |v_y| %.3e of u0\n",
              p.viscosity_ratio, e.l2 / u0, e.max / u0, r.max_abs_vy_m_s / u0);
  EXPECT_LT(e.l2 / u0, 0.02); // issue 4, case 4
}
