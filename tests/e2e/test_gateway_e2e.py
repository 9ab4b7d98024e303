"""End-to-end tests of compass-gateway: simulator -> gateway -> vcan0 <- CAN client.

Run inside tools/vcan-run (CTest does that: label vcan). Each test class is one CTest test
(selected with its name as argument), so CTest can run them in parallel UML instances.
"""

import errno
import json
import math
import os
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import harness  # noqa: E402
from harness import Env, angle_diff_deg, mean, run_calibration, wait_heading  # noqa: E402
from socketcan import Frame  # noqa: E402 (tools/, on the path harness sets)

ALPHA, BETA = 3.0, -2.0  # injected misalignment, degrees
NOISE_UT = 0.05
FIELD = ["--horizontal", "20", "--vertical", "45"]  # uT: R = 20 uT for a level swing


def field_sim_args(script, extra=()):
    return (["--protocol", "hmr3000", "--sentences", "xdr", "--rate", "10", "--seed", "7",
             "--alpha", str(ALPHA), "--beta", str(BETA), "--noise-uT", str(NOISE_UT),
             "--script", script] + FIELD + list(extra))


class E2eCalibration(unittest.TestCase):
    """Full calibration over CAN, commit, and the compensated output against the truth."""

    def setUp(self):
        self.env = Env()
        self._ok = False

    def tearDown(self):
        self.env.close(keep_on_failure=not self._ok)

    def test_full_calibration_commit_and_truth(self):
        env = self.env
        # 6 s still at 0 deg (uncompensated output measured there), one 360 deg turn in 16 s,
        # then still at 100 deg (compensated output measured there).
        sim = env.sim(field_sim_args("hold 0 6; rotate 360 16; hold 100 60"))
        gw = env.gateway(sim.link, ["--protocol", "hmr3000"])
        c = env.client
        first = wait_heading(c, 10)
        self.assertIsNotNone(first, "no CompassHeading with SensorState Ok")
        self.assertEqual(first.named["Compensated"], "No")

        before = c.collect(1.5, {"CompassField", "CompassHeading"})
        t_before = time.monotonic() - sim.started

        statuses, result = run_calibration(self, c)
        states = [s.named["State"] for s in statuses]
        self.assertIn("Collecting", states)
        self.assertEqual(states[-1], "Ready", f"states seen: {states}")
        progress = [s.values["Progress"] for s in statuses if s.named["State"] == "Collecting"]
        self.assertGreaterEqual(len(progress), 5)
        self.assertEqual(progress, sorted(progress), "Progress must not go backwards")
        self.assertGreater(progress[-1], progress[0])
        cov = [s.values["CoverageDeg"] for s in statuses if s.values.get("CoverageDeg") is not None]
        self.assertGreaterEqual(max(cov), 355.0)

        self.assertIsNotNone(result)
        a, b = result["Alpha"], result["Beta"]
        sa, sb = result["SigmaAlpha"], result["SigmaBeta"]
        n = int(statuses[-1]["Samples"])
        expect = harness.expected_sigma_deg(NOISE_UT, 20.0, n)
        print(f"result: alpha {a:.4f} (sigma {sa:.4f}) beta {b:.4f} (sigma {sb:.4f}) deg, "
              f"{n} samples; injected {ALPHA}/{BETA}; formula sigma {expect:.4f} deg")
        self.assertEqual(result.named["Quality"], "Good")
        self.assertEqual(result.named["Active"], "No", "a Ready result is not applied yet")
        # Accuracy: within 3 sigma of the truth (plus the 0.001 deg wire resolution).
        self.assertLessEqual(abs(a - ALPHA), 3 * sa + 0.002)
        self.assertLessEqual(abs(b - BETA), 3 * sb + 0.002)
        # Sigma plausible: within a factor 2.5 of the docs/calibration.md formula.
        for s in (sa, sb):
            self.assertGreater(s, expect / 2.5)
            self.assertLess(s, expect * 2.5)

        self.assertEqual(c.command("CommitCalibration"), "Ok")
        committed = c.wait_for(lambda d: d.name == "CalibrationStatus"
                               and d.named["State"] == "Committed", 5)
        self.assertIsNotNone(committed)
        self.assertTrue(os.path.exists(env.calibration_file))
        active = c.wait_for(lambda d: d.name == "CalibrationResult", 3)
        self.assertEqual(active.named["Active"], "Yes")

        # Applied at once: wait until the carrier holds at 100 deg, then compare with the truth.
        while time.monotonic() - sim.started < 24.0:
            c.receive(0.2)
        t0 = time.monotonic() - sim.started
        after = c.collect(3.0, {"CompassField", "CompassHeading"})
        t1 = time.monotonic() - sim.started
        rows = sim.truth_rows()

        def compare(frames, ta, tb, label):
            fields = [f for f in frames if f.name == "CompassField" and f["FieldX"] is not None]
            heads = [f for f in frames if f.name == "CompassHeading" and f["Heading"] is not None]
            self.assertGreater(len(fields), 5, label)
            self.assertGreater(len(heads), 5, label)
            err = {}
            for axis, key in (("X", "field_body_x_uT"), ("Y", "field_body_y_uT"),
                              ("Z", "field_body_z_uT")):
                truth = mean(harness.truth_between(rows, ta, tb, key))
                got = mean(f[f"Field{axis}"] for f in fields)
                err[axis] = got - truth
            truth_h = harness.mean_angle_deg(harness.truth_between(rows, ta, tb, "heading_true_deg"))
            err["heading"] = angle_diff_deg(harness.mean_angle_deg(h["Heading"] for h in heads),
                                            truth_h)
            print(f"{label}: field error X {err['X']:+.3f} Y {err['Y']:+.3f} Z {err['Z']:+.3f} uT,"
                  f" heading error {err['heading']:+.3f} deg")
            return err

        e_before = compare(before, 0.5, t_before, "before commit (uncompensated)")
        e_after = compare(after, t0, t1, "after commit (compensated)")
        # Uncompensated, a 3 deg tilt of a 49 uT field shows as ~2.5 uT on X and Z.
        self.assertGreater(max(abs(e_before["X"]), abs(e_before["Z"])), 1.0)
        for axis in ("X", "Y", "Z"):
            self.assertLess(abs(e_after[axis]), 0.25, f"field {axis} after commit")
        self.assertLess(abs(e_after["heading"]), 0.3)
        heads_after = [f for f in after if f.name == "CompassHeading"]
        self.assertTrue(all(h.named["Compensated"] == "Yes" for h in heads_after))
        self.assertEqual(gw.stop(), 0)
        self._ok = True


