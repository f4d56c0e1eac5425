#include "shape_prep/shape_preparation.hpp"

#include "shape_prep/appendix_a_model.hpp"
#include "shape_prep/bfgs2_minimiser.hpp"
#include "shape_prep/damped_dynamics.hpp"
#include "solver/common/error.hpp"

namespace rbc::shape_prep {

ShapePreparation::ShapePreparation(const ShapeParameters& parameters) : parameters_(parameters) { parameters_.validate(); }

PreparedShape ShapePreparation::compute() const {
  const AppendixAModel model(parameters_);
  const membrane::Points start = model.initial_shape();

  PreparedShape out;
  ShapeReport& report = out.report;
  report.parameters = parameters_;
  report.l0_m = model.l0_m();
  report.s0_m2 = model.s0_m2();

  // Eq. (A1)-(A2): the paper's route to the shape.
  report.dynamics = DampedDynamicsSettings::for_model(model);
  report.damped = DampedDynamicsRelaxation(model, report.dynamics).run(start);
  // An independent minimiser from the same start must find the same shape.
  report.bfgs2 = Bfgs2Minimiser(model).run(start);
  report.methods = compare_shapes(report.bfgs2.r_m, report.damped.r_m);

  // The solver's frame: centred, long axis along x, counter-clockwise (rotation keeps the order).
  out.shape.r_m = align_to_principal_axes(report.damped.r_m);
  // θ0 = the relaxed shape's own turning angles: the natural state for α = 1 in Eq. (5).
  out.shape.theta0_rad = membrane::turning_angles(out.shape.r_m);
  report.metrics = measure_shape(out.shape.r_m, model.swollen_circle(), parameters_.diameter_m);
  return out;
}

PreparedShape ShapePreparation::run(const std::filesystem::path& out_dir) const {
  PreparedShape out = compute();
  // Never hand the solver a shape that is not an equilibrium or not a simple closed membrane.
  const RelaxationResult& d = out.report.damped;
  ensure_numerics(d.converged, "the damped dynamics did not converge (", d.stop_reason, " after ", d.steps,
                  " steps, residual ", d.residual, " k_B/l0 > tolerance ", parameters_.tolerance,
                  "); no files written: raise --max-steps or --tolerance");
  ensure_numerics(membrane::is_simple(out.shape.r_m) && membrane::signed_area(out.shape.r_m) > 0.0,
                  "the relaxed membrane intersects itself; no files written");
  membrane::write_shape_file(out_dir / "shape.csv", out.shape);
  write_shape_vtp(out_dir / "shape.vtp", out.shape, out.report);
  // shape.json last: its presence says the other two are complete.
  write_shape_json(out_dir / "shape.json", out.report);
  return out;
}

} // namespace rbc::shape_prep
