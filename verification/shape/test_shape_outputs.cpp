// Reads back what `rbc-shape` wrote into the fixture directory (FIXTURES_REQUIRED rbc_shape):
// shape.csv through the solver's reader, shape.vtp through VTK's XML reader, shape.json.
#include "shape_prep/shape_metrics.hpp"
#include "solver/membrane/shape_file.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <cmath>
#include <fstream>

namespace {
const std::filesystem::path dir = RBC_SHAPE_FIXTURE_DIR;
}

TEST(ShapeOutputs, CsvIsCentredAlignedCounterClockwiseWithOwnAngles) {
  const auto s = rbc::membrane::read_shape_file(dir / "shape.csv");
  ASSERT_EQ(s.r_m.cols(), 48);
  const double l0 = rbc::membrane::perimeter(s.r_m) / 48;
  EXPECT_LT(rbc::membrane::centroid(s.r_m).norm(), 1e-9 * l0);
  EXPECT_GT(rbc::membrane::signed_area(s.r_m), 0.0);
  // Long axis along x: aligning again changes nothing.
  const auto again = rbc::shape_prep::align_to_principal_axes(s.r_m);
  EXPECT_LT((again - s.r_m).cwiseAbs().maxCoeff(), 1e-9 * l0);
  EXPECT_GT(s.r_m.row(0).maxCoeff() - s.r_m.row(0).minCoeff(), s.r_m.row(1).maxCoeff() - s.r_m.row(1).minCoeff());
  const Eigen::VectorXd theta = rbc::membrane::turning_angles(s.r_m);
  EXPECT_LT((theta - s.theta0_rad).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(s.theta0_rad.sum(), 2 * M_PI, 1e-12);
}

TEST(ShapeOutputs, VtpIsAClosedPolylineWithTheDeclaredArrays) {
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName((dir / "shape.vtp").string().c_str());
  reader->Update();
  vtkPolyData* poly = reader->GetOutput();
  ASSERT_EQ(poly->GetNumberOfPoints(), 48);
  ASSERT_EQ(poly->GetNumberOfLines(), 1);
  vtkNew<vtkIdList> ids;
  poly->GetLines()->InitTraversal();
  poly->GetLines()->GetNextCell(ids);
  ASSERT_EQ(ids->GetNumberOfIds(), 49);
  EXPECT_EQ(ids->GetId(0), ids->GetId(48));
  const auto csv = rbc::membrane::read_shape_file(dir / "shape.csv");
  vtkDataArray* theta0 = poly->GetPointData()->GetArray("theta0_rad");
  ASSERT_NE(theta0, nullptr);
  ASSERT_NE(poly->GetPointData()->GetArray("index"), nullptr);
  for (vtkIdType i = 0; i < 48; ++i) {
    EXPECT_NEAR(theta0->GetTuple1(i), csv.theta0_rad(i), 1e-15);
    EXPECT_NEAR(poly->GetPoint(i)[0], csv.r_m(0, i), 1e-20);
  }
  for (const char* name : {"area_m2", "perimeter_m", "length_m", "thickness_m", "diameter_m", "n_particles",
                           "area_fraction", "kl_over_kb", "ka_over_kb", "k_B_N"})
    EXPECT_NE(poly->GetFieldData()->GetArray(name), nullptr) << name;
  EXPECT_NEAR(poly->GetFieldData()->GetArray("area_m2")->GetTuple1(0), rbc::membrane::signed_area(csv.r_m), 1e-24);
}

TEST(ShapeOutputs, JsonHoldsParametersResidualsAndMetrics) {
  std::ifstream in(dir / "shape.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("parameters").at("n_particles").get<int>(), 48);
  EXPECT_TRUE(j.at("damped_dynamics").at("converged").get<bool>());
  EXPECT_GT(j.at("damped_dynamics").at("steps").get<long>(), 0);
  const auto csv = rbc::membrane::read_shape_file(dir / "shape.csv");
  EXPECT_NEAR(j.at("metrics").at("theta0_max_rad").get<double>(), csv.theta0_rad.maxCoeff(), 1e-15);
  EXPECT_NEAR(j.at("metrics").at("perimeter_m").get<double>(), rbc::membrane::perimeter(csv.r_m), 1e-20);
}