class E2eHmr3300ModeSwitch(unittest.TestCase):
    """An HMR3300 in heading mode (attitude only): the gateway switches it to *M for the
    session and back to *H afterwards; the committed calibration then corrects pitch/roll."""

    def setUp(self):
        self.env = Env()
        self._ok = False

    def tearDown(self):
        self.env.close(keep_on_failure=not self._ok)

    def test_mode_switch_and_attitude_compensation(self):
        env = self.env
        sim = env.sim(["--protocol", "hmr3300", "--mode", "H", "--rate", "10", "--seed", "3",
                       "--alpha", str(ALPHA), "--beta", str(BETA), "--noise-uT", "0.05",
                       "--script", "hold 30 6; rotate 360 16; hold 200 60"] + FIELD)
        env.gateway(sim.link, ["--protocol", "hmr3300"])
        c = env.client
        first = wait_heading(c, 10)
        self.assertIsNotNone(first)
        pitch0 = mean(h["Pitch"] for h in c.collect(1.0, {"CompassHeading"})
                      if h["Pitch"] is not None)
        statuses, result = run_calibration(self, c)
        self.assertEqual(statuses[-1].named["State"], "Ready",
                         [s.named["State"] for s in statuses])
        self.assertLessEqual(abs(result["Alpha"] - ALPHA), 3 * result["SigmaAlpha"] + 0.05)
        self.assertLessEqual(abs(result["Beta"] - BETA), 3 * result["SigmaBeta"] + 0.05)
        self.assertEqual(c.command("CommitCalibration"), "Ok")
        # Back in *H mode: attitude samples, pitch/roll now of the carrier (level: ~0).
        while time.monotonic() - sim.started < 25.0:
            c.receive(0.2)
        heads = [h for h in c.collect(2.0, {"CompassHeading"}) if h["Pitch"] is not None]
        self.assertGreater(len(heads), 5, "no attitude output after the session")
        pitch1 = mean(h["Pitch"] for h in heads)
        roll1 = mean(h["Roll"] for h in heads)
        print(f"HMR3300 *H: carrier pitch before {pitch0:+.2f} deg, after commit {pitch1:+.2f},"
              f" roll after {roll1:+.2f} deg (carrier level)")
        self.assertGreater(abs(pitch0), 1.0, "the misalignment shows in the uncompensated pitch")
        self.assertLess(abs(pitch1), 0.3)
        self.assertLess(abs(roll1), 0.3)
        self.assertTrue(all(h.named["Compensated"] == "Yes" for h in heads))
        self._ok = True


