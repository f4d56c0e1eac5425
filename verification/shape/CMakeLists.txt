# Verification of the membrane model and the Appendix A shape (issue 3).
rbc_add_gtest(test_bending_modulus LABEL verification TIMEOUT 60
  SOURCES test_bending_modulus.cpp LIBRARIES rbc_membrane nlohmann_json::nlohmann_json)
target_compile_definitions(test_bending_modulus PRIVATE RBC_DATA_REF_DIR="${PROJECT_SOURCE_DIR}/data_ref")

rbc_add_gtest(test_shape_relaxation LABEL verification TIMEOUT 120
  SOURCES test_shape_relaxation.cpp LIBRARIES rbc_shape_prep nlohmann_json::nlohmann_json)
target_compile_definitions(test_shape_relaxation PRIVATE RBC_DATA_REF_DIR="${PROJECT_SOURCE_DIR}/data_ref")

# ---- rbc-shape as later stages use it: the fixture, its outputs read back, determinism, refusals ----
set(shape_fixture_dir ${PROJECT_BINARY_DIR}/fixtures/shape)
add_test(NAME rbc_shape_fixture COMMAND rbc-shape --out ${shape_fixture_dir} --force)
set_tests_properties(rbc_shape_fixture PROPERTIES FIXTURES_SETUP rbc_shape LABELS unit TIMEOUT 120)

add_executable(test_shape_outputs test_shape_outputs.cpp)
target_link_libraries(test_shape_outputs PRIVATE rbc_shape_prep nlohmann_json::nlohmann_json
  VTK::CommonCore VTK::CommonDataModel VTK::IOXML GTest::gtest GTest::gtest_main rbc_build_flags)
target_compile_definitions(test_shape_outputs PRIVATE RBC_SHAPE_FIXTURE_DIR="${shape_fixture_dir}")
add_test(NAME shape_outputs_read_back COMMAND test_shape_outputs)
set_tests_properties(shape_outputs_read_back PROPERTIES FIXTURES_REQUIRED rbc_shape LABELS unit TIMEOUT 60)

# Two runs give byte-identical files.
set(shape_second_dir ${PROJECT_BINARY_DIR}/fixtures/shape-second-run)
add_test(NAME rbc_shape_second_run COMMAND rbc-shape --out ${shape_second_dir} --force)
set_tests_properties(rbc_shape_second_run PROPERTIES FIXTURES_SETUP rbc_shape_second LABELS unit TIMEOUT 120)
foreach(f shape.csv shape.vtp shape.json)
  add_test(NAME rbc_shape_deterministic_${f}
    COMMAND ${CMAKE_COMMAND} -E compare_files ${shape_fixture_dir}/${f} ${shape_second_dir}/${f})
  set_tests_properties(rbc_shape_deterministic_${f} PROPERTIES
    FIXTURES_REQUIRED "rbc_shape;rbc_shape_second" LABELS unit TIMEOUT 30)
endforeach()

# Bad options: exit code 2, the option named, nothing written.
set(refusal_root ${PROJECT_BINARY_DIR}/cli-refusal)
function(rbc_shape_refusal name option args)
  add_test(NAME rbc_shape_refuses_${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rbc-shape> "-DARGS=--out|${refusal_root}/${name}|${args}"
      -DOPTION=${option} -DOUT=${refusal_root}/${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cli_refusal.cmake)
  set_tests_properties(rbc_shape_refuses_${name} PROPERTIES LABELS unit TIMEOUT 30)
endfunction()
rbc_shape_refusal(n_below_3 --n "--n|2")
rbc_shape_refusal(n_not_integer --n "--n|4.5")
rbc_shape_refusal(area_fraction_above_1 --area-fraction "--area-fraction|1.5")
rbc_shape_refusal(area_fraction_zero --area-fraction "--area-fraction|0")
rbc_shape_refusal(kl_kb_negative --kl-kb "--kl-kb|-1")
rbc_shape_refusal(ka_kb_zero --ka-kb "--ka-kb|0")
rbc_shape_refusal(diameter_not_numeric --diameter-m "--diameter-m|abc")
rbc_shape_refusal(diameter_in_micrometres --diameter-m "--diameter-m|6")
rbc_shape_refusal(tolerance_negative --tolerance "--tolerance|-1e-9")
rbc_shape_refusal(unknown_option --frobnicate "--frobnicate|1")

add_test(NAME rbc_shape_refuses_unwritable_out
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rbc-shape> "-DARGS=--out|/proc/rbc-shape-not-writable"
    -DOPTION=--out -DOUT=/proc/rbc-shape-not-writable -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cli_refusal.cmake)
set_tests_properties(rbc_shape_refuses_unwritable_out PROPERTIES LABELS unit TIMEOUT 30)

# Existing results are kept unless --force.
add_test(NAME rbc_shape_refuses_existing_results
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rbc-shape> "-DARGS=--out|${shape_fixture_dir}"
    -DOPTION=--force -DOUT=${shape_fixture_dir} -DOUT_EXISTS=1 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cli_refusal.cmake)
set_tests_properties(rbc_shape_refuses_existing_results PROPERTIES FIXTURES_REQUIRED rbc_shape LABELS unit TIMEOUT 30)
