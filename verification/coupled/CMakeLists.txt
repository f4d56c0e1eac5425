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
set_tests_properties(coupled_conservation PROPERTIES ENVIRONMENT "GTEST_FILTER=-CoupledConservationFull.*")

# Issue 9 at full length (50 ms at rest; gamma t = 200 in shear): label reproduction.
foreach(full RestStiffestFlatNaturalState50ms ShearFlatNaturalStateCaB05To200 ShearAlpha35CaB5To200
        ShearAlpha1CaB005To200)
  add_test(NAME coupled_conservation_full_${full}
    COMMAND test_coupled_conservation --gtest_filter=CoupledConservationFull.${full})
  set_tests_properties(coupled_conservation_full_${full} PROPERTIES LABELS reproduction TIMEOUT 7200
    FIXTURES_REQUIRED rbc_shape)
endforeach()
