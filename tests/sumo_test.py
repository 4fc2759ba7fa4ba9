#!/usr/bin/env python3
"""cfcert's SUMO models against the real SUMO (docs/sumo.md).

A straight one-lane road built with netconvert, three scenarios (the
paper's Figure-2 lead-vehicle problem behind a stopped car, an approach to
a slower leader, a platoon of 5 behind a leader braking to a stop), each at
step lengths 0.01, 0.1 and 1 s, for SUMO's IDM (sumo-idm) and its Krauss
without dawdling (sumo-krauss, sigma 0). SUMO writes its FCD with
--precision 6; `cfcert simulate` runs each follower behind its SUMO
leader's recorded trajectory, free, from SUMO's first state, and must give
SUMO's speed and position at every step to the output's precision. Krauss
also brakes past decel behind a leader that stops harder than it shows
(emergency braking), and with sigma 0.5 every dawdled speed SUMO draws lies
between cfcert's update at eta = 1 and at eta = 0 from SUMO's state.

Environment: CFCERT (the binary); sumo and netconvert on PATH.
"""
import csv
import json
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from decimal import Decimal

CFCERT = os.environ["CFCERT"]
# SUMO prints 6 decimals, each within half a unit (5e-7) of its double:
# the value compared, the first state the run starts from and the leader's
# record are each rounded so, three half units at most between them.
TOLERANCE = 1.5e-6 + 1e-9  # and the test's own double arithmetic
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} exited {r.returncode}:\n{r.stdout}\n{r.stderr}")
    return r


ROAD = 5000  # m
LANE_SPEED = 25  # m/s
IDM_TYPE = ('<vType id="idm" carFollowModel="IDM" accel="2.6" decel="4.5" emergencyDecel="9" tau="1" '
            'minGap="2.5" length="5" maxSpeed="30" speedFactor="1" speedDev="0"/>')
KRAUSS_TYPE = ('<vType id="idm" carFollowModel="Krauss" accel="2.6" decel="4.5" emergencyDecel="9" tau="1" sigma="0" '
               'minGap="2.5" length="5" maxSpeed="30" speedFactor="1" speedDev="0"/>')
# The followers' vType, "idm" by id whatever its model (the scenarios name it so).
FOLLOWER_TYPE = IDM_TYPE
# Krauss reads its leader's apparent deceleration; sumo-krauss takes it to
# be its own decel (4.5 m/s^2), as here.
LEAD_TYPE = '<vType id="lead" carFollowModel="IDM" decel="4.5" maxSpeed="{speed}" speedFactor="1" speedDev="0"/>'

SCENARIOS = {
    # The paper's Figure 2: from rest, 2500 m behind a stopped car.
    "figure-2": {
        "lead_speed": 30,
        "vehicles": [
            ('leader', 'lead', 2505, 0, '<stop lane="r_0" endPos="2505" duration="100000"/>'),
            ('f1', 'idm', 5, 0, ''),
        ],
        "end": 250,
    },
    # At the lane's speed onto a leader cruising at 10 m/s.
    "approach": {
        "lead_speed": 10,
        "vehicles": [
            ('leader', 'lead', 800, 10, ''),
            ('f1', 'idm', 5, 25, ''),
        ],
        "end": 150,
    },
    # Five followers behind a leader that brakes to a stop at 1500 m.
    "platoon": {
        "lead_speed": 20,
        "vehicles": [
            ('leader', 'lead', 300, 15, '<stop lane="r_0" endPos="1500" duration="100000"/>'),
            ('f1', 'idm', 250, 15, ''),
            ('f2', 'idm', 200, 15, ''),
            ('f3', 'idm', 150, 15, ''),
            ('f4', 'idm', 100, 15, ''),
            ('f5', 'idm', 50, 15, ''),
        ],
        "end": 200,
    },
}


def write_net(work, speed=LANE_SPEED, name="net"):
    with open(f"{work}/n.nod.xml", "w") as f:
        f.write(f'<nodes><node id="a" x="0" y="0"/><node id="b" x="{ROAD}" y="0"/></nodes>\n')
    with open(f"{work}/n.edg.xml", "w") as f:
        f.write(f'<edges><edge id="r" from="a" to="b" numLanes="1" speed="{speed}"/></edges>\n')
    run(["netconvert", "-n", f"{work}/n.nod.xml", "-e", f"{work}/n.edg.xml", "-o", f"{work}/{name}.xml"])


