# The coupled RBC-in-shear model (Tsubota & Wada 2010) and its executable rbc-run.
add_library(rbc_coupled
  case_parameters.cpp
  case_reader.cpp
  cell_measurement.cpp
  cell_placement.cpp
  implicit_springs.cpp
  velocity_block_factor.cpp
  block_preconditioner.cpp
  background_factorisation.cpp
  coupled_step.cpp
  run_output.cpp
  checkpoint.cpp
  coupled_run.cpp
)
target_include_directories(rbc_coupled PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rbc_coupled
  PUBLIC rbc_common rbc_membrane rbc_mps Eigen3::Eigen Threads::Threads
  PRIVATE rbc_build_flags SuiteSparse::SuiteSparse tomlplusplus::tomlplusplus VTK::CommonCore VTK::CommonDataModel VTK::IOXML)

add_executable(rbc-run apps/rbc_run.cpp)
target_link_libraries(rbc-run PRIVATE rbc_coupled CLI11::CLI11 rbc_build_flags)

rbc_add_gtest(test_rbc_case LABEL unit SOURCES tests/test_case_parameters.cpp LIBRARIES rbc_coupled
  tomlplusplus::tomlplusplus TIMEOUT 60)
rbc_add_gtest(test_rbc_cell_setup LABEL unit SOURCES tests/test_cell_setup.cpp LIBRARIES rbc_coupled TIMEOUT 60)
rbc_add_gtest(test_rbc_run_output LABEL unit SOURCES tests/test_run_output.cpp LIBRARIES rbc_coupled TIMEOUT 60)
rbc_add_gtest(test_rbc_block_preconditioner LABEL unit SOURCES tests/test_block_preconditioner.cpp
  LIBRARIES rbc_coupled TIMEOUT 120)
rbc_add_gtest(test_rbc_background_factorisation LABEL unit SOURCES tests/test_background_factorisation.cpp
  LIBRARIES rbc_coupled TIMEOUT 120)
rbc_add_gtest(test_rbc_shifting_rate LABEL unit SOURCES tests/test_shifting_rate.cpp LIBRARIES rbc_coupled
  tomlplusplus::tomlplusplus TIMEOUT 120)

# ---- rbc-run with bad input: non-zero exit, a message naming the problem, nothing written. ----
set(RBC_TEST_SHAPE ${CMAKE_CURRENT_SOURCE_DIR}/tests/data/ellipse_shape.csv)
set(RBC_CLI_DIR ${PROJECT_BINARY_DIR}/rbc_cli_tests)
file(MAKE_DIRECTORY ${RBC_CLI_DIR})
file(WRITE ${RBC_CLI_DIR}/malformed.toml "alpha = = 1\n")
file(WRITE ${RBC_CLI_DIR}/unknown_key.toml "alpah = 1.0\n")
file(WRITE ${RBC_CLI_DIR}/clockwise.csv "i,x_m,y_m,theta0_rad\n0,0,0,0\n1,0,1e-6,0\n2,1e-6,1e-6,0\n3,1e-6,0,0\n")
file(WRITE ${RBC_CLI_DIR}/other_case.toml "alpha = 0.5\n")
function(rbc_cli_failure name expect)
  cmake_parse_arguments(ARG "" "PREPARE" "ARGS" ${ARGN})
  set(out ${RBC_CLI_DIR}/${name}_out)
  string(REPLACE "@OUT@" "${out}" args "${ARG_ARGS}")
  string(REPLACE ";" "|" args "${args}") # list separator that survives the command line
  add_test(NAME rbc_run_refuses_${name}
    COMMAND ${CMAKE_COMMAND} -DRBC_RUN=$<TARGET_FILE:rbc-run> -DOUT=${out} "-DEXPECT=${expect}"
      "-DARGS=${args}" -DPREPARE=${ARG_PREPARE} -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_expect_failure.cmake)
  set_tests_properties(rbc_run_refuses_${name} PROPERTIES LABELS unit TIMEOUT 60)
