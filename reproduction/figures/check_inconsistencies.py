#!/usr/bin/python3
"""Recompute the arithmetic of data_ref/inconsistencies.json from the paper's quoted inputs and
fail if an entry's stored numbers disagree (so an edit cannot silently change a finding).
Inputs are the paper's values (Sec. II C, Apps. A-C): mu_out = 1e-3 Pa s, l_RBC = 10 um,
R_RBC = 2.5 um, gamma_dot = 1000 1/s, N = 48 on a 6.0 um circle, B = 1.8e-19 N m, u0 = 1e-2 m/s,
D = 20 um, rho = 1000 kg/m^3."""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import repro_common as rc  # noqa: E402

mu, l_rbc, r_rbc, shear, n, d_circle, b, u0, gap, rho = 1e-3, 10e-6, 2.5e-6, 1000.0, 48, 6e-6, 1.8e-19, 1e-2, 20e-6, 1000.0
l0 = math.pi * d_circle / n
k_b_eq_a4 = 2 * (2 * math.pi * b / d_circle) / (n * math.tan(math.pi / n) ** 2)  # Eq. (A4) with Eq. (2)
expected = {
    "inconsistency.ca_b_formula_vs_k_b": {"printed_Ca_B_at_2e-11": mu * l_rbc**2 * r_rbc * shear / (2e-11 * l0),
                                          "inferred_Ca_B_at_2e-11": mu * l_rbc**2 * shear / 2e-11},
    "inconsistency.k_b_from_bending_modulus": {"k_B_eq_A4_N": k_b_eq_a4, "ratio": 7.3e-12 / k_b_eq_a4},
    "inconsistency.shear_rate_range": {"gamma_dot_inferred": 5 * 7.3e-12 / (mu * l_rbc**2),
                                       "gamma_dot_printed": 5 * 7.3e-12 * l0 / (mu * l_rbc**2 * r_rbc)},
    "inconsistency.rotation_sense": {"vorticity_1_s": 2 * u0 / gap},
    "inconsistency.transition_pair_label": {"theta0_over_pi_if_literal": 3.5 / math.pi},
    "inconsistency.reynolds_u0": {"Re": rho * u0 * gap / mu},
    "inconsistency.two_pi_over_n": {"two_over_N": 2 / n},
}
doc = rc.read_json(os.path.join(rc.DATA_REF, "inconsistencies.json"))
bad = 0
for e in doc["entries"]:
    for key, value in e.get("numbers", {}).items():
        want = expected.get(e["id"], {}).get(key)
        ok = want is not None and math.isclose(value, want, rel_tol=1e-9)
        bad += not ok
        print("%s %s.%s = %.6g (recomputed %s)" % ("ok  " if ok else "FAIL", e["id"], key, value, want))
# The findings themselves: each must still be a disagreement (or the entry is stale).
findings = [abs(expected["inconsistency.ca_b_formula_vs_k_b"]["printed_Ca_B_at_2e-11"] - 5) > 1,
            abs(expected["inconsistency.k_b_from_bending_modulus"]["ratio"] - 1) > 0.5,
            abs(expected["inconsistency.reynolds_u0"]["Re"] - 0.2) < 1e-12,
            abs(expected["inconsistency.two_pi_over_n"]["two_over_N"] - 0.04) > 1e-3]
bad += findings.count(False)
print("%d passed, %d failed" % (sum(len(e.get("numbers", {})) for e in doc["entries"]) + len(findings) - bad, bad))
sys.exit(1 if bad else 0)
