"""End-to-end tests of compass-gateway's NMEA 2000 profile: compass-sim -> compass-gateway
--profile nmea2000 -> vcan0 <- third-party decoders (canboatjs through tools/n2k/decode-candump.js,
canmatrix with the shipped NMEA 2000 DBC through n2k_client.py) and a second address claimant
(tests/can/netmgmt/claimant.py).

Run inside tools/vcan-run (CTest does that: label vcan). Each test class is one CTest test
(selected with its name as argument), in its own UML instance.
"""

import csv
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import harness  # noqa: E402
from harness import angle_diff_deg  # noqa: E402
from n2k_client import N2kClient, name_fields, parse_id  # noqa: E402

SOURCE_DIR = harness.SOURCE_DIR
DECODER = os.path.join(SOURCE_DIR, "tools", "n2k", "decode-candump.js")
CLAIMANT = os.path.join(SOURCE_DIR, "tests", "can", "netmgmt", "claimant.py")
N2K_DBC = os.path.join(SOURCE_DIR, "dbc", "compass_gateway_nmea2000.dbc")

GW_ADDRESS = 35
TOOL = 249
FAST_PACKET_PGNS = {126996, 126464}
DECLINATION = 2.5
# docs/nmea2000.md "Requests (59904)": the lists 126464 carries.
TRANSMIT_PGNS = [59392, 60928, 61184, 65281, 65282, 65285, 65286, 65288, 126464, 126993,
                 126996, 127250, 127251, 127257, 127258]
RECEIVE_PGNS = [59392, 59904, 60928, 61184]
FIELD = ["--horizontal", "20", "--vertical", "45"]  # uT: R = 20 uT for a level swing


# --- processes and logs -----------------------------------------------------------------------

class Candump:
    """`candump -L vcan0 > FILE` for the whole scenario."""

    def __init__(self, path):
        self.path = path
        self.out = open(path, "w")
        self.proc = subprocess.Popen(["candump", "-L", "vcan0"], stdout=self.out,
                                     stderr=subprocess.DEVNULL)
        time.sleep(0.3)  # bound before anything is sent

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.out.close()

    def frames(self):
        """[(t, can_id, data)] of every frame logged so far."""
        if not self.out.closed:
            self.out.flush()
        return parse_candump(self.path)


def parse_candump(path):
    out = []
    with open(path) as f:
        for line in f:
            m = re.match(r"^\((\d+\.\d+)\)\s+\S+\s+([0-9A-Fa-f]+)#([0-9A-Fa-f]*)\s*$", line)
            if m:
                out.append((float(m.group(1)), int(m.group(2), 16),
                            bytes.fromhex(m.group(3)), line.rstrip("\n")))
    return out


def decode_with_canboatjs(path):
    res = subprocess.run(["node", DECODER, path], capture_output=True, text=True, timeout=120)
    if res.returncode != 0:
        raise RuntimeError(f"decode-candump.js failed ({res.returncode}): {res.stderr}")
    return [json.loads(line) for line in res.stdout.splitlines() if line.strip()]


def align_single_frames(raw, decoded):
    """Pairs every decoded single-frame PGN with its candump line (canboatjs's output has no
    time): both lists in the same order, fast packets left out. Returns [(t, decoded)] or raises
    when the two sequences do not agree frame by frame."""
    lines = [(t, cid) for t, cid, _, _ in raw if parse_id(cid)[1] not in FAST_PACKET_PGNS]
    decs = [d for d in decoded if d.get("pgn") not in FAST_PACKET_PGNS]
    if len(lines) != len(decs):
        raise AssertionError(f"{len(lines)} single-frame lines, {len(decs)} decoded")
    out = []
    for (t, cid), d in zip(lines, decs):
        _, pgn, src, _ = parse_id(cid)
        if (pgn, src) != (d["pgn"], d["src"]):
            raise AssertionError(f"alignment lost at {t}: {pgn}/{src} vs {d}")
        out.append((t, d))
    return out


class TruthTail(threading.Thread):
    """Follows the simulator's truth CSV while it is written and notes when each row appeared
    (CLOCK_REALTIME, the clock of candump's timestamps). The simulator writes row i at
    origin + t_s exactly (its clock is paced), so origin = min(seen - t_s) up to the smallest
    write-to-read delay (a few ms)."""

    def __init__(self, path):
        super().__init__(daemon=True)
        self.path = path
        self.rows = []  # (seen, dict)
        self._done = threading.Event()
        self.start()

    def run(self):
        header = None
        pending = ""
        with open(self.path) as f:
            while True:
                chunk = f.read()
                now = time.time()
                if chunk:
                    pending += chunk
                    *lines, pending = pending.split("\n")
                    for line in lines:
                        if header is None:
                            header = next(csv.reader([line]))
                            continue
                        values = next(csv.reader([line]))
                        self.rows.append((now, dict(zip(header, values))))
                elif self._done.is_set():
                    return
                else:
                    time.sleep(0.002)

    def stop(self):
        self._done.set()
        self.join(5)

    def table(self):
        """[(realtime, t_s, row)] with the realtime of each row reconstructed from its t_s."""
        rows = list(self.rows)
        origin = min(seen - float(r["t_s"]) for seen, r in rows)
        return [(origin + float(r["t_s"]), float(r["t_s"]), r) for _, r in rows]

    def sim_time(self):
        return float(self.rows[-1][1]["t_s"]) if self.rows else -1.0

    def wait_sim_time(self, t, timeout=30.0):
        deadline = time.monotonic() + timeout
        while self.sim_time() < t:
            if time.monotonic() > deadline:
                raise AssertionError(f"simulated time did not reach {t} s")
            time.sleep(0.05)


