#include "shape_prep/shape_outputs.hpp"

#include "solver/common/atomic_file.hpp"
#include "solver/common/error.hpp"

#include <nlohmann/json.hpp>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <cmath>

namespace rbc::shape_prep {

namespace {

void add_field(vtkFieldData* fd, const char* name, double value) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfTuples(1);
  a->SetValue(0, value);
  fd->AddArray(a);
}

nlohmann::ordered_json relaxation_json(const RelaxationResult& r) {
  nlohmann::ordered_json j;
  j["method"] = r.method;
  j["converged"] = r.converged;
  j["stop_reason"] = r.stop_reason;
  j["steps"] = r.steps;
  j["gradient_evaluations"] = r.gradient_evaluations;
  j["restarts"] = r.restarts;
  j["residual_max_force_over_kB_per_l0"] = r.residual;
  j["energy_N"] = r.energy_J_m;
  return j;
}

} // namespace

void write_shape_vtp(const std::filesystem::path& path, const membrane::ShapeFile& shape, const ShapeReport& report) {
  const Eigen::Index n = shape.r_m.cols();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (Eigen::Index i = 0; i < n; ++i) points->InsertNextPoint(shape.r_m(0, i), shape.r_m(1, i), 0.0);
  // One closed polyline: the first point id repeated at the end closes the membrane.
  vtkNew<vtkCellArray> lines;
  lines->InsertNextCell(static_cast<vtkIdType>(n + 1));
  for (Eigen::Index i = 0; i <= n; ++i) lines->InsertCellPoint(static_cast<vtkIdType>(i % n));

  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetLines(lines);
  vtkNew<vtkDoubleArray> theta0;
  theta0->SetName("theta0_rad");
  vtkNew<vtkIntArray> index;
  index->SetName("index");
  for (Eigen::Index i = 0; i < n; ++i) {
    theta0->InsertNextValue(shape.theta0_rad(i));
    index->InsertNextValue(static_cast<int>(i));
  }
  poly->GetPointData()->AddArray(theta0);
  poly->GetPointData()->AddArray(index);

  vtkFieldData* fd = poly->GetFieldData();
  const ShapeMetrics& m = report.metrics;
  add_field(fd, "area_m2", m.area_m2);
  add_field(fd, "perimeter_m", m.perimeter_m);
  add_field(fd, "length_m", m.length_m);
  add_field(fd, "thickness_m", m.concave_thickness_m);
  add_field(fd, "diameter_m", report.parameters.diameter_m);
  add_field(fd, "n_particles", report.parameters.n_particles);
  add_field(fd, "area_fraction", report.parameters.area_fraction);
  add_field(fd, "kl_over_kb", report.parameters.kl_over_kb);
  add_field(fd, "ka_over_kb", report.parameters.ka_over_kb);
  add_field(fd, "k_B_N", report.parameters.k_B_N);
  add_field(fd, "l0_m", report.l0_m);
  add_field(fd, "s0_m2", report.s0_m2);

  write_atomically(path, [&](const std::filesystem::path& tmp) {
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetFileName(tmp.string().c_str());
    writer->SetInputData(poly);
    writer->SetDataModeToAscii(); // small, diffable, and byte-identical between runs
    require(writer->Write() == 1, "cannot write VTK file '", tmp.string(), "'");
  });
}

void write_shape_json(const std::filesystem::path& path, const ShapeReport& report) {
  const ShapeParameters& p = report.parameters;
  const ShapeMetrics& m = report.metrics;
  nlohmann::ordered_json j;
  j["generator"] = "rbc-shape (mps-rbc shape_prep): Appendix A of Tsubota & Wada, PRE 81, 011910 (2010)";
  j["parameters"] = {{"diameter_m", p.diameter_m},
                     {"n_particles", p.n_particles},
                     {"area_fraction", p.area_fraction},
                     {"kl_over_kb", p.kl_over_kb},
                     {"ka_over_kb", p.ka_over_kb},
                     {"k_B_N", p.k_B_N},
                     {"k_L_N", p.kl_over_kb * p.k_B_N},
                     {"k_A_N", p.ka_over_kb * p.k_B_N},
                     {"l0_m", report.l0_m},
                     {"s0_m2", report.s0_m2},
                     {"tolerance_max_force_over_kB_per_l0", p.tolerance},
                     {"max_steps", p.max_steps},
                     {"perturbation_cos2phi", p.perturbation},
                     {"m_S_kg", report.dynamics.m_S_kg},
                     {"mu_S_kg_s", report.dynamics.mu_S_kg_s},
                     {"dt_s", report.dynamics.dt_s}};
  j["damped_dynamics"] = relaxation_json(report.damped);
  j["bfgs2"] = relaxation_json(report.bfgs2);
  j["methods_comparison"] = {
      {"max_vertex_difference_over_l0", report.methods.max_vertex_difference_m / report.l0_m},
      {"rigid_only_max_vertex_difference_over_l0", report.methods.rigid_only_difference_m / report.l0_m},
      {"sliding_shift_particles", report.methods.sliding_shift_particles},
      {"note", "vertex distance after rigid alignment and the best shift of the particles along the membrane "
               "(the minimum is degenerate in that shift; see shape_prep/shape_comparison.hpp)"}};
  j["metrics"] = {{"longitudinal_length_m", m.length_m},
                  {"concave_thickness_m", m.concave_thickness_m},
                  {"max_thickness_m", m.max_thickness_m},
                  {"waist_crossings", m.waist_crossings},
                  {"biconcave", m.biconcave},
                  {"theta0_min_rad", m.theta0_min_rad},
                  {"theta0_max_rad", m.theta0_max_rad},
                  {"theta0_min_over_pi", m.theta0_min_rad / M_PI},
                  {"theta0_max_over_pi", m.theta0_max_rad / M_PI},
                  {"area_m2", m.area_m2},
                  {"perimeter_m", m.perimeter_m},
                  {"area_ratio", m.area_ratio},
                  {"perimeter_ratio", m.perimeter_ratio},
                  {"area_ratio_to_circle", m.area_ratio_to_circle},
                  {"perimeter_ratio_to_circle", m.perimeter_ratio_to_circle}};
  write_text_atomically(path, j.dump(2) + "\n");
}

} // namespace rbc::shape_prep
