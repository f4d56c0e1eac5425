#include "solver/mps/kernel.hpp"

#include "solver/common/error.hpp"

#include <cmath>

namespace rbc::mps {

KernelConstants KernelConstants::from_square_lattice(double d0_m, double radius_over_d0) {
  rbc::require(d0_m > 0.0 && std::isfinite(d0_m), "kernel: particle spacing d0_m must be > 0, got ", d0_m);
  rbc::require(radius_over_d0 > 1.0 && radius_over_d0 < 20.0,
               "kernel: effective radius r_e/d0 must be in (1, 20), got ", radius_over_d0);
  KernelConstants k;
  k.d0_m = d0_m;
  k.radius_m = radius_over_d0 * d0_m;
  const int reach = static_cast<int>(std::ceil(radius_over_d0));
  double sum_w = 0.0;
  double sum_wr2 = 0.0;
  for (int i = -reach; i <= reach; ++i) {
    for (int j = -reach; j <= reach; ++j) {
      if (i == 0 && j == 0) continue;
      const double r = d0_m * std::hypot(static_cast<double>(i), static_cast<double>(j));
      const double w = k.weight(r);
      sum_w += w;
      sum_wr2 += w * r * r;
    }
  }
  k.n0 = sum_w;
  k.lambda_m2 = sum_wr2 / sum_w;
  return k;
}

} // namespace rbc::mps
