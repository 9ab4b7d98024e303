"""End-to-end tests of the integrity monitors (issue 15): compass-sim (pty) -> compass-gateway ->
vcan0 <- a CAN client decoding the native frames with the shipped DBC (canmatrix: the multiplexed
CompassIntegrity pages, CompassHeading, GatewayCommandAck, CalibrationResult), against the
simulator's --truth CSV.

What they exercise is the plumbing end to end: the real daemon's sample path into the mount monitor
and the disturbance detector, the pages and SensorState on the bus, AdoptMonitorEstimate through the
ordinary commit path, the compensated heading afterwards. The statistics (false alarms, detection
delay over realistic drives, the estimate against its sigma over 1,000 drives) are the Monte Carlo
unit test's (calib_mount_monitor_monte_carlo_test, docs/calibration.md). Here the carrier circles
on level ground, like a car park's roundabout, far faster than ordinary driving turns (`drive`
averages ~2.4 deg/s, which would need half an hour of wall time for a verdict): the monitor gates
the turn rate in the GATEWAY's clock (wall time, 3..90 deg/s), so 60 deg/s gives a block of
360 deg in 6 s. Not exercised here: grades, banking and vibration (the Monte Carlo's drives have
them), a device reporting its tilt, hard iron (the in-plane iron correction is off by default).
The sensor noise is low (0.05 uT), so the window's sigma is about the wire's 0.01 deg step: the
sigma check is bounded by that resolution, the heading check (< 0.1 deg) is not.

Run inside tools/vcan-run (CTest does that: label vcan); the class name selects the scenario.
"""

import os
import sys
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import harness  # noqa: E402
from harness import Env, angle_diff_deg, mean_angle_deg, run_calibration, wait_heading  # noqa: E402

ALPHA, BETA = 3.0, -2.0  # the mounting at the calibration, degrees
FIELD = ["--horizontal", "20", "--vertical", "45"]  # uT: R = 20 uT, inclination 66 deg
NOISE_UT = 0.05
RATE_HZ = 20


def sim_args(script, noise_uT=NOISE_UT):
    # An HMR3300 in magnetometer mode (*M): the field only, no tilt, so the heading is the level
    # one and shows a mount error (tan(inclination) per degree of tilt). With the device's tilt
    # the tilt-compensated heading would hardly see one: field and down vector move together.
    return (["--protocol", "hmr3300", "--mode", "M", "--rate", str(RATE_HZ), "--seed", "15",
             "--alpha", str(ALPHA), "--beta", str(BETA), "--noise-uT", str(noise_uT),
             "--script", script] + FIELD)


class Timeline:
    """Every decoded frame with its time on the simulator's clock (seconds since the simulator
    started, the truth CSV's t_s), so frames and truth rows can be compared."""

    def __init__(self, client, sim):
        self.client = client
        # Frames carry the kernel's receive time (SO_TIMESTAMP: the wall clock, as time.time());
        # the simulator's clock started at sim.started (monotonic).
        self.wall0 = time.time() - (time.monotonic() - sim.started)
        self.sim = sim
        self.frames = []

    def now(self):
        return time.monotonic() - self.sim.started

    def t(self, frame):
        return frame.timestamp - self.wall0

    def pump(self, until_sim_s=None, seconds=None, stop=None):
        """Receive until the simulator's clock reaches until_sim_s (or for `seconds`, or until
        stop(frame) is true); returns the new frames."""
        deadline = self.now() + seconds if seconds is not None else until_sim_s
        new = []
        while self.now() < deadline:
            d = self.client.receive(max(0.01, min(0.2, deadline - self.now())))
            if d is None:
                continue
            self.frames.append(d)
            new.append(d)
            if stop is not None and stop(d):
                break
        return new

    def command(self, opcode, argument=0):
        """A command whose ack is waited for; the frames seen meanwhile are kept."""
        c = self.client
        c.sequence = (c.sequence + 1) % 255
        seq = c.sequence
        c.send_raw(c.encode_command(opcode, seq, argument))
        new = self.pump(seconds=3.0, stop=lambda d: d.name == "GatewayCommandAck"
                        and d.values.get("Sequence") == seq)
        ack = new[-1] if new and new[-1].name == "GatewayCommandAck" else None
        if ack is None:
            raise TimeoutError(f"no GatewayCommandAck for {opcode} seq {seq}")
        return ack.named.get("Result")


