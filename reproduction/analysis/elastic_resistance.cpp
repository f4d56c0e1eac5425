#include "reproduction/analysis/elastic_resistance.hpp"

#include "solver/common/error.hpp"

#include <algorithm>
#include <cmath>

namespace rbc::analysis {

double fluid_force_scale(double mu_out_Pa_s, double shear_rate_1_s, double l_RBC_m) {
  return mu_out_Pa_s * shear_rate_1_s * l_RBC_m; // Eq. (7)
}

namespace {
std::vector<double> arc_positions(const membrane::Points& shape) {
  const Eigen::VectorXd l = membrane::element_lengths(shape); // element I joins particles I, I+1
  std::vector<double> s(static_cast<std::size_t>(shape.cols()), 0.0);
  for (Eigen::Index i = 1; i < shape.cols(); ++i) s[static_cast<std::size_t>(i)] = s[static_cast<std::size_t>(i) - 1] + l(i - 1);
  return s;
}
std::vector<double> to_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }
} // namespace

ElasticResistance::ElasticResistance(const membrane::Points& shape, const Eigen::VectorXd& theta0_rad,
                                     double alpha, double k_B_N, PeriodicKind interpolation)
    : arc_position_m_(arc_positions(shape)), reference_rad_(to_vector(alpha * theta0_rad)), k_B_(k_B_N),
      perimeter_(membrane::perimeter(shape)),
      theta_(arc_position_m_, to_vector(membrane::turning_angles(shape)), perimeter_, interpolation) {
  require(theta0_rad.size() == shape.cols(), "elastic resistance: ", theta0_rad.size(),
          " reference angles for ", shape.cols(), " membrane particles");
  require(alpha >= 0.0 && std::isfinite(alpha), "alpha must be >= 0 (Eq. 5), got ", alpha);
  require(k_B_N > 0.0 && std::isfinite(k_B_N), "k_B must be positive, got ", k_B_N, " N");
}

double ElasticResistance::bending_energy(double L_m) const {
  double sum = 0.0;
  for (std::size_t j = 0; j < arc_position_m_.size(); ++j) {
    const double half = 0.5 * (theta_.value(arc_position_m_[j] - L_m) - reference_rad_[j]);
    sum += std::tan(half) * std::tan(half);
  }
  return 0.5 * k_B_ * sum; // Eq. (5)
}

double ElasticResistance::resistance_force(double L_m) const {
  // d/dL tan²(x/2) = tan(x/2)·sec²(x/2)·dx/dL with dx/dL = −θ'(s_j − L).
  double sum = 0.0;
  for (std::size_t j = 0; j < arc_position_m_.size(); ++j) {
    const double s = arc_position_m_[j] - L_m;
    const double tan_half = std::tan(0.5 * (theta_.value(s) - reference_rad_[j]));
    sum += tan_half * (1.0 + tan_half * tan_half) * (-theta_.derivative(s));
  }
  return 0.5 * k_B_ * sum; // Eq. (6): F_Mem = dE_B/dL
}

namespace {
/// F*_Max (with where it occurs) and F*_Min of a sampled curve.
void set_extrema(ResistanceCurve& c) {
  const auto max_it = std::max_element(c.F_star.begin(), c.F_star.end());
  c.F_star_max = *max_it;
  c.L_star_at_max = c.L_star[static_cast<std::size_t>(max_it - c.F_star.begin())];
  c.F_star_min = *std::min_element(c.F_star.begin(), c.F_star.end());
}
} // namespace

ResistanceCurve resistance_curve(const ElasticResistance& model, double fluid_force_N_per_m, int samples) {
  require(samples >= 8, "--samples must be at least 8, got ", samples);
  require(fluid_force_N_per_m > 0.0, "fluid force scale must be positive");
  ResistanceCurve c;
  for (int k = 0; k < samples; ++k) {
    const double L_star = static_cast<double>(k) / samples;
    const double L = L_star * model.perimeter_m();
    const double F = model.resistance_force(L);
    c.L_star.push_back(L_star);
    c.L_m.push_back(L);
    c.E_B_N.push_back(model.bending_energy(L));
    c.F_Mem_N_per_m.push_back(F);
    c.F_star.push_back(F / fluid_force_N_per_m);
  }
  set_extrema(c);
  return c;
}

double max_resistance_force(const ElasticResistance& model, int samples) {
  require(samples >= 8, "--samples must be at least 8, got ", samples);
  double best = -INFINITY;
  for (int k = 0; k < samples; ++k)
    best = std::max(best, model.resistance_force(static_cast<double>(k) / samples * model.perimeter_m()));
  return best;
}

ResistanceCurve nodal_shift_resistance_curve(const membrane::Points& shape, const Eigen::VectorXd& theta0_rad,
                                             double alpha, double k_B_N, double fluid_force_N_per_m) {
  const Eigen::Index N = shape.cols();
  require(theta0_rad.size() == N, "nodal shift: ", theta0_rad.size(), " reference angles for ", N, " particles");
  const Eigen::VectorXd theta = membrane::turning_angles(shape);
  const double perimeter = membrane::perimeter(shape);
  std::vector<double> energy(static_cast<std::size_t>(N) + 1);
  for (Eigen::Index k = 0; k <= N; ++k) {
    double sum = 0.0;
    for (Eigen::Index j = 0; j < N; ++j) {
      const double half = 0.5 * (theta(((j - k) % N + N) % N) - alpha * theta0_rad(j));
      sum += std::tan(half) * std::tan(half);
    }
    energy[static_cast<std::size_t>(k)] = 0.5 * k_B_N * sum; // Eq. (5)
  }
  ResistanceCurve c;
  const double step = perimeter / static_cast<double>(N);
  for (Eigen::Index k = 0; k < N; ++k) {
    const double F = (energy[static_cast<std::size_t>(k) + 1] - energy[static_cast<std::size_t>(k)]) / step; // Eq. (6)
    c.L_star.push_back((static_cast<double>(k) + 0.5) / static_cast<double>(N));
    c.L_m.push_back(c.L_star.back() * perimeter);
    c.E_B_N.push_back(0.5 * (energy[static_cast<std::size_t>(k)] + energy[static_cast<std::size_t>(k) + 1]));
    c.F_Mem_N_per_m.push_back(F);
    c.F_star.push_back(F / fluid_force_N_per_m);
  }
  set_extrema(c);
  return c;
}

} // namespace rbc::analysis