class E2eHmr3300Reconnect(unittest.TestCase):
    """The compass disconnects during a session that switched it to *M: the session fails
    (SensorLost) while the port is closed, so the switch back to *H cannot be written then; it
    is written once the compass streams again, exactly once (each switch is an NVM write)."""

    def setUp(self):
        self.env = Env()
        self._ok = False

    def tearDown(self):
        self.env.close(keep_on_failure=not self._ok)

    def nvm_writes(self, sim):
        with open(sim.log.name) as f:
            return [line.strip() for line in f if "NVM write" in line]

    def test_switch_back_owed_over_a_disconnect_is_written_after_the_reconnect(self):
        env = self.env
        # Simulated time starts when the gateway opens the pty. The second disconnect shows
        # that nothing more is written once the switch back is done.
        sim = env.sim(["--protocol", "hmr3300", "--mode", "H", "--rate", "10", "--seed", "5",
                       "--script", "hold 0 4; rotate 360 60; hold 0 300",
                       "--disconnect-after", "9", "--disconnect-after", "20",
                       "--disconnect-pause", "2"] + FIELD)
        gw = env.gateway(sim.link, ["--protocol", "hmr3300"])
        c = env.client
        self.assertIsNotNone(wait_heading(c, 10))
        self.assertEqual(c.command("StartCalibration", 120), "Ok")
        failed = c.wait_for(lambda d: d.name == "CalibrationStatus"
                            and d.named["State"] == "Failed", 20)
        self.assertIsNotNone(failed, "the disconnect did not end the session")
        self.assertEqual(failed.named["Reason"], "SensorLost")
        self.assertEqual(self.nvm_writes(sim), ["compass-sim: *M: mode magnetometer (NVM write #1)"])

        frames = []
        deadline = time.monotonic() + 15
        while len(self.nvm_writes(sim)) < 2 and time.monotonic() < deadline:
            frames += c.collect(0.2, {"CompassHeading"})
        self.assertEqual(self.nvm_writes(sim)[1:], ["compass-sim: *H: mode heading (NVM write #2)"],
                         "the switch back to *H was not written after the reconnect")
        frames += c.collect(3.0, {"CompassHeading"})
        # The gateway wrote *H itself, so the heading lines that follow the last *M line are
        # used at once: no 2 s field-preference window of not-available heading (~20 frames
        # at 10 Hz). *M lines carry no tilt (LevelAssumed Yes), *H lines do (No).
        ok = [i for i, h in enumerate(frames) if h.named["SensorState"] == "Ok"]
        last_m = max(i for i in ok if frames[i]["Heading"] is not None
                     and frames[i].named["LevelAssumed"] == "Yes")
        first_h = min(i for i in ok if i > last_m and frames[i]["Heading"] is not None
                      and frames[i].named["LevelAssumed"] == "No")
        gap = sum(1 for i in ok if last_m < i < first_h)
        print(f"switch back to *H: {gap} CompassHeading frame(s) without a heading")
        self.assertLessEqual(gap, 5, "heading not available after the gateway's switch to *H")
        # Back in *H: attitude output again (no field), through the second disconnect too.
        while time.monotonic() - sim.started < 26.0:
            c.receive(0.2)
        heads = [h for h in c.collect(2.0, {"CompassHeading", "CompassFieldRaw"})]
        self.assertTrue(any(h.name == "CompassHeading" and h["Heading"] is not None
                            for h in heads))
        self.assertTrue(all(h["RawFieldX"] is None for h in heads if h.name == "CompassFieldRaw"))
        self.assertEqual(len(self.nvm_writes(sim)), 2, self.nvm_writes(sim))
        self.assertIn("once it streams again", gw.log_text())
        self._ok = True


