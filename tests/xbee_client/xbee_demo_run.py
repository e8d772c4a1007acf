"""Starts `robot-vp run scenarios/xbee_demo.yaml` for the PC-side tests and returns the running process
and the endpoint its host bridge printed: a pty path (mode pty) or tcp:HOST:PORT (mode tcp)."""
import os
import re
import subprocess
import sys
import threading


def start(robot_vp, source_dir, out_dir, sets, mode="pty", keep_stdout=False):
    bridge = (["xbee_host.pty_link=" + os.path.join(out_dir, "xbee-pty")] if mode == "pty" else
              ["xbee_host.mode=tcp", "xbee_host.port=0"])  # port 0: any free port, printed
    cmd = [robot_vp, "run", os.path.join(source_dir, "scenarios", "xbee_demo.yaml"), "--quiet", "--out", out_dir]
    for key_value in list(sets) + bridge:
        cmd += ["--set", key_value]
    run = subprocess.Popen(cmd, stderr=subprocess.PIPE, stdout=subprocess.PIPE if keep_stdout else subprocess.DEVNULL,
                           text=True)
    printed = r"xbee_host: pty (\S+)" if mode == "pty" else r"xbee_host: listening on (tcp:\S+)"
    endpoint = None
    for line in run.stderr:
        m = re.search(printed, line)
        if m:
            endpoint = m.group(1)
            break
    if not endpoint:
        print(f"FAIL: robot-vp printed no {mode} endpoint")
        sys.exit(1)
    # Drain stderr so robot-vp never blocks on a full pipe.
    threading.Thread(target=lambda: run.stderr.read(), daemon=True).start()
    return run, endpoint
