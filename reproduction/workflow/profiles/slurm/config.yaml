# Snakemake 7 profile for a Slurm cluster (generic "cluster" submission with sbatch).
# Use:  snakemake -s reproduction/workflow/Snakefile --profile reproduction/workflow/profiles/slurm \
#           --config bin=/path/to/build/release/bin root=/shared/scratch/rbc tier=full
# Requirements: the build folder and the source tree visible on the compute nodes at the same paths,
# /usr/bin/python3 with numpy+matplotlib+vtk there, and a shared results root (ROOT).
# Each rbc-run case is one single-node job; a full-tier case (d0 = 0.4 um, gamma_t = 200) takes
# about 42 min on one core of a 2-core desktop (see reproduction/cases/README.md), the 4x-particle
# cases of Fig. 8 about 8x that, so resources.runtime below is per rule (minutes).
cluster: >-
  mkdir -p slurm-logs &&
  sbatch
  --parsable
  --job-name=rbc-{rule}
  --cpus-per-task={threads}
  --mem={resources.mem_mb}
  --time={resources.runtime}
  --output=slurm-logs/{rule}-%j.out
  {resources.slurm_extra}
cluster-cancel: scancel
cluster-status: reproduction/workflow/profiles/slurm/status.py
jobs: 100
latency-wait: 120
restart-times: 0
keep-going: true
rerun-incomplete: true
printshellcmds: true
default-resources:
  - mem_mb=2000
  - runtime=30
  - slurm_extra=""