class N2kEnv:
    """One scenario's processes and files; everything is torn down by close()."""

    def __init__(self):
        self.dir = tempfile.mkdtemp(prefix="cgw-e2e-n2k-")
        self.calibration_file = os.path.join(self.dir, "calibration.json")
        self.address_file = os.path.join(self.dir, "nmea2000.address")
        self.sims, self.gateways, self.dumps, self.claimants, self.tails, self.clients = \
            [], [], [], [], [], []

    def candump(self, name="candump"):
        d = Candump(os.path.join(self.dir, f"{name}.log"))
        self.dumps.append(d)
        return d

    def sim(self, args, name="sim", tail=False):
        s = harness.Sim(self.dir, args, name)
        self.sims.append(s)
        if tail:
            t = TruthTail(s.truth)
            self.tails.append(t)
            return s, t
        return s

    def gateway(self, serial_link, args=(), name="gateway"):
        g = harness.Gateway(self.dir, serial_link,
                            ["--profile", "nmea2000", "--protocol", "hmr3000",
                             "--calibration-file", self.calibration_file] + list(args), name)
        self.gateways.append(g)
        return g

    def claimant(self, args, name="claimant"):
        log = os.path.join(self.dir, f"{name}.jsonl")
        err = open(os.path.join(self.dir, f"{name}.stderr"), "w")
        p = subprocess.Popen(["/usr/bin/python3", CLAIMANT, "--iface", "vcan0", "--log", log]
                             + list(args), stdout=subprocess.DEVNULL, stderr=err)
        err.close()  # the child has its own descriptor
        c = {"proc": p, "log": log}
        self.claimants.append(c)
        return c

    def client(self, **kw):
        c = N2kClient("vcan0", N2K_DBC, **kw)
        self.clients.append(c)
        return c

    @staticmethod
    def stop_claimant(c):
        if c["proc"].poll() is None:
            c["proc"].send_signal(signal.SIGTERM)
            try:
                c["proc"].wait(5)
            except subprocess.TimeoutExpired:
                c["proc"].kill()
                c["proc"].wait()

    def close(self, keep_on_failure=False):
        for g in self.gateways:
            g.stop()
        for c in self.claimants:
            self.stop_claimant(c)
        for s in self.sims:
            s.stop()
        for t in self.tails:
            t.stop()
        for d in self.dumps:
            d.stop()
        for c in self.clients:
            c.close()
        if keep_on_failure:
            print(f"(kept {self.dir} for inspection)")
            for g in self.gateways:
                print(f"--- {g.logpath} (tail)")
                with open(g.logpath) as f:
                    print("".join(f.readlines()[-40:]))
        else:
            shutil.rmtree(self.dir, ignore_errors=True)


