#!/usr/bin/env python3
"""The CI commands of issue 18: `robot-vp test`, the --set output folders, `robot-vp diff`, --version.

    ci_commands.py ROBOT_VP SOURCE_DIR WORK_DIR CASE

CASE is one of: runner, tap, parallel, set_folders, diff, version. Each case works in WORK_DIR/CASE
(made afresh), runs real scenarios (hello, and variants of it written here) and checks exit codes and
outputs; the JUnit file is read with a real XML parser (xml.etree, expat), the TAP stream line by
line against TAP 13's grammar, and diff's figures against the two report.json files read here.
"""
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

ROBOT_VP, SOURCE, WORK, CASE = sys.argv[1:5]
HELLO = os.path.join(SOURCE, "scenarios", "hello.yaml")
WORLD = os.path.join(SOURCE, "scenarios", "worlds", "door.yaml")


def fail(message, output=""):
    print(f"FAIL: {message}")
    if output:
        print("--- output ---\n" + output)
    sys.exit(1)


def run(args, cwd, expect_code):
    proc = subprocess.run([ROBOT_VP] + args, cwd=cwd, capture_output=True, text=True, errors="replace", timeout=300)
    if proc.returncode != expect_code:
        fail(f"robot-vp {' '.join(args)}: exit {proc.returncode}, expected {expect_code}",
             proc.stdout + proc.stderr)
    return proc


def hello_variant(path, name, expect_text=None, time_limit="50ms"):
    """hello.yaml under another name; `expect_text` replaces the UART text it expects."""
    with open(HELLO) as f:
        text = f.read()
    text = text.replace("name: hello", f"name: {name}")
    text = text.replace("time_limit: 50ms", f"time_limit: {time_limit}")
    if expect_text:
        text = text.replace('"Hello from robot-vp"', f'"{expect_text}"')
    with open(path, "w") as f:
        f.write(text)
    return path


def suite(work):
    """A folder of three scenarios (pass, fail, run error), one in a subfolder, and a world file."""
    tests = os.path.join(work, "suite")
    os.makedirs(os.path.join(tests, "more"))
    hello_variant(os.path.join(tests, "a_pass.yaml"), "hello_pass")
    hello_variant(os.path.join(tests, "b_fail.yaml"), "hello_fail", expect_text="Goodbye from robot-vp")
    # 1 us is too short for the firmware to exit: the time limit, exit 3.
    hello_variant(os.path.join(tests, "more", "c_error.yaml"), "hello_time_limit", time_limit="1us")
    shutil.copy(WORLD, os.path.join(tests, "door_world.yaml"))
    return tests


