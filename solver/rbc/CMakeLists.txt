# The coupled RBC-in-shear model (Tsubota & Wada 2010) and its executable rbc-run.
add_library(rbc_coupled
  case_parameters.cpp
  case_reader.cpp
  cell_measurement.cpp
  cell_placement.cpp
  neighbour_pairs.cpp
  coupled_step.cpp
  run_output.cpp
  checkpoint.cpp
  coupled_run.cpp
)
target_include_directories(rbc_coupled PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rbc_coupled
  PUBLIC rbc_common rbc_membrane Eigen3::Eigen
  PRIVATE rbc_build_flags tomlplusplus::tomlplusplus VTK::CommonCore VTK::CommonDataModel VTK::IOXML)

add_executable(rbc-run apps/rbc_run.cpp)
target_link_libraries(rbc-run PRIVATE rbc_coupled CLI11::CLI11 rbc_build_flags)

rbc_add_gtest(test_rbc_case LABEL unit SOURCES tests/test_case_parameters.cpp LIBRARIES rbc_coupled
  tomlplusplus::tomlplusplus TIMEOUT 60)