class E2eCommandsAndPersistence(unittest.TestCase):
    """Restart loads the committed calibration; Revert restores the previous one; Abort and
    refused commands change nothing; every malformed/unauthorized command gets its Result."""

    def setUp(self):
        self.env = Env()
        self._ok = False

    def tearDown(self):
        self.env.close(keep_on_failure=not self._ok)

    def status(self, c):
        self.assertEqual(c.command("RequestStatus"), "Ok")
        s = c.wait_for(lambda d: d.name == "CalibrationStatus", 3)
        r = c.wait_for(lambda d: d.name == "CalibrationResult", 3)
        return s, r

    def calibrate_and_commit(self, c, key=None):
        statuses, result = run_calibration(self, c)
        self.assertEqual(statuses[-1].named["State"], "Ready")
        self.assertEqual(c.command("CommitCalibration", key or 0), "Ok")
        self.assertIsNotNone(c.wait_for(lambda d: d.name == "CalibrationStatus"
                                        and d.named["State"] == "Committed", 5))
        return result

    def test_restart_revert_abort_and_refusals(self):
        env = self.env
        key = 4242
        script = "hold 0 4; rotate 360 12; hold 0 3; rotate 360 12; hold 0 3; rotate 360 12; hold 0 300"
        sim = env.sim(field_sim_args(script))
        gw_args = ["--protocol", "hmr3000", "--access-key", str(key)]
        gw = env.gateway(sim.link, gw_args)
        c = env.client
        self.assertIsNotNone(wait_heading(c, 10))

        # Refusals before any calibration: nothing to commit or revert.
        self.assertEqual(c.command("CommitCalibration", key), "RejectedInState")
        self.assertEqual(c.command("RevertCalibration", key), "RejectedInState")
        self.assertEqual(c.command("FinishCalibration"), "RejectedInState")

        # First calibration A (the injected alpha/beta), committed with the key.
        first = self.calibrate_and_commit(c, key)
        alpha_a = first["Alpha"]

        # A second sensor mounting: stop the simulator, start another one with new angles at
        # the same device path (same sensor identity), calibrate and commit B.
        env.sims[0].stop()
        sim_b = env.sim(["--protocol", "hmr3000", "--sentences", "xdr", "--rate", "10",
                         "--seed", "11", "--alpha", "-1.5", "--beta", "1.0", "--noise-uT", "0.05",
                         "--script", "hold 0 3; rotate 360 12; hold 0 300"] + FIELD, name="sim")
        self.assertIsNotNone(wait_heading(c, 15), "no data from the second simulator")
        second = self.calibrate_and_commit(c, key)
        self.assertAlmostEqual(second["Alpha"], -1.5, delta=0.1)

        # Wrong key -> NotAuthorized, nothing changes.
        s0, r0 = self.status(c)
        self.assertEqual(c.command("RevertCalibration", key + 1), "NotAuthorized")
        s1, r1 = self.status(c)
        self.assertEqual((s0.values, r0.values), (s1.values, r1.values))

        # Revert -> A is active again, durably (checked after the restart below).
        self.assertEqual(c.command("RevertCalibration", key), "Ok")
        time.sleep(0.5)
        _, r = self.status(c)
        self.assertEqual(r.named["Active"], "Yes")
        self.assertAlmostEqual(r["Alpha"], alpha_a, delta=0.002)

        # Abort midway: back to Committed (what is active), the active calibration unchanged.
        self.assertEqual(c.command("StartCalibration", 60), "Ok")
        self.assertIsNotNone(c.wait_for(lambda d: d.name == "CalibrationStatus"
                                        and d.named["State"] == "Collecting", 3))
        self.assertEqual(c.command("StartCalibration", 60), "RejectedInState")
        self.assertEqual(c.command("CommitCalibration", key), "RejectedInState")
        self.assertEqual(c.command("AbortCalibration"), "Ok")
        s, r = self.status(c)
        self.assertEqual(s.named["State"], "Committed")
        self.assertAlmostEqual(r["Alpha"], alpha_a, delta=0.002)
        self.assertEqual(r.named["Active"], "Yes")
        # Nothing left to abort: refused, and the state still says what is active.
        self.assertEqual(c.command("AbortCalibration"), "RejectedInState")
        s, _ = self.status(c)
        self.assertEqual(s.named["State"], "Committed")

        # Malformed and unknown commands: the right Result and no change.
        s0, r0 = self.status(c)
        c.send_raw(c.encode_command("StartCalibration", 77, 60)[:4])  # DLC 4
        ack = c.wait_for(lambda d: d.name == "GatewayCommandAck", 3)
        self.assertEqual(ack.named["Result"], "Malformed")
        c.send_raw(b"", remote=True, dlc=8)
        ack = c.wait_for(lambda d: d.name == "GatewayCommandAck", 3)
        self.assertEqual(ack.named["Result"], "Malformed")
        c.send_raw(c.encode_command("StartCalibration", 255, 60))  # Sequence not available
        ack = c.wait_for(lambda d: d.name == "GatewayCommandAck", 3)
        self.assertEqual(ack.named["Result"], "Malformed")
        self.assertEqual(c.command(99), "UnknownOpcode")
        self.assertEqual(c.command("SetDeclination", 20000), "BadArgument")  # 200 deg
        self.assertEqual(c.command("StartCalibration", -5), "BadArgument")
        s1, r1 = self.status(c)
        self.assertEqual((s0.values, r0.values), (s1.values, r1.values))
        # A command for another node is not answered at all.
        other = harness.GatewayClient("vcan0", harness.DBC, node_id=1)
        other.send_raw(other.encode_command("RequestStatus", 5))
        other.close()
        self.assertIsNone(c.wait_for(lambda d: d.name == "GatewayCommandAck", 1.0))

        # Restart: the reverted calibration (A) is loaded and applied.
        self.assertEqual(gw.stop(), 0)
        c.collect(0.5)  # drain what the first gateway sent before it stopped
        env.gateway(sim_b.link, gw_args, name="gateway2")
        h = wait_heading(c, 10)
        self.assertEqual(h.named["Compensated"], "Yes")
        _, r = self.status(c)
        self.assertEqual(r.named["Active"], "Yes")
        self.assertAlmostEqual(r["Alpha"], alpha_a, delta=0.002)
        self._ok = True