def pages(frames, page):
    return [f for f in frames if f.name == "CompassIntegrity" and f.named.get("Page") == page]


def headings(frames):
    return [f for f in frames if f.name == "CompassHeading" and f["Heading"] is not None]


class E2eIntegrityRemount(unittest.TestCase):
    """Circling after a committed swing, a 2 deg remount, ShiftSuspected with the new angles
    within the reported sigma, AdoptMonitorEstimate, heading error back under 0.1 deg."""

    # The remount: (3, -2) -> (4.6, -0.8), a change of 2.0 deg.
    NEW_ALPHA, NEW_BETA = 4.6, -0.8
    T_CIRCLE = 24.0      # commit before this (the swing ends at 20 s)
    BEFORE_TURNS = 5     # blocks before the remount: the monitor needs 4 for a verdict
    # After it: 13 full blocks more than the one straddling the remount. That block mixes both
    # mounts; when the alarm's change point keeps it, it biases the estimate until it leaves the
    # window of 12 blocks. Which blocks the cut keeps depends on the block phase at the remount
    # (here it was cut off), so the test does not rely on it.
    AFTER_TURNS = 14
    TURN_S = 6.0         # 60 deg/s: a stall of the gateway up to 0.5 s stays under 90 deg/s
    HOLD_S = 6.0         # at each heading after the adoption

    def setUp(self):
        self.env = Env()
        self._ok = False

    def tearDown(self):
        self.env.close(keep_on_failure=not self._ok)

    def script(self):
        before = 360 * self.BEFORE_TURNS
        after = 360 * self.AFTER_TURNS
        # `wait` keeps the heading (a `hold` would jump, a turn rate the gate drops). After the
        # circling the carrier stands still at 0 deg (adoption there), then at 90, 180, 270 and
        # 45 deg: the heading error of a tilt shows most at E/W (alpha) or N/S (beta).
        return (f"hold 0 4; rotate 360 16; wait {self.T_CIRCLE - 20}; "
                f"rotate {before} {self.TURN_S * self.BEFORE_TURNS}; wait 2; "
                f"remount {self.NEW_ALPHA} {self.NEW_BETA}; "
                f"rotate {after} {self.TURN_S * self.AFTER_TURNS}; "
                f"hold 0 8; hold 90 {self.HOLD_S}; hold 180 {self.HOLD_S}; hold 270 {self.HOLD_S}; "
                f"hold 45 300")

    def test_remount_detected_adopted_and_heading_restored(self):
        env = self.env
        sim = env.sim(sim_args(self.script()))
        gw = env.gateway(sim.link, ["--protocol", "hmr3300"])
        c = env.client
        self.assertIsNotNone(wait_heading(c, 10), "no CompassHeading with SensorState Ok")
        statuses, result = run_calibration(self, c)
        self.assertEqual(statuses[-1].named["State"], "Ready",
                         [s.named["State"] for s in statuses])
        self.assertEqual(c.command("CommitCalibration"), "Ok")
        tl = Timeline(c, sim)
        t_commit = tl.now()
        self.assertLess(t_commit, self.T_CIRCLE - 0.5, "committed after the circling began")
        print(f"committed at {t_commit:.1f} s: alpha {result['Alpha']:.3f} beta "
              f"{result['Beta']:.3f} deg (sigma {result['SigmaAlpha']:.3f}, "
              f"{result['SigmaBeta']:.3f})")

        # No verdict yet: the monitor has not seen any turning against the new calibration.
        tl.pump(seconds=1.2)
        self.assertEqual(tl.command("AdoptMonitorEstimate"), "RejectedInState")

        t_remount = self.T_CIRCLE + self.TURN_S * self.BEFORE_TURNS + 2.0
        t_end = t_remount + self.TURN_S * self.AFTER_TURNS
        tl.pump(until_sim_s=t_remount)
        mount = pages(tl.frames, "Mount")
        states = [m.named["MountState"] for m in mount]
        self.assertIn("Unknown", states)
        self.assertEqual(mount[-1].named["MountState"], "Consistent",
                         f"no Consistent verdict before the remount: {states[-5:]}, "
                         f"window {mount[-1]['WindowTurning']} deg")
        self.assertNotIn("ShiftSuspected", states, "a false alarm before the remount")
        before = mount[-1]
        print(f"before the remount: Consistent, alpha {before['MountAlpha']:.2f} +- "
              f"{before['MountSigmaAlpha']:.2f}, beta {before['MountBeta']:.2f} +- "
              f"{before['MountSigmaBeta']:.2f} deg after {before['WindowTurning']:.0f} deg")

        tl.pump(until_sim_s=t_end + 1.5)
        after_mount = [m for m in pages(tl.frames, "Mount") if tl.t(m) > t_remount]
        shift = [m for m in after_mount if m.named["MountState"] == "ShiftSuspected"]
        self.assertTrue(shift, "no ShiftSuspected after the remount: "
                        f"{[m.named['MountState'] for m in after_mount][-5:]}")
        first = shift[0]
        print(f"ShiftSuspected {tl.t(first) - t_remount:.1f} s after the remount: alpha "
              f"{first['MountAlpha']:.2f} beta {first['MountBeta']:.2f} deg")
        # A 2 deg shift is tens of sigmas of one block: the block straddling the remount or the
        # next one raises the alarm (the CUSUM needs no accumulation here).
        self.assertLess(tl.t(first) - t_remount, 2 * self.TURN_S + 2.0)
        self.assertEqual(after_mount[-1].named["MountState"], "ShiftSuspected")

        # The estimate at the end of the circling, against the injected angles. k = 3: the
        # estimate's error in its sigma has an RMS of 0.87 over the Monte Carlo's drives (397/400
        # within 3 sigma); the wire's 0.01 deg steps add half a step to each.
        last = after_mount[-1]
        a, b = last["MountAlpha"], last["MountBeta"]
        sa, sb = last["MountSigmaAlpha"], last["MountSigmaBeta"]
        print(f"at the end: alpha {a:.2f} +- {sa:.2f} (truth {self.NEW_ALPHA}), beta {b:.2f} +- "
              f"{sb:.2f} (truth {self.NEW_BETA}) deg, window {last['WindowTurning']:.0f} deg")
        self.assertLessEqual(abs(a - self.NEW_ALPHA), 3 * sa + 0.005)
        self.assertLessEqual(abs(b - self.NEW_BETA), 3 * sb + 0.005)
        # Sigma not absurd: the plane fit's formula gives about 0.005 deg for the window's ~1,400
        # samples of 0.05 uT noise on R = 20 uT (the wire rounds it to 0.01).
        for s in (sa, sb):
            self.assertLessEqual(s, 0.05)

        # Standing still at 0 deg: the heading is still compensated with the old mount.
        t_hold = t_end
        tl.pump(until_sim_s=t_hold + 3.0)
        rows = sim.truth_rows()
        err_before = self.heading_error(tl, rows, t_hold + 0.5, t_hold + 2.9)

        self.assertEqual(tl.command("AdoptMonitorEstimate"), "Ok")
        committed = tl.pump(seconds=3.0, stop=lambda d: d.name == "CalibrationResult")
        res = committed[-1] if committed and committed[-1].name == "CalibrationResult" else None
        self.assertIsNotNone(res, "no CalibrationResult after the adoption")
        self.assertEqual(res.named["Active"], "Yes")
        self.assertAlmostEqual(res["Alpha"], a, delta=0.011)
        self.assertAlmostEqual(res["Beta"], b, delta=0.011)
        self.assertTrue(any(f.name == "CalibrationStatus" and f.named["State"] == "Committed"
                            for f in tl.frames[-50:]))
        t_adopted = tl.t(res)

        # After the adoption: the heading at 0 (rest of that hold), 90, 180, 270 and 45 deg.
        # (A hold turns at once: the truth row at its first instant already has the next heading.)
        holds = [(t_adopted + 0.3, t_hold + 7.9)]
        t = t_hold + 8.0
        for _ in range(4):
            holds.append((t + 0.5, t + self.HOLD_S - 0.1))
            t += self.HOLD_S
        tl.pump(until_sim_s=holds[-1][1] + 0.5)
        rows = sim.truth_rows()
        errs = [self.heading_error(tl, rows, t0, t1) for t0, t1 in holds]
        with open(os.path.join(env.dir, "headings.csv"), "w") as f:
            for h in headings(tl.frames):
                f.write(f"{tl.t(h):.3f},{h['Heading']:.2f}\n")
        print(f"heading error before the adoption {err_before:+.3f} deg; after: "
              + ", ".join(f"{e:+.3f}" for e in errs) + " deg")
        self.assertGreater(abs(err_before), 0.5, "the remount does not show in the heading")
        for e in errs:
            self.assertLess(abs(e), 0.1)
        self.assertEqual(gw.stop(), 0)
        self._ok = True

    def heading_error(self, tl, rows, t0, t1):
        heads = [h for h in headings(tl.frames) if t0 <= tl.t(h) <= t1]
        self.assertGreater(len(heads), 10, f"too few headings in {t0:.1f}..{t1:.1f} s")
        truth = mean_angle_deg(harness.truth_between(rows, t0, t1, "heading_true_deg"))
        return angle_diff_deg(mean_angle_deg(h["Heading"] for h in heads), truth)