def case_runner(work):
    tests = suite(work)
    junit = os.path.join(work, "junit", "results.xml")
    proc = run(["test", tests, "--junit", junit], work, 1)
    out = proc.stdout
    # One line each, the failing expectation under the failing one, the world file skipped.
    if not re.search(r"PASS\s+hello_pass\s+[0-9.]+ s\s+\S*a_pass.yaml\n", out):
        fail("no PASS line for hello_pass", out)
    if not re.search(r"FAIL\s+hello_fail\s+[0-9.]+ s\s+\S*b_fail.yaml  \(exit 1: an expectation failed\)\n"
                     r"\s+uart.tx_text contains \"Goodbye from robot-vp\"", out):
        fail("no FAIL line with its failing expectation for hello_fail", out)
    if not re.search(r"ERROR\s+hello_time_limit .*\(exit 3: run error\)\n(        .*\n)*        .*time limit of 1us reached",
                     out):
        fail("no ERROR line with the time limit for hello_time_limit", out)
    if not re.search(r"skip\s+\S*door_world.yaml: a world file", out):
        fail("the world file is not listed as skipped", out)
    if not re.search(r"\ntest: 1 passed, 2 failed\n$", out):
        fail("no closing count line", out)

    root = ET.parse(junit).getroot()
    if root.tag != "testsuites":
        fail(f"JUnit root is <{root.tag}>")
    suites = root.findall("testsuite")
    if len(suites) != 1:
        fail(f"{len(suites)} testsuites, expected 1")
    s = suites[0]
    if (s.get("tests"), s.get("failures"), s.get("errors")) != ("3", "1", "1"):
        fail(f"testsuite counts {s.attrib}, expected tests 3 failures 1 errors 1")
    cases = {c.get("name"): c for c in s.findall("testcase")}
    if sorted(cases) != ["hello_fail", "hello_pass", "hello_time_limit"]:
        fail(f"testcases {sorted(cases)}")
    for name, c in cases.items():
        if float(c.get("time")) <= 0:
            fail(f"{name}: time {c.get('time')}")
        if "Hello from robot-vp" not in (c.findtext("system-out") or ""):
            fail(f"{name}: the run's console output is not in system-out")
    if cases["hello_pass"].find("failure") is not None or cases["hello_pass"].find("error") is not None:
        fail("the passing scenario has a failure or error element")
    failure = cases["hello_fail"].find("failure")
    if failure is None or "Goodbye from robot-vp" not in failure.text or failure.get("type") != "expectation":
        fail("hello_fail has no failure naming its expectation")
    error = cases["hello_time_limit"].find("error")
    if error is None or "time limit" not in error.text or "exit 3" not in error.get("message"):
        fail("hello_time_limit has no error naming the time limit")
    if cases["hello_time_limit"].get("classname") != "more":
        fail(f"classname {cases['hello_time_limit'].get('classname')}, expected the folder 'more'")

    # A file name that is not UTF-8, and a scenario that is not YAML: run (exit 2, an error), not
    # skipped; the JUnit file stays well-formed XML (the bytes XML cannot carry become U+FFFD).
    odd = os.path.join(work, "odd")
    os.makedirs(odd)
    with open(os.path.join(os.fsencode(odd), b"bad\xff\x01name.yaml"), "w") as f:
        f.write("name: [unclosed\n")
    odd_junit = os.path.join(work, "odd.xml")
    proc = run(["test", odd, "--junit", odd_junit], work, 1)
    case = ET.parse(odd_junit).getroot().find("testsuite/testcase")
    if case is None or "\ufffd" not in case.get("name") or case.find("error") is None:
        fail("the non-UTF-8 scenario is not an error testcase with U+FFFD in its name", proc.stdout)
    if "exit 2: bad input" not in case.find("error").get("message") or "malformed YAML" not in case.find("error").text:
        fail("the error does not carry the run's message", proc.stdout)

    # --timeout: a long run (door_approach, about 40 s wall) is stopped with SIGTERM,
    # writes its interrupted report and counts as an error.
    door = os.path.join(SOURCE, "scenarios", "door_approach.yaml")
    proc = run(["test", door, "--timeout", "3"], work, 1)
    if not re.search(r"ERROR\s+door_approach .*\(timed out after [0-9.]+ s wall\)", proc.stdout):
        fail("the run past --timeout is not an error line saying so", proc.stdout)
    if report(os.path.join(work, "out", "door_approach", "report.json"))["verdict"] != "interrupted":
        fail("the timed-out run left no interrupted report")

    # Only the passing one (a file named directly): exit 0.
    run(["test", os.path.join(tests, "a_pass.yaml")], work, 0)
    # Bad input to test itself: exit 2 before any run.
    proc = run(["test", os.path.join(work, "no_such_folder")], work, 2)
    if "no_such_folder: no such file or folder" not in proc.stderr:
        fail("missing path not named", proc.stderr)
    only_world = os.path.join(work, "worlds_only")
    os.makedirs(only_world)
    shutil.copy(WORLD, only_world)
    proc = run(["test", only_world], work, 2)
    if "no scenario in" not in proc.stderr:
        fail("a folder without scenarios is not an error", proc.stderr)
    proc = run(["test", tests, "--junit", tests], work, 2)
    if "it is a folder, not a file" not in proc.stderr:
        fail("--junit naming a folder is not refused", proc.stderr)
    twin = os.path.join(work, "twins")
    os.makedirs(twin)
    hello_variant(os.path.join(twin, "one.yaml"), "same")
    hello_variant(os.path.join(twin, "two.yaml"), "same")
    proc = run(["test", twin], work, 2)
    if "are both named 'same'" not in proc.stderr:
        fail("two scenarios of one name are not refused", proc.stderr)


TAP_LINE = re.compile(r"^(TAP version 13|1\.\.\d+|(not )?ok \d+ - \S+|  ---|  \.\.\.|  \S.*|    - .*)$")


