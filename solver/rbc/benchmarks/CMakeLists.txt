# Coupled-step benchmark (label benchmark; not part of the CI tier).
add_executable(bench_coupled_step bench_coupled_step.cpp)
target_link_libraries(bench_coupled_step PRIVATE rbc_coupled rbc_shape_prep benchmark::benchmark rbc_build_flags)
add_test(NAME bench_coupled_step COMMAND bench_coupled_step)
set_tests_properties(bench_coupled_step PROPERTIES LABELS benchmark TIMEOUT 1800)
