"""Shared conventions of the figure reproductions (CTest wiring, verdicts, report, Snakefile).

Tsubota & Wada, Phys. Rev. E 81, 011910 (2010). Everything here only reads the manifest
(reproduction/cases/manifest.json) and derives paths and run settings from it, so CTest and
Snakemake run exactly the same cases with the same executables and case files.

Resolution rule (how a case is run at another particle spacing, Fig. 8 / App. D and the quick
tier): the membrane keeps one particle per d0 (N = round(48 * 0.4 um / d0), l0 = perimeter/N),
and the spring constants are rescaled so that the *continuum* moduli stay fixed:
  - bending: Eq. (2) on a polygon gives E_B ~ (k_B l0 / 8) * integral of curvature^2 ds, so the
    bending modulus is ~ k_B l0 / 4 (the k_B l0 of the printed Ca_B, App. B). Fixed B needs
    k_B ~ 1/l0: with s = l0/l0_ref = 48/N, k_B = k_B_ref / s, i.e. rbc-run's ca_b = Ca_B * s
    (rbc-run maps ca_b -> k_B at the reference l0).
  - stretching: Eq. (1) gives E_L = (k_L / (2 l0)) * integral of strain^2 ds, so fixed modulus
    needs k_L ~ l0: k_L = k_L_ref * s, hence k_L/k_B = 10 * s^2.
  - uniform reference angle: theta0 is a turning angle per particle, ~ curvature * l0, so
    theta0_uniform_rad * s keeps the natural curvature (2 pi/N stays 2 pi/N).
  - time-step cap dt_max_s scales with d0 (the Courant step d0/u0 does by itself).
"""
import hashlib
import json
import math
import os
import re
import subprocess
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_ROOT = os.path.dirname(os.path.dirname(HERE))
MANIFEST = os.path.join(SOURCE_ROOT, "reproduction", "cases", "manifest.json")
CASES_DIR = os.path.join(SOURCE_ROOT, "reproduction", "cases")
DATA_REF = os.path.join(SOURCE_ROOT, "data_ref")


def load_manifest(path=MANIFEST):
    with open(path) as f:
        return json.load(f)


def load_case_toml(manifest, case_id):
    case = manifest["cases"][case_id]
    with open(os.path.join(CASES_DIR, case["file"]), "rb") as f:
        return tomllib.load(f)


def tier_dir(root, tier):
    return os.path.join(root, tier)


def run_dir(root, tier, case_id):
    return os.path.join(root, tier, "runs", case_id)


def figure_dir(root, tier, figure):
    return os.path.join(root, tier, "figures", figure)


def shape_path(root, tier, particles):
    return os.path.join(root, tier, "shapes", "n%d" % particles, "shape.csv")


def resolution(manifest, tier, case_keys, tier_case=None):
    """d0, membrane particle count N and the scale s = l0/l0_ref for one case in one tier.
    The tier's spacing is the case's times the tier's resolution scale, unless the case's entry
    for the tier (tier_case) names its own d0_m: the channel must hold a whole number of
    spacings, which 2 x 0.2985 um (Fig. 8's x1.8 in the quick tier) does not."""
    ref = manifest["reference_resolution"]
    d0_case = float(case_keys.get("d0_m", ref["d0_m"]))
    d0 = float((tier_case or {}).get("d0_m", d0_case * manifest["tiers"][tier]["resolution_scale"]))
    particles = int(round(ref["membrane_particles"] * ref["d0_m"] / d0))
    scale = ref["membrane_particles"] / particles
    return d0, particles, scale, d0_case


def particles_needed(manifest, tier, case_ids):
    return sorted({resolution(manifest, tier, load_case_toml(manifest, c), manifest["cases"][c].get(tier))[1]
                   for c in case_ids})


