// Verification of the MPS core against analytic channel flows (issue 4, cases 1-5). Each case
// prints its error against the analytic solution. Physical parameters are the paper's
// (d0 = 0.4 um, gap 20 um, mu = 1 mPa s, u0 = 1e-2 m/s, Courant 1 unless a transient needs a
// smaller step); the domain is a 12 d0 periodic strip because the flows are uniform in x.
#include "verification/mps/analytic_channel_flows.hpp"
#include "verification/mps/channel_flow_fixture.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

using namespace rbc::mps;
using namespace rbc::mps::verification;

TEST(Verification, SteadyPlaneCouette) {
  // Case 1: walls at +u0 (bottom) and -u0 (top), started from rest, run to 10 H^2/nu.
  auto s = paper_channel();
  s.channel.bottom_wall_velocity_m_s = Eigen::Vector2d(paper_u0_m_s, 0.0);
  s.channel.top_wall_velocity_m_s = Eigen::Vector2d(-paper_u0_m_s, 0.0);
  ChannelFlow flow(s);
  const double H = flow.lattice().gap_m();
  const double nu = paper_mu_Pa_s / paper_rho_kg_m3;
  flow.run(10.0 * H * H / nu);
  const auto e = profile_error(flow.particles(), [&](double y) {
    return analytic::couette_steady(y, H, paper_u0_m_s, -paper_u0_m_s);
  });
  std::printf("steady Couette: %ld steps, dt = %.3e s (%s); L2 error %.3e of u0, max %.3e of u0, max |v_y| %.3e of u0\n",
              flow.step_count(), flow.last_time_step().dt_s, flow.last_time_step().limiting.c_str(),
              e.l2 / paper_u0_m_s, e.max / paper_u0_m_s, e.max_abs_vy / paper_u0_m_s);
  EXPECT_LT(e.l2 / paper_u0_m_s, 0.01);
}

TEST(Verification, StartUpCouetteAgainstFourierSeries) {
  // Case 2: bottom wall at rest, top wall at u0 from t = 0; dt = 1e-3 H^2/nu resolves the
  // transient (implicit Euler is first order in time).
  auto s = paper_channel();
  s.channel.top_wall_velocity_m_s = Eigen::Vector2d(paper_u0_m_s, 0.0);
  const double H = paper_gap_m;
  const double nu = paper_mu_Pa_s / paper_rho_kg_m3;
  const double tau = H * H / nu;
  s.time_step.max_dt_s = 1e-3 * tau;
  ChannelFlow flow(s);
  for (double f : {0.01, 0.03, 0.1, 0.3}) {
    flow.run(f * tau);
    const double t = flow.time_s();
    const auto e = profile_error(flow.particles(), [&](double y) {
      return analytic::couette_startup(y, t, H, paper_u0_m_s, nu);
    });
    std::printf("start-up Couette t = %.2f H^2/nu (%.3e s, %ld steps): L2 error %.3e of u0, max %.3e of u0\n", f, t,
                flow.step_count(), e.l2 / paper_u0_m_s, e.max / paper_u0_m_s);
    EXPECT_LT(e.l2 / paper_u0_m_s, 0.01) << "t = " << f << " H^2/nu";
  }
}

namespace {
struct PoiseuilleRun {
  double steady_l2_rel = 0.0;
  double steady_max_rel = 0.0;
};

// Body force F in x between walls at rest; u_max = F H^2/(8 nu) = u0.
PoiseuilleRun run_poiseuille(int fluid_layers, bool print_transient) {
  auto s = paper_channel(fluid_layers);
  const double H = paper_gap_m;
  const double nu = paper_mu_Pa_s / paper_rho_kg_m3;
  const double tau = H * H / nu;
  const double F = 8.0 * nu * paper_u0_m_s / (H * H);
  s.body_acceleration_m_s2 = Eigen::Vector2d(F, 0.0);
  s.time_step.min_velocity_scale_m_s = paper_u0_m_s;
  if (print_transient) s.time_step.max_dt_s = 1e-3 * tau;
  ChannelFlow flow(s);
  if (print_transient) {
    for (double f : {0.01, 0.03, 0.1}) {
      flow.run(f * tau);
      const double t = flow.time_s();
      const auto e = profile_error(flow.particles(), [&](double y) { return analytic::poiseuille_startup(y, t, H, F, nu); });
      std::printf("Poiseuille transient t = %.2f H^2/nu (%ld steps): L2 error %.3e of u_max, max %.3e of u_max\n", f,
                  flow.step_count(), e.l2 / paper_u0_m_s, e.max / paper_u0_m_s);
      EXPECT_LT(e.l2 / paper_u0_m_s, 0.02) << "t = " << f << " H^2/nu";
    }
  }
  flow.run(3.0 * tau);  // exp(-pi^2 * 3) ~ 1e-13: steady
  const auto e = profile_error(flow.particles(), [&](double y) { return analytic::poiseuille_startup(y, 1e9, H, F, nu); });
  std::printf("Poiseuille steady, %d layers (d0 = %.3e m, %ld steps, dt = %.3e s): L2 error %.4e of u_max, max %.4e\n",
              fluid_layers, s.channel.d0_m, flow.step_count(), flow.last_time_step().dt_s, e.l2 / paper_u0_m_s,
              e.max / paper_u0_m_s);
  return {e.l2 / paper_u0_m_s, e.max / paper_u0_m_s};
}
} // namespace

