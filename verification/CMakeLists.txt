# Verification: the numerics against analytic solutions and the paper's model statements.
add_subdirectory(shape)    # membrane energies, k_B-B mapping, Appendix A shape (issue 3)
add_subdirectory(mps)      # Couette / Poiseuille / two-layer / convergence / incompressibility (issue 4)
add_subdirectory(coupled)  # the coupled cell: area, density, impermeability (issues 5, 9)
add_subdirectory(reliability)  # bad input, interrupted runs, restarts of the three executables (issue 8)
add_subdirectory(fuzz)     # libFuzzer targets for the case-file and shape-file readers (RBC_FUZZ=ON, clang; issue 8)