class E2eShutdown(unittest.TestCase):
    """SIGTERM while a commit's durable write is in flight: the write completes, its
    CalibrationStatus Committed goes out, the gateway exits 0, and a restart loads the file.

    The write is held deterministically, without any test hook in the gateway: the calibration
    file is a FIFO, so the commit's read of the current file blocks in open(2) until the test
    opens the FIFO's other end. The FIFO lives on the tmpfs /dev/shm (under User-Mode Linux,
    a FIFO on hostfs would block the whole UML kernel on the host side)."""

    def setUp(self):
        self.env = Env()
        self._ok = False
        self.shm = tempfile.mkdtemp(prefix="cgw-e2e-shutdown-", dir="/dev/shm")

    def tearDown(self):
        self.env.close(keep_on_failure=not self._ok)
        shutil.rmtree(self.shm, ignore_errors=True)

    def open_fifo_writer(self, path, timeout_s):
        """Open the FIFO's write end without blocking; ENXIO means nobody reads it yet."""
        deadline = time.monotonic() + timeout_s
        while True:
            try:
                return os.open(path, os.O_WRONLY | os.O_NONBLOCK)
            except OSError as e:
                if e.errno != errno.ENXIO or time.monotonic() > deadline:
                    raise
                time.sleep(0.05)

    def test_sigterm_during_commit_completes_the_commit(self):
        env = self.env
        env.calibration_file = os.path.join(self.shm, "calibration.json")
        sim = env.sim(field_sim_args("hold 0 4; rotate 360 16; hold 0 300"))
        gw = env.gateway(sim.link, ["--protocol", "hmr3000"])
        c = env.client
        self.assertIsNotNone(wait_heading(c, 10))
        statuses, _ = run_calibration(self, c)
        self.assertEqual(statuses[-1].named["State"], "Ready")

        os.mkfifo(env.calibration_file)
        # The ack is sent in the same handler that starts the write (docs/can-protocol.md:
        # ack first), so once it is on the bus the commit is in flight; the write cannot
        # finish before the FIFO is opened below.
        self.assertEqual(c.command("CommitCalibration"), "Ok")
        gw.proc.send_signal(signal.SIGTERM)
        deadline = time.monotonic() + 10
        while "waiting for the calibration write" not in gw.log_text():
            self.assertLess(time.monotonic(), deadline, "shutdown did not wait for the write")
            time.sleep(0.1)
        early = c.collect(1.0, {"CalibrationStatus"})
        self.assertIsNone(gw.proc.poll(), "the gateway exited with the commit in flight")
        self.assertFalse([s for s in early if s.named.get("State") == "Committed"])

        # Release the write: the store's read of the "current file" finds no regular file and
        # carries on; the new calibration replaces the FIFO atomically.
        os.close(self.open_fifo_writer(env.calibration_file, 5))
        committed = c.wait_for(lambda d: d.name == "CalibrationStatus"
                               and d.named["State"] == "Committed", 10)
        self.assertIsNotNone(committed, "no CalibrationStatus Committed after the signal")
        try:
            rc = gw.proc.wait(10)
        except subprocess.TimeoutExpired:
            self.fail("the gateway did not exit after the write completed")
        self.assertEqual(rc, 0)
        self.assertIn("compass-gateway: stopped", gw.log_text())
        self.assertTrue(stat.S_ISREG(os.stat(env.calibration_file).st_mode))
        with open(env.calibration_file) as f:
            self.assertEqual(json.load(f)["format"], "compass-gateway-calibration")

        c.collect(0.5)  # drain what the first gateway sent
        env.gateway(sim.link, ["--protocol", "hmr3000"], name="gateway2")
        h = wait_heading(c, 10)
        self.assertIsNotNone(h)
        self.assertEqual(h.named["Compensated"], "Yes", "the committed file did not load")
        self._ok = True


