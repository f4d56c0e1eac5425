# Reliability of the three executables (issue 8): bad input is refused with a message naming the
# problem, a non-zero exit and earlier results untouched; interrupted runs leave readable results
# and restart exactly. README.md lists every case with its expected message.
set(rel_inputs ${CMAKE_CURRENT_SOURCE_DIR}/inputs)
set(rel_root ${PROJECT_BINARY_DIR}/reliability)
set(rel_shape ${PROJECT_SOURCE_DIR}/solver/rbc/tests/data/ellipse_shape.csv) # small valid cell (48 particles)

# ---- Good results that the refusals must leave untouched (CTest fixtures) ----
set(good_run ${rel_root}/good/run)
add_test(NAME reliability_good_run
  COMMAND rbc-run --shape ${rel_shape} --set max_steps=2 --set output_every_gamma_t=0.04 --out ${good_run} --force)
set_tests_properties(reliability_good_run PROPERTIES FIXTURES_SETUP reliability_run LABELS unit TIMEOUT 120)

set(good_shape ${rel_root}/good/shape)
add_test(NAME reliability_good_shape COMMAND rbc-shape --n 24 --out ${good_shape} --force)
set_tests_properties(reliability_good_shape PROPERTIES FIXTURES_SETUP reliability_shape LABELS unit TIMEOUT 60)

set(good_force ${rel_root}/good/elastic_force)
add_test(NAME reliability_good_elastic_force
  COMMAND rbc-analyze elastic-force --shape ${rel_shape} --ca-b 1 --alpha 1 --samples 64 --no-plots
    --out ${good_force} --force)
set_tests_properties(reliability_good_elastic_force PROPERTIES FIXTURES_SETUP reliability_force LABELS unit
  TIMEOUT 60)

