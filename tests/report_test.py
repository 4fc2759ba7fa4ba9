"""Reports and figures, end to end: the HTML report, the six-panel figures
and the phase diagrams parse as XML and carry what a reviewer needs (the
headline verdict and exit code, what was asked and answered, how to
re-check, readable counterexamples with their exact values); the plots'
geometry is checked from the SVG (legends clear of the frame, data and
bounds inside it, marks on the violation and the first z < 0, distinct tick
labels); phase regions match the paper's inequalities at sampled points;
the report renders in headless Chromium without errors and its tables fit a
1400-pixel-wide page (screenshots of a violated and a certified report are
kept in ARTIFACTS).

Environment: CFCERT (the binary), SPECS (specs/), ARTIFACTS (a directory).
"""
import csv
import hashlib
import html as htmllib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

CFCERT, SPECS = os.environ["CFCERT"], os.environ["SPECS"]
ARTIFACTS = os.environ.get("ARTIFACTS", tempfile.mkdtemp())
SVG = "{http://www.w3.org/2000/svg}"
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what)


def run(*args, expect=0):
    p = subprocess.run([CFCERT, *args], capture_output=True)
    out = p.stdout.decode("utf-8", "replace")
    err = p.stderr.decode("utf-8", "replace")
    check(p.returncode == expect, f"cfcert {' '.join(map(str, args))}: exit {p.returncode}, expected {expect}\n{err}")
    return out, err


def text_of(e):
    return "".join(e.itertext())


