#!/usr/bin/env python3
"""Drives robot-vp's GDB stub with a real client, under CTest.

--mode session:    gdb-multiarch -batch runs a typical bring-up session on the gdb_demo firmware
                   (breakpoint, print, registers, stepi, next, watchpoint, run to exit) and the
                   script checks gdb's output and that robot-vp exits with code 0.
--mode disconnect: a bare RSP client stops at a breakpoint, resumes the CPU and drops the
                   connection at once; the run must finish on its own with exit code 0.
--mode devices:    gdb's x on device registers (UART STAT and RX FIFO, CLINT mtime) and every
                   monitor command (time, regs, stats, mark, help), checked against each other, the
                   CLINT rate and the --trace file; reading RX through gdb must not pop it.

Every wait is bounded, so a broken stub fails the test instead of hanging CI.
"""
import argparse
import json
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

    def __init__(self, args, port, extra):
        self.lines = []
        self.ready = threading.Event()
        self.port = port
        self.process = subprocess.Popen(
            [args.robot_vp, "run", args.scenario, "--gdb", str(port)] + extra, cwd=args.workdir,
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


def start_robot_vp(args, extra=()):
    # Another process may grab the probed port first; a fresh one fixes that.
    for _ in range(3):
        vp = RobotVp(args, free_port(), list(extra))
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

# The UART's and the CLINT's registers (models/uart/uart_regs.def, models/clint/clint_regs.def at
# the bases of vp/address_map.def) and the CLINT's default rate.
UART_RX_FIFO, UART_STAT = 0x40600000, 0x40600008
CLINT_MTIME = 0x0200BFF8
CLINT_HZ = 10_000_000
RX_VALID, TX_EMPTY = 0x1, 0x4


def time_ps(text):
    """robot-vp's time format (config::format_time_ps): a number and ps/ns/us/ms/s."""
    match = re.fullmatch(r"([0-9.]+)(ps|ns|us|ms|s)", text)
    scale = {"ps": 1, "ns": 10**3, "us": 10**6, "ms": 10**9, "s": 10**12}[match.group(2)]
    return round(float(match.group(1)) * scale)


def devices(args):
    trace = os.path.join(args.workdir, "trace.json")
    # Two bytes arrive at the UART from t=0 (87 us each at 115200 baud); gdb_demo never reads them,
    # so at its exit (after ~2.7 ms of console output) both wait in the RX FIFO.
    vp = start_robot_vp(args, ["--set", "uart.rx_input=ab", "--trace", trace, "--out", os.path.join(args.workdir, "out")])
    commands = [
        "set architecture riscv:rv32",
        "set confirm off",
        f"target remote 127.0.0.1:{vp.port}",
        "break gdb_demo_step",
        "continue",
        "echo ---first\\n",
        f"x/2wx {CLINT_MTIME:#x}",
        "monitor time",
        "disable 1",
        "break rvp_simctl_exit",
        "continue",
        "echo ---exit\\n",
        f"x/wx {UART_RX_FIFO:#x}",
        f"x/wx {UART_RX_FIFO:#x}",
        f"x/wx {UART_STAT:#x}",
        f"x/2wx {CLINT_MTIME:#x}",
        "monitor time",
        "monitor regs uart",
        "monitor regs clint",
        "monitor regs nosuchdevice",
        "monitor stats",
        "monitor mark gdb was here",
        "monitor help",
        "delete",
        "continue",
    ]
    code, out = run_gdb(args, commands)
    vp_code = vp.wait_exit() if code is not None else (vp.stop() or "killed")
    outputs = (("gdb", out), ("robot-vp", vp.output()))
    if code is None:
        fail(f"gdb did not finish within {GDB_TIMEOUT_S} s", *outputs)
    if "---exit" not in out:
        fail("gdb did not reach rvp_simctl_exit", *outputs)
    first, last = out.split("---first", 1)[1].split("---exit", 1)

    def words(text, address):
        match = re.search(rf"{address:#x}[^:]*:\s+((?:0x[0-9a-f]{{8}}\s*)+)", text)
        if not match:
            fail(f"no x output at {address:#x}", *outputs)
        return [int(w, 16) for w in match.group(1).split()]

    def monitor_time(text):
        match = re.search(r"simulated time (\S+) \(the CPU's; SystemC kernel at (\S+)\)\s+"
                          r"cycles (\d+), instructions (\d+)", text)
        if not match:
            fail("no 'monitor time' output", *outputs)
        return time_ps(match.group(1)), time_ps(match.group(2)), int(match.group(4))

    # mtime through x is the CLINT's count at the CPU's own time, the time monitor time shows (the
    # same instant, so exact); the kernel lags the CPU by up to a quantum, which made x read 0.
    for part in (first, last):
        low, high = words(part, CLINT_MTIME)
        cpu_ps, kernel_ps, _ = monitor_time(part)
        expected = cpu_ps * CLINT_HZ // 10**12
        if (high << 32 | low) != expected:
            fail(f"x on mtime shows {high << 32 | low}, expected {expected} at {cpu_ps} ps", *outputs)
        if kernel_ps > cpu_ps:
            fail(f"SystemC time {kernel_ps} ps is ahead of the CPU's {cpu_ps} ps", *outputs)
    first_mtime = words(first, CLINT_MTIME)[0]
    if first_mtime == 0:
        fail("mtime reads 0 at the first breakpoint", *outputs)
    # Reading RX twice shows the same head byte: the debugger does not pop the FIFO.
    rx = re.findall(rf"{UART_RX_FIFO:#x}[^:]*:\s+(0x[0-9a-f]{{8}})", last)
    if [int(v, 16) for v in rx] != [ord("a"), ord("a")]:
        fail(f"x on RX_FIFO read {rx}, expected 'a' (0x61) twice", *outputs)
    stat = words(last, UART_STAT)[0]
    if stat & (RX_VALID | TX_EMPTY) != RX_VALID | TX_EMPTY:
        fail(f"UART STAT is {stat:#x}, expected RX_VALID and TX_EMPTY set", *outputs)
    # monitor regs: the same values by register name, write-only registers without one.
    regs = dict(re.findall(r"^\s+(\w+)\s+\+0x[0-9a-f]{4}\s+(0x[0-9a-f]{8}|-{10})\s", last, re.M))
    if regs.get("RX_FIFO") != "0x00000061" or regs.get("STAT") != f"{stat:#010x}" or regs.get("TX_FIFO") != "-" * 10:
        fail(f"monitor regs uart shows {regs}", *outputs)
    if int(regs.get("MTIME_LO", "0x0"), 16) != words(last, CLINT_MTIME)[0]:
        fail(f"monitor regs clint shows MTIME_LO {regs.get('MTIME_LO')}, x showed {words(last, CLINT_MTIME)[0]}", *outputs)
    if "no register device 'nosuchdevice' (devices: " not in last or "uart, xbee_uart)" not in last:
        fail("monitor regs of an unknown device does not list the devices", *outputs)
    # monitor stats: the CPU's counters agree with monitor time's.
    cpu_ps, _, instructions = monitor_time(last)
    if f"cpu.instructions = {instructions}\n" not in last or "ddr2.reads = " not in last:
        fail(f"monitor stats lacks cpu.instructions = {instructions} or ddr2.reads", *outputs)
    for command in ("time", "regs DEVICE", "stats", "mark TEXT", "help"):
        if not re.search(rf"^  {re.escape(command)}\s+\S", last, re.M):
            fail(f"monitor help does not list {command!r}", *outputs)
    if "[Inferior 1 (Remote target) exited normally]" not in out and "exited normally" not in out:
        fail("the firmware did not exit normally", *outputs)
    if vp_code != 0:
        fail(f"robot-vp exited with {vp_code}, expected 0", *outputs)
    # The marker is in the trace at the CPU's time (timestamps in microseconds).
    with open(trace) as f:
        events = json.load(f)
    events = events["traceEvents"] if isinstance(events, dict) else events
    marks = [e for e in events if e.get("ph") == "i" and e.get("name") == "gdb was here"]
    if len(marks) != 1 or round(float(marks[0]["ts"]) * 10**6) != cpu_ps:
        fail(f"trace marker {marks} is not one instant at {cpu_ps} ps", *outputs)
    print(f"PASS: devices on port {vp.port}; mtime {first_mtime} at the first stop, RX head 'a' kept, "
          f"STAT {stat:#x}, marker at {cpu_ps} ps")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--mode", choices=("session", "disconnect", "devices"), required=True)
    for name in ("robot-vp", "gdb", "scenario", "elf", "source", "workdir"):
        parser.add_argument("--" + name, required=True)
    args = parser.parse_args()
    for label, path in (("robot-vp", args.robot_vp), ("scenario", args.scenario), ("firmware ELF", args.elf),
                        ("firmware source", args.source)):
        if not os.path.exists(path):
            fail(f"{label} {path} does not exist")
    os.makedirs(args.workdir, exist_ok=True)
    {"session": session, "disconnect": disconnect, "devices": devices}[args.mode](args)


if __name__ == "__main__":
    main()
