#include "solver/rbc/run_output.hpp"

#include "solver/common/atomic_file.hpp"
#include "solver/common/error.hpp"
#include "solver/membrane/polygon.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyLine.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>
#include <vtkXMLUtilities.h>

#include <cstdio>
#include <iomanip>
#include <sstream>

namespace rbc::coupled {
namespace {

template <typename T> vtkSmartPointer<T> make() { return vtkSmartPointer<T>::New(); }

vtkSmartPointer<vtkDoubleArray> array(const char* name, int components, vtkIdType n) {
  auto a = make<vtkDoubleArray>();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(n);
  return a;
}

template <typename Writer, typename Data> void write_vtk(const std::filesystem::path& path, Data* data) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    auto w = make<Writer>();
    w->SetFileName(tmp.string().c_str());
    w->SetInputData(data);
    w->SetDataModeToBinary();
    ensure_numerics(w->Write() == 1, "VTK writer failed on ", tmp.string());
  });
}

std::string numbered(const char* prefix, std::size_t k, const char* ext) {
  std::ostringstream os;
  os << prefix << '_' << std::setw(5) << std::setfill('0') << k << ext;
  return os.str();
}

} // namespace

RunOutput::RunOutput(std::filesystem::path dir, bool restart, std::uintmax_t angles_bytes,
                     std::vector<Snapshot> snapshots)
    : dir_(std::move(dir)), snapshots_(std::move(snapshots)) {
  const auto path = dir_ / "angles.csv";
  if (restart && std::filesystem::exists(path)) {
    std::string header;
    std::getline(std::ifstream(path), header);
    require(header == angles_header || header == angles_header_without_deformation, path.string(),
            ": header is not one rbc-run writes, cannot resume into it (found '", header, "')");
    with_deformation_ = header == angles_header;
    require(std::filesystem::file_size(path) >= angles_bytes, path.string(), " holds ",
            std::filesystem::file_size(path), " bytes, fewer than the ", angles_bytes,
            " the checkpoint records: it was changed after the checkpoint, cannot resume into it");
    std::filesystem::resize_file(path, angles_bytes); // drop rows written after the checkpoint
    angles_.open(path, std::ios::app);
  } else {
    angles_.open(path, std::ios::trunc);
    angles_ << angles_header << '\n';
  }
  require(angles_.good(), "cannot write ", path.string());
  angles_.flush();
  angles_ << std::setprecision(10);
}

std::uintmax_t RunOutput::angles_bytes() {
  angles_.flush();
  return std::filesystem::file_size(dir_ / "angles.csv");
}

void RunOutput::append_angles(const AngleRow& r) {
  angles_ << r.t_s << ',' << r.gamma_t << ',' << r.phi_la_rad << ',' << r.phi_mem_rad << ',' << r.area_m2 << ','
          << r.perimeter_m << ',' << r.stretch_energy_J_per_m << ',' << r.bending_energy_J_per_m << ','
          << r.inner_particles_outside << ',' << r.plasma_particles_inside << ',' << r.fluid_beyond_walls << ','
          << r.min_pair_distance_m << ',' << r.inner_density_mean_deviation << ','
          << r.inner_density_max_deviation << ',' << r.transmural_pressure_Pa << ',' << r.dt_s;
  if (with_deformation_) angles_ << ',' << r.taylor_deformation;
  angles_ << '\n';
  angles_.flush(); // a killed run keeps every completed step
}