def gateway_name(gw, timeout=10.0):
    """The NAME the gateway prints in its start-up line."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        m = re.search(r"NAME ([0-9A-F]{16})", gw.log_text())
        if m:
            return int(m.group(1), 16)
        time.sleep(0.05)
    raise AssertionError("no NAME in the gateway's start-up log")


def wait_log(gw, text, timeout):
    deadline = time.monotonic() + timeout
    while text not in gw.log_text():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.05)
    return True


def read_claimant_log(c):
    with open(c["log"]) as f:
        return [json.loads(line) for line in f if line.strip()]


def claims_of(raw, name):
    """[(t, source)] of the 60928 frames carrying NAME `name`."""
    out = []
    for t, cid, data, _ in raw:
        _, pgn, src, _ = parse_id(cid)
        if pgn == 60928 and len(data) == 8 and int.from_bytes(data, "little") == name:
            out.append((t, src))
    return out


def frames_of_pgn(raw, pgn):
    return [(t, parse_id(cid)[2], data) for t, cid, data, _ in raw if parse_id(cid)[1] == pgn]


def sim_args(script, alpha=0.0, beta=0.0, noise=0.01):
    return (["--protocol", "hmr3000", "--sentences", "xdr", "--rate", "10", "--seed", "7",
             "--alpha", str(alpha), "--beta", str(beta), "--noise-uT", str(noise),
             "--start-on-open", "--script", script] + FIELD)


def cansend(frame):
    subprocess.run(["cansend", "vcan0", frame], check=True, timeout=10)


# --- 1. canboatjs decodes everything, values against the simulator's truth ----------------------

class E2eN2kCanboatjs(unittest.TestCase):
    """The whole candump -L log of a run is decoded by canboatjs (no undecoded line), and the
    decoded values are checked against the simulator's truth. Misalignment 0 so that the
    gateway's uncompensated output equals the carrier truth (heading_true_deg, pitch_deg,
    roll_deg of the truth CSV: the carrier's heading from magnetic north; the simulator has no
    declination)."""

    HOLD_S = 3.0  # hold at 350 deg, then a slow turn through north at 10 deg/s
    SCRIPT = "hold 350 3; rotate 360 36; hold 350 300"
    RATE_DEG_S = 10.0

    def setUp(self):
        self.env = N2kEnv()
        self._ok = False

    def tearDown(self):
        self.env.close(keep_on_failure=not self._ok)

    def run_capture(self, gw_args, capture_s, during=None):
        env = self.env
        dump = env.candump()
        sim, tail = env.sim(sim_args(self.SCRIPT), tail=True)
        gw = env.gateway(sim.link, gw_args)
        name = gateway_name(gw)
        self.assertTrue(wait_log(gw, "source address 35 claimed", 10), "no address claimed")
        if during:
            during(tail)
        tail.wait_sim_time(capture_s, timeout=capture_s + 20)
        self.assertEqual(gw.stop(), 0)
        time.sleep(0.2)
        dump.stop()
        tail.stop()
        raw = parse_candump(dump.path)
        decoded = decode_with_canboatjs(dump.path)
        undecoded = [d["undecoded"] for d in decoded if "undecoded" in d]
        self.assertEqual(undecoded, [], "canboatjs left lines undecoded")
        return name, raw, decoded, align_single_frames(raw, decoded), tail.table()

    def match_samples(self, heads, truth, expected_offset_deg=0.0):
        """Maps each 127250 (t, sid, heading_deg) to the truth row of the sample it carries.

        Frames of one sample share a SID that advances by one per sample, so the k-th sample
        since the first frame is row (k + k0) of the truth for one k0. The k0 is the one for
        which every frame went out after its row was written and at most 0.5 s later (127250
        carries the latest sample at its 10 Hz tick) and the headings agree best. Returns
        (truth row index per frame, errors in deg, latencies in s)."""
        n, seq = 0, []
        prev = None
        for t, sid, h in heads:
            if prev is not None:
                n += (sid - prev) % 253
            prev = sid
            seq.append((n, t, h))
        best = None
        for k0 in range(-len(truth), len(truth)):
            idx = [k + k0 for k, _, _ in seq]
            if min(idx) < 0 or max(idx) >= len(truth):
                continue
            lat = [t - truth[i][0] for i, (_, t, _) in zip(idx, seq)]
            # A stall of the loaded host (UML, UBSan) can hold one frame, or the simulator's
            # truth timestamp, past these bounds: a few outliers are allowed (this mapping
            # once failed the whole test on one), the headings still decide.
            outliers = sum(1 for x in lat if x < -0.02 or x > 0.5)
            if outliers > max(2, len(seq) // 50):
                continue
            err = [angle_diff_deg(h, float(truth[i][2]["heading_true_deg"]) + expected_offset_deg)
                   for i, (_, _, h) in zip(idx, seq)]
            worst = max(abs(e) for e in err)
            if best is None or (outliers, worst) < (best[0], best[1]):
                best = (outliers, worst, idx, err, lat)
        self.assertIsNotNone(best, "no consistent mapping of 127250 samples to truth rows")
        _, _, idx, err, lat = best
        return idx, err, lat

    def heading_frames(self, aligned, src=GW_ADDRESS):
        return [(t, d) for t, d in aligned if d["pgn"] == 127250 and d["src"] == src]

    def test_magnetic_heading_and_every_pgn_against_the_truth(self):
        def requests(tail):
            tail.wait_sim_time(1.0)
            self.t_requests = time.time()
            cansend("18EA23F9#14F001")  # 126996 Product Information, to 35
            cansend("18EA23F9#00EE01")  # 126464 PGN lists, to 35
            cansend("18EAFFF9#00EE00")  # 60928 Address Claim, global
            cansend("18EA23F9#05F801")  # 129029 GNSS Position: not ours -> NAK

        name, raw, decoded, aligned, truth = self.run_capture(
            ["--declination", str(DECLINATION)], capture_s=8.5, during=requests)

        # Address claim, as canboatjs reads the NAME.
        claims = [(t, d) for t, d in aligned if d["pgn"] == 60928 and d["src"] == GW_ADDRESS]
        self.assertGreaterEqual(len(claims), 2, "claim at start and one answering the request")
        f = claims[0][1]["fields"]
        nf = name_fields(name)
        self.assertEqual(f["manufacturerCode"], 2046)
        self.assertEqual(f["industryGroup"], "Marine Industry")
        self.assertEqual(f["arbitraryAddressCapable"], "Yes")
        self.assertEqual(f["deviceClass"], "Steering and Control surfaces")  # class 40
        self.assertEqual(f["deviceFunction"], 160)  # Heading Sensors
        self.assertEqual(f["uniqueNumber"], nf["unique_number"])
        self.assertEqual(claims[0][1]["dst"], 255)
        self.assertTrue(any(t > self.t_requests for t, _ in claims[1:]),
                        "no claim answering the global request for 60928")
        # Nothing but claims before the 250 ms of the first claim are over.
        t_claim = claims[0][0]
        first_data = min(t for t, d in aligned if d["src"] == GW_ADDRESS and d["pgn"] != 60928)
        self.assertGreaterEqual(first_data - t_claim, 0.245, "data sent within 250 ms of the claim")

        # 127250 Vessel Heading against the truth.
        heads = self.heading_frames(aligned)
        self.assertGreater(len(heads), 60)
        for _, d in heads:
            self.assertEqual(d["fields"]["reference"], "Magnetic")
            self.assertAlmostEqual(d["fields"]["variation"], math.radians(DECLINATION), delta=6e-5)
            self.assertNotIn("deviation", d["fields"])  # not known: not available
        with_h = [(t, d["fields"]["sid"], math.degrees(d["fields"]["heading"]))
                  for t, d in heads if "heading" in d["fields"]]
        self.assertGreater(len(with_h), 55, "too few 127250 with a heading")
        rows, err, lat = self.match_samples(with_h, truth)
        print(f"127250: {len(with_h)} headings, error vs truth max {max(map(abs, err)):.3f} deg, "
              f"latency {min(lat) * 1e3:.0f}..{max(lat) * 1e3:.0f} ms")
        self.assertLess(max(abs(e) for e in err), 0.2)
        # The turn went through north (350 -> 0 -> 45): values on both sides of the wrap.
        hs = [h for _, _, h in with_h]
        self.assertTrue(any(h > 340 for h in hs) and any(10 < h < 90 for h in hs), hs)

        # SIDs: the 127251 of one tick carries the 127250's SID (127257 runs on its own 1 Hz
        # schedule; its SID is checked below against the 127250 that carried the same sample).
        rates = [(t, d) for t, d in aligned if d["pgn"] == 127251 and d["src"] == GW_ADDRESS]
        atts = [(t, d) for t, d in aligned if d["pgn"] == 127257 and d["src"] == GW_ADDRESS]
        sid_pairs = 0
        head_times = [t for t, _ in heads] + [float("inf")]
        for (t, d), t_next in zip(heads, head_times[1:]):
            if "sid" not in d["fields"]:
                continue
            same_tick = [r for tr, r in rates if t <= tr < t_next]
            self.assertEqual(len(same_tick), 1, f"no single 127251 after the 127250 at {t}")
            self.assertEqual(same_tick[0]["fields"].get("sid"), d["fields"]["sid"])
            sid_pairs += 1
        self.assertGreater(sid_pairs, 55)

        # 127251 Rate of Turn: 10 deg/s once the turn is steady, ~0 while holding. A frame's
        # sample is the one of the 127250 with its SID (SIDs repeat only every 25 s).
        def row_for(sid, t):
            cand = [i for (tt, s), i in zip([(x[0], x[1]) for x in with_h], rows)
                    if s == sid and abs(tt - t) < 1.0]
            return truth[cand[0]] if cand else None

        steady, holding = [], []
        for t, d in rates:
            fld = d["fields"]
            if "rate" not in fld or "sid" not in fld:
                continue
            row = row_for(fld["sid"], t)
            if row is None:
                continue
            ts = row[1]
            rate = math.degrees(fld["rate"])
            if ts >= self.HOLD_S + 1.0:
                steady.append(rate)
            elif 1.0 <= ts <= self.HOLD_S:
                holding.append(rate)
        print(f"127251: steady {min(steady):.3f}..{max(steady):.3f} deg/s ({len(steady)}), "
              f"holding {min(holding):+.3f}..{max(holding):+.3f} deg/s ({len(holding)})")
        self.assertGreater(len(steady), 25)
        self.assertGreater(len(holding), 10)
        # The rate is the least-squares slope over the samples of 0.5 s, timed by their arrival
        # at the gateway: under UML on a loaded machine (parallel tests, a build beside them)
        # the arrival jitters by tens of ms (a stalled process reads several lines at once),
        # which moves single values by up to ~4 deg/s at 10 deg/s (seen once). So the check is
        # on the distribution: the median within 0.5 deg/s, the mean within 0.4, none off by
        # 6 or more — a wrap, sign or unit error is off by far more (20 deg/s for a sign,
        # hundreds for a bad unwrap at north, 57x for degrees sent as radians).
        for label, values, expect in (("steady", steady, self.RATE_DEG_S),
                                      ("holding", holding, 0.0)):
            errs = sorted(abs(r - expect) for r in values)
            self.assertLess(errs[len(errs) // 2], 0.5, f"{label}: {errs}")
            self.assertLess(abs(sum(values) / len(values) - expect), 0.4, f"{label}: {values}")
            self.assertLess(errs[-1], 6.0, f"{label}: {errs}")

        # 127257 Attitude: yaw = heading (-pi..pi), pitch and roll of the level carrier.
        self.assertGreaterEqual(len(atts), 5)
        checked = 0
        for t, a in atts:
            fld = a["fields"]
            if "yaw" not in fld:
                continue
            self.assertLessEqual(abs(fld["yaw"]), math.pi)
            row = row_for(fld["sid"], t)
            self.assertIsNotNone(row, f"127257 at {t} carries no sample of a 127250")
            same = [h for tt, s, h in with_h if s == fld["sid"] and abs(tt - t) < 1.0]
            self.assertLess(abs(angle_diff_deg(math.degrees(fld["yaw"]), same[0])), 0.012,
                            "yaw and heading of one sample differ")
            self.assertLess(abs(angle_diff_deg(math.degrees(fld["yaw"]),
                                               float(row[2]["heading_true_deg"]))), 0.2)
            self.assertLess(abs(math.degrees(fld["pitch"]) - float(row[2]["pitch_deg"])), 0.2)
            self.assertLess(abs(math.degrees(fld["roll"]) - float(row[2]["roll_deg"])), 0.2)
            checked += 1
        self.assertGreaterEqual(checked, 5)
        self.assertTrue(any(a["fields"].get("yaw", 0) < 0 for _, a in atts),
                        "a heading of 350 deg is a negative yaw")

        # 127258 Magnetic Variation: the configured declination, source Manual.
        var = [d for _, d in aligned if d["pgn"] == 127258 and d["src"] == GW_ADDRESS]
        self.assertGreaterEqual(len(var), 5)
        for d in var:
            self.assertEqual(d["fields"]["source"], "Manual")
            self.assertAlmostEqual(d["fields"]["variation"], math.radians(DECLINATION), delta=6e-5)

        # Answers to the requests (fast packets: not in `aligned`).
        info = [d for d in decoded if d.get("pgn") == 126996]
        self.assertEqual(len(info), 1, info)
        self.assertEqual(info[0]["src"], GW_ADDRESS)
        self.assertEqual(info[0]["fields"]["modelId"], "compass-gateway")
        self.assertTrue(info[0]["fields"]["softwareVersionCode"].startswith("compass-gateway"))
        self.assertEqual(info[0]["fields"]["modelSerialCode"], str(nf["unique_number"]))
        self.assertEqual(info[0]["fields"]["certificationLevel"], "Level B")  # docs/nmea2000.md
        lists = {d["fields"]["functionCode"]: d for d in decoded if d.get("pgn") == 126464}
        self.assertEqual(set(lists), {"Transmit PGN list", "Receive PGN list"})
        for d in lists.values():
            self.assertEqual((d["src"], d["dst"]), (GW_ADDRESS, TOOL))
        # docs/nmea2000.md lists both, sorted. canboatjs 3.20 reads a list to the end of the last
        # frame: entries past ours are its padding artefacts (0 or 65535).
        for fn, expect in (("Transmit PGN list", TRANSMIT_PGNS), ("Receive PGN list", RECEIVE_PGNS)):
            got = [e["pgn"] for e in lists[fn]["fields"]["list"]]
            self.assertEqual(got[:len(expect)], expect, fn)
            self.assertTrue(set(got[len(expect):]) <= {0, 65535}, f"{fn}: {got}")
        sent = {parse_id(cid)[1] for _, cid, _, _ in raw if parse_id(cid)[2] == GW_ADDRESS}
        self.assertLessEqual(sent, set(TRANSMIT_PGNS),
                             "the gateway sent PGNs its transmit list does not name")
        naks = [d for _, d in aligned if d["pgn"] == 59392]
        self.assertEqual(len(naks), 1, naks)
        self.assertEqual((naks[0]["src"], naks[0]["dst"]), (GW_ADDRESS, TOOL))
        self.assertEqual(naks[0]["fields"]["control"], "NAK")
        self.assertEqual(naks[0]["fields"]["pgn"], 129029)
        self._ok = True

    def test_true_heading(self):
        _, raw, decoded, aligned, truth = self.run_capture(
            ["--heading-reference", "true", "--declination", str(DECLINATION)], capture_s=7.0)
        heads = self.heading_frames(aligned)
        self.assertGreater(len(heads), 45)
        for _, d in heads:
            self.assertEqual(d["fields"]["reference"], "True")
            self.assertAlmostEqual(d["fields"]["variation"], math.radians(DECLINATION), delta=6e-5)
        with_h = [(t, d["fields"]["sid"], math.degrees(d["fields"]["heading"]))
                  for t, d in heads if "heading" in d["fields"]]
        self.assertGreater(len(with_h), 40)
        _, err, _ = self.match_samples(with_h, truth, expected_offset_deg=DECLINATION)
        print(f"127250 (true): error vs magnetic truth + {DECLINATION} deg: "
              f"max {max(map(abs, err)):.3f} deg")
        self.assertLess(max(abs(e) for e in err), 0.2)
        # While holding at 350 magnetic the true heading is 352.5 (no time alignment involved).
        hold = [h for t, s, h in with_h[:15]]
        self.assertTrue(all(abs(angle_diff_deg(h, 352.5)) < 0.2 for h in hold), hold)
        self._ok = True


# --- 2. address claim -----------------------------------------------------------------------------

class E2eN2kAddressClaim(unittest.TestCase):
    """Address contests against claimant.py, measured on the candump -L timestamps."""

    def setUp(self):
        self.env = N2kEnv()
        self._ok = False

    def tearDown(self):
        self.env.close(keep_on_failure=not self._ok)

    def start_gateway(self, dump, name="gateway", expect_address=GW_ADDRESS):
        env = self.env
        if not env.sims:
            env.sim(sim_args("hold 0 600"))
        t0 = time.time()
        gw = env.gateway(env.sims[0].link, name=name)
        gw_name = gateway_name(gw)
        self.assertTrue(wait_log(gw, f"source address {expect_address} claimed", 10),
                        f"address {expect_address} not claimed")
        time.sleep(1.0)
        heads = [s for t, s, _ in frames_of_pgn(dump.frames(), 127250) if t > t0]
        self.assertGreater(len(heads), 5, "no 127250 after the claim")
        self.assertEqual(set(heads), {expect_address})
        return gw, gw_name

    def wait_competitor(self, dump, competitor_name, address=GW_ADDRESS, then_s=2.0):
        """Waits until the competitor's claim is on the bus (a Python start in UML takes a
        while), then `then_s` more."""
        deadline = time.monotonic() + 15
        while not [s for _, s in claims_of(dump.frames(), competitor_name) if s == address]:
            self.assertLess(time.monotonic(), deadline, "the competitor never claimed")
            time.sleep(0.05)
        time.sleep(then_s)
        return dump.frames()

    def contest(self, raw, competitor_name, address=GW_ADDRESS):
        """Time of the competitor's claim for `address`."""
        t = [t for t, s in claims_of(raw, competitor_name) if s == address]
        self.assertTrue(t, "the competitor's claim is not in the log")
        return t[0]

    def test_lower_name_takes_the_address_and_a_restart_keeps_the_new_one(self):
        env = self.env
        dump = env.candump()
        gw, gw_name = self.start_gateway(dump)
        lower = gw_name - 1
        self.assertLess(lower, gw_name)
        comp = env.claimant(["--name", hex(lower), "--address", str(GW_ADDRESS),
                             "--duration", "60"])
        raw = self.wait_competitor(dump, lower)
        t_c = self.contest(raw, lower)
        after = [(t, s) for t, s in claims_of(raw, gw_name) if t > t_c]
        self.assertTrue(after, "the gateway did not claim again after losing its address")
        t_new, new = after[0]
        latency = t_new - t_c
        print(f"lower NAME took {GW_ADDRESS}: gateway claimed {new} after {latency * 1e3:.1f} ms")
        self.assertNotIn(new, (GW_ADDRESS, 254, 255))
        self.assertLess(latency, 0.35)
        self.assertEqual({s for _, s in after}, {new}, "the gateway moved more than once")
        heads = [(t, s) for t, s, _ in frames_of_pgn(raw, 127250) if t > t_c]
        # Frames already on their way when the competitor's claim came may still leave from 35;
        # nothing may once the gateway has reacted (its claim from the new address).
        in_flight = [t - t_c for t, s in heads if s == GW_ADDRESS and t < t_new]
        self.assertEqual([line for t, cid, _, line in raw if t > t_new
                          and parse_id(cid)[2] == GW_ADDRESS and parse_id(cid)[1] != 60928], [],
                         f"data from the lost address {GW_ADDRESS} after the move")
        self.assertLessEqual(len(in_flight), 1, in_flight)
        from_new = [t for t, s in heads if s == new]
        self.assertGreater(len(from_new), 10)
        self.assertEqual({s for t, s in heads if t > t_new}, {new})
        self.assertGreaterEqual(min(from_new) - t_new, 0.245, "data within 250 ms of the claim")
        lost = [e for e in read_claimant_log(comp) if e["kind"] == "lost"]
        self.assertEqual(lost, [], "the lower NAME must keep the address")

        # (d) Restart without the competitor: the moved-to address is kept.
        env.stop_claimant(comp)
        self.assertEqual(gw.stop(), 0)
        with open(env.address_file) as f:
            self.assertEqual(int(f.read().strip()), new)
        t_restart = time.time()
        gw2, name2 = self.start_gateway(dump, name="gateway2", expect_address=new)
        self.assertEqual(name2, gw_name)
        raw = dump.frames()
        first = [(t, s) for t, s in claims_of(raw, gw_name) if t > t_restart]
        self.assertTrue(first)
        self.assertEqual(first[0][1], new, "the restarted gateway did not claim its kept address")
        self.assertEqual({s for _, s in first}, {new})
        heads = {s for t, s, _ in frames_of_pgn(raw, 127250) if t > t_restart}
        self.assertEqual(heads, {new})
        self.assertEqual(gw2.stop(), 0)
        with open(env.address_file) as f:
            self.assertEqual(int(f.read().strip()), new)
        self._ok = True

    def test_higher_name_is_defended(self):
        env = self.env
        dump = env.candump()
        gw, gw_name = self.start_gateway(dump)
        higher = gw_name + 1
        comp = env.claimant(["--name", hex(higher), "--address", str(GW_ADDRESS),
                             "--duration", "60"])
        raw = self.wait_competitor(dump, higher)
        t_c = self.contest(raw, higher)
        after = [(t, s) for t, s in claims_of(raw, gw_name) if t > t_c]
        self.assertTrue(after, "the gateway did not defend its address")
        latency = after[0][0] - t_c
        print(f"higher NAME claimed {GW_ADDRESS}: gateway defended after {latency * 1e3:.1f} ms")
        self.assertLess(latency, 0.35)
        self.assertEqual({s for _, s in after}, {GW_ADDRESS})
        heads = [(t, s) for t, s, _ in frames_of_pgn(raw, 127250) if t > t_c]
        self.assertGreater(len(heads), 10)
        self.assertEqual({s for _, s in heads}, {GW_ADDRESS})
        # The gap in 127250 around the contest stays one tick (no re-claim wait).
        times = [t for t, s, _ in frames_of_pgn(raw, 127250)]
        gaps = [b - a for a, b in zip(times, times[1:]) if b > t_c - 0.5]
        self.assertLess(max(gaps), 0.25, "127250 interrupted by a contest the gateway won")
        log = read_claimant_log(comp)
        self.assertTrue([e for e in log if e["kind"] == "lost" and e["sa"] == GW_ADDRESS],
                        "the claimant did not see the gateway's defence")
        self.assertTrue([e for e in log if e["kind"] == "cannot_claim" and e["dir"] == "tx"])
        self.assertEqual(gw.stop(), 0)
        with open(env.address_file) as f:
            self.assertEqual(int(f.read().strip()), GW_ADDRESS)
        self._ok = True

    def test_every_address_held_by_lower_names_gives_cannot_claim(self):
        env = self.env
        dump = env.candump()
        base = 0x8000000000000000  # AAC set, every other field 0: below any gateway NAME
        comp = env.claimant(["--name", hex(base), "--occupy", "0-252", "--duration", "60"])
        deadline = time.monotonic() + 15
        while True:
            held = [s for _, s in claims_of_base(dump.frames(), base)]
            if len(set(held)) == 253:
                break
            self.assertLess(time.monotonic(), deadline, "claimant did not occupy 0-252")
            time.sleep(0.1)
        sim = env.sim(sim_args("hold 0 600"))
        gw = env.gateway(sim.link)
        gw_name = gateway_name(gw)
        self.assertGreater(gw_name, base + 252)
        self.assertTrue(wait_log(gw, "cannot claim an address", 20),
                        "the gateway never gave up claiming")
        t_cc_log = time.time()
        time.sleep(3.0)
        # A global request: a node that cannot claim answers it with a cannot-claim.
        cansend("18EAFFF9#00EE00")
        time.sleep(1.0)
        self.assertEqual(gw.stop(), 0)
        time.sleep(0.2)
        dump.stop()
        raw = parse_candump(dump.path)
        mine = claims_of(raw, gw_name)
        tried = [s for _, s in mine if s != 254]
        print(f"gateway tried {len(tried)} addresses ({len(set(tried))} distinct), then "
              f"{sum(1 for _, s in mine if s == 254)} cannot-claim(s)")
        self.assertEqual(sorted(set(tried)), list(range(253)), "not every address was tried")
        self.assertEqual(tried[0], GW_ADDRESS, "the preferred address first")
        cannot = [t for t, s in mine if s == 254]
        self.assertTrue(cannot, "no cannot-claim (60928 from 254)")
        self.assertTrue([1 for t, cid, _, _ in raw if cid == 0x18EEFFFE and t == cannot[0]],
                        "the cannot-claim is not 0x18EEFFFE")
        t_cc = cannot[0]
        self.assertLess(t_cc, t_cc_log)
        self.assertFalse([t for t, s in mine if s != 254 and t > t_cc],
                         "claims after the cannot-claim")
        t_req = [t for t, cid, _, _ in raw if cid == 0x18EAFFF9]
        self.assertEqual(len(t_req), 1)
        answered = [t - t_req[0] for t in cannot if t > t_req[0]]
        self.assertEqual(len(answered), 1, "the global request was not answered by one "
                                           "cannot-claim")
        self.assertLess(answered[0], 0.3)
        # Nothing but address claims and the one request on the bus while no address is held.
        # A claimant slowed down by a loaded machine may contest a claim late (below): while that
        # claim stood, the gateway held the address and may send from it (seen once in CI: 235
        # stood 187 ms, with 127250/127251/127257 and the proprietary PGNs in it). So data is
        # allowed only from an address of the gateway's own claim, from 250 ms after that claim
        # until 0.1 s after the claimant's contest of it, and nothing after the cannot-claim.
        theirs = claims_of_base(raw, base)

        def held(t, src):
            for tc, s in mine:
                if s != src or s == 254 or t < tc + 0.25:
                    continue
                contest = [u for u, s2 in theirs if s2 == src and u > tc]
                if not contest or t < min(contest) + 0.1:
                    return True
            return False

        data = [(t, parse_id(cid)[1], parse_id(cid)[2]) for t, cid, _, _ in raw
                if parse_id(cid)[1] not in (60928, 59904)]
        stray = [d for d in data if not held(d[0], d[2])]
        self.assertEqual(stray, [], "frames other than claims while no address is held")
        self.assertFalse([d for d in data if d[0] > t_cc], "data after the cannot-claim")
        if data:
            print(f"(a late defender let a claim stand: {len(data)} data frames from "
                  f"{sorted({d[2] for d in data})} while it did)")
        env.stop_claimant(comp)
        exits = [e for e in read_claimant_log(comp) if e["kind"] == "exit"]
        self.assertEqual(len(exits[-1]["held"]), 253, "the claimant lost addresses")
        # The address file is written when a claim stands 250 ms uncontested. Here every
        # claim should be contested at once, but a claimant slowed down by a loaded machine
        # may answer late; then that claim did stand, and keeping it is right. So: a kept
        # address must be one whose claim really went 250 ms without a contest on the bus.
        if os.path.exists(env.address_file):
            with open(env.address_file) as f:
                kept = int(f.read().strip())
            mine_at = [t for t, s in mine if s == kept]
            theirs_at = [t for t, s in claims_of_base(raw, base) if s == kept]
            stood = [t for t in mine_at
                     if not [u for u in theirs_at if t < u < t + 0.25]]
            self.assertTrue(stood, f"address {kept} kept although every claim of it was "
                                   f"contested within 250 ms")
            print(f"(a late defender let the claim of {kept} stand; it was kept)")
        self._ok = True