class E2eIntegrityDisturbance(unittest.TestCase):
    """`disturb 5 3` after a committed swing: the flag (CompassIntegrity Disturbed, CompassHeading
    SensorState FieldDisturbed) rises within a few samples of the truth's start and clears after
    its end; HeadingSigma rises with it and falls back; the heading keeps being published."""

    T_DISTURB = 28.0  # the swing ends at 20 s; a baseline before

    def setUp(self):
        self.env = Env()
        self._ok = False

    def tearDown(self):
        self.env.close(keep_on_failure=not self._ok)

    def test_disturbance_flag_and_heading_sigma(self):
        env = self.env
        # Default direction: east and 60 deg down, +4 uT on the magnitude of a 49 uT field
        # (threshold: 1 uT; without the device's tilt the inclination's is 8 deg).
        sim = env.sim(sim_args(f"hold 0 4; rotate 360 16; hold 30 {self.T_DISTURB - 20}; "
                               "disturb 5 3; hold 30 300"))
        env.gateway(sim.link, ["--protocol", "hmr3300"])
        c = env.client
        self.assertIsNotNone(wait_heading(c, 10), "no CompassHeading with SensorState Ok")
        statuses, _ = run_calibration(self, c)
        self.assertEqual(statuses[-1].named["State"], "Ready",
                         [s.named["State"] for s in statuses])
        self.assertEqual(c.command("CommitCalibration"), "Ok")
        tl = Timeline(c, sim)
        self.assertLess(tl.now(), self.T_DISTURB - 3.0, "committed too late for a baseline")
        tl.pump(until_sim_s=self.T_DISTURB + 7.0)

        rows = sim.truth_rows()
        disturbed_rows = [float(r["t_s"]) for r in rows if float(r["disturbance_uT"]) > 0.0]
        self.assertTrue(disturbed_rows, "the truth CSV records no disturbance")
        t_d0, t_d1 = disturbed_rows[0], disturbed_rows[-1]
        period = 1.0 / RATE_HZ

        heads = [h for h in tl.frames if h.name == "CompassHeading"]
        flagged = [h for h in heads if h.named["SensorState"] == "FieldDisturbed"]
        self.assertTrue(flagged, "no CompassHeading with SensorState FieldDisturbed")
        t_f0, t_f1 = tl.t(flagged[0]), tl.t(flagged[-1])
        # Samples of the disturbance sent before the first flagged heading went out: the
        # detector raises on the 2nd sample over its thresholds; CompassHeading goes out at 10 Hz.
        raise_samples = sum(1 for t in disturbed_rows if t <= t_f0)
        # Samples after the disturbance's end before the last flagged heading: the flag clears
        # after 5 samples back under 0.7 of the thresholds.
        clear_samples = sum(1 for r in rows if t_d1 < float(r["t_s"]) <= t_f1)
        print(f"disturbance {t_d0:.2f}..{t_d1 + period:.2f} s (truth); FieldDisturbed "
              f"{t_f0:.2f}..{t_f1:.2f} s: raised after {raise_samples} disturbed samples, "
              f"last flagged heading {clear_samples} samples after the end")
        self.assertGreaterEqual(t_f0, t_d0, "flagged before the disturbance began")
        self.assertLessEqual(raise_samples, 4)
        self.assertGreaterEqual(t_f1, t_d1 - period, "cleared before the disturbance ended")
        self.assertLessEqual(clear_samples, 10)
        # Flagged only around the disturbance, Ok before and after; the heading is published
        # throughout (the measured one, degraded: there is no other heading source). The one
        # not-available heading allowed is the liveness frame, which goes out when no sample came
        # for 1.5 periods (gateway/pipeline/on_sample_tx.hpp): a stall of the loaded runner makes
        # one (it did, in a CI run four vcan tests at a time). So it must follow such a gap, be
        # rare, and carries no disturbance flag (it has no sample to flag).
        for h in heads:
            if tl.t(h) < t_d0 or tl.t(h) > t_f1:
                self.assertEqual(h.named["SensorState"], "Ok", f"at {tl.t(h):.2f} s")
        for prev, h in zip(heads, heads[1:]):
            if h["Heading"] is None:
                self.assertGreater(tl.t(h) - tl.t(prev), 1.2 * period,
                                   f"a not-available heading at {tl.t(h):.2f} s without a gap")
        missing = sum(1 for h in heads if h["Heading"] is None)
        self.assertLessEqual(missing, len(heads) // 20, f"{missing} of {len(heads)} not available")
        self.assertTrue(all(h.named["SensorState"] == "FieldDisturbed" for h in heads
                            if t_f0 <= tl.t(h) <= t_f1 and h["Heading"] is not None))

        dist = pages(tl.frames, "Disturbance")
        pre = [p for p in dist if tl.t(p) < t_d0]
        during = [p for p in dist if t_f0 <= tl.t(p) <= t_f1]
        post = [p for p in dist if tl.t(p) > t_f1 + 0.5]
        self.assertTrue(pre and during and post, (len(pre), len(during), len(post)))
        self.assertTrue(all(p.named["Disturbed"] == "No" for p in pre + post))
        self.assertTrue(all(p.named["Disturbed"] == "Yes" for p in during))
        # While disturbed, the page every 200 ms (else once a second).
        self.assertGreaterEqual(len(during), int((t_f1 - t_f0) / 0.2) - 1)
        self.assertEqual(pre[-1]["Disturbances"], 0)
        self.assertEqual(post[-1]["Disturbances"], 1)
        sigma_pre = pre[-1]["HeadingSigma"]
        sigma_peak = max(p["HeadingSigma"] for p in during)
        sigma_post = post[-1]["HeadingSigma"]
        dev = max(abs(p["MagnitudeDeviation"]) for p in during)
        print(f"HeadingSigma {sigma_pre:.2f} -> {sigma_peak:.2f} -> {sigma_post:.2f} deg; "
              f"magnitude deviation up to {dev:.2f} uT ({len(during)} pages while disturbed)")
        self.assertGreater(dev, 2.0)
        self.assertLess(sigma_pre, 0.5)
        # The deviation of ~4 uT on R = 20 uT may turn the heading by atan(4/20) = 11 deg.
        self.assertGreater(sigma_peak, 5.0)
        self.assertAlmostEqual(sigma_post, sigma_pre, delta=0.1)
        self._ok = True


if __name__ == "__main__":
    unittest.main(verbosity=2)
