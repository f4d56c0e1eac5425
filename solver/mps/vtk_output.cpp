#include "solver/mps/vtk_output.hpp"

#include "solver/common/atomic_file.hpp"
#include "solver/common/error.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkIndent.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cstdio>
#include <sstream>

namespace rbc::mps {

ParticleVtkSeries::ParticleVtkSeries(std::filesystem::path dir, std::string basename, Selection selection)
    : dir_(std::move(dir)), basename_(std::move(basename)), selection_(selection) {
  rbc::require(std::filesystem::is_directory(dir_), "VTK output: directory '", dir_.string(), "' does not exist");
  rbc::require(!basename_.empty(), "VTK output: empty basename");
}

std::filesystem::path ParticleVtkSeries::write(const Particles& p, double time_s) {
  std::vector<int> selected;
  for (int k = 0; k < p.size(); ++k)
    if (selection_ == Selection::all || is_mobile(p.type[static_cast<std::size_t>(k)])) selected.push_back(k);
  const auto n = static_cast<vtkIdType>(selected.size());

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  vtkNew<vtkCellArray> cells;
  auto make = [&](const char* name, int components) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfComponents(components);
    a->SetNumberOfTuples(n);
    return a;
  };
  auto velocity = make("velocity_m_s", 3);
  auto pressure = make("pressure_Pa", 1);
  auto density_n = make("number_density", 1);
  auto viscosity = make("viscosity_Pa_s", 1);
  auto density = make("density_kg_m3", 1);
  vtkNew<vtkUnsignedCharArray> type;
  type->SetName("type");
  type->SetNumberOfTuples(n);
  vtkNew<vtkUnsignedCharArray> phase;
  phase->SetName("phase");
  phase->SetNumberOfTuples(n);
  for (vtkIdType s = 0; s < n; ++s) {
    const int k = selected[static_cast<std::size_t>(s)];
    points->SetPoint(s, p.position_m(0, k), p.position_m(1, k), 0.0);
    const vtkIdType id = s;
    cells->InsertNextCell(1, &id);
    velocity->SetTuple3(s, p.velocity_m_s(0, k), p.velocity_m_s(1, k), 0.0);
    pressure->SetValue(s, p.pressure_Pa[k]);
    density_n->SetValue(s, p.number_density[k]);
    viscosity->SetValue(s, p.viscosity_Pa_s[k]);
    density->SetValue(s, p.density_kg_m3[k]);
    type->SetValue(s, static_cast<unsigned char>(p.type[static_cast<std::size_t>(k)]));
    phase->SetValue(s, static_cast<unsigned char>(p.phase[static_cast<std::size_t>(k)]));
  }
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  grid->SetCells(VTK_VERTEX, cells);
  for (vtkDataArray* a : {static_cast<vtkDataArray*>(velocity), static_cast<vtkDataArray*>(pressure),
                          static_cast<vtkDataArray*>(density_n), static_cast<vtkDataArray*>(viscosity),
                          static_cast<vtkDataArray*>(density), static_cast<vtkDataArray*>(type.GetPointer()),
                          static_cast<vtkDataArray*>(phase.GetPointer())})
    grid->GetPointData()->AddArray(a);
  grid->GetPointData()->SetActiveVectors("velocity_m_s");

  char index[32];
  std::snprintf(index, sizeof index, "_%06zu.vtu", entries_.size());
  std::string name = basename_;
  name.append(index);
  const std::filesystem::path target = dir_ / name;
  rbc::write_atomically(target, [&](const std::filesystem::path& tmp) {
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    writer->SetFileName(tmp.string().c_str());
    writer->SetInputData(grid);
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    rbc::require(writer->Write() == 1, "VTK output: writing '", tmp.string(), "' failed");
  });
  entries_.emplace_back(time_s, name);

  // The collection index: <VTKFile type="Collection"><Collection><DataSet timestep file/>...
  vtkNew<vtkXMLDataElement> root;
  root->SetName("VTKFile");
  root->SetAttribute("type", "Collection");
  root->SetAttribute("version", "0.1");
  root->SetAttribute("byte_order", "LittleEndian");
  vtkNew<vtkXMLDataElement> collection;
  collection->SetName("Collection");
  for (const auto& [t, file] : entries_) {
    vtkNew<vtkXMLDataElement> ds;
    ds->SetName("DataSet");
    char stamp[40];
    std::snprintf(stamp, sizeof stamp, "%.17g", t);
    ds->SetAttribute("timestep", stamp);
    ds->SetAttribute("group", "");
    ds->SetAttribute("part", "0");
    ds->SetAttribute("file", file.c_str());
    collection->AddNestedElement(ds);
  }
  root->AddNestedElement(collection);
  std::ostringstream xml;
  xml.precision(17);
  xml << "<?xml version=\"1.0\"?>\n";
  root->PrintXML(xml, vtkIndent());
  rbc::write_text_atomically(pvd_path(), xml.str());
  return target;
}

} // namespace rbc::mps