endfunction()
set(S --shape ${RBC_TEST_SHAPE})
rbc_cli_failure(unknown_key "alpah.*did you mean 'alpha'" ARGS ${RBC_CLI_DIR}/unknown_key.toml ${S} --out @OUT@)
rbc_cli_failure(unknown_set_key "viscosity_ratoi.*viscosity_ratio" ARGS ${S} --set viscosity_ratoi=2 --out @OUT@)
rbc_cli_failure(malformed_toml "malformed TOML at line 1" ARGS ${RBC_CLI_DIR}/malformed.toml ${S} --out @OUT@)
rbc_cli_failure(missing_case "case file .*does not exist" ARGS ${RBC_CLI_DIR}/nothing.toml ${S} --out @OUT@)
rbc_cli_failure(wrong_type "'alpha'.*expected a number" ARGS ${S} --set alpha=true --out @OUT@)
rbc_cli_failure(negative_d0 "'d0_m'.*out of range" ARGS ${S} --set d0_m=-4e-7 --out @OUT@)
rbc_cli_failure(zero_mu "'mu_out_Pa_s'.*out of range" ARGS ${S} --set mu_out_Pa_s=0 --out @OUT@)
rbc_cli_failure(negative_alpha "'alpha'.*-1" ARGS ${S} --set alpha=-1 --out @OUT@)
rbc_cli_failure(zero_ca_b "'ca_b'.*out of range" ARGS ${S} --set ca_b=0 --out @OUT@)
rbc_cli_failure(nan_value "'viscosity_ratio'.*not finite" ARGS ${S} --set viscosity_ratio=nan --out @OUT@)
rbc_cli_failure(zero_end "'end_gamma_t'.*out of range" ARGS ${S} --set end_gamma_t=0 --out @OUT@)
rbc_cli_failure(bad_natural_state "'natural_state'.*flat" ARGS ${S} --set natural_state=flat --out @OUT@)
rbc_cli_failure(exclusive_keys "mutually exclusive" ARGS ${S} --set ca_b=1 --set k_b_N=1e-10 --out @OUT@)
rbc_cli_failure(key_without_effect "'alpha' = 2 has no effect with natural_state = .uniform." ARGS ${S}
  --set natural_state=uniform --set alpha=2 --out @OUT@)
rbc_cli_failure(missing_shape "shape" ARGS --shape ${RBC_CLI_DIR}/no_such_shape.csv --out @OUT@)
rbc_cli_failure(clockwise_shape "clockwise" ARGS --shape ${RBC_CLI_DIR}/clockwise.csv --out @OUT@)
rbc_cli_failure(no_shape_option "--shape is required" ARGS --out @OUT@)
rbc_cli_failure(cell_too_big "does not fit" ARGS ${S} --set channel_height_m=3.2e-6 --out @OUT@)
rbc_cli_failure(existing_results "already|exist|--force" ARGS ${S} --out @OUT@ PREPARE existing)
rbc_cli_failure(restart_without_checkpoint "no checkpoint.bin" ARGS ${S} --restart ${RBC_CLI_DIR} --out @OUT@)
rbc_cli_failure(background_with_ldlt "'background_refactor_every_steps' = 3 has no effect with coupled_preconditioner = .ldlt."
  ARGS ${S} --set coupled_preconditioner=ldlt --set background_refactor_every_steps=3 --out @OUT@)
rbc_cli_failure(background_with_refactor_every "'refactor_every_steps' = 4 has no effect with background_refactor_every_steps = 3"
  ARGS ${S} --set refactor_every_steps=4 --set background_refactor_every_steps=3 --out @OUT@)
rbc_cli_failure(negative_background "'background_refactor_every_steps'.*out of range"
  ARGS ${S} --set background_refactor_every_steps=-1 --out @OUT@)

if(RBC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
rbc_add_gtest(test_rbc_implicit_springs LABEL unit SOURCES tests/test_implicit_springs.cpp LIBRARIES rbc_coupled
  TIMEOUT 60)
