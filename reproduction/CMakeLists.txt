# Stage 3 — analysis of run directories (rbc-analyze), and the figure reproductions on top.
add_subdirectory(analysis)