def case_tap(work):
    tests = suite(work)
    proc = run(["test", os.path.join(tests, "a_pass.yaml"), os.path.join(tests, "b_fail.yaml"), "--tap"], work, 1)
    lines = proc.stdout.splitlines()
    if lines[:3] != ["TAP version 13", "1..2", "ok 1 - hello_pass"]:
        fail("TAP header or first result", proc.stdout)
    if "not ok 2 - hello_fail" not in lines:
        fail("no 'not ok 2' for the failing scenario", proc.stdout)
    for line in lines:
        if not TAP_LINE.match(line):
            fail(f"not a TAP 13 line: {line!r}", proc.stdout)
    # The YAML block of the failing test names the expectation (quoted YAML, read back as such).
    block = proc.stdout.split("not ok 2 - hello_fail\n", 1)[1].split("  ...\n", 1)[0]
    if "    - 'uart.tx_text contains \"Goodbye from robot-vp\"" not in block:
        fail("the failing expectation is not in the TAP diagnostics", proc.stdout)
    # The human lines are on stderr, so stdout stays TAP.
    if not re.search(r"FAIL\s+hello_fail", proc.stderr) or "test: 1 passed, 1 failed" not in proc.stderr:
        fail("the per-scenario lines are not on stderr", proc.stderr)


def children(pid):
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as f:
            return len(f.read().split())
    except OSError:
        return 0


def case_parallel(work):
    """-j 2 runs two at a time (seen in /proc while it runs), -j 1 one; results in input order."""
    tests = os.path.join(work, "four")
    os.makedirs(tests)
    for i in range(4):
        hello_variant(os.path.join(tests, f"s{i}.yaml"), f"hello_{i}")
    for jobs, expected in ((2, 2), (1, 1)):
        junit = os.path.join(work, f"j{jobs}.xml")
        proc = subprocess.Popen([ROBOT_VP, "test", tests, "-j", str(jobs), "--junit", junit], cwd=work,
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        most = 0
        while proc.poll() is None:
            most = max(most, children(proc.pid))
            time.sleep(0.005)
        out = proc.stdout.read()
        if proc.returncode != 0:
            fail(f"-j {jobs}: exit {proc.returncode}", out)
        if most != expected:
            fail(f"-j {jobs}: at most {most} runs at once seen, expected {expected}", out)
        names = [c.get("name") for c in ET.parse(junit).getroot().iter("testcase")]
        if names != [f"hello_{i}" for i in range(4)]:
            fail(f"-j {jobs}: JUnit order {names}")
        if not out.endswith("test: 4 passed, 0 failed\n"):
            fail(f"-j {jobs}: closing line", out)


def report(path):
    with open(path) as f:
        return json.load(f)


def case_set_folders(work):
    run(["run", HELLO, "--quiet"], work, 0)
    base = os.path.join(work, "out", "hello", "report.json")
    before = open(base).read()
    proc = run(["run", HELLO, "--quiet", "--set", "cpu.clock=50MHz", "--set", "uart.baud=9600"], work, 0)
    variants = sorted(d for d in os.listdir(os.path.join(work, "out")) if d != "hello")
    if len(variants) != 1 or not re.fullmatch(r"hello--[0-9a-f]{8}", variants[0]):
        fail(f"the --set run's folder: {variants}", proc.stdout)
    first = variants[0]
    if open(base).read() != before:
        fail("the --set run overwrote the baseline's report")
    if f"report out/{first}/report.json" not in proc.stdout:
        fail("the summary does not name the variant's report", proc.stdout)
    # The same variant, written in another order and another spelling: the same folder.
    run(["run", HELLO, "--quiet", "--set", "uart.baud=9600", "--set", "cpu.clock=50000000Hz"], work, 0)
    # Another variant and another seed: folders of their own.
    run(["run", HELLO, "--quiet", "--set", "cpu.clock=25MHz"], work, 0)
    run(["run", HELLO, "--quiet", "--seed", "7"], work, 0)
    folders = sorted(os.listdir(os.path.join(work, "out")))
    if len(folders) != 4:
        fail(f"folders {folders}, expected hello and three variants")
    # --out still names the folder.
    named = os.path.join(work, "named")
    args = ["run", HELLO, "--quiet", "--set", "cpu.clock=25MHz", "--out", named]
    run(args, work, 0)
    r = report(os.path.join(named, "report.json"))
    command_line = r["host"].get("command_line", {})
    if command_line.get("argv") != [ROBOT_VP] + args:
        fail(f"report.json host.command_line {command_line}, expected argv {[ROBOT_VP] + args}")
    if command_line.get("cwd") != os.path.realpath(work):
        fail(f"host.command_line.cwd {command_line.get('cwd')}")
    if r["config"]["cpu"]["clock"] != "25MHz":
        fail(f"the named run's cpu.clock is {r['config']['cpu']['clock']}, not its --set 25MHz")
    # replay too: with --set a folder of its own beside the replay as written.
    replay = os.path.join(SOURCE, "scenarios", "door_replay.yaml")
    run(["replay", replay, "--no-overlays"], work, 0)
    run(["replay", replay, "--no-overlays", "--set", "matcher.a=0.5"], work, 0)
    replays = sorted(d for d in os.listdir(os.path.join(work, "out")) if d.startswith("door_replay"))
    if len(replays) != 2 or replays[0] != "door_replay" or not re.fullmatch(r"door_replay--[0-9a-f]{8}", replays[1]):
        fail(f"replay folders {replays}, expected door_replay and door_replay--<hash>")
    if report(os.path.join(work, "out", replays[1], "report.json"))["config"]["matcher"]["a"] == report(
            os.path.join(work, "out", "door_replay", "report.json"))["config"]["matcher"]["a"]:
        fail("the replay with --set has the configuration of the one without")
    shutil.rmtree(os.path.join(work, "out", replays[0]))
    shutil.rmtree(os.path.join(work, "out", replays[1]))
    # test passes --set through: the run lands in the same variant folder as `run --set` would.
    proc = run(["test", HELLO, "--set", "cpu.clock=25MHz"], work, 0)
    if len(os.listdir(os.path.join(work, "out"))) != 4:
        fail(f"test --set made another folder: {sorted(os.listdir(os.path.join(work, 'out')))}", proc.stdout)


def flat(value, path, out):
    if isinstance(value, dict) and value:
        for k, v in value.items():
            flat(v, f"{path}.{k}" if path else k, out)
    elif isinstance(value, list) and value:
        for i, v in enumerate(value):
            flat(v, f"{path}.{i}", out)
    else:
        out[path] = value
    return out


def moved(a, b, tolerance):
    """The metrics diff must call beyond `tolerance`, computed here from the reports."""
    fa, fb = flat(a["metrics"], "", {}), flat(b["metrics"], "", {})
    beyond = set(fa.keys() ^ fb.keys())
    for k in fa.keys() & fb.keys():
        x, y = fa[k], fb[k]
        numeric = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in (x, y))
        if numeric:
            if x != y and (x == 0 or abs((y - x) / x) > tolerance):
                beyond.add(k)
        elif x != y:
            beyond.add(k)
    return beyond


