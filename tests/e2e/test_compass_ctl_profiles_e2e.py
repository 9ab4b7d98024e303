"""End-to-end tests of compass-ctl on the NMEA 2000 and J1939 profiles: compass-sim ->
compass-gateway --profile X -> vcan0 <- compass-ctl --profile X, with the gateway found by its
NAME (no --node-id) and the tool's address claimed before its commands.

Each class: `status` exits 1 with no gateway on the bus and 0 on a healthy one; `calibrate
--commit --json` reaches a committed calibration whose alpha, beta match the simulator's injected
values within 3 sigma; `abort` of a session started by another tool leaves that calibration
active. Run inside tools/vcan-run (CTest does that: label vcan). Each class is one CTest test.
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import harness  # noqa: E402

ALPHA, BETA = 3.0, -2.0  # injected misalignment, degrees
FIELD = ["--horizontal", "20", "--vertical", "45"]
CTL = os.path.join(harness.BIN, "compass-ctl")
# The rotation starts after the hold; status and discovery are done by then. It goes on a quarter
# turn past the circle (at the same 22.5 deg/s): under load in CI, compass-ctl's discovery and
# address claim put its StartCalibration 2.3 s after CALIBRATE_AT_S, the session began 30 deg into
# the turn and never saw a full circle (both classes failed with reason Timeout at 340 deg).
SCRIPT = "hold 0 10; rotate 450 20; hold 90 300"
CALIBRATE_AT_S = 9.0


def events(stdout):
    return [json.loads(line) for line in stdout.splitlines() if line.strip()]


class ProfileCase:
    """The scenario, parametrised by the profile (mixed into unittest.TestCase below)."""

    PROFILE = None
    GATEWAY_ARGS = ()
    GATEWAY_ADDRESS = None
    # cansend text of a StartCalibration (60 s) from an unclaimed tool at 248, sequence 77.
    START_FRAME = None

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix=f"cgw-e2e-ctl-{self.PROFILE}-")
        self.calibration_file = os.path.join(self.dir, "calibration.json")
        self.sim = None
        self.gw = None
        self._ok = False

    def tearDown(self):
        if self.gw:
            self.gw.stop()
        if self.sim:
            self.sim.stop()
        if self._ok:
            shutil.rmtree(self.dir, ignore_errors=True)
        else:
            print(f"(kept {self.dir})")
            if self.gw:
                print("".join(open(self.gw.logpath).readlines()[-40:]))

    def ctl(self, *args, timeout=120):
        p = subprocess.run([CTL, "--can", "vcan0", "--profile", self.PROFILE, *args],
                           capture_output=True, text=True, timeout=timeout)
        return p.returncode, p.stdout, p.stderr

    def status_json(self):
        rc, out, err = self.ctl("--json", "status")
        ev = events(out)
        return rc, ev[-1] if ev else None, out + err

    def test_status_calibrate_commit_and_abort(self):
        # Nobody on the bus: discovery finds no gateway within --timeout.
        t0 = time.monotonic()
        rc, out, _ = self.ctl("status", "--timeout", "1.5")
        self.assertEqual(rc, 1, out)
        self.assertGreaterEqual(time.monotonic() - t0, 1.5)
        self.assertIn("no compass-gateway claimed an address", out)

        self.sim = harness.Sim(self.dir, [
            "--protocol", "hmr3000", "--sentences", "xdr", "--rate", "10", "--seed", "7",
            "--alpha", str(ALPHA), "--beta", str(BETA), "--noise-uT", "0.05",
            "--script", SCRIPT] + FIELD)
        self.gw = harness.Gateway(self.dir, self.sim.link,
                                  ["--profile", self.PROFILE, "--protocol", "hmr3000",
                                   "--calibration-file", self.calibration_file]
                                  + list(self.GATEWAY_ARGS))
        # Healthy once it claimed its address and the compass data flow.
        deadline = time.monotonic() + 8
        while True:
            rc, st, text = self.status_json()
            if rc == 0 or time.monotonic() > deadline:
                break
            time.sleep(0.3)
        print(f"{self.PROFILE} status:", st)
        self.assertEqual(rc, 0, text)
        self.assertEqual(st["health"], "healthy")
        self.assertEqual(st["faults"], [])
        self.assertEqual(st["calibration_state"], "Idle")
        rc, out, _ = self.ctl("status")
        self.assertEqual(rc, 0, out)
        self.assertIn(f"gateway address {self.GATEWAY_ADDRESS} on vcan0 ({self.PROFILE}): healthy",
                      out)
        # A wrong --node-id: nothing answers there.
        rc, out, _ = self.ctl("--node-id", "77", "status", "--timeout", "1.5")
        self.assertEqual(rc, 1, out)

        while time.monotonic() - self.sim.started < CALIBRATE_AT_S:
            time.sleep(0.1)
        rc, out, err = self.ctl("--json", "calibrate", "--commit", "--timeout", "60")
        self.assertEqual(rc, 0, out + err)
        ev = events(out)
        gateway = next(e for e in ev if e["event"] == "gateway")
        self.assertEqual(gateway["address"], self.GATEWAY_ADDRESS)
        tool = next(e for e in ev if e["event"] == "tool_address")
        self.assertEqual(tool["address"], 249)
        start = next(e for e in ev if e["event"] == "ack")
        self.assertEqual(start["command"], "StartCalibration")
        self.assertTrue(start["success"])
        progress = [e["progress_pct"] for e in ev if e["event"] == "progress"]
        self.assertGreaterEqual(len(progress), 5, progress)
        self.assertEqual(progress, sorted(progress))
        result = next(e for e in ev if e["event"] == "result")
        print(f"{self.PROFILE} compass-ctl result:", result)
        self.assertEqual(result["quality"], "Good")
        self.assertEqual(result["state"], "Ready")
        self.assertLessEqual(abs(result["alpha_deg"] - ALPHA),
                             3 * result["sigma_alpha_deg"] + 0.002)
        self.assertLessEqual(abs(result["beta_deg"] - BETA), 3 * result["sigma_beta_deg"] + 0.002)
        commit = [e for e in ev if e["event"] == "ack" and e["command"] == "CommitCalibration"]
        self.assertEqual(len(commit), 1)
        self.assertTrue(commit[0]["success"])
        committed = next(e for e in ev if e["event"] == "committed")
        self.assertAlmostEqual(committed["alpha_deg"], result["alpha_deg"], delta=0.0011)
        with open(self.calibration_file) as f:
            stored = json.load(f)["payload"]
        self.assertAlmostEqual(stored["alpha_deg"], result["alpha_deg"], delta=0.0011)

        rc, st, text = self.status_json()
        self.assertEqual(rc, 0, text)
        self.assertEqual(st["calibration_state"], "Committed")
        self.assertTrue(st["result"]["active"])
        alpha_committed = st["result"]["alpha_deg"]

        # Another tool starts a session; compass-ctl abort ends it; the committed one stays.
        subprocess.run(["cansend", "vcan0", self.START_FRAME], check=True, timeout=10)
        deadline = time.monotonic() + 5
        while time.monotonic() < deadline:
            _, st, _ = self.status_json()
            if st and st.get("calibration_state") == "Collecting":
                break
        self.assertEqual(st["calibration_state"], "Collecting")
        rc, out, err = self.ctl("--json", "abort")
        self.assertEqual(rc, 0, out + err)
        ack = next(e for e in events(out) if e["event"] == "ack")
        self.assertEqual(ack["command"], "AbortCalibration")
        self.assertTrue(ack["success"])
        rc, st, text = self.status_json()
        self.assertEqual(rc, 0, text)
        self.assertEqual(st["calibration_state"], "Committed")
        self.assertTrue(st["result"]["active"])
        self.assertAlmostEqual(st["result"]["alpha_deg"], alpha_committed, delta=0.0005)
        self._ok = True


class E2eCtlNmea2000(ProfileCase, unittest.TestCase):
    PROFILE = "nmea2000"
    GATEWAY_ARGS = ("--n2k-unique-number", "12345")
    GATEWAY_ADDRESS = 35
    START_FRAME = "18EF23F8#FE9F014D3C000000"


class E2eCtlJ1939(ProfileCase, unittest.TestCase):
    PROFILE = "j1939"
    GATEWAY_ARGS = ("--j1939-identity-number", "99")
    GATEWAY_ADDRESS = 128
    START_FRAME = "18EF80F8#014DFFFF3C000000"


if __name__ == "__main__":
    unittest.main()
