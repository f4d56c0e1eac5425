# mps-rbc — verification and reproduction suite for Tsubota & Wada, Phys. Rev. E 81, 011910 (2010).
# Three stages wired through files: shape_prep (rbc-shape) -> solver (rbc-run) -> analysis (rbc-analyze).
cmake_minimum_required(VERSION 3.25)
project(mps_rbc VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RBC_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (the ci preset)" OFF)
option(RBC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (the debug preset)" OFF)
option(RBC_BUILD_BENCHMARKS "Build the Google Benchmark targets (label benchmark)" ON)

# Every executable in one folder of the build tree.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Warnings and sanitizers apply to the project's own targets only, through this interface target.
add_library(rbc_build_flags INTERFACE)
target_compile_options(rbc_build_flags INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${RBC_WARNINGS_AS_ERRORS}>:-Werror>)
if(RBC_SANITIZE)
  target_compile_options(rbc_build_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(rbc_build_flags INTERFACE -fsanitize=address,undefined)
endif()

# ---- Dependencies: all from Debian 12 packages (ci/install-deps); nothing is downloaded. ----
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
if(RBC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# SuiteSparse 5.12 on Debian 12 ships no CMake config: locate CHOLMOD and its companions by hand.
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(ss_lib cholmod amd camd colamd ccolamd suitesparseconfig umfpack)
  find_library(SUITESPARSE_${ss_lib}_LIBRARY NAMES ${ss_lib} REQUIRED)
  list(APPEND SUITESPARSE_LIBRARIES ${SUITESPARSE_${ss_lib}_LIBRARY})
endforeach()
find_package(BLAS REQUIRED)
find_package(LAPACK REQUIRED)
add_library(SuiteSparse::SuiteSparse INTERFACE IMPORTED)
target_include_directories(SuiteSparse::SuiteSparse SYSTEM INTERFACE ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(SuiteSparse::SuiteSparse INTERFACE ${SUITESPARSE_LIBRARIES} ${LAPACK_LIBRARIES} ${BLAS_LIBRARIES})

find_program(RBC_PYTHON /usr/bin/python3 NAMES python3 DOC "Python with Debian's numpy, matplotlib and vtk")

# ---- Tests ----
enable_testing()
include(GoogleTest)

# rbc_add_gtest(<target> LABEL <label> SOURCES ... LIBRARIES ...)
# One GoogleTest executable whose cases are discovered by CTest and carry the given label.
function(rbc_add_gtest target)
  cmake_parse_arguments(ARG "" "LABEL;TIMEOUT" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBRARIES} GTest::gtest GTest::gtest_main rbc_build_flags)
  gtest_discover_tests(${target} DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT}
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
endfunction()

# The three stages, in the order data flows through them.
add_subdirectory(solver)        # MPS core, membrane model, coupled run (stage 2) and shared code
add_subdirectory(shape_prep)    # stage 1: Appendix A shape relaxation
add_subdirectory(reproduction)  # stage 3: analysis, and the figure reproductions built on it
add_subdirectory(verification)  # analytic-flow and model verification
