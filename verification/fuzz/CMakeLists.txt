# libFuzzer targets for the two input readers (issue 8). Only with -DRBC_FUZZ=ON and clang:
#   cmake -S . -B build/fuzz -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DRBC_FUZZ=ON
#   cmake --build build/fuzz --target fuzz_case_reader fuzz_shape_file
# The readers' sources are compiled into each target with the fuzzer instrumentation (and toml++
# in header-only mode, so its parser is instrumented too); nothing else of the project is built.
# ci/fuzz-short runs both for 30 s on the committed corpus (corpus/<target>/).
option(RBC_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(NOT RBC_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RBC_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

add_library(rbc_fuzz_flags INTERFACE)
target_compile_options(rbc_fuzz_flags INTERFACE -g -O1 -fno-omit-frame-pointer
  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(rbc_fuzz_flags INTERFACE -fsanitize=fuzzer,address,undefined)

get_target_property(rbc_toml_include tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
add_executable(fuzz_case_reader fuzz_case_reader.cpp
  ${PROJECT_SOURCE_DIR}/solver/rbc/case_reader.cpp ${PROJECT_SOURCE_DIR}/solver/rbc/case_parameters.cpp)
target_include_directories(fuzz_case_reader PRIVATE ${PROJECT_SOURCE_DIR} ${rbc_toml_include})
target_compile_definitions(fuzz_case_reader PRIVATE TOML_HEADER_ONLY=1)
target_link_libraries(fuzz_case_reader PRIVATE rbc_fuzz_flags)

add_executable(fuzz_shape_file fuzz_shape_file.cpp
  ${PROJECT_SOURCE_DIR}/solver/membrane/shape_file.cpp ${PROJECT_SOURCE_DIR}/solver/membrane/polygon.cpp
  ${PROJECT_SOURCE_DIR}/solver/common/atomic_file.cpp)
target_include_directories(fuzz_shape_file PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fuzz_shape_file PRIVATE Eigen3::Eigen rbc_fuzz_flags)
