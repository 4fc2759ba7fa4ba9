#!/usr/bin/env python3
"""Each built-in model's formula version (specs/models/*.json) against the
built-in, on every bundled spec: the same simulation figures (double and
exact arithmetic, to the last printed digit) and the same verdicts, one
step and for all time."""
import json, os, subprocess, sys, tempfile

CFCERT, SPECS = os.environ["CFCERT"], os.environ["SPECS"]
ONLY = sys.argv[1:]  # spec stems, for a quicker run by hand
FORMULA = {m: os.path.join(SPECS, "models", m + ".json") for m in
           ["newell", "ba-newell", "bda-newell", "idm", "idm-2013", "gipps-simplified", "gipps", "krauss"]}
failures = []
# Verdicts the formula may leave inconclusive where the built-in decides
# (listed so that a change either way is seen, never a contradiction).
# Over (tau', beta) the search stops at the first violation
# (stopping-region-invariant, 173 boxes); by then the built-in has proved
# no-early-braking within the first stage's 256 boxes, the formula not.
# The IDM's two-part invariant (its desired gap outside an energy core,
# docs/all-time.md) is shaped on the built-in IDM; a formula model may be
# any formula, and the search does not try it there.
KNOWN_GAPS = {("gipps-simplified-ssd-region.json", "/principles/0/one_step/obligations/0")} | {
    ("idm-treiber-range-all-time.json", f"/principles/{i}/all_time") for i in (0, 2, 3)}


def verdicts(report):
    out = []
    def walk(x, path):
        if isinstance(x, dict):
            if "verdict" in x and path:
                out.append((path, x["verdict"], x.get("method", "")))
            for k, v in x.items():
                if k != "spec":
                    walk(v, path + "/" + k)
        elif isinstance(x, list):
            for i, v in enumerate(x):
                walk(v, path + "/" + str(i))
    walk(report, "")
    return out


def run(args):
    r = subprocess.run([CFCERT] + args, capture_output=True, text=True, timeout=1800)
    return r.returncode, r.stdout, r.stderr


def figures(text, name):
    line = [l for l in text.splitlines() if ": peak_speed=" in l]
    return line[0].split(": ", 1)[1] if line else "(none) " + text[-300:]


checked = 0
for file in sorted(os.listdir(SPECS)):
    if not file.endswith(".json") or file.endswith("schema.json"):
        continue
    stem = file[:-5]
    if ONLY and stem not in ONLY:
        continue
    spec = json.load(open(os.path.join(SPECS, file)))
    model = spec.get("model")
    if model not in FORMULA:
        continue
    twin = dict(spec)
    twin["model"] = FORMULA[model]
    params = dict(spec.get("parameters", {}))
    if model.startswith("idm"):
        # The formula writes delta = 4 as the power ^4.
        assert str(params.pop("delta", 4)) == "4", file
    twin["parameters"] = params
    with tempfile.TemporaryDirectory() as tmp:
        twin_path = os.path.join(tmp, file)
        json.dump(twin, open(twin_path, "w"))
        if "simulation" in spec:
            for arithmetic in ["double", "exact"]:
                # Exact runs stop at 3 s: rationals grow with every step.
                limit = ["--set", "T=3"] if arithmetic == "exact" else []
                a = run(["simulate", "--arithmetic", arithmetic] + limit + [os.path.join(SPECS, file)])
                b = run(["simulate", "--arithmetic", arithmetic] + limit + [twin_path])
                if a[0] != b[0] or figures(a[1] + a[2], model) != figures(b[1] + b[2], model):
                    failures.append(f"{file} simulate {arithmetic}: built-in {figures(a[1] + a[2], model)!r} (exit {a[0]}), "
                                    f"formula {figures(b[1] + b[2], model)!r} (exit {b[0]})")
        a = run(["certify", "--no-progress", "--threads", "2", "--json", "-", os.path.join(SPECS, file)])
        b = run(["certify", "--no-progress", "--threads", "2", "--json", "-", twin_path])
        try:
            va, vb = verdicts(json.loads(a[1])), verdicts(json.loads(b[1]))
        except json.JSONDecodeError:
            failures.append(f"{file} certify: no JSON (exit {a[0]} / {b[0]}): {a[2][-300:]} {b[2][-300:]}")
            continue
        gaps = [(x, y) for x, y in zip(va, vb) if x != y and (file, x[0]) in KNOWN_GAPS
                 and x[1] == "certified" and y[1] == "inconclusive"]
        va = [x for x in va if all(x != g[0] for g in gaps)]
        vb = [y for y in vb if all(y != g[1] for g in gaps)]
        # A principle stops at its first violated obligation, the others
        # left inconclusive; which one is first depends on the order the
        # boxes fall in, which the two programs need not share. Where the
        # principle is violated in both, an obligation violated in one and
        # cut short in the other is no contradiction.
        whole_a, whole_b = dict((x[0], x[1]) for x in va), dict((y[0], y[1]) for y in vb)
        def cut_short(x, y):
            parent = x[0].rsplit("/obligations/", 1)[0]
            return ("/obligations/" in x[0] and x[0] == y[0] and whole_a.get(parent) == whole_b.get(parent) == "violated"
                    and {x[1], y[1]} == {"violated", "inconclusive"})
        pairs = [(x, y) for x, y in zip(va, vb) if not cut_short(x, y)]
        va, vb = [x for x, _ in pairs] + va[len(vb):], [y for _, y in pairs] + vb[len(va):]
        if a[0] != b[0] or va != vb:
            diff = [f"{x} vs {y}" for x, y in zip(va, vb) if x != y] or [f"{len(va)} vs {len(vb)} verdicts"]
            failures.append(f"{file} certify: exit {a[0]} vs {b[0]}; " + "; ".join(diff[:6]))
        checked += 1
        print(f"{file}: {len(va)} verdicts compared", flush=True)

print(f"{checked} specs compared")
if checked == 0:
    failures.append("no spec compared")
for f in failures:
    print("FAIL", f)
sys.exit(1 if failures else 0)
