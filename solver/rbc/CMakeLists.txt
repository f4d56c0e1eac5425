# The coupled RBC-in-shear model (Tsubota & Wada 2010) and its executable rbc-run.
add_library(rbc_coupled
  case_parameters.cpp
  case_reader.cpp
)
target_include_directories(rbc_coupled PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rbc_coupled
  PUBLIC rbc_common Eigen3::Eigen
  PRIVATE rbc_build_flags tomlplusplus::tomlplusplus)

rbc_add_gtest(test_rbc_case LABEL unit SOURCES tests/test_case_parameters.cpp LIBRARIES rbc_coupled
  tomlplusplus::tomlplusplus TIMEOUT 60)
