#pragma once
// A smooth periodic function through samples on a closed curve: GSL's periodic cubic spline
// (gsl_interp_cspline_periodic) or periodic Akima spline (gsl_interp_akima_periodic).
#include <gsl/gsl_interp.h>

#include <memory>
#include <string>
#include <vector>

namespace rbc::analysis {

enum class PeriodicKind { cspline, akima };

std::string to_string(PeriodicKind kind);
/// "cspline" or "akima"; throws InputError naming `option` otherwise.
PeriodicKind parse_periodic_kind(const std::string& text, const std::string& option);

class PeriodicInterpolation {
public:
  /// `position` strictly increasing in [0, period), one value per position.
  PeriodicInterpolation(std::vector<double> position, std::vector<double> value, double period,
                        PeriodicKind kind);
  double value(double x) const;      ///< at any x (taken modulo the period)
  double derivative(double x) const; ///< d value / dx at any x
  double period() const { return period_; }

private:
  double reduce(double x) const;
  std::vector<double> x_, y_; // n + 1 knots, the last closing the period (y_[n] = y_[0])
  double period_;
  std::unique_ptr<gsl_interp, void (*)(gsl_interp*)> interp_;
  std::unique_ptr<gsl_interp_accel, void (*)(gsl_interp_accel*)> accel_;
};

} // namespace rbc::analysis