def parse_sets(sets_list):
    """run_case.py's --set key=value list as {key: int for an integer literal (wall_layers=5), float,
    bool for true/false, or str for a double-quoted TOML string such as
    pressure_gradient="difference"}; a later key wins. Anything
    else is refused with the offending item (so a mistyped number or boolean is not passed on as
    text)."""
    extra = {}
    for kv in sets_list:
        k, sep, v = kv.partition("=")
        if not sep or not k:
            raise ValueError("--set '%s': expected key=value" % kv)
        if v in ("true", "false"):
            extra[k] = v == "true"
            continue
        if len(v) >= 2 and v[0] == v[-1] == '"' and '"' not in v[1:-1]:
            extra[k] = v[1:-1]
            continue
        if re.fullmatch(r"[+-]?[0-9]+", v):  # an integer stays one: rbc-run refuses 5.0 for an integer key
            extra[k] = int(v)
            continue
        try:
            extra[k] = float(v)
        except ValueError:
            raise ValueError("--set %s: value '%s' is neither a number, true/false nor a \"quoted\" string" % (k, v)) from None
    return extra


def set_value_text(v):
    """A --set value as rbc-run reads it (TOML booleans are lower case, strings double-quoted)."""
    if isinstance(v, str):
        return '"%s"' % v
    return ("true" if v else "false") if isinstance(v, bool) else "%r" % v


def run_settings(manifest, tier, case_id, extra=None):
    """The --set overrides that run case_id in tier (see the resolution rule above)."""
    case_file = load_case_toml(manifest, case_id)
    keys = dict(case_file)
    keys.update(extra or {})
    ref = manifest["reference_resolution"]
    tier_case = manifest["cases"][case_id].get(tier, {})
    # An explicit --set d0_m is the case's spacing (scaled by the tier), so it also wins over a
    # tier's own d0_m instead of being dropped.
    d0, particles, scale, d0_case = resolution(manifest, tier, keys,
                                               tier_case if "d0_m" not in (extra or {}) else None)
    sets = {}
    sets["d0_m"] = d0
    sets["ca_b"] = float(keys.get("ca_b", 1.0)) * scale
    sets["kl_over_kb"] = float(keys.get("kl_over_kb", ref["kl_over_kb"])) * scale * scale
    if keys.get("natural_state", "shape") == "uniform":
        sets["theta0_uniform_rad"] = float(keys.get("theta0_uniform_rad", 0.0)) * scale
    sets["dt_max_s"] = float(keys.get("dt_max_s", 4e-5)) * d0 / d0_case
    if "end_gamma_t" in tier_case and "end_gamma_t" not in (extra or {}):  # an explicit --set wins
        sets["end_gamma_t"] = tier_case["end_gamma_t"]
    # The tier's model settings (manifest "set", e.g. no particle shifting in the full tier) go to
    # every run of it; a case file that sets one of them would be silently overridden, so it is refused.
    for k, v in manifest["tiers"][tier].get("set", {}).items():
        if k in case_file:
            raise ValueError("case %s sets '%s', which tier %s sets for all its runs (manifest 'set')" % (case_id, k, tier))
        if k not in (extra or {}):  # an explicit --set wins
            sets[k] = v
    for k, v in (extra or {}).items():
        if k not in sets:
            sets[k] = v
    return sets, particles, {"Ca_B": float(keys.get("ca_b", 1.0)), "alpha": float(keys.get("alpha", 1.0)),
                             "natural_state": keys.get("natural_state", "shape"),
                             "theta0_uniform_over_pi": float(keys.get("theta0_uniform_rad", 0.0)) / math.pi,
                             "reynolds": float(keys.get("reynolds", 0.2)),
                             "viscosity_ratio": float(keys.get("viscosity_ratio", 5.0)),
                             # particles relative to this tier's x1 case (the same spacing ratio squared)
                             "particles_factor": (ref["d0_m"] * manifest["tiers"][tier]["resolution_scale"] / d0) ** 2,
                             "d0_m": d0, "membrane_particles": particles, "scale_l0": scale}