class E2eFaults(unittest.TestCase):
    """Sensor disconnect mid-run, and a corrupt calibration file at start."""

    def setUp(self):
        self.env = Env()
        self._ok = False

    def tearDown(self):
        self.env.close(keep_on_failure=not self._ok)

    def test_disconnect_and_recovery(self):
        env = self.env
        sim = env.sim(field_sim_args("hold 45 300", ["--disconnect-after", "5",
                                                      "--disconnect-pause", "3"]))
        env.gateway(sim.link, ["--protocol", "hmr3000", "--no-data-timeout", "1.0"])
        c = env.client
        self.assertIsNotNone(wait_heading(c, 10))
        t_lost = time.monotonic()
        lost = c.wait_for(lambda d: d.name == "CompassHeading"
                          and d.named["SensorState"] == "Disconnected", 10)
        self.assertIsNotNone(lost, "SensorState never became Disconnected")
        self.assertIsNone(lost["Heading"])
        self.assertIsNone(lost["Pitch"])
        field = c.wait_for(lambda d: d.name == "CompassField", 2)
        self.assertIsNone(field["FieldX"], "a disconnected sensor must give not-available field")
        t_down = time.monotonic()
        back = wait_heading(c, 15)
        self.assertIsNotNone(back, "no recovery after the device returned")
        print(f"disconnect seen {t_down - t_lost:.1f} s after the last good frame wait started; "
              f"recovered {time.monotonic() - t_down:.2f} s after (device pause 3 s)")
        self._ok = True

    def test_corrupt_calibration_file(self):
        env = self.env
        with open(env.calibration_file, "w") as f:
            f.write('{"format": "compass-gateway calibration", "version": 1, "crc32": "dead')
        sim = env.sim(field_sim_args("hold 45 300"))
        gw = env.gateway(sim.link, ["--protocol", "hmr3000"])
        c = env.client
        h = wait_heading(c, 10)
        self.assertIsNotNone(h)
        self.assertEqual(h.named["Compensated"], "No")
        health = c.wait_for(lambda d: d.name == "GatewayHealth", 3)
        self.assertEqual(health.named["CalibrationFile"], "Corrupt")
        self.assertEqual(gw.stop(), 0)
        self.assertIn("unusable", gw.log_text())
        self._ok = True


