// Case 6: incompressibility and particle order over 1e4 steps of plane shear flow.
// Paper parameters (d0 = 0.4 um, u0 = 1e-2 m/s, mu = 1 mPa s, Courant 1: dt = 4e-5 s) on a
// reduced domain (12 x 20 fluid particles, gap 8 um, so gamma_dot t = 1000 after 1e4 steps) to
// keep CI time low. The fluid starts on a lattice jittered by +-0.1 d0 (seeded) so the test
// starts from a disordered state rather than sliding perfect rows.
//
// Particle shifting (beta = 0.1, cap 0.05 d0) is on: without it the same run (even without the
// jitter) loses order after ~2,000 steps (max |n - n0|/n0 > 0.5, fluid particles entering the
// wall layers by 1.3 d0), measured while building this test; see BENCHMARKS.md.
#include "verification/mps/analytic_channel_flows.hpp"
#include "verification/mps/channel_flow_fixture.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

using namespace rbc::mps;
using namespace rbc::mps::verification;

TEST(Verification, IncompressibilityOverTenThousandShearSteps) {
  auto s = paper_channel(20, 12);
  s.channel.d0_m = paper_d0_m;
  s.channel.bottom_wall_velocity_m_s = Eigen::Vector2d(paper_u0_m_s, 0.0);
  s.channel.top_wall_velocity_m_s = Eigen::Vector2d(-paper_u0_m_s, 0.0);
  s.shifting = ShiftingSettings{0.1, 0.05};
  ChannelFlow flow(s);
  auto& p = flow.particles();
  const double d0 = s.channel.d0_m;
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> jitter(-0.1 * d0, 0.1 * d0);
  for (int k = 0; k < p.size(); ++k)
    if (is_mobile(p.type[static_cast<std::size_t>(k)])) p.position_m.col(k) += Eigen::Vector2d(jitter(rng), jitter(rng));

  const double H = flow.lattice().gap_m();
  const double n0 = flow.pressure_kernel().n0;
  const long steps = 10000, settle = 100;
  double dn_initial = 0.0, dn_after_settle = 0.0, min_pair = 1e9, y_min = 1e9, y_max = -1e9;
  for (long step = 0; step < steps; ++step) {
    flow.step();
    double dn = 0.0;
    for (int k = 0; k < p.size(); ++k) {
      if (!is_mobile(p.type[static_cast<std::size_t>(k)])) continue;
      dn = std::max(dn, std::abs(p.number_density[k] - n0) / n0);
      y_min = std::min(y_min, p.position_m(1, k));
      y_max = std::max(y_max, p.position_m(1, k));
    }
    (step < settle ? dn_initial : dn_after_settle) = std::max(step < settle ? dn_initial : dn_after_settle, dn);
    for (const auto& pr : flow.neighbours().pairs()) min_pair = std::min(min_pair, pr.distance_m);
  }
  const auto e = profile_error(p, [&](double y) { return analytic::couette_steady(y, H, paper_u0_m_s, -paper_u0_m_s); });
  std::printf("shear, %ld steps (dt = %.2e s, gamma_dot t = %.0f), %d particles:\n"
              "  max |n - n0|/n0: first %ld steps %.3e, afterwards %.3e\n"
              "  min pair distance %.3f d0; fluid y range [%.3f d0, H - %.3f d0] (walls at 0 and H)\n"
              "  Couette profile at the end: L2 error %.3e of u0, max |v_y| %.3e of u0\n",
              steps, flow.last_time_step().dt_s, 2.0 * paper_u0_m_s / H * flow.time_s(), p.size(), settle, dn_initial,
              dn_after_settle, min_pair / d0, y_min / d0, (H - y_max) / d0, e.l2 / paper_u0_m_s, e.max_abs_vy / paper_u0_m_s);
  EXPECT_LT(dn_after_settle, 0.05);              // bounded density deviation, no voids or clusters
  EXPECT_GT(min_pair, 0.6 * d0);                 // no clustering
  EXPECT_GT(y_min, 0.25 * d0);                   // no wall penetration
  EXPECT_LT(y_max, H - 0.25 * d0);
  EXPECT_LT(e.l2 / paper_u0_m_s, 0.01);          // and the flow is still the right one
}
