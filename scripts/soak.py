#!/usr/bin/env python3
"""Soak: random specs through cfcert certify, check and replay (docs/testing.md).

soak.py CFCERT N [SEED]: N random specs (every model, principle, leader
class, domain and dt range) with small budgets; fails on a crash, a run
past its time limit, a certificate that does not check or a
counterexample that does not replay. Prints one line per failure and a
closing "N passed, M failed".
"""
import json
import os
import random
import subprocess
import sys
import tempfile
import time

MODELS = ["newell", "ba-newell", "bda-newell", "idm", "idm-2013", "gipps", "gipps-simplified", "krauss"]
PRINCIPLES = ["comfort-jam-spacing", "minimum-jam-spacing", "forward-travel", "speed-limit", "minimum-time-gap",
              "bounded-acceleration", "bounded-deceleration", "safe-stopping-distance", "bounded-jerk",
              "maximum-speed", "well-defined"]
LIMIT = 1.0  # s per principle


def number(r, lo, hi, step):
    return round(r.uniform(lo, hi) / step) * step


def spec(r):
    model = r.choice(MODELS)
    s = {"model": model}
    dt = r.choice([0.001, 0.01, 0.1, 0.2, 0.5])
    s["dt"] = {"min": dt / 2, "max": dt} if r.random() < 0.2 else dt
    leader = r.choice(["stationary", "constant", "braking", "bounded"])
    speed = number(r, 0, 30, 0.5)
    if leader == "stationary":
        s["leader"] = {"type": "stationary"}
    elif leader == "constant":
        s["leader"] = {"type": "constant", "speed": speed}
    elif leader == "braking":
        s["leader"] = {"type": "braking", "speed": speed, "decel": number(r, 0.5, 5, 0.5)}
    else:
        s["leader"] = {"type": "bounded", "max_speed": number(r, 5, 30, 1), "max_decel": number(r, 0.5, 5, 0.5)}
    domain = {}
    if r.random() < 0.5:
        domain["v"] = {"min": 0, "max": number(r, 5, 30, 1)}
        domain["z"] = {"min": number(r, 0, 10, 1), "max": number(r, 20, 300, 10)}
    if model == "krauss" and r.random() < 0.7:
        lo = number(r, 0, 1, 0.25)
        domain["dawdle"] = {"min": lo, "max": number(r, lo, 1, 0.25)}
    if domain:
        s["domain"] = domain
    s["principles"] = r.sample(PRINCIPLES, r.randint(1, 3))
    if r.random() < 0.7:
        vmax = domain.get("v", {}).get("max", 20)
        z = domain.get("z", {"min": 7, "max": 200})
        kind = r.choice(["box", "equilibrium", "premises"])
        if kind == "box":
            v = number(r, 0, min(vmax, 20), 1)
            zz = number(r, max(z["min"], 7), z["max"], 1)
            s["initial"] = {"type": "box", "v": v, "z": zz}
        elif kind == "equilibrium":
            s["initial"] = {"type": "equilibrium", "v": {"min": 0, "max": min(vmax, 5)}}
        else:
            s["initial"] = {"type": "premises"}
        if leader in ("constant", "braking") and kind != "premises":
            s["initial"]["v_leader"] = speed
        s["horizon"] = r.choice([10, 30, 60])
    return s


def run(cmd, timeout):
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        return p.returncode, p.stdout + p.stderr, time.monotonic() - t0
    except subprocess.TimeoutExpired:
        return None, "timeout", time.monotonic() - t0


def main():
    cfcert, n = sys.argv[1], int(sys.argv[2])
    r = random.Random(int(sys.argv[3]) if len(sys.argv) > 3 else 20261215)
    passed = failed = 0
    with tempfile.TemporaryDirectory() as work:
        for i in range(n):
            s = spec(r)
            path = os.path.join(work, "s%d.json" % i)
            with open(path, "w") as f:
                json.dump(s, f)
            report, cert = path + ".report.json", path + ".cert.json"
            allowed = LIMIT * len(s["principles"]) + 1.5  # the time limit, one step and for all time together
            rc, out, took = run([cfcert, "certify", path, "--time-limit", str(LIMIT), "--max-boxes", "2000",
                                 "--json", report, "--certificate", cert], allowed + 30)
            problems = []
            if rc is None or rc not in (0, 1, 2, 3):
                problems.append("certify exit %s: %s" % (rc, out.strip()[-300:]))
            elif took > allowed:
                problems.append("certify took %.1f s, past %.1f s" % (took, allowed))
            if rc in (0, 1, 3):
                with open(cert) as f:
                    has_claims = bool(json.load(f).get("principles"))
                if has_claims:
                    crc, cout, _ = run([cfcert, "check", cert, "--spec", path, "--partial"], 120)
                    if crc != 0:
                        problems.append("check exit %s: %s" % (crc, cout.strip()[-300:]))
                with open(report) as f:
                    rep = json.load(f)
                has_cx = any("counterexample" in p.get("one_step", {}) or "violation" in p.get("all_time", {})
                             for p in rep["principles"])
                if has_cx:
                    rrc, rout, _ = run([cfcert, "replay", report], 300)
                    if rrc != 0:
                        problems.append("replay exit %s: %s" % (rrc, rout.strip()[-300:]))
            if problems:
                failed += 1
                print("FAIL %s: %s" % (json.dumps(s), "; ".join(problems)))
            else:
                passed += 1
    print("%d passed, %d failed" % (passed, failed))
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
