# Verification of the coupled cell (issues 5, 9): area conservation and impermeability of the
# membrane at the paper's resolution and the production step, in short runs for CI.
add_executable(test_coupled_conservation test_coupled_conservation.cpp)
target_link_libraries(test_coupled_conservation PRIVATE rbc_coupled GTest::gtest GTest::gtest_main rbc_build_flags)
target_compile_definitions(test_coupled_conservation PRIVATE
  RBC_SHAPE_FILE="${PROJECT_BINARY_DIR}/fixtures/shape/shape.csv"
  RBC_OUT_DIR="${PROJECT_BINARY_DIR}/verification_coupled_runs")
add_test(NAME coupled_conservation COMMAND test_coupled_conservation)
set_tests_properties(coupled_conservation PROPERTIES LABELS verification TIMEOUT 240
  FIXTURES_REQUIRED rbc_shape FIXTURES_SETUP coupled_short_runs)
set_tests_properties(coupled_conservation PROPERTIES ENVIRONMENT "GTEST_FILTER=-CoupledConservationFull.*:DynamicSimilarity.*")
# Same Re and Ca_B set by u0, by rho or by mu_out: the same motion (four 10-step runs).
add_test(NAME coupled_dynamic_similarity COMMAND test_coupled_conservation --gtest_filter=DynamicSimilarity.*)
set_tests_properties(coupled_dynamic_similarity PROPERTIES LABELS verification TIMEOUT 300 FIXTURES_REQUIRED rbc_shape)

# Issue 9 at full length (50 ms at rest; gamma t = 200 in shear): label reproduction.
# One fixture per run, so a plot starts only the runs it draws. (A run that fails its bounds
# prints its drift curve in its own output; the plot is then not run.)
foreach(full RestStiffestFlatNaturalState50ms ShearFlatNaturalStateCaB05To200 ShearAlpha35CaB5To200
        ShearAlpha1CaB005To200)
  add_test(NAME coupled_conservation_full_${full}
    COMMAND test_coupled_conservation --gtest_filter=CoupledConservationFull.${full})
  set_tests_properties(coupled_conservation_full_${full} PROPERTIES LABELS reproduction TIMEOUT 7200
    FIXTURES_REQUIRED rbc_shape FIXTURES_SETUP coupled_full_${full})
endforeach()

# The drift curves (area, inner mean and local number density) next to the paper's constant area.
if(RBC_PYTHON)
  set(runs ${PROJECT_BINARY_DIR}/verification_coupled_runs)
  set(plot ${CMAKE_CURRENT_SOURCE_DIR}/plot_drift.py)
  add_test(NAME coupled_conservation_drift_plot COMMAND ${RBC_PYTHON} ${plot} ${runs}/drift_short.png
    ${runs}/rest_ca0.05_theta0=rest,Ca_B=0.05,theta0=0 ${runs}/shear_ca0.5_theta0=shear,Ca_B=0.5,theta0=0)
  set_tests_properties(coupled_conservation_drift_plot PROPERTIES LABELS verification TIMEOUT 60
    FIXTURES_REQUIRED coupled_short_runs)
  add_test(NAME coupled_conservation_full_drift_plot_rest COMMAND ${RBC_PYTHON} ${plot} ${runs}/drift_full_rest.png
    ${runs}/full_rest=rest,Ca_B=0.05,theta0=0)
  add_test(NAME coupled_conservation_full_drift_plot_shear COMMAND ${RBC_PYTHON} ${plot}
    ${runs}/drift_full_shear.png ${runs}/full_shear_theta0_ca0.5=theta0=0,Ca_B=0.5
    ${runs}/full_shear_alpha3.5_ca5=alpha=3.5,Ca_B=5 ${runs}/full_shear_alpha1_ca0.05=alpha=1,Ca_B=0.05)
  set_tests_properties(coupled_conservation_full_drift_plot_rest PROPERTIES LABELS reproduction TIMEOUT 60
    FIXTURES_REQUIRED coupled_full_RestStiffestFlatNaturalState50ms)
  set_tests_properties(coupled_conservation_full_drift_plot_shear PROPERTIES LABELS reproduction TIMEOUT 60
    FIXTURES_REQUIRED "coupled_full_ShearFlatNaturalStateCaB05To200;coupled_full_ShearAlpha35CaB5To200;coupled_full_ShearAlpha1CaB005To200")
endif()

# The coupled step on the plane flows of issue 4 (no cell): Couette at three resolutions with both
# wall treatments and pressure levels, start-up Couette, two-layer Couette at mu' = 5 (~1 min).
add_executable(test_coupled_plane_flows test_coupled_plane_flows.cpp)
target_link_libraries(test_coupled_plane_flows PRIVATE rbc_coupled GTest::gtest GTest::gtest_main rbc_build_flags)
add_test(NAME coupled_plane_flows COMMAND test_coupled_plane_flows)
set_tests_properties(coupled_plane_flows PROPERTIES LABELS verification TIMEOUT 600)
