#pragma once
// Synthetic angle series for the classification tests: continuous angles φ_LA(γ̇t), φ_Mem(γ̇t)
// are sampled, optionally given Gaussian noise, and written in the (−π/2, π/2] convention.
#include "reproduction/analysis/angle_series.hpp"

#include <cmath>
#include <functional>
#include <numbers>
#include <random>

namespace rbc::analysis::testing {

inline double wrap(double x) { return x - std::numbers::pi * std::ceil((x - std::numbers::pi / 2) / std::numbers::pi); }

inline AngleSeries synthetic(const std::function<double(double)>& la, const std::function<double(double)>& mem,
                             double end_gamma_t, double step_gamma_t, double noise_rad = 0.0, unsigned seed = 1) {
  AngleSeries s;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_rad > 0 ? noise_rad : 1.0);
  for (int k = 0; k * step_gamma_t <= end_gamma_t; ++k) {
    const double g = k * step_gamma_t;
    s.gamma_t.push_back(g);
    s.t_s.push_back(g / 1000.0);
    s.phi_LA_rad.push_back(wrap(la(g) + (noise_rad > 0 ? noise(rng) : 0.0)));
    s.phi_Mem_rad.push_back(wrap(mem(g) + (noise_rad > 0 ? noise(rng) : 0.0)));
  }
  return s;
}

} // namespace rbc::analysis::testing
