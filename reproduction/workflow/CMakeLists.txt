# The Snakemake workflow, tested locally on the quick tier (label reproduction-quick):
# a dry run of both tiers (the whole DAG resolves: every case file, shape and bisection), a real
# run of the cheapest figure (Fig. 6: shape + elastic force + verdict) with --cores 2, and a real run
# of one coupled case through the shape, run_case and analyze rules (the cheapest quick case).
# It writes to its own results root so it never races the CTest fixture chains.
find_program(RBC_SNAKEMAKE snakemake DOC "Debian's snakemake 7 (ci/install-deps)")
set(sm_root ${PROJECT_BINARY_DIR}/reproduction-snakemake)
# Each test has its own working directory (.snakemake lock), so ctest -j2 can run them together.
set(sm_cmd ${RBC_SNAKEMAKE} -s ${CMAKE_CURRENT_SOURCE_DIR}/Snakefile --cores 2 --quiet)
if(NOT RBC_SNAKEMAKE)
  # No silent skip: the test exists and fails, naming what is missing.
  add_test(NAME repro.quick.snakemake.available
    COMMAND sh -c "echo 'snakemake not found at configure time: install it (ci/install-deps) and re-run cmake'; exit 1")
  set_tests_properties(repro.quick.snakemake.available PROPERTIES LABELS reproduction-quick)
  return()
endif()
foreach(tier quick full)
  add_test(NAME repro.quick.snakemake.dry_run_${tier}
    COMMAND ${sm_cmd} -n --directory ${sm_root}-dry-${tier}
            --config bin=$<TARGET_FILE_DIR:rbc-run> root=${sm_root}-dry-${tier} tier=${tier})
  set_tests_properties(repro.quick.snakemake.dry_run_${tier} PROPERTIES LABELS "reproduction-quick;workflow" TIMEOUT 300)
endforeach()
add_test(NAME repro.quick.snakemake.fig6
  COMMAND ${sm_cmd} --directory ${sm_root} --forceall ${sm_root}/quick/figures/fig6/verdicts.json
          --config bin=$<TARGET_FILE_DIR:rbc-run> root=${sm_root} tier=quick)
set_tests_properties(repro.quick.snakemake.fig6 PROPERTIES LABELS "reproduction-quick;workflow;fig6" TIMEOUT 600)
add_test(NAME repro.quick.snakemake.case
  COMMAND ${sm_cmd} --directory ${sm_root}-case --forceall
          ${sm_root}-case/quick/runs/uniform_theta0_0_ca0.5/summary.json
          --config bin=$<TARGET_FILE_DIR:rbc-run> root=${sm_root}-case tier=quick)
set_tests_properties(repro.quick.snakemake.case PROPERTIES LABELS "reproduction-quick;workflow" TIMEOUT 900)
