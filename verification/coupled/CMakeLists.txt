# Verification of the coupled cell (issues 5, 9): area conservation and impermeability of the
# membrane at the paper's resolution and the production step, in short runs for CI.
add_executable(test_coupled_conservation test_coupled_conservation.cpp)
target_link_libraries(test_coupled_conservation PRIVATE rbc_coupled GTest::gtest GTest::gtest_main rbc_build_flags)
target_compile_definitions(test_coupled_conservation PRIVATE
  RBC_SHAPE_FILE="${PROJECT_BINARY_DIR}/fixtures/shape/shape.csv"
  RBC_OUT_DIR="${PROJECT_BINARY_DIR}/verification_coupled_runs")
add_test(NAME coupled_conservation COMMAND test_coupled_conservation)
set_tests_properties(coupled_conservation PROPERTIES LABELS verification TIMEOUT 240
  FIXTURES_REQUIRED rbc_shape)
