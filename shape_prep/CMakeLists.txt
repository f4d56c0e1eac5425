# Stage 1 — Appendix A shape-change simulation (rbc-shape): swollen circle -> biconcave RBC.
add_library(rbc_shape_prep
  shape_parameters.cpp appendix_a_model.cpp damped_dynamics.cpp bfgs2_minimiser.cpp
  shape_metrics.cpp shape_comparison.cpp shape_outputs.cpp shape_preparation.cpp)
target_include_directories(rbc_shape_prep PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rbc_shape_prep
  PUBLIC rbc_membrane rbc_common Eigen3::Eigen
  PRIVATE GSL::gsl nlohmann_json::nlohmann_json VTK::CommonCore VTK::CommonDataModel VTK::IOXML rbc_build_flags)

add_executable(rbc-shape main.cpp)
target_link_libraries(rbc-shape PRIVATE rbc_shape_prep CLI11::CLI11 rbc_build_flags)

rbc_add_gtest(test_shape_prep LABEL unit TIMEOUT 60 SOURCES tests/test_shape_prep.cpp LIBRARIES rbc_shape_prep)
