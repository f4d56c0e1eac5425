#pragma once
// MPS weight function and the lattice constants n0 and lambda (Koshizuka & Oka, Nucl. Sci.
// Eng. 123:421, 1996). n0 and lambda are summed over the initial square lattice, not taken
// from the continuum integrals: on a lattice the continuum lambda = r_e^2/6 is off by tens of
// percent, and only the lattice values make the Laplacian of a quadratic and the gradient of a
// linear field exact (see solver/mps/tests/test_operators.cpp).
namespace rbc::mps {

/// Space dimension of the model (the factor d in the MPS operators).
inline constexpr int dimension = 2;

struct KernelConstants {
  double d0_m = 0.0;        ///< lattice spacing the constants were summed on
  double radius_m = 0.0;    ///< effective radius r_e
  double n0 = 0.0;          ///< number density of an interior lattice particle
  double lambda_m2 = 0.0;   ///< lambda = sum w r^2 / sum w over the interior lattice [m^2]

  /// Sums w and w r^2 over an infinite square lattice of spacing d0 around one particle.
  /// Throws InputError unless d0 > 0 and r_e/d0 > 1 (at least the nearest neighbours).
  [[nodiscard]] static KernelConstants from_square_lattice(double d0_m, double radius_over_d0);

  /// w(r) = r_e/r - 1 for 0 < r < r_e, else 0.
  [[nodiscard]] double weight(double r_m) const {
    return (r_m > 0.0 && r_m < radius_m) ? radius_m / r_m - 1.0 : 0.0;
  }
  /// Prefactor 2d/(lambda n0) of the MPS Laplacian.
  [[nodiscard]] double laplacian_factor() const { return 2.0 * dimension / (lambda_m2 * n0); }
  /// Prefactor d/n0 of the MPS gradient and divergence.
  [[nodiscard]] double gradient_factor() const { return dimension / n0; }
};

} // namespace rbc::mps
