# Stage 3 — analysis of run directories and shape files (rbc-analyze, issue 6):
# motion metrics and classification (Sec. II C, Figs. 2–4), the elastic resistance force of
# Sec. III D (Eqs. 6–7, Figs. 5–6) and the Ca_B <-> k_B mappings (Sec. II C, Appendix B).
add_library(rbc_analysis
  angle_series.cpp
  angle_unwrapping.cpp
  motion_metrics.cpp
  motion_segments.cpp
  cell_deformation.cpp
  run_directory.cpp
  capillary_number.cpp
  periodic_interpolation.cpp
  elastic_resistance.cpp
  transition_lines.cpp
  python_plot.cpp
  shape_commands.cpp)
target_include_directories(rbc_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rbc_analysis
  PUBLIC rbc_common rbc_membrane nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE GSL::gsl rbc_build_flags)
# The plotting scripts and the Python that has matplotlib/vtk (Debian's /usr/bin/python3).
target_compile_definitions(rbc_analysis PRIVATE
  RBC_ANALYSIS_PLOT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plots"
  RBC_ANALYSIS_PYTHON="${RBC_PYTHON}")

add_executable(rbc-analyze main.cpp)
target_link_libraries(rbc-analyze PRIVATE rbc_analysis CLI11::CLI11 rbc_build_flags)

rbc_add_gtest(test_analysis LABEL unit TIMEOUT 60
  SOURCES tests/test_angle_series.cpp tests/test_motion_classification.cpp tests/test_motion_segments.cpp
          tests/test_capillary_number.cpp tests/test_elastic_resistance.cpp tests/test_shape_commands.cpp
          tests/test_cell_deformation.cpp
  LIBRARIES rbc_analysis)

# Verification of Sec. III D: F*_Max at the paper's simulated transitions on the relaxed shape
# that the rbc_shape fixture (shape_prep / verification/shape) writes.
add_executable(test_analysis_verification tests/test_elastic_force_transitions.cpp)
target_link_libraries(test_analysis_verification PRIVATE rbc_analysis GTest::gtest rbc_build_flags)
target_compile_definitions(test_analysis_verification PRIVATE
  RBC_DATA_REF_DIR="${PROJECT_SOURCE_DIR}/data_ref")
# What the code must get right (Eq. 7, the trend with Ca_B) is verification and runs in CI.
# Whether our F*_Max lands in the paper's 1.17-1.33 band is a paper-vs-ours verdict of
# Figs. 5-6: it is labelled `reproduction`, so a miss is reported as a failed verdict of the
# full tier instead of being hidden or blocking CI (see data_ref/elastic_force.json).
gtest_discover_tests(test_analysis_verification DISCOVERY_MODE PRE_TEST
  EXTRA_ARGS ${PROJECT_BINARY_DIR}/fixtures/shape/shape.csv
  TEST_FILTER "-*InPapersRange"
  PROPERTIES LABELS verification TIMEOUT 60 FIXTURES_REQUIRED rbc_shape
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
gtest_discover_tests(test_analysis_verification DISCOVERY_MODE PRE_TEST
  EXTRA_ARGS ${PROJECT_BINARY_DIR}/fixtures/shape/shape.csv
  TEST_FILTER "*InPapersRange"
  PROPERTIES LABELS reproduction TIMEOUT 60 FIXTURES_REQUIRED rbc_shape
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(test_analysis PRIVATE RBC_DATA_REF_DIR="${PROJECT_SOURCE_DIR}/data_ref")