void RunOutput::write_snapshot(const CoupledState& s, const MembraneModel& model, double period_m) {
  const std::size_t k = snapshots_.size();
  // Membrane: closed polyline with spring force, theta, reference angle and the marker flag.
  {
    const Eigen::Matrix2Xd r = s.membrane_positions(period_m);
    const auto n = static_cast<vtkIdType>(r.cols());
    membrane::Points gradient = membrane::Points::Zero(2, r.cols());
    membrane::add_gradient(model.stretch, r, gradient);
    membrane::add_gradient(model.bending, r, gradient);
    const Eigen::VectorXd theta = membrane::turning_angles(r);
    auto points = make<vtkPoints>();
    auto force = array("spring_force_N", 3, n), th = array("theta_rad", 1, n),
         ref = array("reference_angle_rad", 1, n), vel = array("velocity_m_s", 3, n);
    auto marker = make<vtkIntArray>();
    marker->SetName("marker");
    marker->SetNumberOfTuples(n);
    auto line = make<vtkPolyLine>();
    line->GetPointIds()->SetNumberOfIds(n + 1);
    for (vtkIdType i = 0; i < n; ++i) {
      points->InsertNextPoint(r(0, i), r(1, i), 0.0);
      force->SetTuple3(i, -gradient(0, i), -gradient(1, i), 0.0);
      th->SetValue(i, theta(i));
      ref->SetValue(i, model.bending.reference_angle_rad(i));
      const auto& v = s.particles.velocity_m_s.col(s.membrane[static_cast<std::size_t>(i)]);
      vel->SetTuple3(i, v.x(), v.y(), 0.0);
      marker->SetValue(i, i == s.marker ? 1 : 0);
      line->GetPointIds()->SetId(i, i);
    }
    line->GetPointIds()->SetId(n, 0); // closed
    auto lines = make<vtkCellArray>();
    lines->InsertNextCell(line);
    auto poly = make<vtkPolyData>();
    poly->SetPoints(points);
    poly->SetLines(lines);
    for (auto* a : {force.GetPointer(), th.GetPointer(), ref.GetPointer(), vel.GetPointer()})
      poly->GetPointData()->AddArray(a);
    poly->GetPointData()->AddArray(marker);
    write_vtk<vtkXMLPolyDataWriter>(dir_ / numbered("membrane", k, ".vtp"), poly.GetPointer());
  }
  // Fluid: every particle as a vertex with the MPS fields.
  {
    const auto& P = s.particles;
    const auto n = static_cast<vtkIdType>(P.size());
    auto points = make<vtkPoints>();
    auto vel = array("velocity_m_s", 3, n), p = array("pressure_Pa", 1, n), nd = array("number_density", 1, n),
         mu = array("viscosity_Pa_s", 1, n);
    auto type = make<vtkIntArray>(), phase = make<vtkIntArray>();
    type->SetName("type");
    type->SetNumberOfTuples(n);
    phase->SetName("phase");
    phase->SetNumberOfTuples(n);
    auto grid = make<vtkUnstructuredGrid>();
    grid->Allocate(n);
    for (vtkIdType i = 0; i < n; ++i) {
      points->InsertNextPoint(P.position_m(0, i), P.position_m(1, i), 0.0);
      vel->SetTuple3(i, P.velocity_m_s(0, i), P.velocity_m_s(1, i), 0.0);
      p->SetValue(i, P.pressure_Pa(i));
      nd->SetValue(i, P.number_density(i));
      mu->SetValue(i, P.viscosity_Pa_s(i));
      type->SetValue(i, static_cast<int>(P.type[static_cast<std::size_t>(i)]));
      phase->SetValue(i, static_cast<int>(P.phase[static_cast<std::size_t>(i)]));
      grid->InsertNextCell(VTK_VERTEX, 1, &i);
    }
    grid->SetPoints(points);
    for (auto* a : {vel.GetPointer(), p.GetPointer(), nd.GetPointer(), mu.GetPointer()}) grid->GetPointData()->AddArray(a);
    grid->GetPointData()->AddArray(type);
    grid->GetPointData()->AddArray(phase);
    write_vtk<vtkXMLUnstructuredGridWriter>(dir_ / numbered("fluid", k, ".vtu"), grid.GetPointer());
  }
  snapshots_.push_back({s.time_s, numbered("membrane", k, ".vtp")});
  write_pvd("membrane.pvd", "membrane");
  write_pvd("fluid.pvd", "fluid");
}

void RunOutput::write_pvd(const std::string& name, const std::string& prefix) const {
  // The collection file, built with VTK's XML element tree (not hand-made XML).
  auto root = make<vtkXMLDataElement>();
  root->SetName("VTKFile");
  root->SetAttribute("type", "Collection");
  root->SetAttribute("version", "0.1");
  auto collection = make<vtkXMLDataElement>();
  collection->SetName("Collection");
  for (std::size_t k = 0; k < snapshots_.size(); ++k) {
    auto ds = make<vtkXMLDataElement>();
    ds->SetName("DataSet");
    ds->SetDoubleAttribute("timestep", snapshots_[k].time_s);
    ds->SetAttribute("part", "0");
    ds->SetAttribute("file", numbered(prefix.c_str(), k, prefix == "membrane" ? ".vtp" : ".vtu").c_str());
    collection->AddNestedElement(ds);
  }
  root->AddNestedElement(collection);
  std::ostringstream os;
  os << "<?xml version=\"1.0\"?>\n";
  vtkXMLUtilities::FlattenElement(root, os);
  os << '\n';
  write_text_atomically(dir_ / name, os.str());
}

} // namespace rbc::coupled