def numbers(d):
    """The (x, y) pairs of a path made of M and L commands."""
    vals = [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", d or "")]
    return list(zip(vals[0::2], vals[1::2]))


def rect(e):
    return tuple(float(e.get(k)) for k in ("x", "y", "width", "height"))


def frame_of(svg):
    """The plot area's rectangle: the frame drawn round it (a rect with no fill)."""
    return next((r for r in svg.iter(SVG + "rect") if r.get("class") == "frame"), None) or next(
        (r for r in svg.iter(SVG + "rect") if r.get("fill") == "none" and r.get("stroke") == "#333333"), None)


def kind_of(path):
    """A series path's kind: as the plot names it, else a dashed straight
    horizontal or vertical line is a reference line."""
    if path.get("data-kind"):
        return path.get("data-kind")
    pts = numbers(path.get("d"))
    straight = len(pts) == 2 and (pts[0][0] == pts[1][0] or pts[0][1] == pts[1][1])
    return "reference" if path.get("stroke-dasharray") and straight else "line"


def plot_geometry(svg, where):
    """Checks one plot's layout from its SVG; returns its title."""
    title = svg.find(SVG + "title").text
    frame = frame_of(svg)
    check(frame is not None, f"{where}: {title}: a frame")
    if frame is None:
        return title
    fx, fy, fw, fh = rect(frame)
    eps = 0.011
    # The legend lies outside the frame (below it): never over the data.
    legend_group = svg.find(f"{SVG}g[@class='legend']")
    box = next((r for r in svg.iter(SVG + "rect") if r.get("class") == "legend-box"), None)
    if box is None and legend_group is not None:
        box = legend_group.find(SVG + "rect")
    check(box is not None, f"{where}: {title}: a legend box")
    if box is not None:
        lx, ly, lw, lh = rect(box)
        check(ly >= fy + fh + 10, f"{where}: {title}: the legend ({ly}) lies below the frame ({fy + fh})")
    paths = [p for p in svg.iter(SVG + "path") if p.get("class") == "series"]
    kinds = [kind_of(p) for p in paths]
    check("line" in kinds, f"{where}: {title}: series kinds {kinds}")
    # Reference lines first, data over them.
    if "reference" in kinds:
        check(max(i for i, k in enumerate(kinds) if k == "reference") < min(i for i, k in enumerate(kinds) if k == "line"),
              f"{where}: {title}: reference lines are drawn before the data")
    for p in paths:
        pts = numbers(p.get("d"))
        inside = all(fx - eps <= x <= fx + fw + eps and fy - eps <= y <= fy + fh + eps for x, y in pts)
        check(inside, f"{where}: {title}: {p.get('data-label')} is clipped to the frame")
        if kind_of(p) == "reference" and pts:
            (x0, y0), (x1, y1) = pts[0], pts[-1]
            at = y0 if y0 == y1 else x0
            lo, hi = (fy, fy + fh) if y0 == y1 else (fx, fx + fw)
            check(lo + 2 <= at <= hi - 2, f"{where}: {title}: the line {p.get('data-label')} lies inside the frame, not on it")
    data = next((p for p in paths if kind_of(p) == "line" and p.get("stroke-dasharray") is None), None)
    pts = numbers(data.get("d")) if data is not None else []
    if len(pts) > 1:
        xs, ys = [x for x, _ in pts], [y for _, y in pts]
        check(min(xs) >= fx + 2 and max(xs) <= fx + fw - 2 and min(ys) >= fy + 2 and max(ys) <= fy + fh - 2,
              f"{where}: {title}: the data stays off the frame (padded axes)")
    markers = [g for g in svg.iter(SVG + "g") if g.get("class") == "markers"]
    for g in markers:
        for m in g:
            if m.tag == SVG + "circle":
                cx, cy = float(m.get("cx")), float(m.get("cy"))
                check(fx - eps <= cx <= fx + fw + eps and fy - eps <= cy <= fy + fh + eps,
                      f"{where}: {title}: marker {g.get('data-label')} inside the frame")
            check(m.find(SVG + "title") is not None, f"{where}: {title}: marker {g.get('data-label')} has a tooltip")
    entries = [t.text for t in legend_group.iter(SVG + "text")] if legend_group is not None else []
    drawn = [p.get("data-label") for p in paths] + [g.get("data-label") for g in markers]
    check(sorted(entries) == sorted(drawn), f"{where}: {title}: every series in the legend: {entries} vs {drawn}")
    for axis in ("x", "y"):
        ticks = [t.text for t in svg.iter(SVG + "text") if t.get("class") == "tick " + axis]
        check(len(ticks) >= 3 and len(set(ticks)) == len(ticks), f"{where}: {title}: distinct {axis} ticks {ticks}")
    for t in svg.iter(SVG + "text"):
        if t.get("class") == "title":
            check(len(t.text or "") * 7 <= float(svg.get("width")), f"{where}: {title}: the title fits: {t.text}")
    return title


def plots_are_readable(root, where):
    plots = [s for s in root.iter(SVG + "svg") if s.get("class") == "plot"]
    check(plots, f"{where}: no plots")
    for svg in plots:
        title = plot_geometry(svg, where)
        labels = {t.get("class"): (t.text or "") for t in svg.iter(SVG + "text") if (t.get("class") or "").startswith("label")}
        check(re.search(r"\(.+\)", labels.get("label x", "")) and re.search(r"\(.+\)", labels.get("label y", "")),
              f"{where}: {title}: axis labels with units, got {labels}")
        series = [p for p in svg.iter(SVG + "path") if p.get("class") == "series"]
        check(series and len(series[0].get("d", "")) > 20 or any(len(p.get("d", "")) > 20 for p in series),
              f"{where}: {title}: the data series is drawn")
    return plots


def marked(svg, label):
    """The markers of a label drawn on a plot, with their tooltips."""
    out = []
    for g in svg.iter(SVG + "g"):
        if g.get("class") == "markers" and g.get("data-label") == label:
            out += [m.find(SVG + "title").text for m in g]
    return out


def section(root, anchor):
    """The elements after <h2 id=anchor> up to the next <h2>."""
    body = root.find("body")
    out, inside = [], False
    for e in body:
        if e.tag in ("h2",):
            if inside:
                break
            inside = e.get("id") == anchor
            continue
        if inside:
            out.append(e)
    return out


def facts(elements):
    """The rows of the first facts table among elements: header -> cell."""
    for e in elements:
        if e.tag == "table" and e.get("class") == "facts":
            return {text_of(tr.find("th")): tr.find("td") for tr in e.iter("tr") if tr.find("th") is not None}
    return {}


def shown(td):
    """A cell's text as a person reads it (the exact values folded away)."""
    return "".join(text_of(s) if s.tag == "span" else "" for s in td.iter("span") if "value" in (s.get("class") or ""))


def headline(root, html, verdict, code, principles, where):
    title = root.find("head/title").text
    check(verdict in title and f"exit code {code}" in title, f"{where}: the title names the verdict: {title}")
    h1 = root.find("body/h1")
    overall = next((s for s in h1.iter("span") if s.get("id") == "overall"), None)
    check(overall is not None and overall.text == verdict and overall.get("class") == verdict,
          f"{where}: the headline's verdict: {text_of(h1)}")
    exit_code = next((b for b in root.iter("b") if b.get("id") == "exit-code"), None)
    check(exit_code is not None and exit_code.text == str(code), f"{where}: the exit code a CI gate sees")
    summary = next((u for u in root.iter("ul") if u.get("class") == "summary"), None)
    items = list(summary) if summary is not None else []
    check(len(items) == len(principles), f"{where}: one sentence per principle, got {len(items)}")
    for li, name in zip(items, principles):
        span = li.find("span")
        check(span is not None and span.get("class") in ("certified", "violated", "inconclusive") and name in text_of(li)
              and text_of(li).endswith("."), f"{where}: the sentence of {name}: {text_of(li)}")
    # The order a reviewer reads: what was asked, answered, how to re-check, the evidence.
    ids = [e.get("id") for e in root.iter("h2")]
    check(ids[:4] == ["asked", "answered", "recheck", "evidence"], f"{where}: the opening sections: {ids[:4]}")
    asked = facts(section(root, "asked"))
    for field in ("model", "parameters", "dt", "domain", "leader", "initial set", "principles", "spec", "spec SHA-256",
                  "command", "tool"):
        check(field in asked, f"{where}: what was asked: {field}")
    for name in principles:
        check(name in text_of(asked.get("principles", ET.Element("x"))), f"{where}: the principles asked name {name}")


work = tempfile.mkdtemp()
try:
    # The report of the paper's BDA-Newell collision: violated, exit 1.
    spec = os.path.join(SPECS, "bda-newell-all-time.json")
    report = os.path.join(work, "report")
    run("certify", spec, "--principle", "comfort-jam-spacing", "--report", report, expect=1)
    index = os.path.join(report, "index.html")
    root = ET.parse(index).getroot()  # well-formed XML
    html = open(index, encoding="utf-8").read()
    check(root.tag == "html", "index.html: an <html> document")
    check("<script" not in html and "http://" not in html.replace("http://www.w3.org/2000/svg", ""),
          "index.html: self-contained, no scripts or network")
    sha = hashlib.sha256(open(spec, "rb").read()).hexdigest()
    check(sha in html, "index.html: the spec's SHA-256")
    headline(root, html, "violated", 1, ["comfort-jam-spacing"], "violated report")
    links = re.findall(r'href="#([^"]+)"', html)
    check("cx-comfort-jam-spacing" in links and "trace-comfort-jam-spacing" in links,
          f"index.html: violated verdicts link to their sections, got {links}")
    for anchor in links:
        check(f'id="{anchor}"' in html, f"index.html: the link #{anchor} has a target")
    recheck = " ".join(text_of(e) for e in section(root, "recheck"))
    check("no certificate to check" in recheck and f"cfcert certify {spec} --principle comfort-jam-spacing --json report.json"
          in recheck and "cfcert replay report.json" in recheck, f"violated report: how to re-check: {recheck}")
    evidence = " ".join(text_of(e) for e in section(root, "evidence"))
    for csv_name in ("comfort-jam-spacing-one-step.csv", "comfort-jam-spacing-all-time.csv", "report.md"):
        check(csv_name in evidence and f'href="{csv_name}"' in html, f"violated report: the evidence lists {csv_name}")
    # The counterexample, as its formula reads it.
    cx = facts(section(root, "cx-comfort-jam-spacing"))
    check(text_of(cx.get("formula violated", ET.Element("x"))).startswith("z(t+e) >= zeta"), "counterexample: the formula")
    check(shown(cx.get("formula's left side, z(t+e)", ET.Element("x"))) == "~6.997"
          and "6.9970000167" in html, f"counterexample: the formula's left side, readable, exact on hover: {cx.keys()}")
    check(text_of(cx.get("relation asked", ET.Element("x"))) == "left >= right", "counterexample: the relation asked")
    check(shown(cx.get("formula's right side, zeta", ET.Element("x"))) == "7", "counterexample: the formula's right side")
    check(text_of(cx.get("what holds instead", ET.Element("x"))) == "left ~6.997 < right 7 (margin -0.0029999833)",
          "counterexample: what holds instead")
    trace = facts(section(root, "trace-comfort-jam-spacing"))
    check("v = 30 m/s, z = 55 m" in text_of(trace.get("initial state", ET.Element("x"))), "the trace's initial state")
    check("step 16784" in text_of(trace.get("first violation", ET.Element("x"))), "the trace's first violation")
    check(text_of(trace.get("what holds instead", ET.Element("x"))) == "left ~6.997357 < right 7 (margin ~-0.002642676)", "the trace's sides")
    plots = plots_are_readable(root, "index.html")
    check(len(plots) == 12, f"index.html: six panels per counterexample and trace, got {len(plots)}")
    # The violation and the first z < 0 are marked on the trace's panels (a)-(e), with exact values on hover.
    panels = [s for e in section(root, "trace-comfort-jam-spacing") for s in e.iter(SVG + "svg") if s.get("class") == "plot"]
    check(len(panels) == 6, f"the trace's six panels, got {len(panels)}")
    for svg in panels[:5]:
        title = svg.find(SVG + "title").text
        tips = marked(svg, "violation")
        check(len(tips) == 1 and "step 16784" in tips[0] and "z in [7.00007703" in tips[0],
              f"{title}: the violation is marked, exact on hover: {tips}")
        check(len(marked(svg, "first z < 0")) == 1, f"{title}: the first z < 0 is marked")
    marks = [t for e in section(root, "trace-comfort-jam-spacing") if e.tag == "table" and e.get("class") == "marks" for t in [e]]
    check(marks and "16784" in text_of(marks[0]) and "first z < 0" in text_of(marks[0]),
          "the marked points are tabulated beside the panels")
    one_step = [s for e in section(root, "cx-comfort-jam-spacing") for s in e.iter(SVG + "svg") if s.get("class") == "plot"]
    check(one_step and marked(one_step[0], "counterexample"), "the counterexample's state is marked on its trajectory")
    for csv_name in re.findall(r'href="([^"#]+\.csv)"', html):
        path = os.path.join(report, csv_name)
        check(os.path.getsize(path) > 1000, f"{csv_name}: written beside the report")
        rows = list(csv.DictReader(open(path)))
        width = max(max(float(r["v_hi"]) - float(r["v_lo"]), float(r["z_hi"]) - float(r["z_lo"])) for r in rows)
        check(width <= 1e-3, f"{csv_name}: a narrow enclosure ({width})")
    md = open(os.path.join(report, "report.md"), encoding="utf-8").read()
    check(md.startswith("# cfcert report: bda-newell is violated (exit code 1)"), "report.md: the headline")
    check("| comfort-jam-spacing | violated | violated |" in md, "report.md: the verdict table")
    check(not any(n.startswith("report.partial") for n in os.listdir(work)), "no partial report left behind")

    # A certified invariant is drawn over the phase plane; the report says how to check its certificate.
    inv = os.path.join(work, "invariant")
    inv_spec = os.path.join(SPECS, "ba-newell-all-time.json")
    run("certify", inv_spec, "--report", inv)
    inv_root = ET.parse(os.path.join(inv, "index.html")).getroot()
    inv_html = open(os.path.join(inv, "index.html"), encoding="utf-8").read()
    headline(inv_root, inv_html, "certified", 0, ["comfort-jam-spacing", "forward-travel"], "certified report")
    phases = [r.get("data-phase") for r in inv_root.iter(SVG + "rect") if r.get("class") == "cell"]
    check("the invariant set" in phases and "below comfort jam spacing" in phases,
          "invariant report: the invariant set drawn in the (v, z) plane")
    recheck = " ".join(text_of(e) for e in section(inv_root, "recheck"))
    check(f"cfcert certify {inv_spec} --certificate proof.json" in recheck
          and f"cfcert check proof.json --spec {inv_spec}" in recheck and "--partial" not in recheck,
          f"certified report: how to produce and check the certificate: {recheck}")
    # The commands follow them: a certificate written and checked as the report says is valid.
    cert = os.path.join(work, "proof.json")
    run("certify", inv_spec, "--certificate", cert)
    out, _ = run("check", cert, "--spec", inv_spec)
    check("valid" in out, "the report's check command validates the certificate")

    # A run that changed the spec names its options, and checks the certificate against its own statement.
    changed = os.path.join(work, "changed")
    one_step = os.path.join(SPECS, "bda-newell.json")
    run("certify", one_step, "--set", "beta=2", "--principle", "speed-limit", "--report", changed)
    ch_root = ET.parse(os.path.join(changed, "index.html")).getroot()
    command = text_of(facts(section(ch_root, "asked")).get("command", ET.Element("x")))
    check(command == f"cfcert certify {one_step} --set beta=2 --principle speed-limit", f"the command of the run: {command}")
    recheck = " ".join(text_of(e) for e in section(ch_root, "recheck"))
    check("cfcert check proof.json" in recheck and "cfcert check proof.json --spec" not in recheck,
          f"a changed spec: check the certificate's own statement: {recheck}")

    # Counterexample values 1400 digits long read as numbers, exact a click away.
    long_dir = os.path.join(work, "long")
    run("certify", os.path.join(SPECS, "idm.json"), "--principle", "bounded-jerk", "--report", long_dir, expect=1)
    long_root = ET.parse(os.path.join(long_dir, "index.html")).getroot()
    cells = facts(section(long_root, "cx-bounded-jerk"))
    for k, td in cells.items():
        check(len(shown(td)) <= 40, f"long values: {k} reads {shown(td)[:60]}...")
    exact = [c.text for c in long_root.iter("code") if c.get("class") == "exact"]
    check(exact and max(len(e) for e in exact) > 1000, "long values: the exact values are kept, folded")
    instead = text_of(cells.get("what holds instead", ET.Element("x")))
    check(re.match(r"left ~\d\.\d{6}e-6 > right 0\.0000025 ", instead) is not None,
          f"long values: what holds instead, readable ({instead[:80]})")

    # A grid invariant is drawn over its region with the initial set and a legend.
    grid_dir = os.path.join(work, "grid")
    run("certify", os.path.join(SPECS, "idm-stop-grid.json"), "--principle", "minimum-jam-spacing", "--report", grid_dir)
    grid_root = ET.parse(os.path.join(grid_dir, "index.html")).getroot()
    grids = [g for g in grid_root.iter(SVG + "svg") if g.get("class") == "grid-invariant"]
    check(len(grids) == 1, f"grid report: one grid picture, got {len(grids)}")
    if grids:
        g = grids[0]
        cells = [r for c in g.iter(SVG + "g") if c.get("class") == "cells" for r in c.iter(SVG + "rect")]
        check(20 <= len(cells) <= 160 * 120, f"grid report: W drawn as {len(cells)} runs")
        xt = [float(t.text) for t in g.iter(SVG + "text") if t.get("class") == "tick x"]
        yt = [float(t.text) for t in g.iter(SVG + "text") if t.get("class") == "tick y"]
        check(len(xt) >= 3 and min(xt) >= -2 and max(xt) <= 2, f"grid report: v ticks within the region: {xt}")
        check(len(yt) >= 3 and min(yt) >= 5 and max(yt) <= 11, f"grid report: z ticks within the region: {yt}")
        labels = [t.text for t in g.iter(SVG + "text") if (t.get("class") or "").startswith("label")]
        check(labels == ["v (m/s)", "z (m)"], f"grid report: axis labels with units: {labels}")
        initial = [r for r in g.iter(SVG + "rect") if r.get("class") == "initial-set"]
        check(len(initial) == 1 and [float(initial[0].get(k)) for k in ("data-v0", "data-v1", "data-z0", "data-z1")]
              == [-1, 1, 6, 9], "grid report: the initial set drawn over W")
        legend = [t.text for l in g.iter(SVG + "g") if l.get("class") == "legend" for t in l.iter(SVG + "text")]
        check(any(t.startswith("W: ") for t in legend) and "initial set (box)" in legend, f"grid report: a legend {legend}")
        for t in g.iter(SVG + "text"):
            if t.get("class") == "title":
                check(len(t.text) * 7 <= float(g.get("width")), f"grid report: the title fits: {t.text}")
    check(os.path.getsize(os.path.join(grid_dir, "index.html")) < 400_000, "grid report: a bounded page")

    # Principles that share one W share one picture.
    follow = os.path.join(work, "follow")
    run("certify", os.path.join(SPECS, "idm-follow-grid.json"), "--report", follow)
    follow_root = ET.parse(os.path.join(follow, "index.html")).getroot()
    grids = [g for g in follow_root.iter(SVG + "svg") if g.get("class") == "grid-invariant"]
    same = [p for p in follow_root.iter("p") if p.get("class") == "same-grid"]
    check(len(grids) == 1 and len(same) == 3, f"one picture of the shared W, got {len(grids)} and {len(same)} references")

    # A spec file whose name is not UTF-8 still gives a well-formed report.
    odd_dir = os.path.join(work, "odd").encode()
    os.makedirs(odd_dir)
    odd_spec = os.path.join(odd_dir, b"\xff.json")
    shutil.copy(one_step, odd_spec)
    odd_report = os.path.join(work, "odd-report")
    p = subprocess.run([os.fsencode(CFCERT), b"certify", odd_spec, b"--principle", b"comfort-jam-spacing",
                        b"--report", odd_report.encode()], capture_output=True)
    check(p.returncode == 1, f"a spec named \\xff.json: exit {p.returncode}\n{p.stderr[-500:]}")
    try:
        odd_root = ET.parse(os.path.join(odd_report, "index.html")).getroot()
        check("\ufffd.json" in text_of(facts(section(odd_root, "asked")).get("spec", ET.Element("x"))),
              "a spec named \\xff.json: the name shown with U+FFFD")
        open(os.path.join(odd_report, "report.md"), encoding="utf-8").read()
    except (ET.ParseError, UnicodeDecodeError, OSError) as e:
        check(False, f"a spec named \\xff.json: index.html and report.md are well-formed UTF-8: {e}")

    # A report that cannot be written leaves nothing behind.
    blocker = os.path.join(work, "file")
    open(blocker, "w").close()
    before = sorted(os.listdir(work))
    run("certify", spec, "--principle", "speed-limit", "--report", os.path.join(blocker, "sub"), expect=2)
    check(sorted(os.listdir(work)) == before, f"nothing half-written: {os.listdir(work)}")

    # An existing directory that is not a report is never replaced.
    keep = os.path.join(work, "keep")
    os.makedirs(keep)
    open(os.path.join(keep, "notes.txt"), "w").close()
    _, err = run("certify", spec, "--principle", "speed-limit", "--report", keep, expect=4)
    check("is not a cfcert report" in err and os.listdir(keep) == ["notes.txt"], "a directory that is not a report is kept")
    shutil.rmtree(keep)
    # An earlier report is replaced whole.
    again = os.path.join(work, "again")
    run("certify", one_step, "--principle", "comfort-jam-spacing", "--report", again, expect=1)
    check(os.path.exists(os.path.join(again, "comfort-jam-spacing-one-step.csv")), "the first report's trace")
    run("certify", one_step, "--principle", "speed-limit", "--report", again)
    check(not os.path.exists(os.path.join(again, "comfort-jam-spacing-one-step.csv")) and
          "speed-limit" in open(os.path.join(again, "index.html"), encoding="utf-8").read(),
          "an earlier report is replaced whole")
    shutil.rmtree(again)

    # Six-panel figures: the IDM's, and the collision, marked, with a readable panel (f).
    figure = os.path.join(work, "idm.svg")
    run("simulate", os.path.join(SPECS, "idm.json"), "--figure", figure)
    fig = ET.parse(figure).getroot()
    check(len(plots_are_readable(fig, "idm.svg")) == 6, "idm.svg: six panels")
    collision = os.path.join(work, "collision.svg")
    run("simulate", one_step, "--figure", collision)
    panels = plots_are_readable(ET.parse(collision).getroot(), "collision.svg")
    check(len(panels) == 6 and all(marked(s, "first z < 0") for s in panels[:5]), "collision.svg: the first z < 0 marked")
    if len(panels) == 6:
        f = panels[5]
        frame = frame_of(f)
        span = [float(frame.get(k, "nan")) for k in ("data-x0", "data-x1", "data-y0", "data-y1")]
        check(span[1] - span[0] > 1e-3 and span[3] - span[2] > 1e-4,
              f"collision.svg: panel (f) keeps a span on a standstill: {span}")
        check(marked(f, "end"), "collision.svg: panel (f) marks the end")

    # Phase diagrams: every region run agrees with the paper's inequalities
    # (BA-Newell, BDA-Newell; Section 3) at its first and last cell; the
    # trace is clipped to the frame and its start marked.
    for model, decel in (("ba-newell", False), ("bda-newell", True)):
        out = os.path.join(work, model + "-phases.svg")
        run("phases", os.path.join(SPECS, model + ".json"), "--set", "dt=1", "--z-max", "80", "--trace", "30,55",
            "--out", out)
        svg = ET.parse(out).getroot()
        zeta, zeta_min, tau, mu, alpha, beta, e = 7, 5, 1.6, 30, 0.73, 1.67, 1.0
        seen, checked = set(), 0
        for r in svg.iter(SVG + "rect"):
            if r.get("class") != "cell":
                continue
            z, phase = float(r.get("data-z")), r.get("data-phase")
            seen.add(phase)
            for v in (float(r.get("data-v0")), float(r.get("data-v1"))):
                v_star = min(mu, (z - zeta) / tau)
                band = e * alpha * (1 - v / mu)
                edges = [v_star - v, v_star - band - v, v_star + e * beta - v]
                if min(abs(x) for x in edges) < 1e-4:
                    continue  # printed to 6 digits: too near a boundary to tell
                if z < zeta_min: want = "below minimum jam spacing"
                elif z < zeta: want = "below comfort jam spacing"
                elif v <= v_star - band: want = "bounded acceleration"
                elif v < v_star: want = "equilibrium acceleration"
                elif decel and v >= v_star + e * beta: want = "bounded deceleration"
                else: want = "equilibrium deceleration"
                checked += 1
                check(phase == want, f"{model}: at v = {v}, z = {z}: {phase}, the paper says {want}")
        check(checked > 200, f"{model}: {checked} sampled cells checked")
        expected = {"bounded acceleration", "equilibrium acceleration", "equilibrium deceleration"} | (
            {"bounded deceleration"} if decel else set())
        check(expected <= seen, f"{model}: the phases drawn {seen}")
        arrows = svg.find(f"{SVG}g[@class='vector-field']")
        check(arrows is not None and len(list(arrows)) > 50, f"{model}: the vector field")
        trace_path = svg.find(f"{SVG}path[@class='trace']")
        check(trace_path is not None, f"{model}: the trace overlaid")
        if trace_path is not None:
            pts = numbers(trace_path.get("d"))
            check(pts and all(63.99 <= x <= 560.01 and 33.99 <= y <= 514.01 for x, y in pts),
                  f"{model}: the trace stays inside the frame")
            start = svg.find(f"{SVG}circle[@class='trace-start']")
            check(start is not None and abs(float(start.get("cx")) - pts[0][0]) < 0.01
                  and abs(float(start.get("cy")) - pts[0][1]) < 0.01, f"{model}: the trace's start is marked")

    # A real browser renders the reports without errors; their tables fit
    # a 1400-pixel-wide page with every exact value unfolded; screenshots.
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    check(chromium, "chromium is installed (scripts/setup-deps.sh installs it)")
    if chromium:
        os.makedirs(ARTIFACTS, exist_ok=True)
        base = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                f"--user-data-dir={os.path.join(work, 'chromium')}", "--enable-logging=stderr", "--v=0"]
        # The measuring script goes into a copy of the page, never into the report.
        probe = ("<script>document.querySelectorAll('details').forEach(function(d){d.open=true;});"
                 "var W=document.documentElement.clientWidth,bad=[];"
                 "document.querySelectorAll('table,pre,svg,.panels,p,li,h1,h2,code').forEach(function(e){"
                 "var r=e.getBoundingClientRect();if(r.right>W+0.5)bad.push(e.tagName+'.'+e.className+' '+Math.round(r.right));});"
                 "document.body.setAttribute('data-layout',JSON.stringify({width:W,"
                 "scroll:document.documentElement.scrollWidth,height:document.documentElement.scrollHeight,"
                 "bad:bad.slice(0,8)}));</script>")

        def layout(page_dir, where):
            page = open(os.path.join(page_dir, "index.html"), encoding="utf-8").read()
            probe_page = os.path.join(page_dir, "layout-probe.html")
            open(probe_page, "w", encoding="utf-8").write(page.replace("</body>", probe + "</body>"))
            p = subprocess.run(base + ["--window-size=1400,900", "--dump-dom", "file://" + probe_page],
                               capture_output=True, text=True, timeout=120)
            os.remove(probe_page)
            m = re.search(r'data-layout="([^"]*)"', p.stdout)
            check(m, f"{where}: the layout was measured\n{p.stderr[-1000:]}")
            if not m:
                return None
            got = json.loads(htmllib.unescape(m.group(1)))
            check(got["width"] == 1400 and got["scroll"] <= 1400 and not got["bad"],
                  f"{where}: everything fits a 1400-pixel-wide page: {got}")
            return got

        def screenshot(page_dir, name, where):
            got = layout(page_dir, where)
            height = min(16000, got["height"] + 20) if got else 4000
            shot = os.path.join(ARTIFACTS, name)
            p = subprocess.run(base + [f"--window-size=1400,{height}", f"--screenshot={shot}",
                                       "file://" + os.path.join(page_dir, "index.html")],
                               capture_output=True, text=True, timeout=120)
            check(p.returncode == 0 and os.path.getsize(shot) > 20000, f"{where}: screenshot: exit {p.returncode}\n{p.stderr[-2000:]}")
            console = [l for l in p.stderr.splitlines() if "CONSOLE" in l or "Uncaught" in l]
            check(not console, f"{where}: no console errors, got {console}")
            print("screenshot:", shot)

        # The command a report names repeats the run: every option that
        # changes what is computed, budgets and --set included, as given.
        rerun_dir = os.path.join(work, "rerun")
        bda = os.path.join(SPECS, "bda-newell.json")
        run("certify", bda, "--set", "leader=braking", "--set", "leader_speed=10", "--set", "leader_decel=2",
            "--principle", "comfort-jam-spacing", "--time-limit", "2", "--max-boxes", "5000", "--report", rerun_dir,
            expect=1)
        asked = facts(section(ET.parse(os.path.join(rerun_dir, "index.html")).getroot(), "asked"))
        command = text_of(asked.get("command", ET.Element("x")))
        check(command == f"cfcert certify {bda} --set leader=braking --set leader_speed=10 --set leader_decel=2 "
              "--principle comfort-jam-spacing --time-limit 2 --max-boxes 5000", f"the command as given: {command}")
        # Doubles the report computed are not called exact.
        rerun_html = open(os.path.join(rerun_dir, "index.html"), encoding="utf-8").read()
        check("<summary>all digits</summary>" in rerun_html, "midpoints and plotted values fold out as 'all digits'")
        check("the leader braking at 2 m/s^2" in rerun_html, "the counterexample's trajectory brakes the leader as its class does")

        screenshot(report, "report-violated.png", "violated report")
        screenshot(follow, "report-certified.png", "certified report")
        layout(long_dir, "long values")
        dom = subprocess.run(base + ["--dump-dom", "file://" + index], capture_output=True, text=True, timeout=120)
        check(dom.returncode == 0 and "What was answered" in dom.stdout and dom.stdout.count("<svg") >= 12,
              "chromium: the rendered DOM has the verdicts and the plots")
finally:
    shutil.rmtree(work, ignore_errors=True)

print(f"{'FAILED' if failures else 'passed'}: {len(failures)} failures")
sys.exit(1 if failures else 0)
