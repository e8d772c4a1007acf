#!/usr/bin/env python3
"""Tests of scripts/sweep, one case per CTest test: test_sweep.py CASE OUT_DIR.

ROBOT_VP_BUILD (set by CTest) selects the robot-vp under test; the sweeps run scenarios/hello.yaml,
which takes well under a second per point.
"""
import csv
import glob
import os
import re
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SWEEP = os.path.join(ROOT, "scripts", "sweep")
HELLO = os.path.join(ROOT, "scenarios", "hello.yaml")
GRID_2X2 = ["--grid", "cpu.quantum=1us,10us", "--grid", "cpu.cpi_alu=1,2",
            "--metric", "cpu.cycles", "--metric", "run.simulated_time_s"]


class Failure(Exception):
    pass


def check(condition, message):
    if not condition:
        raise Failure(message)


def sweep(*args, env=None):
    result = subprocess.run([sys.executable, SWEEP] + list(args), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env)
    print(f"$ sweep {' '.join(args)}\n{result.stdout}{result.stderr}exit {result.returncode}")
    return result


def rows_of(out):
    with open(os.path.join(out, "results.csv"), newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        return reader.fieldnames, list(reader)


def case_grid_2x2(out):
    r = sweep(HELLO, *GRID_2X2, "--out", out, "--jobs", "2")
    check(r.returncode == 0, "a sweep of passing points exits 0")
    columns, rows = rows_of(out)
    check(columns == ["point", "cpu.quantum", "cpu.cpi_alu", "exit_code", "verdict", "message",
                      "cpu.cycles", "run.simulated_time_s"], f"columns: {columns}")
    check(len(rows) == 4, f"4 rows, got {len(rows)}")
    check({(r["cpu.quantum"], r["cpu.cpi_alu"]) for r in rows} ==
          {("1us", "1"), ("1us", "2"), ("10us", "1"), ("10us", "2")}, "every grid point once")
    for row in rows:
        check(row["exit_code"] == "0" and row["verdict"] == "pass", f"point {row['point']} passes")
        check(int(row["cpu.cycles"]) > 0, "cycles are a metric of the run")
        # The point's own report shows the --set reached the run.
        import json
        with open(os.path.join(out, "points", row["point"], "report.json"), encoding="utf-8") as f:
            config = json.load(f)["config"]["cpu"]
        check(config["quantum"] == row["cpu.quantum"] and config["cpi_alu"] == row["cpu.cpi_alu"],
              f"report config {config['quantum']}, {config['cpi_alu']} matches row {row['point']}")
    # The quantum changes where the CPU synchronises, so the simulated end time moves with it.
    times = {r["cpu.quantum"]: float(r["run.simulated_time_s"]) for r in rows if r["cpu.cpi_alu"] == "1"}
    check(times["1us"] != times["10us"], "the two quantum values give different runs")


def case_resume(out):
    check(sweep(HELLO, *GRID_2X2, "--out", out).returncode == 0, "first sweep")
    reports = sorted(glob.glob(os.path.join(out, "points", "*", "report.json")))
    check(len(reports) == 4, "four reports")
    stamps = {p: os.stat(p).st_mtime_ns for p in reports}
    _, first_rows = rows_of(out)
    r = sweep(HELLO, *GRID_2X2, "--out", out)
    check(r.returncode == 0 and "4 already done" in r.stdout and "running" not in r.stdout,
          "a finished sweep runs nothing again")
    check(all(os.stat(p).st_mtime_ns == stamps[p] for p in reports), "no report was rewritten")
    check(rows_of(out)[1] == first_rows, "the same results")
    # A point interrupted before its exit code was written is run again, and only that one.
    victim = os.path.dirname(reports[1])
    os.remove(os.path.join(victim, "exit_code"))
    r = sweep(HELLO, *GRID_2X2, "--out", out)
    check(r.returncode == 0 and "3 already done" in r.stdout and "running 1 point" in r.stdout,
          "only the unfinished point runs")
    check(os.stat(reports[1]).st_mtime_ns != stamps[reports[1]], "the unfinished point ran")
    check(all(os.stat(p).st_mtime_ns == stamps[p] for p in reports if p != reports[1]), "the others did not")


def case_failed_point(out):
    r = sweep(HELLO, "--grid", "cpu.quantum=1us,bogus,10us", "--metric", "cpu.cycles", "--out", out, "--jobs", "2")
    check(r.returncode == 0, "a failed point does not fail the sweep")
    _, rows = rows_of(out)
    by_value = {row["cpu.quantum"]: row for row in rows}
    check(len(rows) == 3, "three rows")
    bad = by_value["bogus"]
    check(bad["exit_code"] == "2" and bad["verdict"] == "bad_input", f"bad value recorded as exit 2: {bad}")
    check("bogus" in bad["message"] and bad["cpu.cycles"] == "", "its message names the value, no metrics")
    for good in ("1us", "10us"):
        check(by_value[good]["exit_code"] == "0" and by_value[good]["cpu.cycles"] != "", f"{good} still ran")
    r = sweep(HELLO, "--grid", "cpu.quantum=1us,bogus,10us", "--metric", "cpu.cycles", "--out", out)
    check("3 already done" in r.stdout, "a recorded exit 2 counts as done on resume")


def case_exit_codes(out):
    r = sweep(HELLO, "--grid", "firmware=hello,gdb_demo", "--grid", "time_limit=50ms,10us",
              "--metric", "run.stop", "--out", out, "--jobs", "2")
    check(r.returncode == 0, "failed points do not fail the sweep")
    _, rows = rows_of(out)
    code = {(row["firmware"], row["time_limit"]): row for row in rows}
    check(code[("hello", "50ms")]["exit_code"] == "0", "hello passes")
    failing = code[("gdb_demo", "50ms")]
    check(failing["exit_code"] == "1" and failing["verdict"] == "fail", "wrong firmware fails an expectation")
    check("uart.tx_text contains" in failing["message"], f"the message names the expectation: {failing}")
    short = code[("hello", "10us")]
    check(short["exit_code"] == "3" and short["verdict"] == "error" and short["run.stop"] == "time_limit",
          f"the time limit is exit 3: {short}")


def case_plot(out):
    r = sweep(HELLO, *GRID_2X2, "--plot", "run.simulated_time_s:cpu.quantum", "--out", out)
    check(r.returncode == 0, "sweep with a plot")
    stem = os.path.join(out, "plots", "run.simulated_time_s__vs__cpu.quantum")
    with open(stem + ".png", "rb") as f:
        check(f.read(8) == b"\x89PNG\r\n\x1a\n", "a PNG file")
    with open(stem + ".svg", encoding="utf-8") as f:
        svg = f.read()
    check("<svg" in svg, "an SVG file")
    # One line per value of the other key: its legend names both values.
    check("cpu.cpi_alu=1" in svg and "cpu.cpi_alu=2" in svg, "a legend entry per cpu.cpi_alu value")


def case_bad_input(out):
    cases = [
        (["--grid", "cpu.quantum"], "expected KEY=V1,V2"),
        (["--grid", "cpu.quantum=1us,,2us"], "is not a value"),
        (["--grid", "quantum=1us"], "bad key 'quantum'"),
        (["--grid", "cpu.quantum:cpu.dmi=1us:true,2us"], "is not 2 values"),
        (["--grid", "cpu.quantum=1us,1us"], "appears twice"),
        (["--grid", "cpu.quantum=1us", "--grid", "cpu.quantum=2us"], "on two --grid axes"),
        (["--grid", "cpu.quantum=1us", "--frobnicate"], "unknown option '--frobnicate'"),
        (["--grid", "cpu.quantum=1us", "--jobs", "zero"], "--jobs 'zero'"),
        (["--grid", "cpu.quantum=1us", "--plot", "cpu.cycles:cpu.dmi"], "'cpu.dmi' is not a grid key"),
        (["--grid", "cpu.quantum=1us", "--hosts", os.path.join(out, "no-such-hosts")], "does not exist"),
        ([], "no --grid given"),
    ]
    for args, message in cases:
        r = sweep(HELLO, *args, "--out", out)
        check(r.returncode == 2 and message in r.stderr, f"{args}: exit 2 with '{message}'")
    r = sweep(os.path.join(out, "missing.yaml"), "--grid", "cpu.quantum=1us", "--out", out)
    check(r.returncode == 2 and "missing.yaml does not exist" in r.stderr, "missing scenario file")
    r = sweep("--study", "no_such_study")
    check(r.returncode == 2 and "no study of that name" in r.stderr, "unknown study")
    # A study file of one's own: errors name the file and line.
    os.makedirs(out, exist_ok=True)
    study = os.path.join(out, "mine.study")
    with open(study, "w", encoding="utf-8") as f:
        f.write(f"scenario: {HELLO}\ngrid: cpu.quantum=1us\ngird: cpu.dmi=true\n")
    r = sweep("--study", study)
    check(r.returncode == 2 and "mine.study:3: expected 'FIELD: VALUE'" in r.stderr, "study file error at line 3")
    check(not os.path.exists(os.path.join(out, "points")), "nothing ran")


def case_slurm(out):
    r = sweep(HELLO, *GRID_2X2, "--out", out, "--slurm")
    check(r.returncode == 0, "--slurm writes the script")
    script = os.path.join(out, "sweep.slurm")
    with open(script, encoding="utf-8") as f:
        text = f.read()
    check("#SBATCH --array=1-4\n" in text, "one array task per point")
    check(subprocess.run(["bash", "-n", script]).returncode == 0, "valid bash")
    check(not glob.glob(os.path.join(out, "points", "*", "exit_code")), "--slurm runs nothing")
    # Run array task 2 as Slurm would, then collect: one point done, three not run (exit 3).
    env = dict(os.environ, SLURM_ARRAY_TASK_ID="2")
    check(subprocess.run(["bash", script], env=env).returncode == 0, "task 2 runs")
    r = sweep(HELLO, *GRID_2X2, "--out", out, "--collect-only")
    check(r.returncode == 3, "unfinished points make --collect-only exit 3")
    _, rows = rows_of(out)
    check(sorted(row["verdict"] for row in rows) == ["not_run", "not_run", "not_run", "pass"],
          f"one point done: {[row['verdict'] for row in rows]}")


def case_hosts(out):
    os.makedirs(out, exist_ok=True)
    hosts = os.path.join(out, "hosts")
    with open(hosts, "w", encoding="utf-8") as f:
        f.write(":\n")  # GNU parallel's name for this machine: no ssh needed
    r = sweep(HELLO, "--grid", "cpu.quantum=1us,10us", "--metric", "cpu.cycles", "--out", out, "--hosts", hosts)
    check(r.returncode == 0, "sweep through --sshloginfile")
    _, rows = rows_of(out)
    check([row["exit_code"] for row in rows] == ["0", "0"], "both points ran")


def case_studies(out):
    listing = sweep("--list-studies")
    studies = listing.stdout.split()
    check(listing.returncode == 0 and len(studies) >= 4, f"the shipped studies: {studies}")
    expected_points = {"ddr2_grade": 8, "core_clock": 10, "arbitration": 8, "sigma_store": 4}
    for name in studies:
        target = os.path.join(out, name)
        # --slurm loads the study, checks its scenario with robot-vp and writes the points, running none.
        r = sweep("--study", name, "--out", target, "--slurm")
        check(r.returncode == 0, f"study {name} is valid")
        with open(os.path.join(target, "pending.txt"), encoding="utf-8") as f:
            count = len(f.read().split("\n")) - 1
        if name in expected_points:
            check(count == expected_points[name], f"{name}: {count} points")


def case_index(out):
    """index.html shows every plot and every row of results.csv; each point's report.html links the
    index and the plots once, also after the sweep is collected again."""
    import html.parser
    args = [HELLO, *GRID_2X2, "--plot", "run.simulated_time_s:cpu.quantum", "--plot", "cpu.cycles:cpu.cpi_alu",
            "--out", out]
    check(sweep(*args).returncode == 0, "sweep with two plots")
    check(sweep(*args, "--collect-only").returncode == 0, "collected again")
    columns, rows = rows_of(out)

    class Page(html.parser.HTMLParser):
        def __init__(self):
            super().__init__()
            self.images, self.links, self.header, self.cells, self.in_body, self.row = [], [], [], [], False, None
            self.title, self.shown = None, []

        def handle_starttag(self, tag, attrs):
            a = dict(attrs)
            if tag == "img":
                self.images.append(a["src"])
            if tag == "a":
                self.links.append(a["href"])
            if tag == "tbody":
                self.in_body = True
            if tag == "tr" and self.in_body:
                self.row = []
                self.cells.append(self.row)
            if tag == "td":
                self.title = a.get("title")

        def handle_data(self, data):
            if self.lasttag == "th" and data.strip():
                self.header.append(data)
            elif self.row is not None and self.lasttag in ("td", "a") and data.strip():
                # A metric shows in engineering notation; its cell's title is the CSV's text.
                self.row.append(self.title if self.title is not None else data)
                if self.title is not None:
                    self.shown.append(data)

    page = Page()
    with open(os.path.join(out, "index.html"), encoding="utf-8") as f:
        text = f.read()
    page.feed(text)
    plots = sorted(os.path.basename(p) for p in glob.glob(os.path.join(out, "plots", "*.png")))
    check(len(plots) == 2, f"two plots: {plots}")
    check(sorted(os.path.basename(i) for i in page.images) == plots, f"every plot shown: {page.images}")
    check(all(not (u.startswith("http") or u.startswith("//")) for u in page.images + page.links),
          "nothing outside the sweep's folder is linked or loaded")
    check("<script src" not in text and "addEventListener('click'" in text, "the sort is inline JavaScript")
    check(page.header == columns, f"the table's columns are results.csv's: {page.header}")
    check(len(page.cells) == len(rows), f"one table row per point: {len(page.cells)}")
    table = {tuple(r) for r in page.cells}
    check(page.shown and not any(re.search(r"\d[eE][-+]?\d", t) for t in page.shown),
          f"metrics shown without exponents: {page.shown}")
    check("4.08 ms" in page.shown, f"run.simulated_time_s in engineering notation: {page.shown}")
    for row in rows:
        check(tuple(v for v in row.values() if v != "") in table, f"row {row['point']} in the table as in the CSV")
        check(f"points/{row['point']}/report.html" in page.links, f"point {row['point']} links its report")
        with open(os.path.join(out, "points", row["point"], "report.html"), encoding="utf-8") as f:
            report = f.read()
        check(report.count('href="../../index.html"') == 1, f"{row['point']}: report links the index once")
        for p in plots:
            check(report.count(f'href="../../plots/{p}"') == 1, f"{row['point']}: report links {p} once")
    # The sort runs in a browser: two clicks on cpu.cycles order the rows by it, largest first.
    browser = os.environ.get("RVP_CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")
    if not browser:
        print("chromium is not installed: the sort is not run in a browser")
        return
    clicks = ('<script>const h = [...document.querySelectorAll("th")].find(t => t.textContent == "cpu.cycles");'
              "h.click(); h.click();</script></body>")
    sorted_page = os.path.join(out, "index_sorted.html")
    with open(sorted_page, "w", encoding="utf-8") as f:
        f.write(text.replace("</body>", clicks))
    dom = subprocess.run([browser, "--headless", "--disable-gpu", "--no-sandbox", "--no-first-run",
                          f"--user-data-dir={os.path.join(out, 'profile')}", "--dump-dom",
                          "file://" + os.path.abspath(sorted_page)],
                         stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, timeout=180).stdout
    after = Page()
    after.feed(dom)
    cycles = {r["point"]: int(r["cpu.cycles"]) for r in rows}
    order = [cycles[r[0]] for r in after.cells]  # the first cell names the point
    check(len(order) == len(rows) and order == sorted(order, reverse=True), f"sorted by cpu.cycles, down: {order}")


CASES = {name[len("case_"):]: fn for name, fn in globals().items() if name.startswith("case_")}

if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] not in CASES:
        print(f"usage: test_sweep.py CASE OUT_DIR; cases: {', '.join(CASES)}", file=sys.stderr)
        sys.exit(2)
    out = os.path.abspath(sys.argv[2])
    shutil.rmtree(out, ignore_errors=True)
    try:
        CASES[sys.argv[1]](out)
    except Failure as e:
        print(f"FAILED: {e}", file=sys.stderr)
        sys.exit(1)
    print("ok")
