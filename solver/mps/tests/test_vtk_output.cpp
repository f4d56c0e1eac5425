// The .vtu series reads back through VTK's own reader and the .pvd parses as XML listing
// every step (what ParaView needs to open an interrupted run).
#include "solver/mps/channel_lattice.hpp"
#include "solver/mps/vtk_output.hpp"

#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUtilities.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <unistd.h>

using namespace rbc::mps;

TEST(VtkOutput, VtuReadsBackAndPvdListsEverySteps) {
  std::string leaf = "rbc_mps_vtk_";
  leaf.append(std::to_string(::getpid()));
  const auto dir = std::filesystem::temp_directory_path() / leaf;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ChannelSpec spec;
  spec.cells_x = 8;
  spec.fluid_layers = 5;
  spec.top_wall_velocity_m_s = Eigen::Vector2d(-1e-2, 0);
  Particles p = ChannelLattice(spec).build();
  for (int k = 0; k < p.size(); ++k) {
    p.pressure_Pa[k] = 0.1 * k;
    p.velocity_m_s(1, k) = 1e-4 * k;
    p.number_density[k] = 6.5 + 1e-3 * k;
  }
  ParticleVtkSeries series(dir, "fluid");
  const double times[] = {0.0, 1.25e-5, 2.5e-5};
  for (double t : times) series.write(p, t);

  // .vtu: mobile particles only, arrays with SI names.
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName((dir / "fluid_000002.vtu").string().c_str());
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  ASSERT_EQ(grid->GetNumberOfPoints(), spec.cells_x * spec.fluid_layers);
  ASSERT_EQ(grid->GetNumberOfCells(), spec.cells_x * spec.fluid_layers);
  for (const char* name : {"velocity_m_s", "pressure_Pa", "number_density", "type", "viscosity_Pa_s"})
    ASSERT_NE(grid->GetPointData()->GetArray(name), nullptr) << name;
  const int k = 17;  // a fluid particle: fluid rows come first
  EXPECT_DOUBLE_EQ(grid->GetPointData()->GetArray("pressure_Pa")->GetTuple1(k), 0.1 * k);
  EXPECT_DOUBLE_EQ(grid->GetPointData()->GetArray("velocity_m_s")->GetComponent(k, 1), 1e-4 * k);
  EXPECT_DOUBLE_EQ(grid->GetPointData()->GetArray("viscosity_Pa_s")->GetTuple1(k), spec.viscosity_Pa_s);
  double xyz[3];
  grid->GetPoint(k, xyz);
  EXPECT_DOUBLE_EQ(xyz[0], p.position_m(0, k));
  EXPECT_DOUBLE_EQ(xyz[1], p.position_m(1, k));

  // .pvd: a Collection with one DataSet per write, in order, pointing at existing files.
  vtkSmartPointer<vtkXMLDataElement> root;
  root.TakeReference(vtkXMLUtilities::ReadElementFromFile(series.pvd_path().string().c_str()));
  ASSERT_NE(root, nullptr);
  EXPECT_STREQ(root->GetName(), "VTKFile");
  EXPECT_STREQ(root->GetAttribute("type"), "Collection");
  vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
  ASSERT_NE(collection, nullptr);
  ASSERT_EQ(collection->GetNumberOfNestedElements(), 3);
  for (int i = 0; i < 3; ++i) {
    vtkXMLDataElement* ds = collection->GetNestedElement(i);
    EXPECT_STREQ(ds->GetName(), "DataSet");
    double t = -1.0;
    ASSERT_TRUE(ds->GetScalarAttribute("timestep", t));
    EXPECT_DOUBLE_EQ(t, times[i]);
    EXPECT_TRUE(std::filesystem::exists(dir / ds->GetAttribute("file")));
  }
  // No temporary files left behind.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    ++files;
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
  }
  EXPECT_EQ(files, 4);
  std::filesystem::remove_all(dir);
}

#include "solver/mps/channel_flow.hpp"

#include <sstream>

TEST(VtkOutput, ChannelFlowWritesSeriesAndLogsTimeStep) {
  std::string leaf = "rbc_mps_flow_";
  leaf.append(std::to_string(::getpid()));
  const auto dir = std::filesystem::temp_directory_path() / leaf;
  std::filesystem::remove_all(dir);
  ChannelFlowSettings s;
  s.channel.cells_x = 12;
  s.channel.fluid_layers = 10;
  s.channel.top_wall_velocity_m_s = Eigen::Vector2d(1e-2, 0.0);
  s.output_dir = dir;
  s.output_interval_s = 1.0e-4;
  std::ostringstream log;
  s.log = &log;
  s.log_every = 1;
  ChannelFlow flow(s);
  flow.run(3.0e-4);  // dt = 4e-5 s (Courant 1): outputs at 0, 1e-4, 2e-4 (+/- a step), 3e-4
  vtkSmartPointer<vtkXMLDataElement> root;
  root.TakeReference(vtkXMLUtilities::ReadElementFromFile((dir / "fluid.pvd").string().c_str()));
  ASSERT_NE(root, nullptr);
  vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
  ASSERT_NE(collection, nullptr);
  EXPECT_EQ(collection->GetNumberOfNestedElements(), 4);
  double last = -1.0;
  collection->GetNestedElement(collection->GetNumberOfNestedElements() - 1)->GetScalarAttribute("timestep", last);
  EXPECT_NEAR(last, 3.0e-4, 1e-12);
  EXPECT_NE(log.str().find("limiting=advective"), std::string::npos) << log.str();
  std::filesystem::remove_all(dir);
}