def claims_of_base(raw, base):
    out = []
    for t, cid, data, _ in raw:
        _, pgn, src, _ = parse_id(cid)
        if pgn == 60928 and len(data) == 8 and int.from_bytes(data, "little") == base + src:
            out.append((t, src))
    return out


# --- 3. calibration over the proprietary PGNs -------------------------------------------------------

ALPHA, BETA = 3.0, -2.0
NOISE_UT = 0.05


class E2eN2kCalibration(unittest.TestCase):
    """A calibration run entirely over NMEA 2000: CalibrationCommand (61184) from the tool
    address to the gateway's claimed address, acks addressed back, CalibrationStatus/Result/
    ResultSigma broadcast, decoded with canmatrix from the shipped NMEA 2000 DBC."""

    def setUp(self):
        self.env = N2kEnv()
        self._ok = False

    def tearDown(self):
        self.env.close(keep_on_failure=not self._ok)

    def acks_in(self, c, seconds):
        """(acks to us, CalibrationResult frames, 61184 frames from the gateway to anyone)."""
        acks, results, any61184 = [], [], []
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            m = c.receive_raw(0.1)
            if m is None:
                continue
            _, pgn, src, _ = parse_id(m.arbitration_id)
            if pgn == 61184 and src == c.gateway_address:
                any61184.append(m)
            d = c.decode(m)
            if d is None:
                continue
            if d.name == "CalibrationCommandAck" and d.destination == c.address:
                acks.append(d)
            elif d.name == "CalibrationResult":
                results.append(d)
        return acks, results, any61184

    def test_calibration_over_proprietary_pgns(self):
        env = self.env
        sim = env.sim(["--protocol", "hmr3000", "--sentences", "xdr", "--rate", "10",
                       "--seed", "7", "--alpha", str(ALPHA), "--beta", str(BETA),
                       "--noise-uT", str(NOISE_UT),
                       "--script", "hold 0 6; rotate 360 16; hold 100 60"] + FIELD)
        env.gateway(sim.link)
        c = env.client(address=TOOL)
        first = c.wait_for(lambda d: d.name == "VesselHeading" and d["Heading"] is not None, 10)
        self.assertIsNotNone(first, "no 127250 with a heading")
        self.assertEqual(c.discover_gateway(2.0), GW_ADDRESS)

        self.assertEqual(c.command("StartCalibration", 60), "Ok")
        statuses, result, sigma = [], None, None
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            d = c.receive(0.5)
            if d is None:
                continue
            if d.name == "CalibrationStatus":
                statuses.append(d)
                if d.named.get("State") in ("Ready", "Failed"):
                    break
            elif d.name == "CalibrationResult" and d["Alpha"] is not None:
                result = d
            elif d.name == "CalibrationResultSigma" and d["SigmaAlpha"] is not None:
                sigma = d
        states = [s.named["State"] for s in statuses]
        self.assertIn("Collecting", states)
        self.assertEqual(states[-1], "Ready", f"states seen: {states}")
        self.assertTrue(all(s.source == GW_ADDRESS for s in statuses))
        progress = [s["Progress"] for s in statuses if s.named["State"] == "Collecting"]
        self.assertGreaterEqual(len(progress), 5)
        self.assertEqual(progress, sorted(progress), "Progress must not go backwards")
        self.assertGreater(progress[-1], progress[0])
        self.assertGreaterEqual(max(s["CoverageDeg"] for s in statuses
                                    if s["CoverageDeg"] is not None), 355.0)
        if result is None:
            result = c.wait_for(lambda d: d.name == "CalibrationResult"
                                and d["Alpha"] is not None, 5)
        if sigma is None:
            sigma = c.wait_for(lambda d: d.name == "CalibrationResultSigma"
                               and d["SigmaAlpha"] is not None, 5)
        self.assertIsNotNone(result, "no CalibrationResult")
        self.assertIsNotNone(sigma, "no CalibrationResultSigma")
        a, b = result["Alpha"], result["Beta"]
        sa, sb = sigma["SigmaAlpha"], sigma["SigmaBeta"]
        n = int(statuses[-1]["Samples"])
        expect = harness.expected_sigma_deg(NOISE_UT, 20.0, n)
        print(f"result over NMEA 2000: alpha {a:.4f} (sigma {sa:.4f}) beta {b:.4f} "
              f"(sigma {sb:.4f}) deg, {n} samples; formula sigma {expect:.4f} deg")
        for frame in (result, sigma):
            self.assertEqual(frame.named["Quality"], "Good")
            self.assertEqual(frame.named["Active"], "No", "a Ready result is not applied yet")
        # Within 3 sigma of the truth, plus the wire resolution (0.001 deg for the angles,
        # 0.0005 deg for the sigmas).
        self.assertLessEqual(abs(a - ALPHA), 3 * (sa + 0.00025) + 0.0005)
        self.assertLessEqual(abs(b - BETA), 3 * (sb + 0.00025) + 0.0005)
        for s in (sa, sb):
            self.assertGreater(s, expect / 2.5)
            self.assertLess(s, expect * 2.5)

        self.assertEqual(c.command("CommitCalibration"), "Ok")
        committed = c.wait_for(lambda d: d.name == "CalibrationStatus"
                               and d.named["State"] == "Committed", 5)
        self.assertIsNotNone(committed, "no CalibrationStatus Committed")
        self.assertTrue(os.path.exists(env.calibration_file))
        active = c.wait_for(lambda d: d.name == "CalibrationResult", 3)
        self.assertIsNotNone(active)
        self.assertEqual(active.named["Active"], "Yes")
        self.assertAlmostEqual(active["Alpha"], a, delta=0.0015)
        active_s = c.wait_for(lambda d: d.name == "CalibrationResultSigma", 3)
        self.assertIsNotNone(active_s)
        self.assertEqual(active_s.named["Active"], "Yes")

        # A valid RequestStatus is answered and makes the result go out (the control for the
        # silence checks below).
        c.drain()
        seq = c.next_sequence()
        c.send_raw(c.encode_command("RequestStatus", seq))
        acks, results, _ = self.acks_in(c, 1.5)
        self.assertEqual([(x["Sequence"], x.named["Result"]) for x in acks], [(seq, "Ok")])
        self.assertTrue(results, "RequestStatus did not send the CalibrationResult")

        # Wrong DLC with our manufacturer code: exactly one ack, Malformed, echoing what the
        # frame carried.
        seq = c.next_sequence()
        c.send_raw(c.encode_command("RequestStatus", seq)[:4])
        acks, results, _ = self.acks_in(c, 1.5)
        self.assertEqual(len(acks), 1, acks)
        self.assertEqual(acks[0].named["Result"], "Malformed")
        self.assertEqual(acks[0]["Sequence"], seq)
        self.assertEqual(results, [], "a malformed RequestStatus was executed")

        # A remote frame on 61184 to the gateway: Malformed too.
        c.send_raw(b"", remote=True, dlc=8)
        acks, _, _ = self.acks_in(c, 1.5)
        self.assertEqual([x.named["Result"] for x in acks], ["Malformed"])

        # Another maker's proprietary command (code 1857): not ours, no answer, not executed.
        other = c.encode_command("RequestStatus", c.next_sequence(), manufacturer_code=1857)
        c.send_raw(other)
        acks, results, raw61184 = self.acks_in(c, 1.5)
        self.assertEqual((acks, results, raw61184), ([], [], []),
                         "a command with another manufacturer code was answered")

        # A command for another address: no answer, not executed.
        c.send_raw(c.encode_command("RequestStatus", c.next_sequence()), destination=36)
        acks, results, raw61184 = self.acks_in(c, 1.5)
        self.assertEqual((acks, results, raw61184), ([], [], []),
                         "a command addressed to 36 was answered")

        # Still serving after all that.
        self.assertEqual(c.command("RequestStatus"), "Ok")
        s = c.wait_for(lambda d: d.name == "CalibrationStatus", 3)
        self.assertIn(s.named["State"], ("Committed", "Idle"))
        self._ok = True


if __name__ == "__main__":
    unittest.main(verbosity=2)
