#pragma once
// The dashed and dotted lines of Fig. 5: the (Ca_B, α) pairs at which F*_Max (Sec. III D)
// equals a threshold (1.17 and 1.33 in the paper). Since k_B ∝ 1/Ca_B in both mappings,
// F*_Max(Ca_B, α) = k_B(Ca_B)/F_Fld · h(α) with h(α) = max_L dÊ_B/dL (Ê_B = E_B/k_B); for each
// Ca_B the smallest α with F*_Max ≥ threshold is found by a scan in α and bisection.
#include "reproduction/analysis/capillary_number.hpp"
#include "reproduction/analysis/periodic_interpolation.hpp"
#include "solver/membrane/polygon.hpp"

#include <Eigen/Core>

#include <vector>

namespace rbc::analysis {

struct TransitionLineSettings {
  std::vector<double> thresholds{1.17, 1.33};
  double ca_b_min = 0.05, ca_b_max = 5.0;
  int ca_b_points = 41;          ///< log-spaced
  double alpha_max = 10.0;       ///< no crossing below this → NaN in the table
  double alpha_scan_step = 0.05; ///< bracket search step before bisection
  int samples = 2000;            ///< L samples per F*_Max evaluation
  double shear_rate_1_s = 1000.0;
  double mu_out_Pa_s = 1.0e-3;
  double l_RBC_m = 10.0e-6;
  CapillaryMapping mapping = CapillaryMapping::paper_runs;
  PeriodicKind interpolation = PeriodicKind::cspline;
};

struct TransitionLines {
  std::vector<double> ca_b;
  std::vector<std::vector<double>> alpha; ///< alpha[t][c]: threshold t, Ca_B value c (NaN: none)
};

/// F*_Max for one (Ca_B, α), the quantity the lines are level sets of.
double max_relative_resistance(const membrane::Points& shape, const Eigen::VectorXd& theta0_rad, double ca_b,
                               double alpha, const TransitionLineSettings& settings);

TransitionLines transition_lines(const membrane::Points& shape, const Eigen::VectorXd& theta0_rad,
                                 const TransitionLineSettings& settings);

} // namespace rbc::analysis
