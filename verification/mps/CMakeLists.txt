# MPS core against analytic channel flows and its incompressibility under shear (issue 4).
rbc_add_gtest(verify_mps_channel_flows LABEL verification TIMEOUT 600
  SOURCES test_couette_poiseuille.cpp
  LIBRARIES rbc_mps)
rbc_add_gtest(verify_mps_incompressibility LABEL verification TIMEOUT 600
  SOURCES test_incompressibility.cpp
  LIBRARIES rbc_mps)
