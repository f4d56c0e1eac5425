# Code shared by all three stages: user-facing errors, atomic file writes, output folders.
add_library(rbc_common atomic_file.cpp output_directory.cpp)
target_include_directories(rbc_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(rbc_common PRIVATE rbc_build_flags)
