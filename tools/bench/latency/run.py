#!/usr/bin/env python3
"""The latency/throughput harness, run *inside* tools/vcan-run (README.md here explains it all).

    capture (kernel time stamps) <- vcan0 <- DUT <- pty <- feeder (time stamps its writes)

The feeder's lines carry heading = (seq mod 36000) x 0.01 deg, so each CompassHeading frame
names the line it carries. A frame is matched to the last line of its heading written before
the frame's kernel time stamp; latency = t_frame - t_write (the clock read just before write()).

Rate scenarios (10 Hz, 100 Hz): one run per repeat and DUT, one DUT at a time, CompassHeading
on 0x500. Figures: lines written, the fraction that reached the bus, p50/p99/max latency.

Flood: all DUTs run at once, each on its own pty and CAN ID (0x500 + n), and are flooded in
turn, in short bursts, round after round (the order rotating), so that the null forwarder and
the gateway meet the same host load (UML's one CPU is a host process, and the host is shared).
Per burst: lines consumed per second (the feeder blocks on a full pty, so in steady state it
writes exactly as fast as the DUT reads), the DUT's CPU per line (utime+stime from /proc/PID/stat
over burst and drain / lines). Ratios pair each burst with the null forwarder's of the same
round. VmHWM (/proc/PID/status) at the end.

Only the Python standard library: inside UML this runs with whatever python3 the host has.
"""

import argparse
import bisect
import json
import os
import select
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from array import array

HEADING_STEPS = 36000  # the feeder's heading wraps after 360.00 deg, 0.01 deg per line
NOT_AVAILABLE = 0xFFFF
BASE_ID = 0x500  # CompassHeading of node 0 (docs/can-protocol.md)
CLK_TCK = os.sysconf("SC_CLK_TCK")
# A tmpfs inside UML (vcan-run mounts one there): the runs' files never touch hostfs or disk.
TMP = "/dev/shm" if os.path.isdir("/dev/shm") else None
RATES = {"10hz": 10.0, "100hz": 100.0}
SCENARIOS = ["10hz", "100hz", "flood"]


def log(msg):
    print(msg, flush=True)


# --- the devices under test -----------------------------------------------------------------

class Dut:
    """A device under test: `argv(link, workdir, node)` starts it on the pty `link`, sending
    CompassHeading on BASE_ID + node."""

    def __init__(self, name, label, argv, scenarios):
        self.name, self.label, self.argv, self.scenarios = name, label, argv, scenarios


def make_duts(args):
    """The DUTs this gateway binary supports (it may or may not have --tx-mode)."""
    try:
        out = subprocess.run([args.gateway, "--help"], capture_output=True, text=True,
                             timeout=60)
    except (OSError, subprocess.TimeoutExpired) as e:
        sys.exit(f"run.py: cannot run {args.gateway} --help: {e}")
    has_tx_mode = "--tx-mode" in out.stdout + out.stderr

    def null(link, workdir, node):
        return [os.path.join(args.bin, "latency_null_forwarder"), "--serial", link,
                "--can", args.iface, "--id", hex(BASE_ID + node)]

    def gw(extra):
        def argv(link, workdir, node):
            return ([args.gateway, "--serial", link, "--protocol", "hmr3000", "--can", args.iface,
                     "--calibration-file", os.path.join(workdir, f"calibration-{node}.json")]
                    + (["--node-id", str(node)] if node else [])
                    + extra + args.gateway_arg)
        return argv

    every = set(SCENARIOS)
    duts = [Dut("null", "null forwarder", null, every),
            Dut("gateway", "gateway (defaults)", gw([]), every)]
    if has_tx_mode:
        # On sample, a message still goes out at most at its rate: at 100 Hz input the rate is
        # raised to 100 Hz too, or the mode would decimate to 10 Hz by design.
        duts.append(Dut("gateway-on-sample", "gateway --tx-mode on-sample",
                        gw(["--tx-mode", "on-sample"]), {"10hz", "flood"}))
        duts.append(Dut("gateway-on-sample-hr100",
                        "gateway --tx-mode on-sample --heading-rate 100",
                        gw(["--tx-mode", "on-sample", "--heading-rate", "100"]), {"100hz"}))
        duts.append(Dut("gateway-hr100", "gateway --tx-mode schedule --heading-rate 100",
                        gw(["--tx-mode", "schedule", "--heading-rate", "100"]), {"100hz"}))
    else:
        duts.append(Dut("gateway-hr100", "gateway --heading-rate 100",
                        gw(["--heading-rate", "100"]), {"100hz"}))
    if args.duts:
        wanted = set(args.duts.split(","))
        duts = [d for d in duts if d.name in wanted or d.name == "null"]
    return duts, has_tx_mode


