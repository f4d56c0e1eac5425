# MPS step benchmarks (label benchmark; not part of the CI tier). See ../BENCHMARKS.md.
add_executable(bench_mps_step bench_mps_step.cpp)
target_link_libraries(bench_mps_step PRIVATE rbc_mps benchmark::benchmark rbc_build_flags)
add_test(NAME bench_mps_step COMMAND bench_mps_step --benchmark_min_time=2)
set_tests_properties(bench_mps_step PROPERTIES LABELS benchmark TIMEOUT 1800)

add_executable(mps-step-timer mps_step_timer.cpp)
target_link_libraries(mps-step-timer PRIVATE rbc_mps rbc_common rbc_build_flags)
add_test(NAME mps_step_timer COMMAND mps-step-timer 200)
set_tests_properties(mps_step_timer PROPERTIES LABELS benchmark TIMEOUT 1800)
