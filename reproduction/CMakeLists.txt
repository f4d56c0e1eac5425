# Stage 3 — analysis of run directories (rbc-analyze), and the figure reproductions on top.
add_subdirectory(analysis)
add_subdirectory(figures)   # Figs. 2-8: CTest fixture chains per tier and the verdict tests
add_subdirectory(report)    # REPORT.md per tier
add_subdirectory(workflow)  # the same cases as a Snakemake workflow (tested on the quick tier)