def run_sumo(work, name, scenario, step, net="net"):
    routes = f"{work}/{name}.rou.xml"
    with open(routes, "w") as f:
        lead = scenario.get("lead_type", LEAD_TYPE)
        f.write("<routes>\n  " + FOLLOWER_TYPE + "\n  " + lead.format(speed=scenario["lead_speed"]) + "\n")
        f.write('  <route id="rt" edges="r"/>\n')
        for vid, vtype, pos, speed, inner, *extra in scenario["vehicles"]:
            f.write(f'  <vehicle id="{vid}" type="{vtype}" route="rt" depart="0" departPos="{pos}" '
                    f'departSpeed="{speed}"{"".join(" " + x for x in extra)}>{inner}</vehicle>\n')
        f.write("</routes>\n")
    fcd = f"{work}/{name}-{step}.fcd.xml"
    run(["sumo", "-n", f"{work}/{net}.xml", "-r", routes, "--step-length", str(step), "--end", str(scenario["end"]),
         "--fcd-output", fcd, "--precision", "6", "--no-step-log", "--no-warnings"])
    # vehicle -> [(time text, pos, speed)], in time order
    traces = {}
    for ts in ET.parse(fcd).getroot():
        for veh in ts:
            traces.setdefault(veh.get("id"), []).append((ts.get("time"), veh.get("pos"), veh.get("speed")))
    return routes, traces


def follower_model():
    return "sumo-krauss" if 'carFollowModel="Krauss"' in FOLLOWER_TYPE else "sumo-idm"


def imported_spec(routes, step, lane_speed=LANE_SPEED):
    """The follower's vType as `cfcert sumo import` writes its spec."""
    r = run([CFCERT, "sumo", "import", routes, "--vtype", "idm", "--step-length", str(step),
             "--lane-speed", str(lane_speed)])
    spec = json.loads(r.stdout)
    check(spec["model"] == follower_model(), f"import: the vType is {follower_model()}")
    check(spec["parameters"]["mu"] == str(lane_speed), "import: mu is the lane's speed (speedFactor 1, speedDev 0)")
    check(spec["parameters"]["zeta"] == "7.5" and spec["parameters"]["zeta_min"] == "5",
          "import: zeta = length + minGap, zeta_min = length")
    return spec


def simulate_behind(work, tag, spec, leader_trace, follower_trace, step):
    """cfcert simulate of sumo-idm behind SUMO's leader, from SUMO's first state."""
    start = follower_trace[0][0]
    times = [t for t, _, _ in follower_trace]
    lead = {t: (x, v) for t, x, v in leader_trace}
    check(all(t in lead for t in times), f"{tag}: the leader is recorded whenever the follower is")
    lead_csv = f"{work}/{tag}-leader.csv"
    with open(lead_csv, "w") as f:
        f.write("t,x,v\n")
        for k, t in enumerate(times):
            x, v = lead[t]
            # Row k at k e exactly (a decimal, as SUMO prints its times).
            f.write(f"{Decimal(k) * Decimal(str(step))},{x},{v}\n")
    x0, v0 = follower_trace[0][1], follower_trace[0][2]
    z0 = f"{float(lead[start][0]) - float(x0):.6f}"
    spec = dict(spec)
    spec["leader"] = {"type": "trajectory", "file": os.path.basename(lead_csv)}
    spec["simulation"] = {"v0": v0, "z0": z0, "T": str(Decimal(len(times) - 1) * Decimal(str(step)))}
    spec_path = f"{work}/{tag}.json"
    with open(spec_path, "w") as f:
        json.dump(spec, f)
    out_csv = f"{work}/{tag}.csv"
    run([CFCERT, "simulate", spec_path, "--csv", out_csv])
    rows = list(csv.DictReader(open(out_csv)))
    check(len(rows) == len(times), f"{tag}: {len(rows)} rows for SUMO's {len(times)} steps")
    worst_v = worst_x = 0.0
    for k, (t, x, v) in enumerate(follower_trace[: len(rows)]):
        cx = float(lead[t][0]) - float(rows[k]["z"])
        dv, dx = abs(float(rows[k]["v"]) - float(v)), abs(cx - float(x))
        worst_v, worst_x = max(worst_v, dv), max(worst_x, dx)
        if dv > TOLERANCE or dx > TOLERANCE:
            check(False, f"{tag}: step {k} (t = {t}): cfcert v = {rows[k]['v']}, x = {cx:.6f}; SUMO v = {v}, x = {x}")
            break
    print(f"{tag}: {len(rows)} steps, largest |dv| = {worst_v:.2e} m/s, |dx| = {worst_x:.2e} m")
    return worst_v, worst_x


