"""End-to-end tests of compass-ctl: compass-sim -> compass-gateway -> vcan0 <- compass-ctl (and
the DBC-decoding client of tools/cgw_client.py as an independent observer).

Run inside tools/vcan-run (CTest does that: label vcan). Each class is one CTest test.
"""

import json
import os
import pty
import re
import select
import signal
import subprocess
import sys
import time
import unittest
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import harness  # noqa: E402
from harness import Env, wait_heading  # noqa: E402

ALPHA, BETA = 3.0, -2.0  # injected misalignment, degrees
FIELD = ["--horizontal", "20", "--vertical", "45"]
CTL = os.path.join(harness.BIN, "compass-ctl")


def sim_args(script, seed=7, alpha=ALPHA, beta=BETA, extra=()):
    return (["--protocol", "hmr3000", "--sentences", "xdr", "--rate", "10", "--seed", str(seed),
             "--alpha", str(alpha), "--beta", str(beta), "--noise-uT", "0.05", "--script", script]
            + FIELD + list(extra))


def ctl(*args, iface="vcan0", timeout=120):
    p = subprocess.run([CTL, "--can", iface, *args], capture_output=True, text=True,
                       timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def events(stdout):
    return [json.loads(line) for line in stdout.splitlines() if line.strip()]


def gateway_state(client):
    """CalibrationStatus and CalibrationResult after a RequestStatus."""
    client.collect(0.3)
    client.command("RequestStatus")
    s = client.wait_for(lambda d: d.name == "CalibrationStatus", 3)
    r = client.wait_for(lambda d: d.name == "CalibrationResult", 3)
    return s, r


def start_ctl_until(args, pattern, timeout=30, iface="vcan0"):
    """compass-ctl started in the background; returns it once a stdout line matches."""
    p = subprocess.Popen([CTL, "--can", iface, *args], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    lines = []
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        line = p.stdout.readline()
        if not line:
            break
        lines.append(line)
        if re.search(pattern, line):
            return p, lines
    p.kill()
    raise AssertionError(f"compass-ctl never printed {pattern!r}: {lines}")


class E2eCtlCalibrate(unittest.TestCase):
    """calibrate --commit --json reaches a committed calibration matching the injected angles;
    abort and Ctrl-C leave the old calibration active; the report."""

    def setUp(self):
        self.env = Env()
        self._ok = False

    def tearDown(self):
        self.env.close(keep_on_failure=not self._ok)

    def test_calibrate_commit_abort_sigint_and_report(self):
        env = self.env
        script = "hold 0 8; rotate 360 16; hold 0 4; rotate 360 40; hold 0 300"
        sim = env.sim(sim_args(script))
        # Every sample on the bus: the CompassFieldRaw cap (10 Hz by default) above the
        # compass's 10 Hz, so a line that comes early is not decimated away (docs/can-protocol.md
        # "When data messages are sent"); the offline check below needs the very same samples.
        env.gateway(sim.link, ["--protocol", "hmr3000", "--raw-field-rate", "50"])
        c = env.client
        self.assertIsNotNone(wait_heading(c, 10))

        # Abort with no calibration applied: back to Idle.
        self.assertEqual(c.command("StartCalibration", 60), "Ok")
        rc, out, err = ctl("abort")
        self.assertEqual(rc, 0, out + err)
        self.assertIn("AbortCalibration accepted", out)
        s, r = gateway_state(c)
        self.assertEqual(s.named["State"], "Idle")
        # Nothing left to abort: refused, explained, exit 4.
        rc, out, _ = ctl("abort")
        self.assertEqual(rc, 4)
        self.assertIn("there is no session to abort", out)
        self.assertIn("idle", out)

        # The calibration through compass-ctl, while the simulator turns 360 deg in 16 s.
        while time.monotonic() - sim.started < 7.5:
            time.sleep(0.1)
        report = os.path.join(env.dir, "report.svg")
        log_path = os.path.join(env.dir, "swing.log")
        with open(log_path, "w") as log:
            candump = subprocess.Popen(["candump", "-L", "vcan0"], stdout=log)
            time.sleep(0.3)
            rc, out, err = ctl("--json", "calibrate", "--commit", "--timeout", "60",
                               "--report", report)
            time.sleep(0.3)
            candump.terminate()
            candump.wait()
        self.assertEqual(rc, 0, out + err)
        ev = events(out)
        kinds = [e["event"] for e in ev]
        self.assertEqual(kinds[0], "ack")
        self.assertEqual(ev[0]["command"], "StartCalibration")
        self.assertTrue(ev[0]["success"])
        progress = [e for e in ev if e["event"] == "progress"]
        pct = [e["progress_pct"] for e in progress]
        self.assertGreaterEqual(len(progress), 8, pct)
        self.assertEqual(pct, sorted(pct))
        deciles = [int(p // 10) for p in pct]
        self.assertEqual(len(deciles), len(set(deciles)), "one event per 10 %")
        result = next(e for e in ev if e["event"] == "result")
        print("compass-ctl result:", result)
        self.assertEqual(result["quality"], "Good")
        self.assertEqual(result["state"], "Ready")
        self.assertLessEqual(abs(result["alpha_deg"] - ALPHA), 3 * result["sigma_alpha_deg"] + 0.002)
        self.assertLessEqual(abs(result["beta_deg"] - BETA), 3 * result["sigma_beta_deg"] + 0.002)
        commit_ack = [e for e in ev if e["event"] == "ack" and e["command"] == "CommitCalibration"]
        self.assertEqual(len(commit_ack), 1)
        self.assertTrue(commit_ack[0]["success"])
        committed = next(e for e in ev if e["event"] == "committed")
        self.assertAlmostEqual(committed["alpha_deg"], result["alpha_deg"], delta=0.0011)
        s, r = gateway_state(c)
        self.assertEqual(s.named["State"], "Committed")
        self.assertEqual(r.named["Active"], "Yes")
        alpha_committed = r["Alpha"]
        self.assertAlmostEqual(alpha_committed, result["alpha_deg"], delta=0.0011)

        # The mount monitor starts on the new calibration with no turning yet: status says so,
        # and adopt is refused with the monitor's state (the remount e2e adopts a real verdict).
        rc, out, err = ctl("--json", "status")
        self.assertEqual(rc, 0, out + err)
        mount = events(out)[0]["integrity"]["mount"]
        self.assertEqual(mount["state"], "Unknown", mount)
        self.assertIn("not enough turning yet", mount["words"])
        rc, out, err = ctl("adopt")
        self.assertEqual(rc, 4, out + err)
        self.assertIn("AdoptMonitorEstimate refused: the mount monitor has no verdict yet", out)
        self.assertRegex(out,
                         r"mount: not enough turning yet \(\d+° of the 1440° a verdict needs\)")
        s, r = gateway_state(c)
        self.assertEqual(s.named["State"], "Committed")
        self.assertAlmostEqual(r["Alpha"], alpha_committed, delta=0.0005)

        # The report: the figure's panels and the gateway's numbers in its table, and a PNG.
        rep = next(e for e in ev if e["event"] == "report")
        # The frames recorded from the StartCalibration ack until collecting ended are the
        # session's samples (one more or less at the end: the last frame and the status that
        # ends the collection leave in the same handler).
        self.assertLessEqual(abs(rep["samples"] - result["samples"]), 1, (rep, result))
        check_report(self, report, result)

        check_offline_calibration_of_the_log(self, log_path, env.calibration_file)

        # Ctrl-C (the terminal's ^C) during the second (slow) swing, with compass-ctl on a
        # terminal: the live screen, then AbortCalibration, exit 130, the old one active.
        pid, fd = pty.fork()
        if pid == 0:
            os.execv(CTL, [CTL, "--can", "vcan0", "calibrate", "--timeout", "60"])
        screen = read_pty_until(fd, r"sectors +([3-9]|1\d) of 16 pointed into", 40)
        check_progress_screen(self, screen)
        os.write(fd, b"\x03")
        rest = read_pty_until(fd, None, 20)
        _, status = os.waitpid(pid, 0)
        self.assertEqual(os.waitstatus_to_exitcode(status), 130, rest)
        self.assertIn("AbortCalibration accepted", rest)
        s, r = gateway_state(c)
        self.assertEqual(s.named["State"], "Committed")
        self.assertEqual(r.named["Active"], "Yes")
        self.assertAlmostEqual(r["Alpha"], alpha_committed, delta=0.0005)

        # compass-ctl abort of a running session with a calibration applied: back to Committed.
        self.assertEqual(c.command("StartCalibration", 60), "Ok")
        rc, out, _ = ctl("--json", "abort")
        self.assertEqual(rc, 0, out)
        self.assertTrue(events(out)[0]["success"])
        s, r = gateway_state(c)
        self.assertEqual(s.named["State"], "Committed")
        self.assertAlmostEqual(r["Alpha"], alpha_committed, delta=0.0005)
        self._ok = True


def read_pty_until(fd, pattern, timeout):
    """Text from a pty master until `pattern` matches (None: until the child closes it)."""
    data = b""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        r, _, _ = select.select([fd], [], [], max(0.0, deadline - time.monotonic()))
        if not r:
            break
        try:
            chunk = os.read(fd, 65536)
        except OSError:
            break
        if not chunk:
            break
        data += chunk
        if pattern and re.search(pattern, data.decode("utf-8", "replace")):
            return data.decode("utf-8", "replace")
    text = data.decode("utf-8", "replace")
    if pattern:
        raise AssertionError(f"never saw {pattern!r} on the terminal: {text[-2000:]!r}")
    return text


def check_progress_screen(test, text):
    """The calibrate screen on a terminal: redrawn in place, bar, advice, rose."""
    screens = re.split(r"\x1b\[\d+F\x1b\[J", text)
    test.assertGreaterEqual(len(screens), 4, "the screen is redrawn in place")
    last = screens[-1]
    print("calibrate screen:\n" + last)
    test.assertIn("state      collecting samples", last)
    test.assertRegex(last, r"progress   \[[█░]{30}\] +\d+ %")
    test.assertRegex(last, r"only \d+° of the circle covered — keep turning")
    test.assertRegex(last, r"time left  \d+ s")
    rose = last[last.index("pointed into"):]
    test.assertEqual(rose.count("◉"), 1, "the current heading's sector")
    covered = int(re.search(r"sectors +(\d+) of 16", last).group(1))
    test.assertEqual(rose.count("●"), covered - 1)
    test.assertIn("\x1b[32m", last, "colours on a terminal")


def check_report(test, path, result):
    root = ET.parse(path).getroot()
    texts = ["".join(t.itertext()) for t in root.iter() if t.tag.endswith("text")]
    joined = "\n".join(texts)
    for panel in ("Z against X", "Z against Y", "Components before compensation",
                  "Components after compensation", "Z before and after (own scale)", "Result",
                  "Against heading, before (sensor frame)", "Against heading, after (body frame)",
                  "Body Y against X, ellipse",
                  "Deviation, residual", "gateway reason"):
        test.assertIn(panel, joined)
    test.assertIn(f"{result['alpha_deg']:.3f}\u00b0, {result['beta_deg']:.3f}\u00b0", joined)
    png = path[:-4] + ".png"
    subprocess.run(["rsvg-convert", "-o", png, path], check=True)
    with open(png, "rb") as f:
        head = f.read(24)
    test.assertEqual(head[:8], b"\x89PNG\r\n\x1a\n")
    width, height = int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")
    test.assertEqual(width, 1400)
    test.assertGreater(height, 1800)  # five rows of panels
    return png


def check_offline_calibration_of_the_log(test, log_path, calibration_file):
    """compass-calibrate on the candump -L log: the gateway's samples are the CompassFieldRaw
    frames from the StartCalibration ack on (the session takes the next sample, which is also
    the next frame), as many as the committed file says; given exactly those, the offline
    estimate equals the gateway's full-precision one."""
    with open(calibration_file) as f:
        payload = json.load(f)["payload"]
    with open(log_path) as f:
        lines = f.read().splitlines()
    start = next(i for i, line in enumerate(lines)
                 if re.search(r" 540#01[0-9A-F]{2}00", line))
    # A CompassFieldRaw sent at the nominal period without a fresh sample says "not available"
    # (0x7FFF in X, Y and Z): not a session sample, and compass-calibrate skips it too. On a busy
    # machine (the suite next to a build) such a frame falls inside the session now and then.
    def is_sample(line):
        data = line.split("#", 1)[1]
        return all(data[i:i + 4].upper() != "FF7F" for i in (0, 4, 8))

    raw = [line for line in lines[start + 1:]
           if " 520#" in line and is_sample(line)][:payload["samples"]]
    test.assertEqual(len(raw), payload["samples"])
    same = log_path + ".session"
    with open(same, "w") as f:
        f.write("\n".join(raw) + "\n")
    calibrate = os.path.join(harness.BIN, "compass-calibrate")
    p = subprocess.run([calibrate, same], capture_output=True, text=True, check=True)
    j = json.loads(p.stdout)
    print(f"offline from the log: alpha {j['alpha_deg']:.9f} beta {j['beta_deg']:.9f}; gateway "
          f"file: alpha {payload['alpha_deg']:.9f} beta {payload['beta_deg']:.9f}")
    test.assertEqual(j["samples"], payload["samples"])
    test.assertAlmostEqual(j["alpha_deg"], payload["alpha_deg"], delta=1e-6)
    test.assertAlmostEqual(j["beta_deg"], payload["beta_deg"], delta=1e-6)
    # The whole log (holds before and after included), with a plot, auto-detected.
    plot = log_path + ".svg"
    p = subprocess.run([calibrate, log_path, "--plot", plot], capture_output=True, text=True)
    test.assertEqual(p.returncode, 0, p.stderr)
    whole = json.loads(p.stdout)
    test.assertGreater(whole["samples"], payload["samples"])
    test.assertLessEqual(abs(whole["alpha_deg"] - ALPHA), 3 * whole["sigma_alpha_deg"] + 0.002)
    test.assertLessEqual(abs(whole["beta_deg"] - BETA), 3 * whole["sigma_beta_deg"] + 0.002)
    test.assertTrue(ET.parse(plot).getroot().tag.endswith("svg"))


class E2eCtlStatus(unittest.TestCase):
    """status: exit 0 healthy, 1 not seen, 3 fault, the integrity lines; adopt refused without a
    calibration; watch through a pty."""

    def setUp(self):
        self.env = Env()
        self._ok = False

    def tearDown(self):
        self.env.close(keep_on_failure=not self._ok)

    def test_status_exit_codes_and_watch_on_a_terminal(self):
        env = self.env
        # No gateway at all yet.
        t0 = time.monotonic()
        rc, out, _ = ctl("status", "--timeout", "2")
        self.assertEqual(rc, 1, out)
        self.assertGreaterEqual(time.monotonic() - t0, 2.0)
        self.assertIn("not seen (waited 2.", out)

        sim = env.sim(sim_args("rotate 360 36; hold 0 300"))
        env.gateway(sim.link, ["--protocol", "hmr3000", "--no-data-timeout", "1.0"])
        self.assertIsNotNone(wait_heading(env.client, 10))
        rc, out, err = ctl("status")
        print(out)
        self.assertEqual(rc, 0, out + err)
        self.assertIn("healthy", out)
        self.assertIn("sensor:           ok", out)
        self.assertIn("mount:            not monitored (no calibration with a swing", out)
        rc, out, _ = ctl("--json", "status")
        self.assertEqual(rc, 0)
        j = events(out)[0]
        self.assertEqual(j["health"], "healthy")
        self.assertEqual(j["calibration_state"], "Idle")
        self.assertEqual(j["calibration_file"], "Missing")
        self.assertEqual(j["integrity"]["mount"]["state"], "NoReference")
        self.assertFalse(j["integrity"]["disturbance"]["disturbed"])
        # Nothing to adopt without a calibration: refused, exit 4.
        rc, out, _ = ctl("adopt")
        self.assertEqual(rc, 4, out)
        self.assertIn("no calibration is applied", out)
        # Another node: not seen.
        rc, out, _ = ctl("--node-id", "3", "status", "--timeout", "2")
        self.assertEqual(rc, 1, out)

        check_watch_on_a_pty(self)

        # The sensor goes away: the gateway reports it, status exits 3 and says why.
        env.sims[0].stop()
        self.assertIsNotNone(env.client.wait_for(
            lambda d: d.name == "GatewayHealth" and d.named["SensorState"] != "Ok", 10))
        rc, out, _ = ctl("status")
        self.assertEqual(rc, 3, out)
        self.assertIn("FAULT", out)
        self.assertRegex(out, r"fault: +sensor: (disconnected|no data)")
        self._ok = True


def check_watch_on_a_pty(test):
    """compass-ctl watch on a terminal redraws its table in place."""
    pid, fd = pty.fork()
    if pid == 0:
        os.execv(CTL, [CTL, "--can", "vcan0", "watch", "--duration", "4"])
    text = read_pty_until(fd, None, 15)
    _, status = os.waitpid(pid, 0)
    test.assertEqual(os.waitstatus_to_exitcode(status), 0)
    redraws = re.findall(r"\x1b\[(\d+)F\x1b\[J", text)
    test.assertGreaterEqual(len(redraws), 8, "the table is redrawn in place several times")
    screens = re.split(r"\x1b\[\d+F\x1b\[J", text)
    last = screens[-1]
    print("last watch screen:\n" + last)
    test.assertIn("heading", last)
    m = re.search(r"heading +(\d+\.\d+)°.*\[(\d+\.\d) Hz\]", last)
    test.assertIsNotNone(m, last)
    test.assertAlmostEqual(float(m.group(2)), 10.0, delta=2.5)
    test.assertRegex(last, r"field +x -?\d+\.\d+")
    test.assertRegex(last, r"drops +kernel rx \d+, over budget \d+")
    # Each redraw moves up over the screen before it, which may be a line shorter than the next
    # (a row appears with its message's first frame). Comparing the last redraw with the last
    # screen failed when that row came just before the end.
    for k, up in enumerate(redraws):
        test.assertEqual(int(up), screens[k].count("\n"), f"redraw {k} moved up over the old table")


class E2eCtlRetry(unittest.TestCase):
    """A missing ack: the first GatewayCommandAck is dropped by a bridge between the gateway's
    interface and the tool's, so compass-ctl must resend with the same sequence number."""

    def setUp(self):
        self.env = Env()
        self._ok = False
        self.bridge = None

    def tearDown(self):
        if self.bridge:
            self.bridge.kill()
            self.bridge.wait()
        self.env.close(keep_on_failure=not self._ok)

    def bridge_dropping(self, n):
        if self.bridge:
            self.bridge.kill()
            self.bridge.wait()
        self.bridge = subprocess.Popen(
            [sys.executable, os.path.join(os.path.dirname(__file__), "ack_dropper.py"), "vcan0",
             "vcan1", "540", str(n)], stdout=subprocess.PIPE, text=True)
        self.assertEqual(self.bridge.stdout.readline().strip(), "ready")

    def test_missing_ack_is_retried_with_the_same_sequence(self):
        env = self.env
        sim = env.sim(sim_args("hold 0 300"))
        gw = env.gateway(sim.link, ["--protocol", "hmr3000"])
        self.assertIsNotNone(wait_heading(env.client, 10))

        self.bridge_dropping(1)
        rc, out, err = ctl("--json", "declination", "5.25", iface="vcan1")
        self.assertEqual(rc, 0, out + err)
        ack = events(out)[0]
        self.assertEqual(ack["attempts"], 2)
        self.assertEqual(ack["result"], "Ok")
        self.assertIn("earlier acks lost", ack["words"])
        self.assertIn("dropped ack", self.bridge.stdout.readline())
        # The gateway answered the same command (opcode 7) and sequence twice.
        seqs = re.findall(r"command: opcode 7 seq (\d+) -> result 0", gw.log_text())
        self.assertEqual(len(seqs), 2, seqs)
        self.assertEqual(seqs[0], seqs[1])
        self.assertEqual(int(seqs[0]), ack["sequence"])

        # A StartCalibration whose ack is lost: the retry is refused (the first attempt was
        # taken), which compass-ctl recognises from the state the gateway reports.
        self.bridge_dropping(1)
        p, lines = start_ctl_until(["--json", "calibrate", "--no-commit", "--timeout", "60"],
                                   r'"event":"ack"', iface="vcan1")
        ack = json.loads(lines[-1])
        self.assertEqual(ack["command"], "StartCalibration")
        self.assertEqual(ack["attempts"], 2)
        self.assertEqual(ack["result"], "RejectedInState")
        self.assertTrue(ack["success"], ack)
        self.assertIn("taken on an earlier attempt", ack["words"])
        p.send_signal(signal.SIGINT)
        rest, _ = p.communicate(timeout=20)
        self.assertEqual(p.returncode, 130, rest)
        s, _ = gateway_state(env.client)
        self.assertEqual(s.named["State"], "Idle")
        self._ok = True


if __name__ == "__main__":
    unittest.main()
