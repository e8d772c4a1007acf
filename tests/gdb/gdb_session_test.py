#!/usr/bin/env python3
"""Drives robot-vp's GDB stub with a real client, under CTest.

--mode session:    gdb-multiarch -batch runs a typical bring-up session on the gdb_demo firmware
                   (breakpoint, print, registers, stepi, next, watchpoint, run to exit) and the
                   script checks gdb's output and that robot-vp exits with code 0.
--mode disconnect: a bare RSP client stops at a breakpoint, resumes the CPU and drops the
                   connection at once; the run must finish on its own with exit code 0.

Every wait is bounded, so a broken stub fails the test instead of hanging CI.
"""
import argparse
import os
import re
import socket
import subprocess
import sys
import threading
import time

STARTUP_TIMEOUT_S = 60
GDB_TIMEOUT_S = 120
EXIT_TIMEOUT_S = 60


def fail(message, *outputs):
    print("FAIL: " + message, file=sys.stderr)
    for title, text in outputs:
        print(f"----- {title} -----\n{text}", file=sys.stderr)
    sys.exit(1)


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


class RobotVp:
    """robot-vp in the background, its output collected by reader threads."""

    def __init__(self, args, port):
        self.lines = []
        self.ready = threading.Event()
        self.port = port
        self.process = subprocess.Popen(
            [args.robot_vp, "run", args.scenario, "--gdb", str(port)], cwd=args.workdir,
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()

    def _read(self):
        for line in self.process.stdout:
            self.lines.append(line)
            if f"waiting for gdb on 127.0.0.1:{self.port}" in line:
                self.ready.set()

    def output(self):
        return "".join(self.lines)

    def wait_ready(self):
        deadline = time.monotonic() + STARTUP_TIMEOUT_S
        while time.monotonic() < deadline:
            if self.ready.wait(0.1):
                return True
            if self.process.poll() is not None:
                self.reader.join(5)
                return False
        self.stop()
        fail(f"robot-vp did not wait for gdb within {STARTUP_TIMEOUT_S} s", ("robot-vp", self.output()))

    def wait_exit(self):
        try:
            code = self.process.wait(EXIT_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            self.stop()
            fail(f"robot-vp did not end within {EXIT_TIMEOUT_S} s after the session", ("robot-vp", self.output()))
        self.reader.join(5)
        return code

    def stop(self):
        if self.process.poll() is None:
            self.process.kill()
            self.process.wait()


def start_robot_vp(args):
    # Another process may grab the probed port first; a fresh one fixes that.
    for _ in range(3):
        vp = RobotVp(args, free_port())
        if vp.wait_ready():
            return vp
        if "cannot listen" not in vp.output():
            fail(f"robot-vp ended with code {vp.process.returncode} before waiting for gdb",
                 ("robot-vp", vp.output()))
    fail("no free port found for --gdb", ("robot-vp", vp.output()))


def run_gdb(args, commands):
    command = [args.gdb, "-nx", "-batch", args.elf]
    for line in commands:
        command += ["-ex", line]
    try:
        done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                              timeout=GDB_TIMEOUT_S, cwd=args.workdir)
    except subprocess.TimeoutExpired as expired:
        return None, expired.stdout or ""
    return done.returncode, done.stdout


def session(args):
    vp = start_robot_vp(args)
    commands = [
        "set architecture riscv:rv32",
        "set confirm off",
        f"target remote 127.0.0.1:{vp.port}",
        "break gdb_demo_step",
        "continue",
        "print gdb_demo_counter",
        "info registers pc",
        "print/x $pc",
        "stepi",
        "print/x $pc",
        "next",
        "print/x $pc",
        # The breakpoint would stop the next call before its increment: let the watchpoint catch it.
        "disable 1",
        "watch gdb_demo_counter",
        "continue",
        "delete",
        "continue",
    ]
    code, out = run_gdb(args, commands)
    vp_code = vp.wait_exit() if code is not None else (vp.stop() or "killed")
    outputs = (("gdb", out), ("robot-vp", vp.output()))
    if code is None:
        fail(f"gdb did not finish within {GDB_TIMEOUT_S} s", *outputs)

    def expect(pattern, what):
        match = re.search(pattern, out)
        if not match:
            fail(f"gdb output lacks {what} (pattern {pattern!r})", *outputs)
        return match

    expect(r"Breakpoint 1 at 0x[0-9a-f]+: file .*main\.c, line \d+\.", "the breakpoint")
    expect(r"Breakpoint 1, (0x[0-9a-f]+ in )?gdb_demo_step \(x=-?\d+\) at .*main\.c:\d+", "the stop at gdb_demo_step")
    counter = int(expect(r"\$1 = (-?\d+)", "the counter's value").group(1))
    if not 0 <= counter <= 5:
        fail(f"gdb_demo_counter at the first call is {counter}, outside 0..5", *outputs)
    expect(r"\npc\s+0x[0-9a-f]+\s+0x[0-9a-f]+ <gdb_demo_step(\+\d+)?>", "'info registers pc' inside gdb_demo_step")
    pcs = [int(m, 16) for m in re.findall(r"\$\d+ = (0x[0-9a-f]+)", out)]
    if len(pcs) != 3:
        fail(f"expected three pc values (before stepi, after stepi, after next), got {pcs}", *outputs)
    if pcs[1] == pcs[0] or pcs[2] == pcs[1]:
        fail(f"stepi or next did not move the pc: {[hex(p) for p in pcs]}", *outputs)
    expect(r"Hardware watchpoint 2: gdb_demo_counter", "the hardware watchpoint")
    change = expect(r"Old value = (-?\d+)\s+New value = (-?\d+)", "the watchpoint hit")
    if int(change.group(2)) != int(change.group(1)) + 1:
        fail(f"watchpoint saw {change.group(1)} -> {change.group(2)}, expected an increment by one", *outputs)
    expect(r"\[Inferior 1 \([^)]*\) exited normally\]", "the normal exit")
    for bad in ("Remote connection closed", "Ignoring packet error", "Remote failure reply",
                "Truncated register", "warning: Architecture rejected target-supplied description"):
        if bad in out:
            fail(f"gdb reported {bad!r}", *outputs)
    if vp_code != 0:
        fail(f"robot-vp exited with {vp_code}, expected 0", *outputs)
    print(f"PASS: gdb session on port {vp.port}; counter at first stop {counter}; "
          f"watch {change.group(1)} -> {change.group(2)}")


class RawClient:
    """Just enough RSP (ack mode) to plant a breakpoint, resume and vanish."""

    def __init__(self, port):
        self.sock = socket.create_connection(("127.0.0.1", port), timeout=GDB_TIMEOUT_S)
        self.buffer = b""

    def _byte(self):
        if not self.buffer:
            self.buffer = self.sock.recv(4096)
            if not self.buffer:
                raise ConnectionError("stub closed the connection")
        byte, self.buffer = self.buffer[:1], self.buffer[1:]
        return byte

    def send(self, body):
        data = body.encode("latin-1")
        self.sock.sendall(b"$" + data + b"#%02x" % (sum(data) % 256))
        ack = self._byte()
        if ack != b"+":
            raise ConnectionError(f"expected '+' after {body!r}, got {ack!r}")

    def receive(self):
        while self._byte() != b"$":
            pass
        body = b""
        while (byte := self._byte()) != b"#":
            body += byte
        sent = int(self._byte() + self._byte(), 16)
        if sent != sum(body) % 256:
            raise ConnectionError(f"bad checksum on {body!r}")
        self.sock.sendall(b"+")
        return body.decode("latin-1")

    def ask(self, body):
        self.send(body)
        return self.receive()

    @staticmethod
    def expand(reply):
        """Undoes run-length encoding: X*N means X then N-29 more copies."""
        out = ""
        i = 0
        while i < len(reply):
            if reply[i] == "*" and out and i + 1 < len(reply):
                out += out[-1] * (ord(reply[i + 1]) - 29)
                i += 2
            else:
                out += reply[i]
                i += 1
        return out


def symbol_address(args, name):
    code, out = run_gdb(args, [f"print/x &{name}"])
    match = re.search(r"= (?:\([^)]*\) )?0x([0-9a-f]+)", out)
    if code != 0 or not match:
        fail(f"cannot find {name} in {args.elf}", ("gdb", out))
    return int(match.group(1), 16)


def disconnect(args):
    address = symbol_address(args, "gdb_demo_step")
    vp = start_robot_vp(args)
    try:
        client = RawClient(vp.port)
        client.ask("qSupported:swbreak+;hwbreak+")
        stop = client.ask("?")
        if not stop.startswith(("S05", "T05")):
            fail(f"first stop reply is {stop!r}", ("robot-vp", vp.output()))
        if client.ask(f"Z0,{address:x},4") != "OK":
            fail("the stub refused a software breakpoint", ("robot-vp", vp.output()))
        stop = client.ask("c")
        if not stop.startswith("T05"):
            fail(f"stop reply at the breakpoint is {stop!r}", ("robot-vp", vp.output()))
        pc = client.expand(client.ask("p20"))
        if int.from_bytes(bytes.fromhex(pc), "little") != address:
            fail(f"pc at the breakpoint is {pc!r}, expected 0x{address:x}", ("robot-vp", vp.output()))
        client.send("c")
        client.sock.close()  # gone mid-run: robot-vp must finish on its own
    except (ConnectionError, OSError) as error:
        vp.stop()
        fail(f"RSP exchange failed: {error}", ("robot-vp", vp.output()))
    code = vp.wait_exit()
    if code != 0:
        fail(f"robot-vp exited with {code} after the client vanished, expected 0", ("robot-vp", vp.output()))
    print(f"PASS: client vanished mid-run on port {vp.port}; robot-vp ran to exit code 0")
    print(vp.output())


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--mode", choices=("session", "disconnect"), required=True)
    for name in ("robot-vp", "gdb", "scenario", "elf", "source", "workdir"):
        parser.add_argument("--" + name, required=True)
    args = parser.parse_args()
    for label, path in (("robot-vp", args.robot_vp), ("scenario", args.scenario), ("firmware ELF", args.elf),
                        ("firmware source", args.source)):
        if not os.path.exists(path):
            fail(f"{label} {path} does not exist")
    os.makedirs(args.workdir, exist_ok=True)
    session(args) if args.mode == "session" else disconnect(args)


if __name__ == "__main__":
    main()
