#include "shape_prep/bfgs2_minimiser.hpp"

#include "solver/common/error.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>

#include <cmath>
#include <memory>

namespace rbc::shape_prep {

namespace {

// GSL sees dimensionless unknowns, positions in units of l0 and energy in units of k_B, so
// its step sizes and tolerances are O(1) whatever the physical scale.
struct Problem {
  const AppendixAModel* model;
  Eigen::Index n;
  long gradient_evaluations = 0;

  membrane::Points positions(const gsl_vector* x) const {
    membrane::Points r(2, n);
    for (Eigen::Index i = 0; i < 2 * n; ++i) r.data()[i] = gsl_vector_get(x, static_cast<size_t>(i)) * model->l0_m();
    return r;
  }
  double f(const gsl_vector* x) const { return model->energy(positions(x)) / model->k_B_N(); }
  void df(const gsl_vector* x, gsl_vector* g) {
    const membrane::Points grad = model->gradient(positions(x));
    ++gradient_evaluations;
    const double to_dimensionless = model->l0_m() / model->k_B_N();
    for (Eigen::Index i = 0; i < 2 * n; ++i) gsl_vector_set(g, static_cast<size_t>(i), grad.data()[i] * to_dimensionless);
  }
};

double f_callback(const gsl_vector* x, void* p) { return static_cast<Problem*>(p)->f(x); }
void df_callback(const gsl_vector* x, void* p, gsl_vector* g) { static_cast<Problem*>(p)->df(x, g); }
void fdf_callback(const gsl_vector* x, void* p, double* f, gsl_vector* g) {
  *f = f_callback(x, p);
  df_callback(x, p, g);
}

struct MinimiserDeleter {
  void operator()(gsl_multimin_fdfminimizer* m) const { gsl_multimin_fdfminimizer_free(m); }
};
struct VectorDeleter {
  void operator()(gsl_vector* v) const { gsl_vector_free(v); }
};

} // namespace

Bfgs2Minimiser::Bfgs2Minimiser(const AppendixAModel& model, const Bfgs2Settings& settings)
    : model_(model), settings_(settings) {}

RelaxationResult Bfgs2Minimiser::run(const membrane::Points& start) const {
  const Eigen::Index n = start.cols();
  const auto dim = static_cast<size_t>(2 * n);
  Problem problem{&model_, n};
  gsl_multimin_function_fdf fdf{&f_callback, &df_callback, &fdf_callback, dim, &problem};

  std::unique_ptr<gsl_vector, VectorDeleter> x(gsl_vector_alloc(dim));
  for (size_t i = 0; i < dim; ++i) gsl_vector_set(x.get(), i, start.data()[i] / model_.l0_m());
  std::unique_ptr<gsl_multimin_fdfminimizer, MinimiserDeleter> minimiser(
      gsl_multimin_fdfminimizer_alloc(gsl_multimin_fdfminimizer_vector_bfgs2, dim));
  // GSL's default handler aborts the program; we read the status codes instead.
  gsl_error_handler_t* previous = gsl_set_error_handler_off();
  gsl_multimin_fdfminimizer_set(minimiser.get(), &fdf, x.get(), settings_.first_step_l0, settings_.line_search_tol);

  RelaxationResult result;
  result.method = "GSL vector_bfgs2";
  const double tolerance = model_.parameters().tolerance;
  long iteration = 0;
  int restarts = 0;
  while (true) {
    // The gradient GSL holds is dimensionless already: |g_i| in units of k_B/l0 is the residual.
    const gsl_vector* g = gsl_multimin_fdfminimizer_gradient(minimiser.get());
    double residual = 0.0;
    for (Eigen::Index i = 0; i < n; ++i)
      residual = std::max(residual, std::hypot(gsl_vector_get(g, static_cast<size_t>(2 * i)),
                                               gsl_vector_get(g, static_cast<size_t>(2 * i + 1))));
    if (residual < tolerance) {
      result.converged = true;
      result.stop_reason = "max |F_i| below tolerance";
      break;
    }
    if (iteration >= settings_.max_iterations) {
      result.stop_reason = "iteration limit reached";
      break;
    }
    const int status = gsl_multimin_fdfminimizer_iterate(minimiser.get());
    ++iteration;
    if (status == GSL_ENOPROG && restarts < settings_.max_restarts) {
      // The line search found no decrease along the quasi-Newton direction: drop the
      // accumulated curvature and start again from steepest descent at the current point.
      gsl_multimin_fdfminimizer_restart(minimiser.get());
      ++restarts;
      continue;
    }
    if (status != GSL_SUCCESS) {
      result.stop_reason = std::string("GSL stopped: ") + gsl_strerror(status);
      break;
    }
  }
  gsl_set_error_handler(previous);

  result.r_m = problem.positions(gsl_multimin_fdfminimizer_x(minimiser.get()));
  result.steps = iteration;
  result.restarts = restarts;
  result.gradient_evaluations = problem.gradient_evaluations;
  result.residual = model_.relative_residual(result.r_m);
  result.energy_J_m = model_.energy(result.r_m);
  result.converged = result.residual < tolerance;
  return result;
}

} // namespace rbc::shape_prep