class E2eExtendedIds(unittest.TestCase):
    """29-bit identifiers (issue 11, item 11): commands from any source address to the node on
    J1939 Proprietary A, each ack back to its sender; the data and the cumulative counters on
    Proprietary B from the node; decoded with the DBC compass-decode generates for 29-bit IDs."""

    NODE = 0x23

    def setUp(self):
        self.env = Env()
        self._ok = False
        self.clients = []

    def tearDown(self):
        for c in self.clients:
            c.close()
        self.env.close(keep_on_failure=not self._ok)

    def test_commands_from_two_senders_are_acked_back_to_each(self):
        env = self.env
        dbc = os.path.join(env.dir, "extended.dbc")
        with open(dbc, "w") as f:
            subprocess.run([os.path.join(harness.BIN, "compass-decode"), "--print-dbc",
                            "--extended"], stdout=f, check=True)
        tool = harness.GatewayClient("vcan0", dbc, node_id=self.NODE, source_address=0xF9)
        other = harness.GatewayClient("vcan0", dbc, node_id=self.NODE, source_address=0x22)
        self.clients += [tool, other]
        sim = env.sim(field_sim_args("hold 45 300"))
        env.gateway(sim.link, ["--protocol", "hmr3000", "--extended-ids", "true",
                               "--node-id", str(self.NODE)])
        h = wait_heading(tool, 10)
        self.assertIsNotNone(h, "no 29-bit CompassHeading (18FF4023) decoded")

        # Interleaved, so a wrong reply_to would show: each sender gets its own ack only.
        tool.send_raw(tool.encode_command("RequestStatus", 11))
        other.send_raw(other.encode_command("SetDeclination", 12, 150))
        ack_tool = tool.wait_for(lambda d: d.name == "GatewayCommandAck", 3)
        ack_other = other.wait_for(lambda d: d.name == "GatewayCommandAck", 3)
        self.assertIsNotNone(ack_tool, "no ack to 0xF9 (18EFF923)")
        self.assertIsNotNone(ack_other, "no ack to 0x22 (18EF2223)")
        self.assertEqual((ack_tool["Sequence"], ack_tool.named["Result"]), (11, "Ok"))
        self.assertEqual((ack_other["Sequence"], ack_other.named["Opcode"]), (12, "SetDeclination"))
        self.assertEqual(ack_other.named["Result"], "Ok")
        self.assertIsNone(tool.wait_for(lambda d: d.name == "GatewayCommandAck", 1.0),
                          "0xF9 also saw an ack addressed to 0x22")
        self.assertEqual(tool.command("RequestStatus"), "Ok")
        self.assertEqual(other.command("FinishCalibration"), "RejectedInState")

        # The old 29-bit command ID (Proprietary B 0xFF43, the gateway's own address as source)
        # is nothing any more; neither is a command to another node.
        raw = tool.encode_command("RequestStatus", 13)
        tool.bus.send(Frame(0x18FF4300 | self.NODE, is_extended_id=True, data=raw))
        tool.bus.send(Frame(0x18EF24F9, is_extended_id=True, data=raw))
        self.assertIsNone(tool.wait_for(lambda d: d.name == "GatewayCommandAck", 1.0))

        # The cumulative counters: lines accepted grow by about the compass rate (10 Hz).
        first = tool.wait_for(lambda d: d.name == "GatewayCounters", 3)
        second = tool.wait_for(lambda d: d.name == "GatewayCounters", 3)
        drops = tool.wait_for(lambda d: d.name == "GatewayDrops", 3)
        self.assertIsNotNone(first)
        self.assertIsNotNone(second)
        self.assertIsNotNone(drops)
        lines = (int(second["SerialLinesAccepted"]) - int(first["SerialLinesAccepted"])) % 2**32
        self.assertGreaterEqual(lines, 5)
        self.assertLessEqual(lines, 30)
        print(f"29-bit: acks to 0xF9 and 0x22, {lines} lines/s from GatewayCounters, "
              f"GatewayDrops {drops.values}")
        self._ok = True


if __name__ == "__main__":
    unittest.main(verbosity=2)