def case_diff(work):
    run(["run", HELLO, "--quiet", "--out", "a"], work, 0)
    run(["run", HELLO, "--quiet", "--out", "b", "--set", "cpu.clock=50MHz"], work, 0)
    a_file, b_file = os.path.join(work, "a", "report.json"), os.path.join(work, "b", "report.json")
    a, b = report(a_file), report(b_file)
    # The same report: exit 0, nothing differs.
    proc = run(["diff", a_file, a_file], work, 0)
    if "configuration: the same" not in proc.stdout or "metrics: all" not in proc.stdout:
        fail("a report against itself", proc.stdout)
    # Half the clock: the configuration key and the moved metrics, by model, with relative change.
    proc = run(["diff", a_file, b_file, "--all"], work, 1)
    out = proc.stdout
    if not re.search(r"configuration: 1 key differs\n  cpu.clock\s+100MHz -> 50MHz\n", out):
        fail("the differing configuration key", out)
    beyond = moved(a, b, 0)
    if not beyond:
        fail("halving the clock moved no metric; the diff case needs one that moves")
    fa, fb = flat(a["metrics"], "", {}), flat(b["metrics"], "", {})
    for name in beyond:
        model = name.split(".")[0]
        if not re.search(rf"\n  {re.escape(model)} \(\d+\):\n(    .*\n|  [ !] .*\n)*  ! {re.escape(name)} ", out):
            fail(f"{name} is not listed under {model} as beyond the tolerance", out)
        x, y = fa.get(name), fb.get(name)
        if isinstance(x, (int, float)) and isinstance(y, (int, float)) and x:
            shown = re.search(rf"  ! {re.escape(name)}\s+([+-][0-9.e+-]+)%", out)
            if not shown or not math.isclose(float(shown.group(1)), 100 * (y - x) / abs(x), rel_tol=5e-3):
                fail(f"{name}: relative change shown {shown and shown.group(1)}, computed {100 * (y - x) / abs(x)}",
                     out)
    if f"metrics: {len(beyond)} of " not in out:
        fail(f"expected {len(beyond)} differing metrics", out)
    # A tolerance above every numeric change: exit 0 unless something moved from 0 or is not a number.
    changes = [abs((fb[k] - fa[k]) / fa[k]) for k in beyond
               if isinstance(fa.get(k), (int, float)) and isinstance(fb.get(k), (int, float)) and fa[k]]
    loose = max(changes) * 1.01
    expected = 1 if moved(a, b, loose) else 0
    run(["diff", a_file, b_file, "--tolerance", f"{loose * 100:.6g}%"], work, expected)
    run(["diff", a_file, b_file, "--tolerance", f"{loose:.6g}"], work, expected)
    # Run folders name their report.json.
    run(["diff", "a", "b"], work, 1)
    # Bad input: exit 2 with where.
    proc = run(["diff", a_file, os.path.join(work, "missing.json")], work, 2)
    if "missing.json" not in proc.stderr:
        fail("the missing file is not named", proc.stderr)
    broken = os.path.join(work, "broken.json")
    text = '{\n  "metrics": {\n    "cpu": {"instructions": 12,, "x": 1}\n  }\n}\n'
    with open(broken, "w") as f:
        f.write(text)
    proc = run(["diff", a_file, broken], work, 2)
    second_comma = text.index(",,") + 1
    line = text.count("\n", 0, second_comma) + 1
    col = second_comma - text.rfind("\n", 0, second_comma)
    if f"broken.json:{line}:{col}: not valid JSON" not in proc.stderr:
        fail(f"the JSON error is not at broken.json:{line}:{col} (the second comma)", proc.stderr)
    not_report = os.path.join(work, "not_report.json")
    with open(not_report, "w") as f:
        f.write('{"verdict": "pass"}\n')
    proc = run(["diff", not_report, a_file], work, 2)
    if "not a robot-vp report" not in proc.stderr:
        fail("a JSON file without metrics", proc.stderr)
    for bad in ("-1", "abc", "1%%", "inf", "%"):
        proc = run(["diff", a_file, b_file, "--tolerance", bad], work, 2)
        if "--tolerance" not in proc.stderr:
            fail(f"--tolerance {bad} is not refused with its name", proc.stderr)
    proc = run(["diff", a_file, os.path.join(SOURCE, "scenarios")], work, 2)
    if "cannot open report" not in proc.stderr:
        fail("a folder without report.json", proc.stderr)


