# The figure reproductions of Tsubota & Wada (2010), Figs. 2-8, as CTest fixtures chains:
#   rbc-shape (per membrane particle count) -> rbc-run per case (run_case.py) -> rbc-analyze
#   -> one verdict test per figure (figure_verdicts.py: CSV, PNG, verdict per reference value)
#   -> REPORT.md (reproduction/report).
# Two tiers from reproduction/cases/manifest.json: "quick" (label reproduction-quick, in CI)
# and "full" (label reproduction, the paper's resolution). Each test also carries its figure
# as a label, so `ctest -L fig3` runs one figure. Results: ${REPRO_ROOT}/<tier>/...
set(REPRO_ROOT ${PROJECT_BINARY_DIR}/reproduction-results)
set(REPRO_SCRIPTS ${CMAKE_CURRENT_SOURCE_DIR})
set(REPRO_MANIFEST ${PROJECT_SOURCE_DIR}/reproduction/cases/manifest.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${REPRO_MANIFEST} ${PROJECT_SOURCE_DIR}/data_ref/figures.json
  ${REPRO_SCRIPTS}/manifest_to_cmake.py ${REPRO_SCRIPTS}/repro_common.py)
execute_process(COMMAND ${RBC_PYTHON} ${REPRO_SCRIPTS}/manifest_to_cmake.py ${CMAKE_CURRENT_BINARY_DIR}/repro_cases.cmake
  RESULT_VARIABLE repro_manifest_result)
if(NOT repro_manifest_result EQUAL 0)
  message(FATAL_ERROR "reproduction: could not read ${REPRO_MANIFEST} or data_ref/figures.json with ${RBC_PYTHON} (message above)")
endif()
include(${CMAKE_CURRENT_BINARY_DIR}/repro_cases.cmake)