def audit_against_certify(work, routes, spec, traces, step):
    """`cfcert audit` of SUMO's output against what `certify` proves of the vType.

    Every principle certified one step ahead over a domain holding each
    recorded state must be kept in the recording; SUMO's IDM and Krauss are
    certified never to travel backward and are seen not to. The IDM
    undercuts minGap (comfort jam spacing) at short steps, as certify's
    violation predicts; Krauss stops at minGap.
    """
    tag = f"figure-2-{step}-{follower_model()}"
    wide = dict(spec)
    wide["domain"] = {"v": {"min": "0", "max": str(LANE_SPEED)}, "z": {"min": "0", "max": "3000"}}
    spec_path = f"{work}/{tag}-certify.json"
    with open(spec_path, "w") as f:
        json.dump(wide, f)
    principles = ["forward-travel", "speed-limit", "comfort-jam-spacing", "minimum-jam-spacing"]
    r = subprocess.run([CFCERT, "certify", spec_path, "--json", f"{work}/{tag}-certify.out.json", "--no-progress"]
                       + [w for p in principles for w in ("--principle", p)], capture_output=True, text=True)
    check(r.returncode in (0, 1), f"{tag}: certify ran ({r.returncode}: {r.stderr})")
    verdicts = {p["id"]: p["one_step"]["verdict"] for p in json.load(open(f"{work}/{tag}-certify.out.json"))["principles"]}
    fcd = f"{work}/figure-2-{step}.fcd.xml"
    r = subprocess.run([CFCERT, "audit", fcd, "--spec", spec_path, "--json", f"{work}/{tag}-audit.json"],
                       capture_output=True, text=True)
    check(r.returncode in (0, 1), f"{tag}: audit ran ({r.returncode}: {r.stderr})")
    audit = {p["principle"]: p for p in json.load(open(f"{work}/{tag}-audit.json"))["principles"]}
    # The recorded states lie in the domain (speeds up to the lane's, spacings below 3000 m).
    for vid, trace in traces.items():
        check(all(0 <= float(v) <= LANE_SPEED for _, _, v in trace), f"{tag}: {vid}'s speeds lie in the domain")
    for p in principles:
        if verdicts[p] == "certified":
            check(audit[p]["verdict"] == "kept", f"{tag}: {p} certified, so the recording keeps it ({audit[p]['verdict']})")
    check(verdicts["forward-travel"] == "certified", f"{tag}: SUMO's model is certified never to travel backward")
    check(audit["forward-travel"]["verdict"] == "kept", f"{tag}: and the recording shows no backward travel")
    check(verdicts["comfort-jam-spacing"] == "violated", f"{tag}: certify finds minGap undercut (from states the recording never reaches for Krauss)")
    check(audit["minimum-jam-spacing"]["verdict"] == "kept", f"{tag}: no collision in the recording")
    if follower_model() == "sumo-krauss":
        check(audit["comfort-jam-spacing"]["verdict"] == "kept", f"{tag}: Krauss stops at minGap behind the stopped car")
    elif step < 1:
        worst = audit["comfort-jam-spacing"]["violating_pairs"]
        check(audit["comfort-jam-spacing"]["verdict"] == "violated" and worst[0]["follower"] == "f1",
              f"{tag}: the recording undercuts minGap behind the stopped car")
    # The same recording as a CSV (id,t,x,v,lane): the same audit.
    csv_path = f"{work}/{tag}.csv"
    with open(csv_path, "w") as f:
        f.write("id,t,x,v,lane\n")
        for ts in ET.parse(fcd).getroot():
            for veh in ts:
                f.write(f"{veh.get('id')},{ts.get('time')},{veh.get('pos')},{veh.get('speed')},{veh.get('lane')}\n")
    r = subprocess.run([CFCERT, "audit", csv_path, "--spec", spec_path, "--json", f"{work}/{tag}-audit-csv.json"],
                       capture_output=True, text=True)
    again = {p["principle"]: p for p in json.load(open(f"{work}/{tag}-audit-csv.json"))["principles"]}
    check(again == audit, f"{tag}: the CSV of the recording audits as its FCD")
    print(f"{tag}: certify {verdicts}; audit " + ", ".join(f"{p} {audit[p]['verdict']}" for p in principles))