def feeder_rate(nominal_hz, seconds):
    """The feeder's real rate for a nominal one: one line per run slower.

    A compass and the gateway run on two free-running clocks, so a gateway that sends on its own
    schedule meets the lines at every phase in turn. Inside one short run an exact rate would
    freeze one phase (at 10 Hz in and 10 Hz out the latency is then the same for every line, any
    value from 0 to 100 ms, chosen by when the run started). Stretching the period by 1/n, for n
    nominal lines per run, slides the phase through exactly one period in each run: every run
    samples all phases once. Slower, not faster, than the gateway's schedule at the same nominal
    rate: a period of the gateway then never holds two lines, except through jitter."""
    n = nominal_hz * seconds
    return nominal_hz * n / (n + 1)


# --- processes and /proc ----------------------------------------------------------------------

def cpu_ticks(pid):
    """utime + stime of a process, in clock ticks (fields 14 and 15 of /proc/PID/stat)."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return int(fields[11]) + int(fields[12])


def vm_hwm_kib(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1])
    return None


def child_of(pid, timeout=30.0):
    """The first child process of `pid` (the DUT that strace started)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        for entry in os.listdir("/proc"):
            if not entry.isdigit():
                continue
            try:
                with open(f"/proc/{entry}/stat") as f:
                    if int(f.read().rsplit(")", 1)[1].split()[1]) == pid:
                        return int(entry)
            except (OSError, ValueError, IndexError):
                continue
        time.sleep(0.05)
    raise RuntimeError(f"process {pid} started no child")


def readline_timeout(proc, timeout, what):
    ready, _, _ = select.select([proc.stdout], [], [], timeout)
    if not ready:
        raise RuntimeError(f"no '{what}' within {timeout} s")
    line = proc.stdout.readline()
    if not line:
        raise RuntimeError(f"'{what}' expected, got end of output (exit {proc.poll()})")
    return line.strip()


def stop(proc, sig=signal.SIGTERM, timeout=10):
    if proc.poll() is None:
        proc.send_signal(sig)
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    return proc.returncode


def parse_done(line):
    """The feeder's "done first_seq=.. lines=.. t_first_ns=.. t_last_ns=.." as a dict."""
    if not line.startswith("done"):
        raise RuntimeError(f"feeder said '{line}'")
    kv = dict(item.split("=", 1) for item in line.split()[1:])
    if kv.get("lost_reader"):
        raise RuntimeError("the DUT closed the pty during the burst")
    return {k: int(v) for k, v in kv.items()}