foreach(tier IN LISTS REPRO_TIERS)
  set(label ${REPRO_${tier}_LABEL})
  set(tier_fixtures "")

  # Stage 1: one relaxed shape per membrane particle count the tier needs.
  foreach(n IN LISTS REPRO_${tier}_SHAPES)
    add_test(NAME repro.${tier}.shape.n${n}
      COMMAND rbc-shape --n ${n} --out ${REPRO_ROOT}/${tier}/shapes/n${n} --force)
    set_tests_properties(repro.${tier}.shape.n${n} PROPERTIES
      FIXTURES_SETUP repro_${tier}_shape_n${n} LABELS "${label}" TIMEOUT 600)
  endforeach()

  # Stage 2 and 3: each case once, however many figures use it.
  foreach(case IN LISTS REPRO_${tier}_CASES)
    set(n ${REPRO_${tier}_${case}_SHAPE})
    add_test(NAME repro.${tier}.run.${case}
      COMMAND ${RBC_PYTHON} ${REPRO_SCRIPTS}/run_case.py --root ${REPRO_ROOT} --bin-dir $<TARGET_FILE_DIR:rbc-run>
              --tier ${tier} --case ${case})
    set_tests_properties(repro.${tier}.run.${case} PROPERTIES
      FIXTURES_SETUP repro_${tier}_run_${case} FIXTURES_REQUIRED repro_${tier}_shape_n${n}
      LABELS "${label};${REPRO_${tier}_${case}_FIGS}" TIMEOUT ${REPRO_${tier}_TIMEOUT})
    # Every case is accepted by rbc-run at this tier (input checks and cell placement only, 0.1 s).
    add_test(NAME repro.${tier}.check.${case}
      COMMAND ${RBC_PYTHON} ${REPRO_SCRIPTS}/run_case.py --root ${REPRO_ROOT} --bin-dir $<TARGET_FILE_DIR:rbc-run>
              --tier ${tier} --case ${case} --check)
    set_tests_properties(repro.${tier}.check.${case} PROPERTIES
      FIXTURES_REQUIRED repro_${tier}_shape_n${n} LABELS "unit;${REPRO_${tier}_${case}_FIGS}" TIMEOUT 60)
    add_test(NAME repro.${tier}.analyze.${case}
      COMMAND rbc-analyze ${REPRO_ROOT}/${tier}/runs/${case} ${REPRO_${tier}_ANALYZE_ARGS})
    set_tests_properties(repro.${tier}.analyze.${case} PROPERTIES
      FIXTURES_SETUP repro_${tier}_analyze_${case} FIXTURES_REQUIRED repro_${tier}_run_${case}
      LABELS "${label};${REPRO_${tier}_${case}_FIGS}" TIMEOUT 300)
    list(APPEND tier_fixtures repro_${tier}_analyze_${case})
  endforeach()

  # Fig. 6: F_Mem/F_Fld against L* (elastic force only, on the paper's 48-particle shape).
  set(fig6_fixtures "")
  foreach(ef IN LISTS REPRO_EF_IDS)
    add_test(NAME repro.${tier}.fig6.elastic_force.${ef}
      COMMAND rbc-analyze elastic-force --shape ${REPRO_ROOT}/${tier}/shapes/n48/shape.csv ${REPRO_EF_${ef}_ARGS}
              --out ${REPRO_ROOT}/${tier}/figures/fig6/${ef} --force)
    set_tests_properties(repro.${tier}.fig6.elastic_force.${ef} PROPERTIES
      FIXTURES_SETUP repro_${tier}_ef_${ef} FIXTURES_REQUIRED repro_${tier}_shape_n48
      LABELS "${label};fig6" TIMEOUT 300)
    list(APPEND fig6_fixtures repro_${tier}_ef_${ef})
  endforeach()

  # Fig. 5: the F*_Max = 1.17 / 1.33 lines, and (full tier) the bisection on alpha per Ca_B.
  add_test(NAME repro.${tier}.fig5.transition_lines
    COMMAND rbc-analyze transition-lines --shape ${REPRO_ROOT}/${tier}/shapes/n48/shape.csv
            --out ${REPRO_ROOT}/${tier}/figures/fig5/lines --force)
  set_tests_properties(repro.${tier}.fig5.transition_lines PROPERTIES
    FIXTURES_SETUP repro_${tier}_lines FIXTURES_REQUIRED repro_${tier}_shape_n48
    LABELS "${label};fig5" TIMEOUT 600)
  set(fig5_fixtures repro_${tier}_lines)
  foreach(ca IN LISTS REPRO_${tier}_BISECT_CA_B)
    add_test(NAME repro.${tier}.fig5.bisect.ca${ca}
      COMMAND ${RBC_PYTHON} ${REPRO_SCRIPTS}/bisect_transition.py --root ${REPRO_ROOT}
              --bin-dir $<TARGET_FILE_DIR:rbc-run> --tier ${tier} --ca-b ${ca})
    set_tests_properties(repro.${tier}.fig5.bisect.ca${ca} PROPERTIES
      FIXTURES_SETUP repro_${tier}_bisect_${ca}
      FIXTURES_REQUIRED "repro_${tier}_lines;repro_${tier}_shape_n${REPRO_${tier}_BISECT_SHAPE}"
      LABELS "${label};fig5" TIMEOUT 200000)
    list(APPEND fig5_fixtures repro_${tier}_bisect_${ca})
  endforeach()
  list(APPEND tier_fixtures ${fig6_fixtures} ${fig5_fixtures})

  # One verdict test per figure that has something to judge in this tier.
  set(verdict_tests "")
  foreach(fig IN LISTS REPRO_FIGURES)
    set(needed "")
    foreach(case IN LISTS REPRO_${tier}_${fig}_CASES)
      list(APPEND needed repro_${tier}_analyze_${case})
    endforeach()
    if(fig STREQUAL "fig6")
      set(needed ${fig6_fixtures})
    elseif(fig STREQUAL "fig5")
      set(needed ${fig5_fixtures})
      # fig5.no_intermittency (in the tiers that have it) also reads the mode census of the
      # alpha = 1 cases of Figs. 3-4.
      if(REPRO_${tier}_FIG5_READS_FIG4)
        foreach(case IN LISTS REPRO_${tier}_fig4_CASES)
          list(APPEND needed repro_${tier}_analyze_${case})
        endforeach()
      endif()
    endif()
    if(NOT needed)
      continue()  # a figure with no case in this tier has nothing to judge
    endif()
    add_test(NAME repro.${tier}.${fig}.verdict
      COMMAND ${RBC_PYTHON} ${REPRO_SCRIPTS}/figure_verdicts.py --root ${REPRO_ROOT} --tier ${tier} --figure ${fig})
    set_tests_properties(repro.${tier}.${fig}.verdict PROPERTIES
      FIXTURES_REQUIRED "${needed}" LABELS "${label};${fig}" TIMEOUT 300)
    list(APPEND verdict_tests repro.${tier}.${fig}.verdict)
  endforeach()
  set(REPRO_${tier}_VERDICT_TESTS ${verdict_tests} PARENT_SCOPE)
  set(REPRO_${tier}_VERDICT_TESTS ${verdict_tests})
  set(REPRO_${tier}_FIXTURES ${tier_fixtures} PARENT_SCOPE)
  set(REPRO_${tier}_FIXTURES ${tier_fixtures})
  set(REPRO_${tier}_LABEL ${label} PARENT_SCOPE)
endforeach()
set(REPRO_ROOT ${REPRO_ROOT} PARENT_SCOPE)
set(REPRO_TIERS ${REPRO_TIERS} PARENT_SCOPE)

# The arithmetic of data_ref/inconsistencies.json, recomputed from the paper's inputs (seconds).
add_test(NAME repro.quick.inconsistencies
  COMMAND ${RBC_PYTHON} ${REPRO_SCRIPTS}/check_inconsistencies.py)
set_tests_properties(repro.quick.inconsistencies PROPERTIES LABELS "reproduction-quick;reproduction" TIMEOUT 60)

# The scripts' logic with stand-in executables (seconds): Fig. 5's bisection and its reuse of
# finished runs; run_case.py --continue and --check; figure_verdicts.py's census check.
add_test(NAME repro_bisect_transition
  COMMAND ${RBC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_bisect_transition.py)
set_tests_properties(repro_bisect_transition PROPERTIES LABELS unit TIMEOUT 120)
add_test(NAME repro_figure_verdicts
  COMMAND ${RBC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_figure_verdicts.py)
set_tests_properties(repro_figure_verdicts PROPERTIES LABELS unit TIMEOUT 60)
add_test(NAME repro_run_case
  COMMAND ${RBC_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_run_case.py)
set_tests_properties(repro_run_case PROPERTIES LABELS unit TIMEOUT 120)