def edge_cases(work):
    """Where SUMO's doubles and its lane cap decide: a step of 0.3 s at
    stepping 0.2 s (0.3 / 0.2 + 0.5 < 2 in doubles: one sub-step, not two),
    and a slow urban lane where a whole-step sub-step overshoots the lane's
    speed and SUMO holds the vehicle at it."""
    global FOLLOWER_TYPE
    saved = FOLLOWER_TYPE
    write_net(work, 25, "net25")
    write_net(work, 8.33, "net-urban")
    cases = [
        ("stepping-0.2", 0.3, 25, "net25", 'stepping="0.2"',
         [('leader', 'lead', 800, 10, ''), ('f1', 'idm', 600, 20, '')]),
        ("urban", 1, 8.33, "net-urban", 'stepping="1"',
         [('leader', 'lead', 1500, 0, '<stop lane="r_0" endPos="1500" duration="100000"/>'), ('f1', 'idm', 5, 0, '')]),
    ]
    for name, step, lane, net, extra, vehicles in cases:
        FOLLOWER_TYPE = saved.replace('speedDev="0"', f'speedDev="0" {extra}')
        scenario = {"lead_speed": 10, "vehicles": vehicles, "end": 200}
        routes, traces = run_sumo(work, name, scenario, step, net)
        spec = imported_spec(routes, step, lane)
        simulate_behind(work, f"{name}-{step}-f1", spec, traces["leader"], traces["f1"], step)
        if name == "urban":
            check(max(float(v) for _, _, v in traces["f1"]) == lane, f"{name}: SUMO holds the vehicle at the lane's speed")
    FOLLOWER_TYPE = saved


def krauss_emergency(work):
    """A leader braking at 8 m/s^2 to a stop 35 m ahead while it shows 4.5
    (apparentDecel): Krauss behind it must brake past its decel, through
    calculateEmergencyDeceleration, and cfcert follows it step by step."""
    lead = ('<vType id="lead" carFollowModel="Krauss" sigma="0" decel="8" apparentDecel="4.5" emergencyDecel="9" '
            'maxSpeed="{speed}" speedFactor="1" speedDev="0"/>')
    scenario = {"lead_speed": 20, "lead_type": lead, "end": 60, "vehicles": [
        ('leader', 'lead', 300, 20, '<stop lane="r_0" endPos="335" duration="100000"/>'),
        ('f1', 'idm', 255, 20, ''), ('f2', 'idm', 215, 20, '')]}
    for step in (0.01, 0.1):
        routes, traces = run_sumo(work, "emergency", scenario, step)
        spec = imported_spec(routes, step)
        for ahead, behind in (("leader", "f1"), ("f1", "f2")):
            simulate_behind(work, f"emergency-{step}-{behind}", spec, traces[ahead], traces[behind], step)
        decel = max((float(a[2]) - float(b[2])) / step for a, b in zip(traces["f1"], traces["f1"][1:]))
        if step == 0.1:
            check(decel > 4.5 + 0.01, f"emergency-{step}: f1 brakes past decel ({decel:.4f} m/s^2)")


def krauss_no_gap(work):
    """Inserted at minGap (gap 0) and inside it (gap -1 m, collisions not
    counted), behind a stopped car: SUMO 1.15's calculateEmergencyDeceleration
    returns emergencyDecel at a gap <= 0, and cfcert brakes so too."""
    global FOLLOWER_TYPE
    saved = FOLLOWER_TYPE
    FOLLOWER_TYPE = KRAUSS_TYPE.replace('speedDev="0"', 'speedDev="0" collisionMinGapFactor="0"')
    stop = '<stop lane="r_0" endPos="100" duration="100000"/>'
    for name, follower_pos, step in (("gap-0", 92.5, 1), ("gap-0", 92.5, 0.2), ("gap-below-0", 94, 0.2), ("gap-below-0", 94, 1)):
        scenario = {"lead_speed": 10, "end": 10, "vehicles": [
            ('leader', 'lead', 100, 0, stop, 'insertionChecks="none"'),
            ('f1', 'idm', follower_pos, 5, '', 'insertionChecks="none"')]}
        routes, traces = run_sumo(work, name, scenario, step)
        spec = imported_spec(routes, step)
        simulate_behind(work, f"{name}-{step}-f1", spec, traces["leader"], traces["f1"], step)
        first = (float(traces["f1"][0][2]) - float(traces["f1"][1][2])) / step
        check(first > 4.5 + 0.01, f"{name}-{step}: SUMO brakes past decel at once ({first:.4f} m/s^2)")
    FOLLOWER_TYPE = saved


