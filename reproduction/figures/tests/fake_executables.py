"""Stand-ins for rbc-run and rbc-analyze, so the reproduction scripts' logic can be tested in
seconds. The fake rbc-run records its --set values (and --restart) in the run folder, writes a
checkpoint.bin and logs each call (and exits 143 after the checkpoint, as if killed, when
$FAKE_INTERRUPT is set); the fake rbc-analyze classes a run as tumbling when its alpha is
above $FAKE_THRESHOLD (undetermined above $FAKE_UNDETERMINED) and writes a mode census
(motion_segments.json; `rbc-analyze segments RUN` writes only that)."""
import os
import sys
import textwrap

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import repro_common as rc  # noqa: E402

FAKE_RUN = """#!%s
import json, os, sys
args = sys.argv[1:]
if "--check" in args:
    sys.exit(0)
out = args[args.index("--out") + 1]
sets = dict(args[i + 1].split("=", 1) for i, x in enumerate(args) if x == "--set")
if "--restart" in args:
    sets["restarted_from"] = args[args.index("--restart") + 1]
os.makedirs(out, exist_ok=True)
json.dump(sets, open(os.path.join(out, "fake_sets.json"), "w"))
open(os.path.join(out, "checkpoint.bin"), "w").close()
with open(os.path.join(os.path.dirname(os.path.dirname(out)), "calls.log"), "a") as f:
    f.write(os.path.basename(out) + "\\n")
if os.environ.get("FAKE_INTERRUPT"):  # killed after its first checkpoint, as by SIGTERM
    sys.exit(143)
"""

FAKE_ANALYZE = """#!%s
import json, os, sys
census_only = sys.argv[1] == "segments"
run = sys.argv[2] if census_only else sys.argv[1]
alpha = float(json.load(open(os.path.join(run, "fake_sets.json"))).get("alpha", 1.0))
threshold, undetermined_above = float(os.environ.get("FAKE_THRESHOLD", "0.5")), float(os.environ.get("FAKE_UNDETERMINED", "1e9"))
motion = "undetermined" if alpha > undetermined_above else "tumbling" if alpha > threshold else "rotational-oscillation"
modes = "TTTT" if motion == "tumbling" else "BBBB"
json.dump({"determined": True, "modes": modes, "both_modes": False, "census_only": census_only},
          open(os.path.join(run, "motion_segments.json"), "w"))
if not census_only:
    json.dump({"motion": motion}, open(os.path.join(run, "summary.json"), "w"))
"""


def install(bin_dir):
    """Writes executable fake rbc-run and rbc-analyze into bin_dir."""
    os.makedirs(bin_dir, exist_ok=True)
    for name, text in (("rbc-run", FAKE_RUN), ("rbc-analyze", FAKE_ANALYZE)):
        path = os.path.join(bin_dir, name)
        with open(path, "w") as f:
            f.write(textwrap.dedent(text % sys.executable))
        os.chmod(path, 0o755)


def fake_tree(folder, case):
    """A results root and a bin folder under `folder`, with the fakes installed and an (empty)
    full-tier shape file for `case`'s membrane particle count; returns (root, bin_dir)."""
    root, bin_dir = os.path.join(folder, "results"), os.path.join(folder, "bin")
    install(bin_dir)
    shape = rc.shape_path(root, "full", rc.run_settings(rc.load_manifest(), "full", case)[1])
    os.makedirs(os.path.dirname(shape))
    open(shape, "w").close()
    return root, bin_dir


def calls(folder):
    """The run folders the fake rbc-run was called for, in order, from folder/calls.log."""
    path = os.path.join(folder, "calls.log")
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return f.read().split()
