"""Reports and figures, end to end: the HTML report, the six-panel figures
and the phase diagrams parse as XML and carry what a reviewer needs; phase
regions match the paper's inequalities at sampled points; the report renders
in headless Chromium without errors (a screenshot is kept in ARTIFACTS).

Environment: CFCERT (the binary), SPECS (specs/), ARTIFACTS (a directory).
"""
import hashlib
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
    p = subprocess.run([CFCERT, *args], capture_output=True, text=True)
    check(p.returncode == expect, f"cfcert {' '.join(args)}: exit {p.returncode}, expected {expect}\n{p.stderr}")
    return p


def plots_are_readable(root, where):
    plots = [s for s in root.iter(SVG + "svg") if s.get("class") == "plot"]
    check(plots, f"{where}: no plots")
    for svg in plots:
        title = svg.find(SVG + "title").text
        labels = {t.get("class"): (t.text or "") for t in svg.iter(SVG + "text") if (t.get("class") or "").startswith("label")}
        check(re.search(r"\(.+\)", labels.get("label x", "")) and re.search(r"\(.+\)", labels.get("label y", "")),
              f"{where}: {title}: axis labels with units, got {labels}")
        xt = [t for t in svg.iter(SVG + "text") if t.get("class") == "tick x"]
        yt = [t for t in svg.iter(SVG + "text") if t.get("class") == "tick y"]
        check(len(xt) >= 3 and len(yt) >= 3, f"{where}: {title}: ticks on both axes ({len(xt)}, {len(yt)})")
        series = [p for p in svg.iter(SVG + "path") if p.get("class") == "series"]
        legend = svg.find(f"{SVG}g[@class='legend']")
        entries = [t.text for t in legend.iter(SVG + "text")]
        check([p.get("data-label") for p in series] == entries,
              f"{where}: {title}: one path per series, each in the legend: {entries}")
        check(series and len(series[0].get("d", "")) > 20, f"{where}: {title}: the data series is drawn")
    return plots


work = tempfile.mkdtemp()
try:
    # The report of the paper's BDA-Newell collision.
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
    for field in ("model", "parameters", "dt", "domain", "leader", "initial set", "tool", "spec"):
        check(f"<th>{field}</th>" in html, f"index.html: header row {field}")
    links = re.findall(r'href="#([^"]+)"', html)
    check("cx-comfort-jam-spacing" in links and "trace-comfort-jam-spacing" in links,
          f"index.html: violated verdicts link to their sections, got {links}")
    for anchor in links:
        check(f'id="{anchor}"' in html, f"index.html: the link #{anchor} has a target")
    check("6.9970000167" in html and "z(t+e) &gt;= zeta" in html, "index.html: the counterexample's values and inequality")
    check("v = 30 m/s, z = 55 m" in html, "index.html: the trace's initial state")
    plots = plots_are_readable(root, "index.html")
    check(len(plots) == 12, f"index.html: six panels per counterexample and trace, got {len(plots)}")
    for csv in re.findall(r'href="([^"#]+\.csv)"', html):
        check(os.path.getsize(os.path.join(report, csv)) > 1000, f"{csv}: written beside the report")
    md = open(os.path.join(report, "report.md"), encoding="utf-8").read()
    check("| comfort-jam-spacing | violated | violated |" in md, "report.md: the verdict table")
    check(not any(n.startswith("report.partial") for n in os.listdir(work)), "no partial report left behind")

    # A certified invariant is drawn over the phase plane.
    inv = os.path.join(work, "invariant")
    run("certify", os.path.join(SPECS, "ba-newell-all-time.json"), "--report", inv)
    inv_root = ET.parse(os.path.join(inv, "index.html")).getroot()
    phases = [r.get("data-phase") for r in inv_root.iter(SVG + "rect") if r.get("class") == "cell"]
    check("the invariant set" in phases and "below comfort jam spacing" in phases,
          "invariant report: the invariant set drawn in the (v, z) plane")

    # A grid invariant is drawn over its region: cells where W is, axes with
    # units and ticks; its size does not grow with the cells.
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
    check(os.path.getsize(os.path.join(grid_dir, "index.html")) < 400_000, "grid report: a bounded page")

    # A report that cannot be written leaves nothing behind.
    blocker = os.path.join(work, "file")
    open(blocker, "w").close()
    run("certify", spec, "--principle", "speed-limit", "--report", os.path.join(blocker, "sub"), expect=4)
    check(sorted(os.listdir(work)) == ["file", "grid", "invariant", "report"], f"nothing half-written: {os.listdir(work)}")

    # An existing directory that is not a report is never replaced.
    keep = os.path.join(work, "keep")
    os.makedirs(keep)
    open(os.path.join(keep, "notes.txt"), "w").close()
    p = run("certify", spec, "--principle", "speed-limit", "--report", keep, expect=4)
    check("is not a cfcert report" in p.stderr and os.listdir(keep) == ["notes.txt"], "a directory that is not a report is kept")
    shutil.rmtree(keep)
    # An earlier report is replaced whole.
    again = os.path.join(work, "again")
    one_step = os.path.join(SPECS, "bda-newell.json")
    run("certify", one_step, "--principle", "comfort-jam-spacing", "--report", again, expect=1)
    check(os.path.exists(os.path.join(again, "comfort-jam-spacing-one-step.csv")), "the first report's trace")
    run("certify", one_step, "--principle", "speed-limit", "--report", again)
    check(not os.path.exists(os.path.join(again, "comfort-jam-spacing-one-step.csv")) and
          "speed-limit" in open(os.path.join(again, "index.html"), encoding="utf-8").read(),
          "an earlier report is replaced whole")
    shutil.rmtree(again)

    # Six-panel figures.
    figure = os.path.join(work, "idm.svg")
    run("simulate", os.path.join(SPECS, "idm.json"), "--figure", figure)
    fig = ET.parse(figure).getroot()
    check(len(plots_are_readable(fig, "idm.svg")) == 6, "idm.svg: six panels")

    # Phase diagrams: every region run agrees with the paper's inequalities
    # (BA-Newell, BDA-Newell; Section 3) at its first and last cell.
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
        check(svg.find(f"{SVG}path[@class='trace']") is not None, f"{model}: the trace overlaid")

    # A real browser renders the report without errors.
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    check(chromium, "chromium is installed (scripts/setup-deps.sh installs it)")
    if chromium:
        os.makedirs(ARTIFACTS, exist_ok=True)
        shot = os.path.join(ARTIFACTS, "report.png")
        base = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                f"--user-data-dir={os.path.join(work, 'chromium')}", "--enable-logging=stderr", "--v=0"]
        p = subprocess.run(base + ["--window-size=1200,2600", f"--screenshot={shot}", "file://" + index],
                           capture_output=True, text=True, timeout=120)
        check(p.returncode == 0 and os.path.getsize(shot) > 20000, f"chromium screenshot: exit {p.returncode}\n{p.stderr[-2000:]}")
        console = [l for l in p.stderr.splitlines() if "CONSOLE" in l or "Uncaught" in l]
        check(not console, f"chromium: no console errors, got {console}")
        dom = subprocess.run(base + ["--dump-dom", "file://" + index], capture_output=True, text=True, timeout=120)
        check(dom.returncode == 0 and "Verdicts" in dom.stdout and dom.stdout.count("<svg") >= 12,
              "chromium: the rendered DOM has the verdicts and the plots")
        print("screenshot:", shot)
finally:
    shutil.rmtree(work, ignore_errors=True)

print(f"{'FAILED' if failures else 'passed'}: {len(failures)} failures")
sys.exit(1 if failures else 0)