def krauss_dawdling(work):
    """sigma 0.5: from SUMO's state at sampled steps, one cfcert step at
    eta = 1 and at eta = 0 brackets SUMO's dawdled speed, and SUMO does
    dawdle (below eta = 0's speed) at some of them."""
    global FOLLOWER_TYPE
    saved, FOLLOWER_TYPE = FOLLOWER_TYPE, KRAUSS_TYPE.replace('sigma="0"', 'sigma="0.5"')
    for step in (0.1, 1):
        routes, traces = run_sumo(work, "dawdle", SCENARIOS["platoon"], step)
        spec = imported_spec(routes, step)
        check(spec["parameters"]["sigma"] == "0.5", "import: sigma is Krauss's dawdling")
        lead = {t: (x, v) for t, x, v in traces["leader"]}
        trace = traces["f1"]
        inside = dawdled = 0
        samples = range(0, len(trace) - 1, max(1, (len(trace) - 1) // 40))
        for k in samples:
            (t0, x0, v0), (t1, _, v1) = trace[k], trace[k + 1]
            with open(f"{work}/dawdle-leader.csv", "w") as f:
                f.write(f"t,x,v\n0,{lead[t0][0]},{lead[t0][1]}\n{step},{lead[t1][0]},{lead[t1][1]}\n")
            one = dict(spec)
            one["leader"] = {"type": "trajectory", "file": "dawdle-leader.csv"}
            one["simulation"] = {"v0": v0, "z0": f"{float(lead[t0][0]) - float(x0):.6f}", "T": str(step)}
            with open(f"{work}/dawdle.json", "w") as f:
                json.dump(one, f)
            ends = []
            for d in ("0", "1"):
                run([CFCERT, "simulate", f"{work}/dawdle.json", "--set", f"dawdle={d}", "--csv", f"{work}/dawdle.csv"])
                ends.append(float(list(csv.DictReader(open(f"{work}/dawdle.csv")))[1]["v"]))
            fastest, slowest = ends
            ok = slowest - TOLERANCE <= float(v1) <= fastest + TOLERANCE
            check(ok, f"dawdle-{step}: step {k}: SUMO's {v1} outside [{slowest}, {fastest}]")
            inside += ok
            dawdled += float(v1) < fastest - 1e-4
        check(dawdled > 0, f"dawdle-{step}: SUMO dawdles at some sampled step")
        print(f"dawdle-{step}: {inside} of {len(samples)} sampled steps inside cfcert's range, {dawdled} dawdled")
    FOLLOWER_TYPE = saved


def round_trip(work, scenario_name):
    """The vType `cfcert sumo export` writes from the imported spec makes
    SUMO drive as the original vType, to the last digit (with Krauss's
    sigma 0.5, SUMO's seeded draws included)."""
    global FOLLOWER_TYPE
    routes, original = run_sumo(work, scenario_name, SCENARIOS[scenario_name], 1)
    spec_path = f"{work}/imported.json"
    with open(spec_path, "w") as f:
        json.dump(imported_spec(routes, 1), f)
    exported = run([CFCERT, "sumo", "export", spec_path, "--id", "idm"]).stdout
    vtype = ET.fromstring(exported).find("vType")
    model = "Krauss" if follower_model() == "sumo-krauss" else "IDM"
    check(vtype is not None and vtype.get("carFollowModel") == model, f"export: a {model} vType")
    saved, FOLLOWER_TYPE = FOLLOWER_TYPE, ET.tostring(vtype, encoding="unicode")
    _, again = run_sumo(work, f"{scenario_name}-exported", SCENARIOS[scenario_name], 1)
    FOLLOWER_TYPE = saved
    check(again["f1"] == original["f1"], f"export: SUMO runs the exported {model} vType exactly as the original")


def range_export(work):
    """A random speed factor imports as a certified mu range; exported on the
    same lane, SUMO reads the cut-offs back and keeps every vehicle's desired
    speed inside the range, whatever it draws."""
    global FOLLOWER_TYPE
    saved = FOLLOWER_TYPE
    FOLLOWER_TYPE = KRAUSS_TYPE.replace('speedFactor="1" speedDev="0"', 'speedFactor="normc(1,0.1,0.8,1.2)"')
    scenario = {"lead_speed": 30, "end": 150, "vehicles": [
        (f'v{k}', 'idm', 4000 - 400 * k, 0, '') for k in range(8)]}
    routes, _ = run_sumo(work, "range", scenario, 1)
    spec = json.loads(run([CFCERT, "sumo", "import", routes, "--vtype", "idm", "--lane-speed", "25"]).stdout)
    check(spec["parameters"]["mu"] == {"min": "20", "max": "30"}, f"range: mu is a range ({spec['parameters']['mu']})")
    spec_path = f"{work}/range.json"
    with open(spec_path, "w") as f:
        json.dump(spec, f)
    exported = run([CFCERT, "sumo", "export", spec_path, "--id", "idm", "--lane-speed", "25"]).stdout
    FOLLOWER_TYPE = ET.tostring(ET.fromstring(exported).find("vType"), encoding="unicode")
    _, traces = run_sumo(work, "range-exported", scenario, 1)
    peaks = [max(float(v) for _, _, v in trace) for trace in traces.values()]
    check(all(20 - TOLERANCE <= p <= 30 + TOLERANCE for p in peaks), f"range: every desired speed within [20, 30] m/s ({peaks})")
    check(len({round(p, 3) for p in peaks}) > 1, "range: SUMO draws different speed factors")
    # SUMO rounds a speed factor to 4 decimals: 0.801875 drives at 0.8019 x 25.
    FOLLOWER_TYPE = KRAUSS_TYPE.replace('speedFactor="1"', 'speedFactor="0.801875"')
    routes, traces = run_sumo(work, "factor", scenario, 1)
    spec = json.loads(run([CFCERT, "sumo", "import", routes, "--vtype", "idm", "--lane-speed", "25"]).stdout)
    check(spec["parameters"]["mu"] == "20.0475", f"factor: mu is the rounded factor's ({spec['parameters']['mu']})")
    peak = max(float(v) for trace in traces.values() for _, _, v in trace)
    check(abs(peak - 20.0475) < TOLERANCE, f"factor: SUMO drives at 20.0475 m/s ({peak})")
    FOLLOWER_TYPE = saved


def main():
    global FOLLOWER_TYPE
    with tempfile.TemporaryDirectory() as work:
        edge_cases(work)
        write_net(work)
        for follower in (IDM_TYPE, KRAUSS_TYPE):
            FOLLOWER_TYPE = follower
            for name, scenario in SCENARIOS.items():
                for step in (0.01, 0.1, 1):
                    routes, traces = run_sumo(work, name, scenario, step)
                    spec = imported_spec(routes, step)
                    ids = [vid for vid, *_ in scenario["vehicles"]]
                    for ahead, behind in zip(ids, ids[1:]):
                        check(behind in traces and ahead in traces, f"{name}: SUMO ran {behind} and {ahead}")
                        simulate_behind(work, f"{follower_model()}-{name}-{step}-{behind}", spec, traces[ahead],
                                        traces[behind], step)
                    if name == "figure-2":
                        audit_against_certify(work, routes, spec, traces, step)
            round_trip(work, "figure-2")
        FOLLOWER_TYPE = KRAUSS_TYPE
        krauss_emergency(work)
        krauss_no_gap(work)
        krauss_dawdling(work)
        FOLLOWER_TYPE = KRAUSS_TYPE.replace('sigma="0"', 'sigma="0.5"')
        round_trip(work, "platoon")
        range_export(work)
        FOLLOWER_TYPE = IDM_TYPE
    if failures:
        print(f"{len(failures)} failure(s)")
        sys.exit(1)
    print("sumo_test: all passed")


if __name__ == "__main__":
    main()
