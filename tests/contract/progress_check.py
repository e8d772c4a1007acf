#!/usr/bin/env python3
"""Honest progress (issue 19): what robot-vp says before and during a run.

  progress_check.py ROBOT_VP SCENARIOS OUT estimate   the estimate's text for a long RTL run, and its
                                                      figure against a real run's CPU time
  progress_check.py ROBOT_VP SCENARIOS OUT terminal   on a terminal: the progress line with its ETA,
                                                      and console lines never mixed into it
Exit 0 when the checks hold, 1 with what failed otherwise.
"""
import os
import pty
import re
import resource
import subprocess
import sys
import time


def fail(message):
    print("FAIL:", message)
    sys.exit(1)


def seconds_of(text):
    """'about 1 min 05 s' / 'about 3.4 s' / 'about 2 h 03 min' -> seconds."""
    m = re.search(r"about ((?:\d+ h )?(?:\d+ min )?[\d.]+ (?:s|min))", text)
    if not m:
        fail(f"no duration in: {text}")
    total = 0.0
    for value, unit in re.findall(r"([\d.]+) (h|min|s)", m.group(1)):
        total += float(value) * {"h": 3600, "min": 60, "s": 1}[unit]
    return total


def estimate(vp, scenarios, out):
    # A long scenario with its RTL cores: said with the reason, the simulated time and the basis,
    # and --estimate does not run it (it answers at once and writes no report).
    started = time.monotonic()
    r = subprocess.run([vp, "run", f"{scenarios}/room_loop.yaml", "--estimate", "--out", f"{out}/room_loop"],
                       capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        fail(f"--estimate exit {r.returncode}: {r.stdout}{r.stderr}")
    text = r.stdout
    pattern = (r"robot-vp: room_loop: this run will take about .* of CPU time \(= wall time on an unloaded core; "
               r"RTL Harris and RTL EKF over 56 s simulated at most\); measured speeds: door_approach")
    if not re.search(pattern, text):
        fail(f"estimate text does not match '{pattern}':\n{text}")
    room_loop_s = seconds_of(text)
    if room_loop_s < 30:
        fail(f"room_loop with RTL cores estimated at {room_loop_s} s: not a long run?")
    if os.path.exists(f"{out}/room_loop/report.json") or time.monotonic() - started > 60:
        fail("--estimate ran the scenario")

    # A transaction-level trace of it: the trace's size is said too.
    r = subprocess.run([vp, "run", f"{scenarios}/room_loop.yaml", "--estimate", "--trace", f"{out}/t.json",
                        "--trace-level", "transaction"], capture_output=True, text=True, timeout=120)
    if not re.search(r"and a transaction-level trace over 56 s simulated at most\) and write about [\d.]+ GB "
                     r"\(trace [\d.]+ GB\)", r.stdout):
        fail(f"trace size not said:\n{r.stdout}")

    # The figure against a real run: door_approach for 1.5 s with its RTL cores, estimated, then run.
    # The run's CPU time (user + sys of the child) is what the estimate predicts; it does not depend
    # on how loaded the shared machine is. Within a factor of 3 either way: the table is measured on
    # 3 s of the same scenario, and "roughly how long" is all it promises.
    args = [f"{scenarios}/door_approach.yaml", "--set", "time_limit=1500ms", "--quiet", "--out", f"{out}/door_1500ms"]
    r = subprocess.run([vp, "run", "--estimate"] + args, capture_output=True, text=True, timeout=120)
    predicted = seconds_of(r.stdout)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([vp, "run"] + args, capture_output=True, text=True, timeout=900)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    used = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    print(f"door_approach 1.5 s RTL: estimated {predicted:.2f} s, used {used:.2f} s CPU")
    if not (used / 3 <= predicted <= used * 3):
        fail(f"estimate {predicted:.2f} s is not within a factor of 3 of the run's {used:.2f} s of CPU time")


class Terminal:
    """Enough of a terminal for the progress line: CR, LF and erase-to-end-of-line (ESC [ K)."""

    def __init__(self):
        self.lines, self.line, self.col = [], [], 0

    def feed(self, text):
        i = 0
        while i < len(text):
            c = text[i]
            if text.startswith("\x1b[K", i):
                del self.line[self.col:]
                i += 3
                continue
            if c == "\r":
                self.col = 0
            elif c == "\n":
                self.lines.append("".join(self.line))
                self.line, self.col = [], 0
            else:
                if self.col < len(self.line):
                    self.line[self.col] = c
                else:
                    self.line.append(c)
                self.col += 1
            i += 1

    def screen(self):
        return self.lines + ["".join(self.line)]


def terminal(vp, scenarios, out):
    # corner_budget prints a console line per Harris frame while the progress line is redrawn: on a
    # terminal (stdout and stderr on one pseudo-terminal) no screen line may hold both.
    pid, fd = pty.fork()
    if pid == 0:
        os.execv(vp, [vp, "run", f"{scenarios}/corner_budget.yaml", "--set", "harris.model=tlm",
                      "--out", f"{out}/terminal"])
    raw = b""
    while True:
        try:
            chunk = os.read(fd, 65536)
        except OSError:
            break
        if not chunk:
            break
        raw += chunk
    _, status = os.waitpid(pid, 0)
    text = raw.decode("utf-8", "replace")
    if os.waitstatus_to_exitcode(status) != 0:
        fail(f"corner_budget exit {os.waitstatus_to_exitcode(status)}:\n{text}")
    if not re.search(r"simulated [\d.]+ s of 0\.4 s  wall [\d.]+ s  speed [\d.e+-]+x  ETA <= \d", text):
        fail(f"no progress line with an ETA in the output:\n{text!r}")
    term = Terminal()
    term.feed(text)
    screen = term.screen()
    console = [line for line in screen if re.search(r"cam_(left|right) capture \d+ \(pair \d+\)", line)]
    if len(console) != 6:  # frames 0 to 2 of both cameras
        fail(f"expected the 6 frame lines of the console, found {len(console)}:\n" + "\n".join(screen))
    progress = re.compile(r"simulated [\d.]+ s of")
    mixed = [line for line in screen if progress.search(line) and ("frame " in line or "OV7720" in line)]
    if mixed:
        fail("console output mixed into the progress line:\n" + "\n".join(mixed))
    if any(progress.search(line) for line in screen):
        fail("the progress line is left on the screen after the run:\n" + "\n".join(screen))


def main():
    vp, scenarios, out, what = sys.argv[1:5]
    os.makedirs(out, exist_ok=True)
    {"estimate": estimate, "terminal": terminal}[what](vp, scenarios, out)
    print("ok")


if __name__ == "__main__":
    main()
