#include "reproduction/analysis/periodic_interpolation.hpp"

#include "solver/common/error.hpp"

#include <gsl/gsl_errno.h>

#include <cmath>

namespace rbc::analysis {

std::string to_string(PeriodicKind kind) { return kind == PeriodicKind::cspline ? "cspline" : "akima"; }

PeriodicKind parse_periodic_kind(const std::string& text, const std::string& option) {
  if (text == "cspline") return PeriodicKind::cspline;
  if (text == "akima") return PeriodicKind::akima;
  throw InputError(option + ": unknown interpolation '" + text + "' (use cspline or akima)");
}

PeriodicInterpolation::PeriodicInterpolation(std::vector<double> position, std::vector<double> value,
                                             double period, PeriodicKind kind)
    : x_(std::move(position)), y_(std::move(value)), period_(period),
      interp_(nullptr, gsl_interp_free), accel_(gsl_interp_accel_alloc(), gsl_interp_accel_free) {
  // GSL's default handler aborts the process; errors are turned into exceptions here instead.
  gsl_set_error_handler_off();
  const gsl_interp_type* type = kind == PeriodicKind::cspline ? gsl_interp_cspline_periodic : gsl_interp_akima_periodic;
  require(x_.size() == y_.size(), "periodic interpolation: ", x_.size(), " positions but ", y_.size(), " values");
  require(x_.size() + 1 >= gsl_interp_type_min_size(type), "periodic interpolation: too few samples (",
          x_.size(), ")");
  require(period_ > 0.0 && x_.front() >= 0.0 && x_.back() < period_, "periodic interpolation: positions must lie in [0, period)");
  for (std::size_t i = 1; i < x_.size(); ++i)
    require(x_[i] > x_[i - 1], "periodic interpolation: positions must increase strictly (index ", i, ")");
  // Close the period: the knot at x0 + period repeats the first value.
  x_.push_back(x_.front() + period_);
  y_.push_back(y_.front());
  interp_.reset(gsl_interp_alloc(type, x_.size()));
  ensure_numerics(interp_ != nullptr, "gsl_interp_alloc failed");
  const int status = gsl_interp_init(interp_.get(), x_.data(), y_.data(), x_.size());
  ensure_numerics(status == GSL_SUCCESS, "gsl_interp_init: ", gsl_strerror(status));
}

double PeriodicInterpolation::reduce(double x) const {
  double r = std::fmod(x - x_.front(), period_);
  if (r < 0.0) r += period_;
  return x_.front() + r;
}

double PeriodicInterpolation::value(double x) const {
  return gsl_interp_eval(interp_.get(), x_.data(), y_.data(), reduce(x), accel_.get());
}

double PeriodicInterpolation::derivative(double x) const {
  return gsl_interp_eval_deriv(interp_.get(), x_.data(), y_.data(), reduce(x), accel_.get());
}

} // namespace rbc::analysis
