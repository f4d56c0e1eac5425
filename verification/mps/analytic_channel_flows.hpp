#pragma once
// Analytic solutions of plane channel flows (gap H, walls at y = 0 and y = H, kinematic
// viscosity nu), as in /work/shared/notes/mps-reference.md; series are summed until the
// terms drop below 1e-14 of the leading term.
#include <cmath>

namespace rbc::mps::analytic {

/// Steady plane Couette: linear between the wall speeds.
inline double couette_steady(double y, double H, double u_bottom, double u_top) {
  return u_bottom + (u_top - u_bottom) * y / H;
}

/// Start-up Couette: fluid at rest, bottom wall at rest, top wall set to U at t = 0.
/// u = U y/H + (2U/pi) sum_{n>=1} ((-1)^n / n) sin(n pi y/H) exp(-n^2 pi^2 nu t/H^2).
inline double couette_startup(double y, double t, double H, double U, double nu) {
  double u = U * y / H;
  for (int n = 1; n < 100000; ++n) {
    const double decay = std::exp(-static_cast<double>(n) * n * M_PI * M_PI * nu * t / (H * H)); // n*n overflows int
    const double term = 2.0 * U / M_PI * ((n % 2 == 0) ? 1.0 : -1.0) / n * std::sin(n * M_PI * y / H) * decay;
    u += term;
    if (decay < 1e-16 || (t == 0.0 && n > 20000)) break;
  }
  return u;
}

/// Body-force (F per unit mass) plane Poiseuille from rest, walls at rest:
/// u = F/(2 nu) y (H - y) - sum_{n odd} 4 F H^2/(nu pi^3 n^3) sin(n pi y/H) exp(-n^2 pi^2 nu t/H^2).
inline double poiseuille_startup(double y, double t, double H, double F, double nu) {
  double u = F / (2.0 * nu) * y * (H - y);
  for (int n = 1; n < 100001; n += 2) {
    const double decay = std::exp(-static_cast<double>(n) * n * M_PI * M_PI * nu * t / (H * H)); // n*n overflows int
    u -= 4.0 * F * H * H / (nu * M_PI * M_PI * M_PI * n * n * n) * std::sin(n * M_PI * y / H) * decay;
    if (decay < 1e-16) break;
  }
  return u;
}

/// Two-layer Couette: viscosity mu1 below y = h, mu2 above; uniform shear stress
/// tau = (u_top - u_bottom) / (h/mu1 + (H - h)/mu2), du/dy = tau/mu_k.
inline double two_layer_couette(double y, double H, double h, double mu1, double mu2, double u_bottom, double u_top) {
  const double tau = (u_top - u_bottom) / (h / mu1 + (H - h) / mu2);
  return y < h ? u_bottom + tau / mu1 * y : u_bottom + tau / mu1 * h + tau / mu2 * (y - h);
}

} // namespace rbc::mps::analytic