def case_version(work):
    proc = run(["--version"], work, 0)
    git = shutil.which("git")
    in_git = git and os.path.exists(os.path.join(SOURCE, ".git"))
    m = re.fullmatch(r"robot-vp \d+\.\d+ \(commit ([0-9a-f]{12})(-dirty)?, \d{4}-\d{2}-\d{2}\)\n", proc.stdout)
    outside_git = not in_git and re.fullmatch(r"robot-vp \d+\.\d+ \(commit unknown\)\n", proc.stdout)
    if not m and not outside_git:
        fail("--version", proc.stdout)
    # The commit is one of the tree's (the binary may be older than HEAD).
    if m and in_git:
        check = subprocess.run([git, "-C", SOURCE, "cat-file", "-e", m.group(1) + "^{commit}"], capture_output=True)
        if check.returncode != 0:
            fail(f"commit {m.group(1)} is not in {SOURCE}")
    # Every subcommand's --help has its own exit codes.
    lists = {("run",): "  3  run error", ("replay",): "  1  an expectation failed", ("check",): "  2  at least one",
             ("list",): "  2  unknown model", ("ddr2", "trace"): "  3  an output (--json", ("calibrate",): "  0  the "
             "calibration file", ("test",): "  3  the --junit file", ("diff",): "  1  at least one does"}
    for command, line in lists.items():
        proc = run(list(command) + ["--help"], work, 0)
        if "Exit codes:\n" not in proc.stdout or line not in proc.stdout:
            fail(f"robot-vp {' '.join(command)} --help has no exit code list with '{line}'", proc.stdout)
    if "Each subcommand's --help lists" not in run(["--help"], work, 0).stdout:
        fail("robot-vp --help does not point to the subcommands' lists")


def main():
    work = os.path.join(WORK, CASE)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    globals()["case_" + CASE](work)
    print(f"ok: {CASE}")


if __name__ == "__main__":
    main()
