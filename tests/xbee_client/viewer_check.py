"""scripts/telemetry-viewer on a running scenario: robot-vp runs xbee_demo with the host bridge in
`mode` (pty: the viewer opens the printed pty; tcp: it connects to the printed tcp:HOST:PORT), the
viewer in --headless --frames N mode must connect, exit after N pose updates and leave a PNG plot
(and the PNG of the image it requested)."""
import os
import re
import subprocess
import sys

import xbee_demo_run

source_dir, robot_vp, out_dir, mode = sys.argv[1:5]
os.makedirs(out_dir, exist_ok=True)
run, port = xbee_demo_run.start(robot_vp, source_dir, out_dir, ["xbee_host.demo_run_time=14s"], mode)
frames = 15
plot_dir = os.path.join(out_dir, "viewer")
viewer = subprocess.run([sys.executable, os.path.join(source_dir, "scripts", "telemetry-viewer"), "--headless",
                         "--frames", str(frames), "--out", plot_dir, "--request-image", "left",
                         "--timeout", "200", port], capture_output=True, text=True, timeout=300)
print(viewer.stdout, viewer.stderr)
run.wait(timeout=300)
if viewer.returncode != 0:
    sys.exit(f"FAIL: viewer exited {viewer.returncode}")
m = re.search(r"(\d+) updates", viewer.stdout)
if not m or int(m.group(1)) < frames:
    sys.exit("FAIL: viewer did not report the updates it waited for")
plot = os.path.join(plot_dir, "track.png")
with open(plot, "rb") as f:
    if f.read(8) != b"\x89PNG\r\n\x1a\n":
        sys.exit("FAIL: track.png is not a PNG")
print("PASS: viewer plot", plot)