# rbc_refusal(<name> <executable> <seed> <expected message> ARGS ... [PREPARE cmd...])
# <seed>: run | shape | force (a copy of that good result), a folder of inputs/ (the bad input,
# copied so a wrongly accepted run cannot write into the source tree), or none (OUT must stay absent).
# In ARGS, @OUT@ is the test's own directory, where the seed is copied.
function(rbc_refusal name exe seed expect)
  cmake_parse_arguments(ARG "" "" "ARGS;PREPARE" ${ARGN})
  set(out ${rel_root}/refusals/${name})
  set(fixture "")
  if(seed STREQUAL "run")
    set(seed_dir ${good_run})
    set(fixture reliability_run)
  elseif(seed STREQUAL "shape")
    set(seed_dir ${good_shape})
    set(fixture reliability_shape)
  elseif(seed STREQUAL "force")
    set(seed_dir ${good_force})
    set(fixture reliability_force)
  elseif(seed STREQUAL "none")
    set(seed_dir "")
  else()
    set(seed_dir ${rel_inputs}/${seed})
  endif()
  string(REPLACE ";" "|" args "${ARG_ARGS}")
  string(REPLACE ";" "|" prepare "${ARG_PREPARE}")
  add_test(NAME reliability_refuses_${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${exe}> "-DARGS=${args}" "-DEXPECT=${expect}" -DOUT=${out}
      -DSEED=${seed_dir} "-DPREPARE=${prepare}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)
  set_tests_properties(reliability_refuses_${name} PROPERTIES LABELS unit TIMEOUT 120)
  if(fixture)
    set_tests_properties(reliability_refuses_${name} PROPERTIES FIXTURES_REQUIRED ${fixture})
  endif()
endfunction()

# ... and the guard against that toml++ bug still accepts UTF-8 in comments.
add_test(NAME reliability_accepts_utf8_comments
  COMMAND rbc-run ${rel_inputs}/utf8_comments.toml --shape ${rel_shape} --out ${rel_root}/utf8_comments --force)
set_tests_properties(reliability_accepts_utf8_comments PROPERTIES LABELS unit TIMEOUT 120)

# rbc-run over a good run directory with --force: the bad input must be refused before anything
# in the directory is touched.
set(run_over --out @OUT@ --force)
set(S --shape ${rel_shape})
set(I ${rel_inputs})
# -- case file: malformed TOML
rbc_refusal(run_toml_unclosed_string rbc-run run "malformed TOML at line 1" ARGS ${I}/malformed_unclosed_string.toml ${S} ${run_over})
rbc_refusal(run_toml_duplicate_key rbc-run run "malformed TOML at line 2" ARGS ${I}/malformed_duplicate_key.toml ${S} ${run_over})
rbc_refusal(run_toml_integer_overflow rbc-run run "malformed TOML at line 1" ARGS ${I}/malformed_integer_overflow.toml ${S} ${run_over})
# (no line number: where the first non-ASCII byte falls depends on the checkpoint's bytes, e.g. its case hash)
rbc_refusal(run_toml_binary_file rbc-run run "non-ASCII byte at line" ARGS ${good_run}/checkpoint.bin ${S} ${run_over})
# found by verification/fuzz: toml++ 3.3 hits __builtin_unreachable on this (marzer/tomlplusplus#295)
rbc_refusal(run_toml_non_ascii_key rbc-run run "non-ASCII byte at line 1, column 14" ARGS ${I}/non_ascii_key.toml ${S} ${run_over})
rbc_refusal(run_set_non_ascii_value rbc-run run "non-ASCII byte at line 1, column 2" ARGS ${S} --set "alpha=1µ" ${run_over})
rbc_refusal(run_case_is_directory rbc-run run "is not a regular file" ARGS ${I} ${S} ${run_over})
# -- unknown keys, with the nearest valid key
rbc_refusal(run_unknown_key_typo rbc-run run "unknown case key 'viscosity_ration'" ARGS ${I}/unknown_key_typo.toml ${S} ${run_over})
rbc_refusal(run_unknown_key_nearest rbc-run run "did you mean 'viscosity_ratio'" ARGS ${I}/unknown_key_typo.toml ${S} ${run_over})
rbc_refusal(run_unknown_table rbc-run run "unknown case key 'membrane'" ARGS ${I}/unknown_key_table.toml ${S} ${run_over})
rbc_refusal(run_set_without_value rbc-run run "--set 'mu_out_Pa_s': expected key=value" ARGS ${S} --set mu_out_Pa_s ${run_over})
# -- wrong types
rbc_refusal(run_type_string_for_number rbc-run run "'d0_m' (case file ${I}/type_string_for_number.toml): expected a number [m], got string" ARGS ${I}/type_string_for_number.toml ${S} ${run_over})
rbc_refusal(run_type_float_for_integer rbc-run run "expected an integer, got number 4.5" ARGS ${I}/type_float_for_integer.toml ${S} ${run_over})
rbc_refusal(run_type_integer_for_boolean rbc-run run "expected true or false, got integer 1" ARGS ${I}/type_integer_for_boolean.toml ${S} ${run_over})
rbc_refusal(run_type_array_for_number rbc-run run "got an array" ARGS ${I}/type_array_for_number.toml ${S} ${run_over})
rbc_refusal(run_type_date_for_number rbc-run run "got a date/time" ARGS ${I}/type_date_for_number.toml ${S} ${run_over})
rbc_refusal(run_type_number_for_text rbc-run run "expected a string, got integer 1" ARGS ${I}/type_number_for_text.toml ${S} ${run_over})
rbc_refusal(run_set_word_for_integer rbc-run run "value 'many' is not a valid number" ARGS ${S} --set wall_layers=many ${run_over})
# -- out of range and non-finite
rbc_refusal(run_d0_zero rbc-run run "value 0 is out of range (0, 0.01] [m]" ARGS ${I}/range_d0_zero.toml ${S} ${run_over})
rbc_refusal(run_mu_negative rbc-run run "value -0.001 is out of range" ARGS ${I}/range_mu_negative.toml ${S} ${run_over})
rbc_refusal(run_alpha_negative rbc-run run "'alpha' (case file" ARGS ${I}/range_alpha_negative.toml ${S} ${run_over})
rbc_refusal(run_ca_b_negative rbc-run run "'ca_b' (case file" ARGS ${I}/range_ca_b_negative.toml ${S} ${run_over})
rbc_refusal(run_end_negative rbc-run run "'end_gamma_t' (case file" ARGS ${I}/range_end_negative.toml ${S} ${run_over})
rbc_refusal(run_ca_b_inf rbc-run run "'ca_b' (case file" ARGS ${I}/nonfinite_ca_b_inf.toml ${S} ${run_over})
rbc_refusal(run_d0_nan rbc-run run "value nan is not finite" ARGS ${I}/nonfinite_d0_nan.toml ${S} ${run_over})
rbc_refusal(run_alpha_overflow rbc-run run "'1e400' could not be interpreted as a value" ARGS ${I}/nonfinite_alpha_overflow.toml ${S} ${run_over})
rbc_refusal(run_set_end_minus_inf rbc-run run "'end_gamma_t' (--set end_gamma_t=-inf): value -inf is not finite" ARGS ${S} --set end_gamma_t=-inf ${run_over})
rbc_refusal(run_d0_not_dividing_channel rbc-run run "must be a whole multiple" ARGS ${S} --set d0_m=3e-7 ${run_over})
# rbc-run --check refuses the same input, and accepts a good case without writing anything.
rbc_refusal(run_check_d0_not_dividing_channel rbc-run none "must be a whole multiple" ARGS ${S} --set d0_m=3e-7 --check)
add_test(NAME reliability_check_accepts_good_case COMMAND rbc-run ${S} --set ca_b=0.05 --check)
set_tests_properties(reliability_check_accepts_good_case PROPERTIES LABELS unit TIMEOUT 60
  PASS_REGULAR_EXPRESSION "rbc-run --check: case and shape accepted; placement: [0-9]+ plasma")
# -- shape files
rbc_refusal(run_shape_empty rbc-run run "is empty" ARGS --shape ${I}/shape_empty.csv ${run_over})
rbc_refusal(run_shape_binary rbc-run run "is not a text CSV file" ARGS --shape ${good_run}/checkpoint.bin ${run_over})
rbc_refusal(run_shape_directory rbc-run run "is not a regular file" ARGS --shape ${I} ${run_over})
rbc_refusal(run_shape_wrong_header rbc-run run "expected 'i,x_m,y_m,theta0_rad'" ARGS --shape ${I}/shape_wrong_header.csv ${run_over})
rbc_refusal(run_shape_missing_column rbc-run run "3 columns, expected 4" ARGS --shape ${I}/shape_missing_column.csv ${run_over})
rbc_refusal(run_shape_non_numeric rbc-run run "value 'one' is not a number" ARGS --shape ${I}/shape_non_numeric.csv ${run_over})
rbc_refusal(run_shape_nan rbc-run run "is not finite (NaN or Inf)" ARGS --shape ${I}/shape_nan.csv ${run_over})
rbc_refusal(run_shape_header_only rbc-run run "0 points, a closed membrane needs at least 3" ARGS --shape ${I}/shape_header_only.csv ${run_over})
rbc_refusal(run_shape_two_points rbc-run run "2 points, a closed membrane needs at least 3" ARGS --shape ${I}/shape_two_points.csv ${run_over})
rbc_refusal(run_shape_self_intersecting rbc-run run "intersects itself" ARGS --shape ${I}/shape_self_intersecting.csv ${run_over})
rbc_refusal(run_shape_duplicate_point rbc-run run "coincide" ARGS --shape ${I}/shape_duplicate_point.csv ${run_over})
rbc_refusal(run_shape_micrometres rbc-run run "micrometre values in a metre column" ARGS --shape ${I}/shape_micrometres.csv ${run_over})
rbc_refusal(run_shape_theta0_degrees rbc-run run "angles must be in radians" ARGS --shape ${I}/shape_theta0_degrees.csv ${run_over})
# -- geometry and output directory
rbc_refusal(run_cell_longer_than_channel rbc-run run "does not fit in the periodic length" ARGS ${S} --set channel_length_m=8e-6 ${run_over})
rbc_refusal(run_out_under_regular_file rbc-run run "cannot create directory" ARGS ${S} --out @OUT@/angles.csv/run)
rbc_refusal(run_out_is_regular_file rbc-run run "exists and is not a directory" ARGS ${S} --out @OUT@/angles.csv --force)
rbc_refusal(run_out_in_proc rbc-run none "--out: cannot create directory '/proc/rbc-reliability-run'" ARGS ${S} --out /proc/rbc-reliability-run)
rbc_refusal(run_restart_into_other_results rbc-run run "already holds results; pass --force" ARGS ${S} --restart ${good_run} --out @OUT@)
# -- restarts
rbc_refusal(run_restart_other_case rbc-run run "the checkpoint was written by another case or shape" ARGS ${S} --set alpha=0.5 --restart @OUT@ --out @OUT@)
rbc_refusal(run_restart_other_shape rbc-run run "the checkpoint was written by another case or shape" ARGS --shape ${I}/shape_other_cell.csv --restart @OUT@ --out @OUT@)
rbc_refusal(run_restart_not_a_checkpoint rbc-run run "is not an rbc-run checkpoint" ARGS ${S} --restart @OUT@ --out @OUT@
  PREPARE ${CMAKE_COMMAND} -E copy ${I}/not_a_checkpoint.bin @OUT@/checkpoint.bin)
rbc_refusal(run_restart_truncated_checkpoint rbc-run run "is truncated" ARGS ${S} --restart @OUT@ --out @OUT@
  PREPARE truncate -s 4000 @OUT@/checkpoint.bin)

# rbc-shape over a good shape directory with --force (its option checks are in verification/shape).
rbc_refusal(shape_perturbation_nan rbc-shape shape "--perturbation: value nan" ARGS --perturbation nan --out @OUT@ --force)
rbc_refusal(shape_diameter_inf rbc-shape shape "--diameter-m: value inf" ARGS --diameter-m inf --out @OUT@ --force)
rbc_refusal(shape_max_steps_zero rbc-shape shape "--max-steps: value 0 must be positive" ARGS --max-steps 0 --out @OUT@ --force)
rbc_refusal(shape_out_under_regular_file rbc-shape shape "cannot create directory" ARGS --out @OUT@/shape.csv/again)
rbc_refusal(shape_out_is_regular_file rbc-shape shape "exists and is not a directory" ARGS --out @OUT@/shape.json --force)

# rbc-analyze: run directories with bad angles.csv (the bad input is the seed), and elastic-force.
rbc_refusal(analyze_run_dir_missing rbc-analyze none "RUN_DIR: '${rel_root}/refusals/analyze_run_dir_missing' is not a directory" ARGS @OUT@ --no-plots)
rbc_refusal(analyze_run_dir_without_angles rbc-analyze shape "holds no angles.csv" ARGS @OUT@ --no-plots)
rbc_refusal(analyze_angles_empty rbc-analyze angles_empty "file is empty (no header line)" ARGS @OUT@ --no-plots)
rbc_refusal(analyze_angles_binary rbc-analyze angles_binary "header column 1 must be 't_s'" ARGS @OUT@ --no-plots)
rbc_refusal(analyze_angles_wrong_header rbc-analyze angles_wrong_header "found 'time'" ARGS @OUT@ --no-plots)
rbc_refusal(analyze_angles_nan rbc-analyze angles_nan "column 'phi_LA_rad' is not a finite number: 'nan'" ARGS @OUT@ --no-plots)
rbc_refusal(analyze_angles_short_row rbc-analyze angles_short_row ":3: expected 4 fields as in the header, found 3" ARGS @OUT@ --no-plots)
rbc_refusal(analyze_angles_time_backwards rbc-analyze angles_time_backwards "gamma_t must increase strictly" ARGS @OUT@ --no-plots)
set(ef elastic-force --ca-b 1 --alpha 1 --samples 64 --no-plots)
rbc_refusal(analyze_shape_missing rbc-analyze force "shape file '${I}/no_such_shape.csv' does not exist" ARGS ${ef} --shape ${I}/no_such_shape.csv --out @OUT@ --force)
rbc_refusal(analyze_shape_clockwise rbc-analyze force "the points run clockwise" ARGS ${ef} --shape ${I}/shape_clockwise.csv --out @OUT@ --force)
rbc_refusal(analyze_shape_inf rbc-analyze force "is not finite (NaN or Inf)" ARGS ${ef} --shape ${I}/shape_inf.csv --out @OUT@ --force)
rbc_refusal(analyze_shape_micrometres rbc-analyze force "micrometre values in a metre column" ARGS ${ef} --shape ${I}/shape_micrometres.csv --out @OUT@ --force)
rbc_refusal(analyze_shape_bad_new_out rbc-analyze none "is not finite (NaN or Inf)" ARGS ${ef} --shape ${I}/shape_nan.csv --out @OUT@)
rbc_refusal(analyze_transition_lines_bad_new_out rbc-analyze none "a closed membrane needs at least 3" ARGS transition-lines --shape ${I}/shape_two_points.csv --no-plots --out @OUT@)
rbc_refusal(analyze_ca_b_zero rbc-analyze force "--ca-b must be positive, got 0" ARGS elastic-force --shape ${rel_shape} --ca-b 0 --alpha 1 --out @OUT@ --force)
rbc_refusal(analyze_ca_b_nan rbc-analyze force "--ca-b must be positive, got nan" ARGS elastic-force --shape ${rel_shape} --ca-b nan --alpha 1 --out @OUT@ --force)
rbc_refusal(analyze_alpha_negative rbc-analyze force "--alpha must be >= 0, got -1" ARGS elastic-force --shape ${rel_shape} --ca-b 1 --alpha -1 --out @OUT@ --force)
rbc_refusal(analyze_mapping_unknown rbc-analyze force "--mapping: unknown Ca_B mapping 'paper'" ARGS elastic-force --shape ${rel_shape} --ca-b 1 --alpha 1 --mapping paper --out @OUT@ --force)
rbc_refusal(analyze_existing_results rbc-analyze force "already holds results; pass --force" ARGS ${ef} --shape ${rel_shape} --out @OUT@)
rbc_refusal(analyze_out_under_regular_file rbc-analyze force "cannot create directory" ARGS ${ef} --shape ${rel_shape} --out @OUT@/elastic_force.csv/again)

# ---- Interrupted runs: SIGTERM/SIGINT, kill -9, restart reproduces the uninterrupted run ----
add_executable(test_interrupted_runs test_interrupted_runs.cpp)
target_link_libraries(test_interrupted_runs PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML
  GTest::gtest GTest::gtest_main rbc_build_flags)
target_compile_definitions(test_interrupted_runs PRIVATE RBC_RUN="$<TARGET_FILE:rbc-run>" RBC_SHAPE="${rel_shape}"
  RBC_RELIABILITY_DIR="${rel_root}/interrupted")
add_dependencies(test_interrupted_runs rbc-run)
# Each test makes its own uninterrupted run to compare with, so they run in any order or at once.
gtest_discover_tests(test_interrupted_runs TEST_PREFIX reliability. DISCOVERY_MODE PRE_TEST
  PROPERTIES LABELS unit TIMEOUT 300
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
