#include "shape_prep/shape_comparison.hpp"

#include "shape_prep/shape_metrics.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>

#include <cmath>
#include <complex>
#include <memory>
#include <vector>

namespace rbc::shape_prep {

membrane::Points shifted_along_membrane(const membrane::Points& r, double sigma) {
  const Eigen::Index n = r.cols();
  using C = std::complex<double>;
  // Discrete Fourier coefficients of z_j = x_j + i y_j (N is small: the direct sum is enough).
  std::vector<C> c(static_cast<size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k) {
    C sum = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) sum += C(r(0, j), r(1, j)) * std::polar(1.0, -2.0 * M_PI * double(k * j % n) / double(n));
    c[static_cast<size_t>(k)] = sum / double(n);
  }
  // Evaluate with wavenumbers −N/2 < k ≤ N/2 (the Nyquist term split evenly for even N) so the
  // interpolant is the smoothest one through the samples.
  membrane::Points out(2, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double t = double(j) + sigma;
    C z = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) {
      const C ck = c[static_cast<size_t>(k)];
      if (2 * k < n) {
        z += ck * std::polar(1.0, 2.0 * M_PI * double(k) * t / double(n));
      } else if (2 * k == n) {
        z += 0.5 * ck * (std::polar(1.0, M_PI * t) + std::polar(1.0, -M_PI * t));
      } else {
        z += ck * std::polar(1.0, 2.0 * M_PI * double(k - n) * t / double(n));
      }
    }
    out(0, j) = z.real();
    out(1, j) = z.imag();
  }
  return out;
}

namespace {
struct Pair {
  const membrane::Points* a;
  const membrane::Points* b;
};
double mismatch(double sigma, void* p) {
  const auto* pair = static_cast<const Pair*>(p);
  return max_vertex_difference_after_alignment(shifted_along_membrane(*pair->a, sigma), *pair->b);
}
} // namespace

ShapeComparison compare_shapes(const membrane::Points& a, const membrane::Points& b) {
  ShapeComparison out;
  out.rigid_only_difference_m = max_vertex_difference_after_alignment(a, b);
  Pair pair{&a, &b};
  // Coarse scan over one turn, then Brent's method (GSL) on the bracket around the best.
  const double n = double(a.cols());
  const double h = 0.1;
  double best = -0.5 * n;
  double best_value = mismatch(best, &pair);
  for (double s = -0.5 * n + h; s < 0.5 * n; s += h) {
    const double v = mismatch(s, &pair);
    if (v < best_value) {
      best_value = v;
      best = s;
    }
  }
  gsl_error_handler_t* previous = gsl_set_error_handler_off();
  std::unique_ptr<gsl_min_fminimizer, decltype(&gsl_min_fminimizer_free)> brent(
      gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent), &gsl_min_fminimizer_free);
  gsl_function f{&mismatch, &pair};
  double sigma = best;
  const double lo = best - h, hi = best + h;
  if (mismatch(lo, &pair) > best_value && mismatch(hi, &pair) > best_value &&
      gsl_min_fminimizer_set(brent.get(), &f, best, lo, hi) == GSL_SUCCESS) {
    for (int it = 0; it < 100; ++it) {
      if (gsl_min_fminimizer_iterate(brent.get()) != GSL_SUCCESS) break;
      sigma = gsl_min_fminimizer_x_minimum(brent.get());
      if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(brent.get()), gsl_min_fminimizer_x_upper(brent.get()),
                                1e-10, 0.0) == GSL_SUCCESS)
        break;
    }
  }
  gsl_set_error_handler(previous);
  out.sliding_shift_particles = sigma;
  out.max_vertex_difference_m = std::min(best_value, mismatch(sigma, &pair));
  if (mismatch(sigma, &pair) > best_value) out.sliding_shift_particles = best;
  return out;
}

} // namespace rbc::shape_prep
