# Stage 2 — the coupled MPS solver (rbc-run), and the code the other stages share with it.
add_subdirectory(common)    # errors, atomic writes, output folders
rbc_add_gtest(test_common LABEL unit SOURCES common/tests/test_common.cpp LIBRARIES rbc_common)
