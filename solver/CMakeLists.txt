# Stage 2 — the coupled MPS solver (rbc-run), and the code the other stages share with it.
add_subdirectory(common)    # errors, atomic writes, output folders
add_subdirectory(membrane)  # spring model of the membrane (Eqs. 1-3, 5, A3) and shape files
add_subdirectory(mps)       # 2-D MPS incompressible-flow core (Koshizuka & Oka 1996)
add_subdirectory(rbc)       # the coupled RBC-in-shear model and rbc-run
rbc_add_gtest(test_common LABEL unit SOURCES common/tests/test_common.cpp LIBRARIES rbc_common)
