# REPORT.md per tier, the last step of each tier's fixture chain: it needs every data fixture
# of the tier and runs after the figures' verdict tests (DEPENDS: ordering only, so a failed
# verdict does not stop the report that shows it).
foreach(tier IN LISTS REPRO_TIERS)
  add_test(NAME repro.${tier}.report
    COMMAND ${RBC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/make_report.py --root ${REPRO_ROOT} --tier ${tier})
  set_tests_properties(repro.${tier}.report PROPERTIES
    FIXTURES_REQUIRED "${REPRO_${tier}_FIXTURES}" DEPENDS "${REPRO_${tier}_VERDICT_TESTS}"
    LABELS "${REPRO_${tier}_LABEL};report" TIMEOUT 600)
endforeach()

# The archive that lets a tier longer than one session be completed over several.
add_test(NAME report_archive_runs COMMAND ${RBC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_archive_runs.py)
set_tests_properties(report_archive_runs PROPERTIES LABELS unit TIMEOUT 120)
add_test(NAME report_la_spectrum COMMAND ${RBC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_la_spectrum.py)
set_tests_properties(report_la_spectrum PROPERTIES LABELS unit TIMEOUT 60)
add_test(NAME report_window_metrics COMMAND ${RBC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_window_metrics.py)
set_tests_properties(report_window_metrics PROPERTIES LABELS unit TIMEOUT 60)
add_test(NAME report_make_report COMMAND ${RBC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_make_report.py)
set_tests_properties(report_make_report PROPERTIES LABELS unit TIMEOUT 60)
