"""Every counterexample and violating trace of a certify report reads as its
formula failing: check_sides.py REPORT.

The formula's relation is read from its text (after "=>" when it has a
premise) and must be the report's `relation`; then "lhs relation rhs" must be
false for every value the report gives (exact, or both ends of an enclosure)
and the margin (the slack) negative. Exit 1 with what fails.
"""
import json
import re
import sys
from fractions import Fraction


def relation_in(formula):
    formula = formula.split("=>")[-1]
    m = re.search(r" (>=|<=|>|<) ", formula)
    return m.group(1) if m else None


def ends(value):
    if "exact" in value:
        q = Fraction(value["exact"])
        return q, q
    return Fraction(value["lower"]), Fraction(value["upper"])


def holds_somewhere(lo_l, hi_l, rel, lo_r, hi_r):
    # Could "l rel r" hold for some l in [lo_l, hi_l], r in [lo_r, hi_r]?
    return {">=": hi_l >= lo_r, ">": hi_l > lo_r, "<=": lo_l <= hi_r, "<": lo_l < hi_r}[rel]


def main(path):
    report = json.load(open(path))
    bad = []
    seen = 0
    for p in report["principles"]:
        cx = p["one_step"].get("counterexample")
        if cx and cx.get("defined") and "values" in cx:
            seen += 1
            rel = cx.get("relation")
            if rel != relation_in(cx["formula"]):
                bad.append(f"{p['id']}: relation {rel!r} but the formula reads {cx['formula']!r}")
                continue
            (ll, lh), (rl, rh) = ends(cx["values"]["lhs"]), ends(cx["values"]["rhs"])
            if holds_somewhere(ll, lh, rel, rl, rh):
                bad.append(f"{p['id']}: {cx['formula']}: lhs [{float(ll)}, {float(lh)}] {rel} rhs [{float(rl)}, {float(rh)}] may hold")
            if not ends(cx["values"]["margin"])[1] < 0:
                bad.append(f"{p['id']}: the margin of a counterexample is not negative")
        v = p.get("all_time", {}).get("violation")
        if v and "lhs" in v:
            seen += 1
            rel = v.get("relation")
            if rel != relation_in(v["formula"]):
                bad.append(f"{p['id']} (all time): relation {rel!r} but the formula reads {v['formula']!r}")
                continue
            l, r = v["lhs"], v["rhs"]
            if holds_somewhere(Fraction(l["lower"]), Fraction(l["upper"]), rel, Fraction(r["lower"]), Fraction(r["upper"])):
                bad.append(f"{p['id']} (all time): {v['formula']}: lhs {l} {rel} rhs {r} may hold")
    for b in bad:
        print(f"{path}: {b}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