def settings_mismatch(manifest, tier, case_id, meta, extra=None):
    """Why a finished run (its repro_case.json, `meta`) is not a run of case_id in this tier as the
    manifest defines it now, or None if it is. Its --set list must equal run_settings' (with `extra`,
    as for a Fig. 5 bisection run): a run made before the tier's settings changed (say, its model
    settings) is a run of another tier, however it was carried here."""
    want = run_settings(manifest, tier, case_id, extra)[0]
    have = (meta or {}).get("set", {})
    diffs = ["%s = %s, the tier's %s" % (k, have.get(k, "unset (rbc-run's default when it ran)"), want.get(k, "unset"))
             for k in sorted(set(have) | set(want)) if have.get(k) != want.get(k)]
    return ("made with other settings than the tier's (%s)" % "; ".join(diffs)) if diffs else None


def case_run_mismatch(manifest, tier, case_id, run_dir):
    """settings_mismatch for the case's run in run_dir; None also for a run without repro_case.json,
    which nothing shows to be stale."""
    meta = read_json(os.path.join(run_dir, "repro_case.json"))
    return None if meta is None else settings_mismatch(manifest, tier, case_id, meta)


def bisection_run_mismatch(manifest, tier, run_dir):
    """settings_mismatch for one run of a Fig. 5 bisection (bisect_transition.py's settings); None also
    for a run without repro_case.json, which nothing shows to be stale (its census is judged as it is)."""
    meta = read_json(os.path.join(run_dir, "repro_case.json"))
    if meta is None:
        return None
    spec = manifest["figures"]["fig5"]["bisection"]
    base_id = spec["base_case"][:-5].replace("/", "_")
    extra = {"ca_b": meta.get("physical", {}).get("Ca_B"), "alpha": meta.get("physical", {}).get("alpha"),
             "end_gamma_t": spec["end_gamma_t"]}
    return settings_mismatch(manifest, tier, base_id, meta, extra)


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def write_json_atomically(path, data):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(data, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(tmp, path)


# The sources a run's result depends on, as git pathspecs (the report does not change a run).
RUN_SOURCES = ["solver", "shape_prep", "reproduction", "CMakeLists.txt", ":!reproduction/report"]


def source_fingerprint():
    """A hash of the content of the run sources as they are on disk (committed or not), tests and
    Markdown documents left out, or None without git. Two runs with the same fingerprint were made
    from the same code, so a run interrupted under one fingerprint may be resumed under it
    (run_case.py) and no other."""
    try:
        files = subprocess.check_output(["git", "-C", SOURCE_ROOT, "ls-files", "-z", "--cached", "--others",
                                         "--exclude-standard", "--"] + RUN_SOURCES
                                        # tests and documents do not change a run either (while they
                                        # counted, carried x4 runs had to wait on README edits)
                                        + [":!*/tests/*", ":!*__pycache__*", ":!*.md"],
                                        stderr=subprocess.DEVNULL).split(b"\0")
    except (OSError, subprocess.CalledProcessError):
        return None
    h = hashlib.sha1()
    for rel in sorted(f for f in files if f):
        path = os.path.join(SOURCE_ROOT, os.fsdecode(rel))
        if os.path.isfile(path):  # a file deleted but not yet committed is simply absent
            h.update(rel + b"\0")
            with open(path, "rb") as f:
                h.update(hashlib.sha1(f.read()).digest())
    return h.hexdigest()[:16]


def source_commit():
    """The short commit hash of this checkout, with "+dirty" if the sources of the runs (solver,
    shape preparation, analysis, case files, scripts, CMake) have uncommitted or untracked
    changes; "unknown" without git or outside a checkout."""
    try:
        head = subprocess.check_output(["git", "-C", SOURCE_ROOT, "rev-parse", "--short", "HEAD"], text=True,
                                       stderr=subprocess.DEVNULL).strip()
        status = subprocess.check_output(["git", "-C", SOURCE_ROOT, "status", "--porcelain", "--"] + RUN_SOURCES,
                                         text=True, stderr=subprocess.DEVNULL)
        return head + ("+dirty" if status.strip() else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
