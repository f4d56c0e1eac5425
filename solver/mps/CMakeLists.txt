# 2-D MPS incompressible-flow core (Koshizuka & Oka 1996), issue 4.
add_library(rbc_mps
  particles.cpp
  kernel.cpp
  channel_lattice.cpp
  neighbour_search.cpp
  operators.cpp
  sparse_spd_solver.cpp
  implicit_viscous_predictor.cpp
  pressure_solver.cpp
  time_step_control.cpp
  particle_regularisation.cpp
  vtk_output.cpp
  channel_flow.cpp)
target_include_directories(rbc_mps PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rbc_mps
  # SuiteSparse is public: two_level_preconditioner.hpp holds a CHOLMOD factor.
  PUBLIC Eigen3::Eigen rbc_common SuiteSparse::SuiteSparse
  PRIVATE rbc_build_flags VTK::CommonCore VTK::CommonDataModel VTK::IOXML)

rbc_add_gtest(test_mps_unit LABEL unit TIMEOUT 120
  SOURCES tests/test_kernel_operators.cpp tests/test_neighbour_search.cpp tests/test_vtk_output.cpp
          tests/test_solvers.cpp
  LIBRARIES rbc_mps VTK::CommonCore VTK::CommonDataModel VTK::IOXML)

if(RBC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