class Bench:
    """Capture, feeders and DUTs of one run; everything is torn down by close()."""

    def __init__(self, args, workdir, mask=0x7FF):
        self.args, self.workdir = args, workdir
        self.procs = []
        self.logs = []
        self.frames_csv = os.path.join(workdir, "frames.csv")
        self.capture = self.spawn([os.path.join(args.bin, "latency_capture"), "--iface",
                                   args.iface, "--id", hex(BASE_ID), "--mask", hex(mask),
                                   "--out", self.frames_csv], stdout=subprocess.PIPE, text=True)
        readline_timeout(self.capture, 30, "ready")

    def spawn(self, argv, **kw):
        p = subprocess.Popen(argv, **kw)
        self.procs.append(p)
        return p

    def feeder(self, tag, feeder_args, seconds):
        link = os.path.join(self.workdir, f"pty-{tag}")
        writes_csv = os.path.join(self.workdir, f"writes-{tag}.csv")
        f = self.spawn([os.path.join(self.args.bin, "latency_feeder"), "--out", writes_csv,
                        "--seconds", repr(seconds), "--link", link] + feeder_args,
                       stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
        readline_timeout(f, 30, "pty")
        return f, link, writes_csv

    def dut(self, tag, argv):
        log_file = open(os.path.join(self.workdir, f"dut-{tag}.log"), "w")
        self.logs.append(log_file)
        return self.spawn(argv, stdout=log_file, stderr=subprocess.STDOUT)

    def go(self, feeder, timeout):
        feeder.stdin.write("go\n")
        feeder.stdin.flush()
        return parse_done(readline_timeout(feeder, timeout, "done"))

    def finish(self, duts, feeders):
        """Stops the DUTs, then the feeders (their CSVs are written when stdin closes), then the
        capture; returns the capture's drop count."""
        for d in duts:
            stop(d)
        for f in feeders:
            f.stdin.close()
            if f.wait(60) not in (0, 1):
                raise RuntimeError(f"feeder exit {f.returncode}")
        if stop(self.capture, signal.SIGTERM, 60) != 0:
            raise RuntimeError(f"capture exit {self.capture.returncode}")
        summary = self.capture.stdout.read()
        return int(summary.split("dropped=")[1]) if "dropped=" in summary else -1

    def close(self):
        for p in reversed(self.procs):
            if p.poll() is None:
                p.kill()
                p.wait()
        for f in self.logs:
            f.close()


def check_alive(proc, name, when):
    if proc.poll() is not None:
        raise RuntimeError(f"{name} exited with {proc.returncode} {when}")


# --- a rate run: one DUT ----------------------------------------------------------------------

def rate_run(args, workdir, dut, scenario, keep_dir=None, syscalls=False):
    """One DUT fed at 10 or 100 Hz (or, for the syscall count, flooded) for --seconds."""
    bench = Bench(args, workdir)
    try:
        if scenario == "flood":
            feeder_args = ["--flood"]
        else:
            feeder_args = ["--rate", repr(feeder_rate(RATES[scenario], args.seconds))]
        feeder, link, writes_csv = bench.feeder("0", feeder_args, args.seconds)
        cmd = dut.argv(link, workdir, 0)
        trace = os.path.join(workdir, "strace.txt")
        if syscalls:
            # The whole run under `strace -c`: calls per line = calls / lines written. strace
            # slows the DUT a lot, so such a run is reported on its own, never in the figures.
            cmd = ["strace", "-c", "-f", "-o", trace] + cmd
        proc = bench.dut("0", cmd)
        readline_timeout(feeder, 60, "attached")
        # Under strace the DUT is strace's child; strace blocks fatal signals while it runs a
        # program (-o FILE PROG implies -I3), so the DUT itself is stopped.
        dut_pid = child_of(proc.pid) if syscalls else proc.pid
        # The DUT has opened the pty; let it finish starting (the gateway flushes its input on
        # open, opens CAN, sends its first frames) before the first line.
        time.sleep(args.settle)
        check_alive(proc, dut.name, "before the run")
        cpu0 = cpu_ticks(dut_pid)
        bench.go(feeder, args.seconds + 60)
        time.sleep(args.drain)  # what the pty still buffers is consumed and sent
        check_alive(proc, dut.name, "during the run")
        cpu_s = (cpu_ticks(dut_pid) - cpu0) / CLK_TCK
        hwm = vm_hwm_kib(dut_pid)
        if syscalls:
            os.kill(dut_pid, signal.SIGTERM)
        dropped = bench.finish([proc], [feeder])
    finally:
        bench.close()
    writes = Writes(writes_csv)
    # The last lines of a run are followed by none: a gateway sending on a schedule publishes
    # them at its next tick, up to a whole period later, where in a continuing stream a newer
    # line would have replaced them. Not the steady state: only lines written up to --tail
    # before the last one count (all are fed, and matched, all the same).
    t_end = writes.before[-1] - int(args.tail * 1e9) if writes.lines else 0
    counted = sum(c for c, t in zip(writes.count, writes.before) if t <= t_end)
    empty = (array("q"), array("l"))
    r = analyse(writes, load_frames(bench.frames_csv).get(BASE_ID, empty),
                None if scenario == "flood" else counted)
    del r["first_frames"]
    r.update(dut=dut.name, scenario=scenario, cpu_s=cpu_s, vm_hwm_kib=hwm,
             capture_dropped=dropped)
    if scenario in RATES and writes.lines > 1:
        # How late the feeder's own writes were against its schedule: a line written 50 ms late
        # means UML itself (feeder, DUT and all) stood still for 50 ms, the host's doing. Such
        # a stall lands in the latency of whatever line was in flight, whichever the DUT.
        period = 1e9 / feeder_rate(RATES[scenario], args.seconds)
        late = [(t - writes.before[0]) - k * period for k, t in enumerate(writes.before)]
        base = min(late)
        late = sorted((x - base) / 1e6 for x in late)
        r["feeder_late_p99_ms"], r["feeder_late_max_ms"] = percentile(late, 99), late[-1]
    if syscalls:
        counts = strace_counts(trace)
        n = writes.lines
        r["syscalls_per_line"] = {k: v / n for k, v in counts.items()} if n else {}
    if keep_dir:
        os.makedirs(keep_dir, exist_ok=True)
        shutil.copy(writes_csv, os.path.join(keep_dir, f"{dut.name}-writes.csv"))
        shutil.copy(bench.frames_csv, os.path.join(keep_dir, f"{dut.name}-frames.csv"))
        shutil.copy(os.path.join(workdir, "dut-0.log"), os.path.join(keep_dir, f"{dut.name}.log"))
    return r


def strace_counts(path):
    """{syscall: calls} from the table of `strace -c`."""
    counts = {}
    with open(path) as f:
        for line in f:
            parts = line.split()
            # % time, seconds, usecs/call, calls, [errors], syscall
            if len(parts) in (5, 6) and parts[3].isdigit() and parts[-1] != "total":
                counts[parts[-1]] = int(parts[3])
    return counts


# --- the flood: all DUTs at once, flooded in turn --------------------------------------------

def flood_repeat(args, workdir, duts, repeat, keep_dir=None):
    bench = Bench(args, workdir, mask=0x7F0)
    bursts = []
    try:
        feeders, procs = [], []
        for n, dut in enumerate(duts):
            f, link, writes_csv = bench.feeder(str(n), ["--flood"], args.flood_seconds)
            feeders.append((f, writes_csv))
            procs.append(bench.dut(str(n), dut.argv(link, workdir, n)))
        for f, _ in feeders:
            readline_timeout(f, 60, "attached")
        time.sleep(args.settle)
        for rnd in range(args.flood_rounds):
            for k in range(len(duts)):
                n = (k + rnd) % len(duts)  # rotate: nobody always follows the same DUT
                check_alive(procs[n], duts[n].name, "before a burst")
                cpu0 = cpu_ticks(procs[n].pid)
                done = bench.go(feeders[n][0], args.flood_seconds + 60)
                time.sleep(args.drain)
                check_alive(procs[n], duts[n].name, "after a burst")
                done.update(dut=n, round=rnd,
                            cpu_s=(cpu_ticks(procs[n].pid) - cpu0) / CLK_TCK)
                bursts.append(done)
        hwm = [vm_hwm_kib(p.pid) for p in procs]
        dropped = bench.finish(procs, [f for f, _ in feeders])
    finally:
        bench.close()

    results = []
    warm = int(min(0.25, 0.2 * args.flood_seconds) * 1e9)
    frames = load_frames(bench.frames_csv)
    for n, dut in enumerate(duts):
        writes = Writes(feeders[n][1])
        r = analyse(writes, frames.get(BASE_ID + n, (array("q"), array("l"))))
        per_burst = burst_figures(writes, r.pop("first_frames"),
                                  [b for b in bursts if b["dut"] == n], warm)
        # A flood's latency is mostly the time a line waits in the pty's full buffer; kept as
        # per-repeat figures only (pooling hundreds of thousands of them costs UML's memory).
        r["latencies_ms"] = None
        r.update(dut=dut.name, scenario="flood", repeat=repeat, bursts=per_burst,
                 vm_hwm_kib=hwm[n], capture_dropped=dropped)
        for key in ("lines_per_s", "bus_lines_per_s", "cpu_per_line_us"):
            vals = [b[key] for b in per_burst if b[key] is not None]
            r[key] = statistics.median(vals) if vals else None
        results.append(r)
        if keep_dir:
            os.makedirs(keep_dir, exist_ok=True)
            shutil.copy(feeders[n][1], os.path.join(keep_dir, f"{dut.name}-writes.csv"))
            shutil.copy(os.path.join(workdir, f"dut-{n}.log"),
                        os.path.join(keep_dir, f"{dut.name}.log"))
    if keep_dir:
        shutil.copy(bench.frames_csv, os.path.join(keep_dir, "frames.csv"))
    return results


# --- analysis -----------------------------------------------------------------------------------

class Writes:
    """The feeder's CSV: one entry per write(), lines first[i] .. first[i] + count[i] - 1 written
    between before[i] and after[i] (ns, CLOCK_REALTIME). Arrays, not a tuple per line: a flood
    of the gateway at f1dd0f2 is 100 000 lines a second, and UML has 1 GiB."""

    def __init__(self, path):
        self.first, self.count = array("q"), array("q")
        self.before, self.after = array("q"), array("q")
        with open(path) as f:
            next(f)
            for row in f:
                a, b, c, d = row.split(",")
                self.first.append(int(a))
                self.count.append(int(b))
                self.before.append(int(c))
                self.after.append(int(d))
        self.lines = self.first[-1] + self.count[-1] if self.first else 0

    def index_of(self, seq):
        return bisect.bisect_right(self.first, seq) - 1


def load_frames(path):
    """{CAN ID: (kernel times, heading raws)} of the capture's CSV."""
    by_id = {}
    with open(path) as f:
        next(f)
        for row in f:
            t, can_id, raw, _ = row.split(",")
            times, raws = by_id.setdefault(int(can_id), (array("q"), array("l")))
            times.append(int(t))
            raws.append(int(raw))
    return by_id


def percentile(sorted_values, p):
    """Linear interpolation between closest ranks (numpy's default)."""
    if not sorted_values:
        return None
    k = (len(sorted_values) - 1) * p / 100.0
    lo = int(k)
    hi = min(lo + 1, len(sorted_values) - 1)
    return sorted_values[lo] + (sorted_values[hi] - sorted_values[lo]) * (k - lo)


def analyse(writes, frames, counted=None):
    """Matches frames to lines; latency and on-the-bus figures over the first `counted` lines
    (default: all).

    A frame with heading h carries the last line written before it whose seq = h (mod 36000):
    the last line whose write() had begun by the frame's time stamp is S, and the line is
    S - ((S - h) mod 36000)."""
    times, raws = frames
    counted = writes.lines if counted is None else counted
    seen = bytearray(writes.lines)
    first_seq, first_t = array("q"), array("q")  # the first frame of each line on the bus
    lat_ms = array("d")
    unmatched = not_available = before_return = 0
    for t_k, raw in zip(times, raws):
        if raw == NOT_AVAILABLE:
            not_available += 1  # the gateway's NoData before the first line, after the last
            continue
        w = bisect.bisect_right(writes.before, t_k) - 1
        if w < 0 or raw >= HEADING_STEPS:
            unmatched += 1
            continue
        last = writes.first[w] + writes.count[w] - 1
        seq = last - (last - raw) % HEADING_STEPS
        if seq < 0:
            unmatched += 1
            continue
        if seen[seq]:
            continue
        seen[seq] = 1
        if seq >= counted:
            continue
        if seq < writes.first[w]:
            w = writes.index_of(seq)
        first_seq.append(seq)
        first_t.append(t_k)
        lat_ms.append((t_k - writes.before[w]) / 1e6)
        # On one CPU the DUT often runs between the feeder's write() and its return.
        before_return += t_k < writes.after[w]
    lat = sorted(lat_ms)
    return {
        "lines": counted,
        "lines_written": writes.lines,
        "frames": len(times),
        "frames_not_available": not_available,
        "frames_unmatched": unmatched,
        "lines_on_bus": len(first_seq),
        "on_bus_fraction": len(first_seq) / counted if counted else None,
        "p50_ms": percentile(lat, 50),
        "p99_ms": percentile(lat, 99),
        "max_ms": lat[-1] if lat else None,
        "frames_before_write_returned": before_return,
        "latencies_ms": lat,
        "first_frames": (first_seq, first_t),
    }


def burst_figures(writes, first_frames, bursts, warm_ns):
    """Lines consumed per second and lines on the bus per second of each burst, in its steady
    state: from warm_ns after its first write (the feeder fills the pty's buffer at its own
    speed at first) to its last write."""
    out = []
    starts = [b["first_seq"] for b in bursts]
    on_bus = [0] * len(bursts)
    for seq, t in zip(*first_frames):
        i = bisect.bisect_right(starts, seq) - 1
        if i < 0:
            continue
        b = bursts[i]
        if seq < b["first_seq"] + b["lines"] and b["t_first_ns"] + warm_ns < t <= b["t_last_ns"]:
            on_bus[i] += 1
    for i, b in enumerate(bursts):
        w0, w1 = b["t_first_ns"] + warm_ns, b["t_last_ns"]
        span = (w1 - w0) / 1e9
        consumed = 0
        for k in range(writes.index_of(b["first_seq"]), len(writes.first)):
            if writes.first[k] >= b["first_seq"] + b["lines"]:
                break
            if w0 < writes.after[k] <= w1:
                consumed += writes.count[k]
        out.append({
            "round": b["round"], "lines": b["lines"], "cpu_s": b["cpu_s"],
            "lines_per_s": consumed / span if span > 0 else None,
            "bus_lines_per_s": on_bus[i] / span if span > 0 else None,
            "cpu_per_line_us": b["cpu_s"] / b["lines"] * 1e6 if b["lines"] else None})
    return out


# --- reporting ------------------------------------------------------------------------------------

def fmt(v, spec):
    return "–" if v is None else format(v, spec)


def ratio(v, floor):
    return "–" if v is None or not floor else f"{v / floor:.2f}×"


def paired_ratios(results, name, key):
    """DUT ÷ null forwarder for every flood burst, each against the null forwarder's burst of
    the same round: they ran seconds apart, so the host's load mostly cancels out."""
    out = []
    for r in results:
        if r["dut"] != name or r["scenario"] != "flood":
            continue
        floor = [f for f in results if f["dut"] == "null" and f["scenario"] == "flood"
                 and f["repeat"] == r["repeat"]]
        if not floor:
            continue
        null_by_round = {b["round"]: b for b in floor[0]["bursts"]}
        for b in r["bursts"]:
            nb = null_by_round.get(b["round"])
            if nb and b[key] is not None and nb[key]:
                out.append(b[key] / nb[key])
    return out


def fmt_ratios(rs):
    if not rs:
        return "–"
    med, lo, hi = statistics.median(rs), min(rs), max(rs)
    return f"{med:.2f}× ({lo:.2f}–{hi:.2f})" if hi - lo >= 0.005 else f"{med:.2f}×"


def summarise(results, duts, scenarios, label):
    out = [f"Latency and throughput ({label})", ""]
    ok = [r for r in results if "error" not in r]
    rows = {}
    for s in scenarios:
        for dut in duts:
            rs = [r for r in ok if r["dut"] == dut.name and r["scenario"] == s]
            if s not in dut.scenarios or not rs:
                continue
            def med(key):
                vals = [r[key] for r in rs if r.get(key) is not None]
                return statistics.median(vals) if vals else None

            if s == "flood":  # medians of the repeats' figures (max: the largest)
                p50, p99 = med("p50_ms"), med("p99_ms")
                worst = max((r["max_ms"] for r in rs if r["max_ms"] is not None), default=None)
            else:  # pooled over the repeats
                lat = sorted(x for r in rs for x in r["latencies_ms"])
                p50, p99, worst = percentile(lat, 50), percentile(lat, 99), lat[-1] if lat else None

            rows[(s, dut.name)] = {
                "label": dut.label,
                "lines": sum(r["lines"] for r in rs),
                "on_bus": sum(r["lines_on_bus"] for r in rs) / max(1, sum(r["lines"] for r in rs)),
                "p50": p50, "p99": p99, "max": worst,
                "feeder_late_max_ms": max((r["feeder_late_max_ms"] for r in rs
                                           if r.get("feeder_late_max_ms") is not None),
                                          default=None),
                "lines_per_s": med("lines_per_s"), "bus_lines_per_s": med("bus_lines_per_s"),
                "cpu_per_line_us": med("cpu_per_line_us"),
                "vm_hwm_kib": max((r["vm_hwm_kib"] for r in rs if r["vm_hwm_kib"]), default=None),
                "lines_per_s_ratios": paired_ratios(ok, dut.name, "lines_per_s"),
                "cpu_per_line_ratios": paired_ratios(ok, dut.name, "cpu_per_line_us"),
                # Best of all bursts: the host's load only ever adds time (a stalled UML is
                # charged to whoever was running), so the least disturbed burst is the one
                # nearest the program's own cost.
                "best_lines_per_s": max((b["lines_per_s"] for r in rs for b in r.get("bursts", [])
                                         if b["lines_per_s"]), default=None),
                "best_cpu_per_line_us": min((b["cpu_per_line_us"] for r in rs
                                             for b in r.get("bursts", [])
                                             if b["cpu_per_line_us"]), default=None),
            }
    out.append("| input | DUT | lines | on the bus | p50 ms | p99 ms | max ms | p50 ÷ null "
               "| p99 ÷ null | feeder late, max ms |")
    out.append("|---|---|---|---|---|---|---|---|---|---|")
    for (s, name), v in rows.items():
        floor = rows.get((s, "null"))
        out.append(f"| {s} | {v['label']} | {v['lines']} | {100 * v['on_bus']:.1f} % "
                   f"| {fmt(v['p50'], '.2f')} | {fmt(v['p99'], '.2f')} | {fmt(v['max'], '.2f')} "
                   # A flood's latency is the wait in a full buffer: no ratio to speak of.
                   f"| {ratio(v['p50'], s != 'flood' and floor and floor['p50'])} "
                   f"| {ratio(v['p99'], s != 'flood' and floor and floor['p99'])} "
                   f"| {fmt(v['feeder_late_max_ms'], '.1f')} |")
    flood = [(name, v) for (s, name), v in rows.items() if s == "flood"]
    if flood:
        floor = rows.get(("flood", "null"))
        out += ["", "| flood, DUT | lines consumed/s: median | best | ÷ null: paired (range) "
                "| best ÷ best | CPU µs/line: median | best | ÷ null: paired (range) "
                "| best ÷ best | lines on the bus/s | VmHWM MiB | ÷ null |",
                "|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for name, v in flood:
            hwm = v["vm_hwm_kib"]
            out.append(
                f"| {v['label']} | {fmt(v['lines_per_s'], ',.0f')} "
                f"| {fmt(v['best_lines_per_s'], ',.0f')} "
                f"| {fmt_ratios(v['lines_per_s_ratios'])} "
                f"| {ratio(v['best_lines_per_s'], floor and floor['best_lines_per_s'])} "
                f"| {fmt(v['cpu_per_line_us'], '.1f')} | {fmt(v['best_cpu_per_line_us'], '.1f')} "
                f"| {fmt_ratios(v['cpu_per_line_ratios'])} "
                f"| {ratio(v['best_cpu_per_line_us'], floor and floor['best_cpu_per_line_us'])} "
                f"| {fmt(v['bus_lines_per_s'], ',.0f')} "
                f"| {fmt(hwm and hwm / 1024, '.1f')} "
                f"| {ratio(hwm, floor and floor['vm_hwm_kib'])} |")
    out += ["",
            "Latencies: pooled over the repeats (flood: medians of the repeats; mostly the wait in "
            "the pty's full buffer), the last --tail s of each run left out. Feeder late: how far "
            "behind its schedule the feeder wrote, worst of the repeats; UML stood still that long "
            "(the host's load), so a max or p99 near it is a stall, not the DUT. Flood: median and "
            "best over all bursts; paired: median (range) over the bursts of DUT ÷ the null "
            "forwarder's burst of the same round; best ÷ best: the least disturbed bursts of "
            "each.",
            "Issue 12's targets, as ratios to the null forwarder of the same run: p50 ≤ 2×, "
            "p99 ≤ 3×, flood throughput ≥ 0.8×, CPU per line ≤ 1.5×; 100 % of the lines on "
            "the bus at 100 Hz in on-sample mode; VmHWM ≤ 8 MiB."]
    return "\n".join(out)


def run_line(rep, r):
    extra = ""
    if r["scenario"] == "flood":
        extra = (f" consumed {fmt(r.get('lines_per_s'), ',.0f')}/s"
                 f" cpu {fmt(r.get('cpu_per_line_us'), '.1f')} µs/line")
    return (f"  repeat {rep} {r['scenario']:>5} {r['dut']:<18} lines {r['lines']:>6} "
            f"on bus {100 * r['on_bus_fraction']:5.1f} % p50 {fmt(r['p50_ms'], '7.2f')} "
            f"p99 {fmt(r['p99_ms'], '7.2f')} max {fmt(r['max_ms'], '7.2f')} ms"
            + (f" (feeder late max {r['feeder_late_max_ms']:.1f} ms)"
               if r.get("feeder_late_max_ms") is not None else "")
            + f"{extra} VmHWM {r['vm_hwm_kib']} KiB"
            + (f" CAPTURE DROPPED {r['capture_dropped']}" if r["capture_dropped"] else "")
            + (f" ({r['frames_unmatched']} frames unmatched)" if r["frames_unmatched"] else ""))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", required=True, help="directory with latency_* (a build's bin/)")
    ap.add_argument("--gateway", help="compass-gateway binary (default: BIN/compass-gateway)")
    ap.add_argument("--iface", default="vcan0")
    ap.add_argument("--seconds", type=float, default=6.0, help="feeding time of a rate run")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--scenarios", default=",".join(SCENARIOS))
    ap.add_argument("--duts", help="comma-separated subset of gateway,gateway-on-sample,"
                    "gateway-on-sample-hr100,gateway-hr100 (the null forwarder always runs)")
    ap.add_argument("--gateway-arg", action="append", default=[],
                    help="extra argument for every gateway run (repeat the option)")
    ap.add_argument("--flood-seconds", type=float, default=1.0, help="length of a flood burst")
    ap.add_argument("--flood-rounds", type=int, default=6, help="flood bursts per DUT and repeat")
    ap.add_argument("--settle", type=float, default=0.5, help="s between attach and first line")
    ap.add_argument("--tail", type=float, default=0.25, help="s of lines at the end of a 10/100 "
                    "Hz run left out of its figures (no later line replaces them)")
    ap.add_argument("--drain", type=float, default=0.5, help="s after the last line of a run "
                    "or burst before the DUT's CPU time is read")
    ap.add_argument("--syscalls", action="store_true",
                    help="one more flood run per DUT under `strace -c`: system calls per line")
    ap.add_argument("--out", help="write results.json and summary.md here")
    ap.add_argument("--keep", action="store_true", help="keep every run's CSVs and logs in --out")
    ap.add_argument("--label", default="", help="a note for the summary (commit, build)")
    args = ap.parse_args()
    args.gateway = args.gateway or os.path.join(args.bin, "compass-gateway")
    scenarios = [s for s in args.scenarios.split(",") if s]
    for s in scenarios:
        if s not in SCENARIOS:
            sys.exit(f"run.py: unknown scenario '{s}' ({', '.join(SCENARIOS)})")
    duts, has_tx_mode = make_duts(args)
    if args.out:
        os.makedirs(args.out, exist_ok=True)
    label = args.label or args.gateway
    log(f"run.py: kernel {os.uname().release}, {os.cpu_count()} CPU, CLK_TCK {CLK_TCK}; "
        f"{args.gateway} ({'has' if has_tx_mode else 'no'} --tx-mode); {args.repeats} repeats; "
        + ", ".join(f"{s} {args.seconds:g} s at {feeder_rate(RATES[s], args.seconds):.3f} Hz"
                    for s in scenarios if s in RATES)
        + (f", flood {args.flood_rounds} x {args.flood_seconds:g} s per DUT"
           if "flood" in scenarios else ""))

    results = []

    def attempt(what, fn):
        workdir = tempfile.mkdtemp(prefix="cgw-lat-", dir=TMP)
        try:
            return fn(workdir)
        except (RuntimeError, OSError, subprocess.SubprocessError) as e:
            log(f"  {what}: FAILED: {e}")
            results.append({"scenario": what, "dut": "", "error": str(e)})
            return None
        finally:
            shutil.rmtree(workdir, ignore_errors=True)

    for s in scenarios:
        for rep in range(1, args.repeats + 1):
            keep_dir = os.path.join(args.out, f"{s}-r{rep}") if args.keep and args.out else None
            if s == "flood":
                rs = attempt(f"repeat {rep} flood", lambda w: flood_repeat(
                    args, w, [d for d in duts if s in d.scenarios], rep, keep_dir)) or []
            else:
                rs = []
                for dut in duts:
                    if s in dut.scenarios:
                        r = attempt(f"repeat {rep} {s} {dut.name}",
                                    lambda w: rate_run(args, w, dut, s, keep_dir))
                        if r:
                            r["repeat"] = rep
                            rs.append(r)
            for r in rs:
                log(run_line(rep, r))
            results += rs

    traced = []
    if args.syscalls:
        for dut in duts:
            if "flood" in dut.scenarios:
                r = attempt(f"syscalls {dut.name}", lambda w: rate_run(args, w, dut, "flood",
                                                                        syscalls=True))
                if r:
                    per = sorted(r["syscalls_per_line"].items(), key=lambda kv: -kv[1])
                    log(f"  system calls per line, flood, {dut.name} (a run of its own under "
                        f"strace, {r['lines']} lines): {sum(v for _, v in per):.2f}: "
                        + ", ".join(f"{k} {v:.3f}" for k, v in per[:6]))
                    traced.append({"dut": dut.name, "lines": r["lines"],
                                   "syscalls_per_line": dict(per)})

    text = summarise(results, duts, scenarios, label)
    log("")
    log(text)
    if args.out:
        with open(os.path.join(args.out, "results.json"), "w") as f:
            json.dump({"label": label, "has_tx_mode": has_tx_mode, "args": vars(args),
                       "syscalls": traced,
                       "runs": [{k: v for k, v in r.items() if k != "latencies_ms"}
                                for r in results]}, f, indent=1)
        with open(os.path.join(args.out, "summary.md"), "w") as f:
            f.write(text + "\n")
    return 1 if any("error" in r for r in results) else 0


if __name__ == "__main__":
    sys.exit(main())
