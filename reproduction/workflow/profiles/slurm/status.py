#!/usr/bin/python3
"""Snakemake cluster-status script for Slurm: prints running | success | failed for a job id."""
import subprocess
import sys

job = sys.argv[1]
try:
    out = subprocess.run(["sacct", "-j", job, "-X", "-n", "-o", "State"], capture_output=True, text=True, timeout=60).stdout
except Exception:
    print("running")
    sys.exit(0)
state = (out.split() or ["PENDING"])[0]
if state.startswith("COMPLETED"):
    print("success")
elif state in ("PENDING", "RUNNING", "REQUEUED", "RESIZING", "SUSPENDED", "CONFIGURING", "COMPLETING"):
    print("running")
else:
    print("failed")