TEST(Verification, BodyForcePoiseuilleTransientAndSteady) {
  // Case 3.
  const auto r = run_poiseuille(50, true);
  EXPECT_LT(r.steady_l2_rel, 0.02);
}

TEST(Verification, TwoLayerCouetteViscosityRatio5) {
  // Case 4: mu1 = 5 mPa s below the mid-plane, mu2 = 1 mPa s above (the RBC's inner/outer
  // ratio), walls at +-u0. The interface lies between two particle rows.
  auto s = paper_channel();
  s.channel.bottom_wall_velocity_m_s = Eigen::Vector2d(paper_u0_m_s, 0.0);
  s.channel.top_wall_velocity_m_s = Eigen::Vector2d(-paper_u0_m_s, 0.0);
  ChannelFlow flow(s);
  const double H = flow.lattice().gap_m(), h = 0.5 * H;
  const double mu1 = 5.0 * paper_mu_Pa_s, mu2 = paper_mu_Pa_s;
  auto& p = flow.particles();
  for (int k = 0; k < p.size(); ++k)
    if (is_mobile(p.type[static_cast<std::size_t>(k)])) {
      p.viscosity_Pa_s[k] = p.position_m(1, k) < h ? mu1 : mu2;
      p.phase[static_cast<std::size_t>(k)] = p.position_m(1, k) < h ? Phase::inner : Phase::plasma;
    }
  flow.run(10.0 * H * H * paper_rho_kg_m3 / mu2);
  const auto e = profile_error(p, [&](double y) {
    return analytic::two_layer_couette(y, H, h, mu1, mu2, paper_u0_m_s, -paper_u0_m_s);
  });
  std::printf("two-layer Couette, mu1/mu2 = 5: %ld steps; L2 error %.3e of u0, max %.3e of u0\n", flow.step_count(),
              e.l2 / paper_u0_m_s, e.max / paper_u0_m_s);
  EXPECT_LT(e.l2 / paper_u0_m_s, 0.02);
}

TEST(Verification, ConvergenceOfStartUpCouette) {
  // Case 5: start-up Couette at t = 0.02 H^2/nu, gap 20 um with 10, 20, 40 rows (d0 = 2, 1,
  // 0.5 um), dt = 2e-5 H^2/nu at every resolution so the time error (first order, ~1e-5)
  // stays below the spatial one. At t = 0.02 H^2/nu the rows have slid by < 0.2 d0, so this
  // measures the operators with the wall extrapolation on a near-lattice; on long sheared
  // runs the error instead plateaus at a few 1e-3 of u0 as rows slide past each other (the
  // MPS operators are exact only on the lattice, Souto-Iglesias et al. CPC 184:732, 2013).
  const double H = paper_gap_m;
  const double nu = paper_mu_Pa_s / paper_rho_kg_m3;
  const double tau = H * H / nu;
  const std::vector<int> layers = {10, 20, 40};
  std::vector<double> err;
  for (int n : layers) {
    auto s = paper_channel(n);
    s.channel.top_wall_velocity_m_s = Eigen::Vector2d(paper_u0_m_s, 0.0);
    s.time_step.max_dt_s = 2e-5 * tau;
    ChannelFlow flow(s);
    flow.run(0.02 * tau);
    const double t = flow.time_s();
    const auto e = profile_error(flow.particles(), [&](double y) {
      return analytic::couette_startup(y, t, H, paper_u0_m_s, nu);
    });
    std::printf("start-up Couette t = 0.02 H^2/nu, %d rows (d0 = %.2e m, %ld steps): L2 error %.4e of u0, max %.4e\n", n,
                s.channel.d0_m, flow.step_count(), e.l2 / paper_u0_m_s, e.max / paper_u0_m_s);
    err.push_back(e.l2 / paper_u0_m_s);
  }
  for (std::size_t i = 1; i < err.size(); ++i) {
    const double order = std::log(err[i - 1] / err[i]) / std::log(static_cast<double>(layers[i]) / layers[i - 1]);
    std::printf("observed order %d -> %d rows: %.3f\n", layers[i - 1], layers[i], order);
    EXPECT_GT(order, 1.5);
  }
}
