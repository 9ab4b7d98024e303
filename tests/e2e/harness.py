"""End-to-end harness: the real compass-sim on a pty -> the real compass-gateway -> vcan0 <- a
CAN client (tools/cgw_client.py, decoding with the shipped DBC through canmatrix).

Runs inside tools/vcan-run (vcan0 exists). Binaries come from $CGW_BINARY_DIR/bin.
"""

import csv
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

SOURCE_DIR = os.environ.get("CGW_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY_DIR = os.environ.get("CGW_BINARY_DIR", os.path.join(SOURCE_DIR, "build"))
BIN = os.path.join(BINARY_DIR, "bin")
sys.path.insert(0, os.path.join(SOURCE_DIR, "tools"))

from cgw_client import GatewayClient, angle_diff_deg, mean, mean_angle_deg  # noqa: E402,F401

DBC = os.path.join(SOURCE_DIR, "dbc", "compass_gateway.dbc")


class Sim:
    """compass-sim on a pty with a stable --link path and a truth CSV."""

    def __init__(self, workdir, args, name="sim"):
        self.link = os.path.join(workdir, f"{name}.tty")
        self.truth = os.path.join(workdir, f"{name}-truth.csv")
        self.log = open(os.path.join(workdir, f"{name}.log"), "w")
        cmd = [os.path.join(BIN, "compass-sim"), "--link", self.link, "--truth", self.truth] + args
        self.proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=self.log, text=True)
        first = self.proc.stdout.readline().strip()
        if not first.startswith("/dev/"):
            raise RuntimeError(f"compass-sim did not print its pty path (got {first!r})")
        self.pty = first
        self.started = time.monotonic()

    def truth_rows(self):
        with open(self.truth, newline="") as f:
            return list(csv.DictReader(f))

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.log.close()


class Gateway:
    def __init__(self, workdir, serial_link, args, name="gateway", log_level="debug"):
        self.logpath = os.path.join(workdir, f"{name}.log")
        self.log = open(self.logpath, "w")
        cmd = [os.path.join(BIN, "compass-gateway"), "--serial", serial_link, "--can", "vcan0",
               "--log-level", log_level] + args
        self.proc = subprocess.Popen(cmd, stdout=self.log, stderr=subprocess.STDOUT)

    def stop(self, sig=signal.SIGTERM):
        rc = self.proc.poll()
        if rc is None:
            self.proc.send_signal(sig)
            try:
                rc = self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                rc = self.proc.wait()
        self.log.close()
        return rc

    def log_text(self):
        if not self.log.closed:
            self.log.flush()
        with open(self.logpath) as f:
            return f.read()


class Env:
    """One scenario's processes and files; everything is torn down by close()."""

    def __init__(self):
        self.dir = tempfile.mkdtemp(prefix="cgw-e2e-")
        self.sims = []
        self.gateways = []
        self.client = GatewayClient("vcan0", DBC)
        self.calibration_file = os.path.join(self.dir, "calibration.json")

    def sim(self, args, name="sim"):
        s = Sim(self.dir, args, name)
        self.sims.append(s)
        return s

    def gateway(self, serial_link, args=(), name="gateway", log_level="debug"):
        g = Gateway(self.dir, serial_link,
                    ["--calibration-file", self.calibration_file] + list(args), name, log_level)
        self.gateways.append(g)
        return g

    def close(self, keep_on_failure=False):
        for g in self.gateways:
            g.stop()
        for s in self.sims:
            s.stop()
        self.client.close()
        if keep_on_failure:
            print(f"(kept {self.dir} for inspection)")
            for g in self.gateways:
                print(f"--- {g.logpath} (tail)")
                print("".join(open(g.logpath).readlines()[-40:]))
        else:
            shutil.rmtree(self.dir, ignore_errors=True)


def wait_heading(client, timeout=10.0, state="Ok"):
    """The first CompassHeading with SensorState `state` and a heading value."""
    return client.wait_for(lambda d: d.name == "CompassHeading"
                           and d.named.get("SensorState") == state
                           and d.values.get("Heading") is not None, timeout)


def run_calibration(test, client, start_timeout_s=60, wait_s=60):
    """StartCalibration -> Collecting with rising progress -> Ready; returns (statuses, result)."""
    test.assertEqual(client.command("StartCalibration", start_timeout_s), "Ok")
    statuses = []
    deadline = time.monotonic() + wait_s
    result = None
    while time.monotonic() < deadline:
        d = client.receive(0.5)
        if d is None:
            continue
        if d.name == "CalibrationStatus":
            statuses.append(d)
            if d.named.get("State") in ("Ready", "Failed"):
                break
    result = client.wait_for(lambda d: d.name == "CalibrationResult"
                             and d.values.get("Alpha") is not None, 5)
    return statuses, result


def truth_between(rows, t0, t1, key):
    return [float(r[key]) for r in rows if t0 <= float(r["t_s"]) <= t1]


def expected_sigma_deg(noise_uT, radius_uT, n):
    """docs/calibration.md: sigma of each angle ~ noise / (R sqrt(N/2)) radians."""
    return math.degrees(noise_uT / (radius_uT * math.sqrt(n / 2.0)))
