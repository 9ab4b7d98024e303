"""End-to-end tests of compass-gateway's J1939 profile: compass-sim -> compass-gateway --profile
j1939 -> vcan0 (the kernel's J1939 stack, can-j1939) <- other ECUs: can-utils' j1939acd as a
competing address claimant, a CAN_J1939 socket receiving the DM1 BAM reassembled by the kernel,
cansend as a service tool at 249, and canmatrix decoding 65256/61459 with the SHIPPED
dbc/compass_gateway_j1939.dbc. Timing is taken from candump -L timestamps.

Run inside tools/vcan-run (CTest does that: label vcan). Each test class is one CTest test
(selected with its name as argument), in its own UML instance.
"""

import os
import signal
import sys
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from harness import angle_diff_deg  # noqa: E402
from j1939_client import (  # noqa: E402
    GLOBAL, GW_ADDRESS, PGN_ACK, PGN_ADDRESS_CLAIM, PGN_COMPASS_HEADING, PGN_DM1, PGN_DM2,
    PGN_PROP_A, PGN_REQUEST, PGN_SSI, PGN_TP_CM, PGN_TP_DT, PGN_VDS, TOOL, J1939Dbc, J1939Env,
    bursts, cansend, claims_of, decode_dm, gateway_name, name_fields, parse_candump,
    request_frame, sim_args, tilt_compensated_heading_deg, wait_log, xdr_values)

NO_CALIBRATION = (520195, 13)  # docs/j1939.md: running uncompensated
NO_DATA = (520192, 9)  # connected, but no valid sample for serial.no_data_timeout_s (1 s)
UNSUPPORTED_PGN = 65262  # Engine Temperature 1: not ours
BEARING_RES = 1.0 / 128  # SPN 165, SPN 583
SSI_RES = 0.002  # SPN 3318, 3319


def command_payload(dbc, opcode, sequence, argument=0):
    """GatewayCommand from the shipped DBC (unused bits 1)."""
    return dbc.encode("GatewayCommand", {"Opcode": opcode, "Sequence": sequence,
                                         "Argument": argument & 0xFFFFFFFF})


def carries(frame, pgn):
    """The frame is `pgn`, or the TP.CM announcing it (a DM1 with several DTCs)."""
    return frame.pgn == pgn or (frame.pgn == PGN_TP_CM and len(frame.data) == 8
                                and int.from_bytes(frame.data[5:8], "little") == pgn)


def data_frames(frames, sa):
    """Frames from `sa` other than address claims."""
    return [f for f in frames if f.sa == sa and f.pgn != PGN_ADDRESS_CLAIM]


# --- 1. address claim against j1939acd ------------------------------------------------------------

class E2eJ1939AddressClaim(unittest.TestCase):
    """The gateway's claim of 128 and what happens when can-utils' j1939acd, with a lower NAME,
    takes 128: the move to another self-configurable address, every PGN and the commands following
    it, requests answered from it, and a restart keeping it (DIR/j1939.address)."""

    def setUp(self):
        self.env = J1939Env()
        self.dbc = J1939Dbc()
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
        time.sleep(1.2)
        vds = [f.sa for f in dump.frames() if f.pgn == PGN_VDS and f.t > t0]
        self.assertGreater(len(vds), 5, "no 65256 after the claim")
        self.assertEqual(set(vds), {expect_address})
        return gw, gw_name, t0

    def wait_claim(self, dump, name, address, after, timeout=15):
        deadline = time.monotonic() + timeout
        while True:
            t = [t for t, s in claims_of(dump.frames(), name) if s == address and t > after]
            if t:
                return t[0]
            self.assertLess(time.monotonic(), deadline, f"no claim of {address} by {name:016X}")
            time.sleep(0.05)

    def test_lower_name_takes_128_and_everything_moves(self):
        env = self.env
        dump = env.candump()
        gw, gw_name, t0 = self.start_gateway(dump)

        # (a) The claim: the first frame on the bus, 18EEFF80 with the NAME; data 250 ms later.
        nf = name_fields(gw_name)
        self.assertEqual((nf["identity_number"], nf["manufacturer_code"], nf["function"],
                          nf["industry_group"], nf["arbitrary_address_capable"]),
                         (99, 2046, 130, 0, True), f"NAME {gw_name:016X}")
        raw = [f for f in dump.frames() if f.t > t0]
        first = raw[0]
        self.assertEqual(first.can_id, 0x18EEFF80, f"first frame: {first}")
        self.assertEqual(int.from_bytes(first.data, "little"), gw_name)
        early = [f for f in raw if f.t < first.t + 0.245 and f.pgn != PGN_ADDRESS_CLAIM]
        self.assertEqual(early, [], "data within 250 ms of the claim")
        first_data = data_frames(raw, GW_ADDRESS)[0]
        print(f"claim of 128 at {first.t:.6f}, first data {first_data} "
              f"{(first_data.t - first.t) * 1e3:.1f} ms later")
        self.assertLess(first_data.t - first.t, 1.0)
        self.assertTrue({PGN_VDS, PGN_SSI} <= {f.pgn for f in data_frames(raw, GW_ADDRESS)})

        # (b) j1939acd with a lower NAME, range 128 only: it requests the claims, then takes 128.
        lower = gw_name - 1
        t_acd = time.time()
        acd = env.j1939acd(lower, "128")
        t_c = self.wait_claim(dump, lower, GW_ADDRESS, t_acd)
        time.sleep(2.0)
        raw = dump.frames()
        after = [(t, s) for t, s in claims_of(raw, gw_name) if t > t_c]
        self.assertTrue(after, "the gateway did not claim again after losing 128")
        t_new, new = after[0]
        latency = t_new - t_c
        print(f"j1939acd {lower:016X} took 128 at {t_c:.6f}: gateway claimed {new} after "
              f"{latency * 1e3:.1f} ms")
        self.assertTrue(129 <= new <= 247, f"moved to {new}, not in 129..247")
        self.assertLess(latency, 0.35)
        self.assertEqual({s for _, s in after}, {new}, "the gateway moved more than once")
        self.assertTrue(wait_log(gw, f"source address {new} claimed", 2))

        # Frames already on their way may still leave from 128 (at most one tick), nothing once
        # the gateway has reacted; 65256/61459 then only from the new address, 250 ms after its
        # claim.
        in_flight = [f for f in data_frames(raw, GW_ADDRESS) if t_c < f.t < t_new]
        self.assertLessEqual(len(bursts(in_flight)), 1, in_flight)
        self.assertEqual(data_frames([f for f in raw if f.t > t_new], GW_ADDRESS), [],
                         "data from the lost address 128 after the move")
        self.assertEqual([f for f in raw if f.sa == new and f.t < t_new], [],
                         "frames from the new address before its claim")
        moved = [f for f in raw if f.pgn in (PGN_VDS, PGN_SSI) and f.t > t_new]
        self.assertGreater(len(moved), 20)
        self.assertEqual({f.sa for f in moved}, {new})
        for pgn in (PGN_VDS, PGN_SSI, PGN_DM1, PGN_COMPASS_HEADING):
            self.assertTrue([f for f in raw if f.sa == new and carries(f, pgn)],
                            f"no PGN {pgn} from {new}")
        gap = min(f.t for f in data_frames(raw, new)) - t_new
        print(f"first data from {new}: {gap * 1e3:.1f} ms after its claim")
        self.assertGreaterEqual(gap, 0.245, "data within 250 ms of the new claim")
        self.assertLess(gap, 1.0)
        v = self.dbc.decode(moved[-1].can_id, moved[-1].data)
        self.assertIsNotNone(v, "canmatrix does not match the moved PGN")

        # (c) Commands follow the address: to the new one acked to 249, to 128 (j1939acd's now)
        # not answered by the gateway.
        t_cmd = time.time()
        cansend(f"18EF{new:02X}{TOOL:02X}#" + command_payload(self.dbc, 6, 11).hex())
        time.sleep(0.5)
        cansend(f"18EF{GW_ADDRESS:02X}{TOOL:02X}#" + command_payload(self.dbc, 6, 12).hex())
        time.sleep(0.5)
        # (d) Requests for 60928: global, and addressed to the new address.
        t_req_global = time.time()
        cansend(request_frame(PGN_ADDRESS_CLAIM))
        time.sleep(0.5)
        t_req_new = time.time()
        cansend(request_frame(PGN_ADDRESS_CLAIM, destination=new))
        time.sleep(0.5)
        raw = dump.frames()
        acks = [f for f in raw if f.t > t_cmd and f.pgn == PGN_PROP_A and f.sa != TOOL]
        self.assertEqual(len(acks), 1, acks)
        ack = acks[0]
        self.assertEqual(ack.can_id, 0x18EF0000 | (TOOL << 8) | new, ack)
        values, named = self.dbc.by_name("GatewayCommandAck", ack.data)
        self.assertEqual((values["Opcode"], values["Sequence"], named.get("Result")),
                         (6.0, 11.0, "Ok"))
        cmd = [f for f in raw if f.t > t_cmd and f.can_id == 0x18EF0000 | (new << 8) | TOOL][0]
        print(f"command to {new} acked after {(ack.t - cmd.t) * 1e3:.1f} ms")
        self.assertLess(ack.t - cmd.t, 0.5)

        req = [f for f in raw if f.pgn == PGN_REQUEST and f.sa == TOOL and f.t > t_req_global]
        self.assertEqual(len(req), 2, req)
        for r, t_next in ((req[0], req[1].t), (req[1], float("inf"))):
            answers = [(t, s) for t, s in claims_of(raw, gw_name) if r.t < t < min(t_next,
                                                                                   r.t + 0.4)]
            self.assertEqual([s for _, s in answers], [new], f"answers to {r}: {answers}")
            self.assertLess(answers[0][0] - r.t, 0.3)
        # j1939acd answers the global request from 128; the gateway claims nothing else.
        self.assertTrue([t for t, s in claims_of(raw, lower) if s == GW_ADDRESS
                         and req[0].t < t < req[0].t + 0.4], "j1939acd did not answer")
        self.assertEqual({s for t, s in claims_of(raw, gw_name) if t > t_c}, {new})
        self.assertGreater(req[1].t, t_req_new)

        # (e) Restart without the competitor: the moved-to address is kept and claimed first.
        env.stop_process(acd)
        time.sleep(0.3)
        self.assertEqual(gw.stop(), 0)
        with open(env.address_file) as f:
            self.assertEqual(int(f.read().strip()), new)
        gw2, name2, t_restart = self.start_gateway(dump, name="gateway2", expect_address=new)
        self.assertEqual(name2, gw_name)
        raw = [f for f in dump.frames() if f.t > t_restart]
        mine = claims_of(raw, gw_name)
        self.assertTrue(mine)
        self.assertEqual(raw[0].can_id, 0x18EEFF00 | new, f"first frame after restart: {raw[0]}")
        self.assertEqual({s for _, s in mine}, {new})
        self.assertEqual({f.sa for f in raw if f.pgn in (PGN_VDS, PGN_SSI, PGN_DM1)}, {new})
        self.assertEqual(data_frames(raw, GW_ADDRESS), [])
        self.assertEqual(gw2.stop(), 0)
        with open(env.address_file) as f:
            self.assertEqual(int(f.read().strip()), new)
        print(f"restart: claimed {new} first, from {env.address_file}")
        self._ok = True

    def test_higher_name_is_defended(self):
        env = self.env
        dump = env.candump()
        gw, gw_name, _ = self.start_gateway(dump)
        higher = gw_name + 1
        t_send = time.time()
        cansend("18EEFF80#" + higher.to_bytes(8, "little").hex())
        time.sleep(1.5)
        raw = dump.frames()
        t_c = [t for t, s in claims_of(raw, higher) if s == GW_ADDRESS and t > t_send][0]
        after = [(t, s) for t, s in claims_of(raw, gw_name) if t > t_c]
        self.assertTrue(after, "the gateway did not defend 128")
        latency = after[0][0] - t_c
        print(f"higher NAME claimed 128: gateway defended after {latency * 1e3:.1f} ms")
        self.assertLess(latency, 0.35)
        self.assertEqual({s for _, s in after}, {GW_ADDRESS})
        vds = [f for f in raw if f.pgn == PGN_VDS and f.t > t_c - 0.5]
        self.assertGreater(len(vds), 10)
        self.assertEqual({f.sa for f in vds}, {GW_ADDRESS})
        # No re-claim wait: 65256 goes on at the next tick after the defence (a 250 ms wait would
        # put the next one >= 250 ms after it).
        t_def = after[0][0]
        next_vds = min(f.t for f in vds if f.t > t_def)
        print(f"next 65256 {(next_vds - t_def) * 1e3:.1f} ms after the defence")
        self.assertLess(next_vds - t_def, 0.2, "65256 paused by a contest the gateway won")
        gaps = [b.t - a.t for a, b in zip(vds, vds[1:])]
        self.assertLess(max(gaps), 0.5, "65256 interrupted by a contest the gateway won")
        self.assertEqual(gw.stop(), 0)
        with open(env.address_file) as f:
            self.assertEqual(int(f.read().strip()), GW_ADDRESS)
        self._ok = True


# --- 2. 65256 / 61459 with the shipped DBC, requests ----------------------------------------------

class E2eJ1939DataAndDbc(unittest.TestCase):
    """65256 and 61459 from a candump -L capture, decoded with the shipped DBC through canmatrix,
    against the simulator: the exact XDR line the gateway got (to the wire resolution) and the
    carrier's truth (to the simulator's 0.1 deg output resolution). Misalignment 0, no
    calibration: the uncompensated output is the carrier truth. The rotation plane is tilted so
    that pitch and roll change during the turn. Requests: 65256 and DM2 answered, an unsupported
    PGN NACKed when addressed to 128 and ignored when global."""

    SCRIPT = "tilt 4 -3; hold 350 3; rotate 360 36; hold 350 300"
    HOLD_S = 3.0

    def setUp(self):
        self.env = J1939Env()
        self.dbc = J1939Dbc()
        self._ok = False

    def tearDown(self):
        self.env.close(keep_on_failure=not self._ok)

    def capture(self, sim_rate, capture_s, during=None):
        env = self.env
        dump = env.candump()
        sim, tail = env.sim(sim_args(self.SCRIPT, noise_uT=0.0, rate=sim_rate), tail=True)
        gw = env.gateway(sim.link)
        self.assertTrue(wait_log(gw, "source address 128 claimed", 10), "128 not claimed")
        if during:
            during(tail)
        tail.wait_sim_time(capture_s, timeout=capture_s + 20)
        self.assertEqual(gw.stop(), 0)
        time.sleep(0.2)
        dump.stop()
        tail.stop()
        return parse_candump(dump.path), tail.table()

    def periodic_ticks(self, raw):
        """[(vds, ssi)] of the periodic ticks from 128, in time order. Both PGNs run on one 10 Hz
        schedule and a tick sends 65256 before 61459, so each 61459 pairs with the 65256 right
        before it (an answered request adds a 65256 that pairs with nothing)."""
        vs = [f for f in data_frames(raw, GW_ADDRESS) if f.pgn in (PGN_VDS, PGN_SSI)]
        return [(a, b) for a, b in zip(vs, vs[1:])
                if a.pgn == PGN_VDS and b.pgn == PGN_SSI and b.t - a.t < 0.05]

    def test_vds_ssi_against_the_truth_and_requests(self):
        def requests(tail):
            tail.wait_sim_time(1.5)
            self.t_req = time.time()
            cansend(request_frame(PGN_VDS, destination=GW_ADDRESS))
            time.sleep(0.45)
            cansend(request_frame(PGN_DM2, destination=GW_ADDRESS))
            time.sleep(0.45)
            cansend(request_frame(UNSUPPORTED_PGN, destination=GW_ADDRESS))
            time.sleep(0.45)
            cansend(request_frame(UNSUPPORTED_PGN))  # global: nobody answers
            time.sleep(0.45)

        raw, truth = self.capture(10, 10.0, during=requests)
        gw_frames = data_frames(raw, GW_ADDRESS)
        self.assertEqual({f.sa for f in raw if f.pgn in (PGN_VDS, PGN_SSI)}, {GW_ADDRESS})
        # Priorities and identifiers as the DBC has them.
        self.assertEqual({f.can_id for f in gw_frames if f.pgn == PGN_VDS}, {0x18FEE880})
        self.assertEqual({f.can_id for f in gw_frames if f.pgn == PGN_SSI}, {0x0CF01380})

        # Expected values of every truth row: from the XDR line it sent (what the gateway read)
        # and the carrier truth.
        rows = []
        for t_real, t_s, r in truth:
            pitch, roll, m = xdr_values(r["line"])
            rows.append({"t": t_real, "t_s": t_s, "pitch": pitch, "roll": roll,
                         "heading": tilt_compensated_heading_deg(pitch, roll, m),
                         "true_heading": float(r["heading_true_deg"]),
                         "true_pitch": float(r["pitch_deg"]), "true_roll": float(r["roll_deg"])})

        ticks = self.periodic_ticks(raw)
        self.assertGreater(len(ticks), 70, "too few periodic 65256/61459")
        checked, lat, err_line, err_truth = 0, [], [], []
        rates_hold, rates_turn = [], []
        without_bearing = []
        for vds, ssi in ticks:
            name, v, _ = self.dbc.decode(vds.can_id, vds.data)
            self.assertEqual(name, "VehicleDirectionSpeed")
            name, s, s_named = self.dbc.decode(ssi.can_id, ssi.data)
            self.assertEqual(name, "SlopeSensorInformation")
            self.assertIsNone(v["NavigationBasedVehicleSpeed"])  # a compass has no speed
            self.assertIsNone(v["Altitude"])
            if v["CompassBearing"] is None:
                # Before the first sample, or a tick with no new sample since the previous one
                # (the simulator's 10 Hz and the 10 Hz schedule drift against each other, more so
                # on a loaded machine): not available, never a repeat. Counted below.
                without_bearing.append(vds)
                continue
            # The sample: the truth row written at most 0.5 s before (sample-to-send delay) whose
            # line gives this bearing.
            cands = [r for r in rows if -0.02 <= vds.t - r["t"] <= 0.5]
            self.assertTrue(cands, f"no truth row within 0.5 s before {vds}")
            # (Holding, several rows give the same line: the newest one written before the
            # sample's stated age.)
            latency = s["RollAndPitchMeasurementLatency"]  # None: older than 125 ms
            age = latency / 1e3 if latency is not None else 0.125
            row = min(cands, key=lambda r: (
                round(abs(angle_diff_deg(v["CompassBearing"], r["heading"])), 6),
                ssi.t - r["t"] < age - 0.005, ssi.t - r["t"]))
            e = angle_diff_deg(v["CompassBearing"], row["heading"])
            err_line.append(abs(e))
            self.assertLessEqual(abs(e), BEARING_RES / 2 + 1e-4, f"{vds}: bearing vs line")
            self.assertLessEqual(abs(v["Pitch"] - row["pitch"]), BEARING_RES / 2 + 1e-6, vds)
            self.assertLessEqual(abs(s["PitchAngle"] - row["pitch"]), SSI_RES / 2 + 1e-6, ssi)
            self.assertLessEqual(abs(s["RollAngle"] - row["roll"]), SSI_RES / 2 + 1e-6, ssi)
            # Against the carrier truth: the simulator's tilt has 0.1 deg steps, which moves the
            # tilt-compensated heading by up to ~0.1 deg at this inclination (66 deg).
            err_truth.append(abs(angle_diff_deg(v["CompassBearing"], row["true_heading"])))
            self.assertLess(err_truth[-1], 0.25, f"{vds}: bearing vs truth {row}")
            self.assertLessEqual(abs(s["PitchAngle"] - row["true_pitch"]), 0.05 + SSI_RES, ssi)
            self.assertLessEqual(abs(s["RollAngle"] - row["true_roll"]), 0.05 + SSI_RES, ssi)
            self.assertEqual(s_named, {"PitchAngleFigureOfMerit": "FullyFunctional",
                                       "RollAngleFigureOfMerit": "FullyFunctional",
                                       "PitchRateFigureOfMerit": "FullyFunctional",
                                       "PitchAndRollCompensated": "No"})
            delay = ssi.t - row["t"]
            lat.append(delay)
            # SPN 3327: the sample's age when sent, measured from its arrival at the gateway
            # (after the row was written); not available beyond its range (125 ms).
            if latency is None:
                self.assertGreater(delay, 0.115, f"{ssi}: latency not available")
            else:
                self.assertLessEqual(latency / 1e3, delay + 0.005, ssi)
            # Pitch rate: 0 while holding; during the turn, the truth's slope over the 0.5 s of
            # samples before this one.
            if row["t_s"] <= self.HOLD_S - 0.1:
                if row["t_s"] >= 0.6:
                    rates_hold.append(s["PitchRate"])
            elif row["t_s"] >= self.HOLD_S + 0.7:
                window = [(r["t_s"], r["true_pitch"]) for r in rows
                          if row["t_s"] - 0.45 <= r["t_s"] <= row["t_s"]]
                rates_turn.append((s["PitchRate"], slope(window)))
            checked += 1
        print(f"65256/61459: {checked} ticks checked; bearing vs line max {max(err_line):.4f} deg,"
              f" vs truth max {max(err_truth):.3f} deg; sample-to-send "
              f"{min(lat) * 1e3:.0f}..{max(lat) * 1e3:.0f} ms")
        self.assertGreater(checked, 70)
        # Ticks without a value are the exception (about one in ten when the two 10 Hz clocks
        # drift), and no bearing may go missing while samples flow at twice the tick rate's half.
        print(f"65256: {len(without_bearing)} of {len(ticks)} ticks without a fresh sample")
        self.assertLess(len(without_bearing), 0.3 * len(ticks))
        # The turn went through north (350 -> 0 -> 60): values on both sides of the wrap.
        bearings = [self.dbc.decode(v.can_id, v.data)[1]["CompassBearing"] for v, _ in ticks]
        bearings = [b for b in bearings if b is not None]
        self.assertTrue(any(b > 350.5 for b in bearings) and any(10 < b < 90 for b in bearings))
        self.assertTrue(all(0 <= b < 360 for b in bearings))
        self.assertGreater(len(rates_hold), 10)
        self.assertTrue(all(r is not None and abs(r) <= SSI_RES for r in rates_hold), rates_hold)
        self.assertGreater(len(rates_turn), 30)
        diffs = sorted(abs(g - t) for g, t in rates_turn if g is not None)
        mean_gw = sum(g for g, _ in rates_turn) / len(rates_turn)
        mean_truth = sum(t for _, t in rates_turn) / len(rates_turn)
        print(f"pitch rate in the turn: gateway mean {mean_gw:.3f}, truth {mean_truth:.3f} deg/s, "
              f"median |diff| {diffs[len(diffs) // 2]:.3f}")
        self.assertEqual(len(diffs), len(rates_turn))
        self.assertLess(abs(mean_gw - mean_truth), 0.15)
        self.assertLess(diffs[len(diffs) // 2], 0.25)

        # DM1, periodic, single frame: the no-calibration DTC, amber lamp.
        dm1 = [f for f in gw_frames if f.pgn == PGN_DM1]
        self.assertGreaterEqual(len(dm1), 8)
        for f in dm1[1:]:
            self.assertEqual(f.can_id, 0x18FECA80)
            d = decode_dm(f.data)
            self.assertEqual(d["dtcs"], [NO_CALIBRATION + (1, 0)], f)
            self.assertEqual(d["lamps"]["amber_warning"], "on")

        # Requests. 65256: one extra 65256 (a tick has one of each PGN; the answer makes it two).
        reqs = [f for f in raw if f.pgn == PGN_REQUEST and f.sa == TOOL]
        self.assertEqual(len(reqs), 4, reqs)
        r_vds, r_dm2, r_nack, r_global = reqs
        # Within a tick 65256 goes out before 61459 and nothing comes between the frames of one
        # tick and the answer: from the last 61459 before the request to the first one 0.3 s
        # after it, the ticks give as many 65256 as 61459, the answer one more.
        vs = [f for f in gw_frames if f.pgn in (PGN_VDS, PGN_SSI)]
        a = max(i for i, f in enumerate(vs) if f.pgn == PGN_SSI and f.t < r_vds.t)
        b = min(i for i, f in enumerate(vs) if f.pgn == PGN_SSI and f.t > r_vds.t + 0.3)
        between = vs[a + 1:b + 1]
        n_vds = len([f for f in between if f.pgn == PGN_VDS])
        self.assertEqual(n_vds - (len(between) - n_vds), 1,
                         f"no extra 65256 after {r_vds}: {between}")
        answer = [f for f in between if f.pgn == PGN_VDS and r_vds.t < f.t < r_vds.t + 0.2]
        self.assertTrue(answer, f"no 65256 within 200 ms of {r_vds}")
        # The answer is the PGN as it is now: a value only if no tick has carried that sample yet
        # (values are never repeated), so it decodes as VDS with a bearing or not available.
        self.assertEqual(self.dbc.decode(answer[0].can_id, answer[0].data)[0],
                         "VehicleDirectionSpeed")
        # DM2 (nothing previously active yet): the no-fault form, lamps off.
        dm2 = [f for f in gw_frames if f.pgn == PGN_DM2]
        self.assertEqual(len(dm2), 1, dm2)
        self.assertEqual(dm2[0].sa, GW_ADDRESS)
        self.assertLess(dm2[0].t - r_dm2.t, 0.2)
        self.assertEqual(dm2[0].data, bytes.fromhex("00FF00000000FFFF"), dm2[0])
        d = decode_dm(dm2[0].data)
        self.assertEqual((d["dtcs"], set(d["lamps"].values())), ([], {"off"}))
        # NACK (J1939-21 59392): control 1, group function 0xFF, the requester, the PGN.
        acks = [f for f in raw if f.pgn == PGN_ACK]
        self.assertEqual(len(acks), 1, acks)
        nack = acks[0]
        self.assertEqual(nack.sa, GW_ADDRESS)
        self.assertIn(nack.da, (GLOBAL, TOOL))
        self.assertTrue(r_nack.t < nack.t < r_nack.t + 0.2, nack)
        self.assertEqual(nack.data[0], 1, "control byte: not NACK")
        self.assertEqual(nack.data[1], 0xFF)
        self.assertEqual(nack.data[4], TOOL, "address acknowledged")
        self.assertEqual(int.from_bytes(nack.data[5:8], "little"), UNSUPPORTED_PGN)
        print(f"NACK {nack} {(nack.t - r_nack.t) * 1e3:.1f} ms after {r_nack}")
        # The global request: nothing but the periodic traffic follows (no NACK, no 65262).
        self.assertFalse([f for f in raw if f.pgn == UNSUPPORTED_PGN])
        after_global = [f for f in gw_frames if r_global.t < f.t < r_global.t + 0.5]
        self.assertTrue(after_global)
        self.assertLessEqual({f.pgn for f in after_global},
                             {PGN_VDS, PGN_SSI, PGN_DM1, PGN_TP_CM, PGN_TP_DT, 0xFF40, 0xFF41,
                              0xFF42, 0xFF45, 0xFF47, 0xFF48, 0xFF49, 0xFF4A})
        self._ok = True

    def test_no_stale_sample_is_repeated(self):
        """docs/j1939.md: "a value without a fresh sample ... is never repeated". With the compass
        at 8 Hz and 65256/61459 at 10 Hz, two ticks in ten have no fresh sample. During the turn
        every sample has its own bearing, so a tick whose 65256 equals the previous tick's
        repeats a sample.

        The gateway's take-fresh check (J1939Profile::send_pgn) makes such a tick not-available.
        Two not-available ticks in a row are equal too but repeat nothing: they are not counted.
        (Counting them made this test skip itself under a loaded host as if the old bug were
        back, where a stalled compass gave two empty ticks in a row.)"""
        raw, truth = self.capture(8, 7.5)
        t_turn = min(t for t, t_s, _ in truth if t_s >= self.HOLD_S + 0.3)
        ticks = [(vds, ssi) for vds, ssi in self.periodic_ticks(raw) if vds.t > t_turn]
        self.assertGreater(len(ticks), 30)
        repeats, fresh = [], 0
        for (v0, s0), (v1, s1) in zip(ticks, ticks[1:]):
            bearing = self.dbc.decode(v1.can_id, v1.data)[1]["CompassBearing"]
            if bearing is None:
                continue  # not available: no sample, nothing repeated
            if v1.data == v0.data and s1.data[:6] == s0.data[:6]:
                lat = [self.dbc.decode(f.can_id, f.data)[1]["RollAndPitchMeasurementLatency"]
                       for f in (s0, s1)]
                repeats.append((v1, s1, lat))
            else:
                fresh += 1
        print(f"turn: {len(ticks)} ticks, {fresh} with a new sample, {len(repeats)} repeating "
              f"the previous one")
        # 8 samples a second: about 8 of every 10 ticks carry a new one.
        self.assertGreater(fresh, 0.65 * len(ticks))
        self.assertEqual([(r[0].line, r[1].line, r[2]) for r in repeats], [],
                         "65256/61459 repeat a stale sample")
        self._ok = True


def slope(points):
    """Least-squares slope of [(x, y)]."""
    n = len(points)
    if n < 2:
        return 0.0
    mx = sum(x for x, _ in points) / n
    my = sum(y for _, y in points) / n
    sxx = sum((x - mx) ** 2 for x, _ in points)
    return sum((x - mx) * (y - my) for x, y in points) / sxx if sxx > 0 else 0.0


# --- 3. DM1 through BAM to a J1939 socket ---------------------------------------------------------

class E2eJ1939Dm1Bam(unittest.TestCase):
    """DM1 with two DTCs (the simulator stopped: no data) travels as BAM and arrives intact at a
    CAN_J1939 socket (reassembled by the kernel); DM2 lists the cleared DTC with its count."""

    def setUp(self):
        self.env = J1939Env()
        self._ok = False

    def tearDown(self):
        self.env.close(keep_on_failure=not self._ok)

    def dm1(self, rx, after, timeout, n_dtcs):
        m = rx.wait(lambda m: m["pgn"] == PGN_DM1 and m["sa"] == GW_ADDRESS
                    and len(decode_dm(m["data"])["dtcs"]) == n_dtcs, timeout, after=after)
        self.assertIsNotNone(m, f"no DM1 with {n_dtcs} DTC(s) after {after:.3f}")
        return m

    def stop_and_resume(self, sim, rx, occurrence):
        """SIGSTOP the simulator until a DM1 with both DTCs arrived (twice), SIGCONT; returns
        (t_stop, t_cont, the first two-DTC DM1)."""
        t_stop = time.time()
        sim.proc.send_signal(signal.SIGSTOP)
        two = self.dm1(rx, t_stop, 5, 2)
        self.dm1(rx, two["t"] + 0.1, 3, 2)  # and the next one
        t_cont = time.time()
        sim.proc.send_signal(signal.SIGCONT)
        d = decode_dm(two["data"])
        print(f"stopped at {t_stop:.3f}: DM1 {two['data'].hex()} at {two['t']:.3f} "
              f"({two['t'] - t_stop:.2f} s later)")
        self.assertEqual(len(two["data"]), 10)
        self.assertEqual(sorted(d["dtcs"]), sorted([NO_CALIBRATION + (1, 0),
                                                    NO_DATA + (occurrence, 0)]))
        self.assertEqual(d["lamps"], {"mil": "off", "red_stop": "off", "amber_warning": "on",
                                      "protect": "off"})
        self.assertEqual(two["data"][0], 0x04)
        self.assertEqual(d["flash"], 0xFF)
        self.assertGreater(two["t"] - t_stop, 0.8, "no-data DTC before the 1 s timeout")
        self.assertLess(two["t"] - t_stop, 3.0)
        return t_stop, t_cont, two

    def resumed(self, rx, t_cont, occurrence):
        one = self.dm1(rx, t_cont + 0.25, 3, 1)
        self.assertEqual(decode_dm(one["data"])["dtcs"], [NO_CALIBRATION + (1, 0)])
        self.assertEqual(len(one["data"]), 8)
        late = [m for m in rx.received(PGN_DM1, GW_ADDRESS, after=t_cont + 0.25)
                if len(m["data"]) > 8]
        self.assertEqual(late, [], "two DTCs after the compass resumed")
        t_req = time.time()
        rx.request(PGN_DM2, destination=GW_ADDRESS)
        dm2 = rx.wait(lambda m: m["pgn"] == PGN_DM2 and m["sa"] == GW_ADDRESS, 2, after=t_req)
        self.assertIsNotNone(dm2, "DM2 not answered")
        d = decode_dm(dm2["data"])
        print(f"resumed: DM1 {one['data'].hex()}, DM2 {dm2['data'].hex()}")
        self.assertEqual(d["dtcs"], [NO_DATA + (occurrence, 0)], "DM2: previously active")
        self.assertEqual(set(d["lamps"].values()), {"off"})
        self.assertEqual(len(dm2["data"]), 8)
        return one

    def test_dm1_bam_to_a_j1939_socket_and_dm2(self):
        env = self.env
        dump = env.candump()
        rx = env.socket(TOOL)
        sim = env.sim(sim_args("hold 0 600"))
        gw = env.gateway(sim.link)
        self.assertTrue(wait_log(gw, "source address 128 claimed", 10))
        first = self.dm1(rx, 0, 5, 1)
        self.assertEqual(first["data"], bytes.fromhex("04FF03F0ED01FFFF"))
        time.sleep(0.3)

        t_stop1, t_cont1, _ = self.stop_and_resume(sim, rx, 1)
        self.resumed(rx, t_cont1, 1)
        time.sleep(0.5)
        # Again: the count of the no-data DTC becomes 2, the other one stays 1.
        t_stop2, t_cont2, _ = self.stop_and_resume(sim, rx, 2)
        self.resumed(rx, t_cont2, 2)
        time.sleep(1.2)
        self.assertEqual(gw.stop(), 0)
        time.sleep(0.2)
        dump.stop()
        self.check_bam_on_the_wire(parse_candump(dump.path), rx)
        self._ok = True

    def check_bam_on_the_wire(self, raw, rx):
        """Every two-DTC DM1 went out as one BAM (TP.CM to global + 2 TP.DT, J1939-21 timing);
        the socket got each reassembled, the same bytes."""
        gw = [f for f in raw if f.sa == GW_ADDRESS]
        cms = [f for f in gw if f.pgn == PGN_TP_CM]
        dts = [f for f in gw if f.pgn == PGN_TP_DT]
        self.assertGreaterEqual(len(cms), 4)
        on_wire, spacing = [], []
        for cm in cms:
            self.assertEqual(cm.can_id, 0x18ECFF80, cm)
            self.assertEqual(cm.data, bytes.fromhex("200A0002FFCAFE00"), f"not a BAM of 10 bytes "
                                                                         f"of 65226: {cm}")
            pk = [f for f in dts if cm.t < f.t < cm.t + 0.5][:2]
            self.assertEqual([f.can_id for f in pk], [0x18EBFF80] * 2, pk)
            self.assertEqual([f.data[0] for f in pk], [1, 2], pk)
            # J1939-21: 50..200 ms between BAM packets (the kernel uses 50 ms); above 200 ms
            # only when the UML instance was stalled, so the upper bound has slack.
            gaps = [pk[0].t - cm.t, pk[1].t - pk[0].t]
            spacing.extend(gaps)
            self.assertTrue(all(0.045 <= g <= 0.3 for g in gaps),
                            f"BAM packet spacing {gaps} outside J1939-21's 50..200 ms")
            on_wire.append((pk[1].t, (pk[0].data[1:] + pk[1].data[1:])[:10]))
            self.assertEqual(pk[1].data[4:], b"\xff" * 4, "TP.DT padding")
        self.assertEqual(len(dts), 2 * len(cms))
        got = [(m["t"], m["data"]) for m in rx.received(PGN_DM1, GW_ADDRESS)
               if len(m["data"]) > 8]
        self.assertEqual([d for _, d in got], [d for _, d in on_wire],
                         "the socket's reassembled DM1s differ from the BAMs on the wire")
        skew = [t_sock - t_wire for (t_sock, _), (t_wire, _) in zip(got, on_wire)]
        print(f"socket receive time - last TP.DT on the wire: "
              f"{min(skew) * 1e3:.1f}..{max(skew) * 1e3:.1f} ms")
        self.assertTrue(all(-0.01 <= s < 0.2 for s in skew), skew)
        spacing.sort()
        self.assertLess(spacing[len(spacing) // 2], 0.1, spacing)
        # DM1 once a second throughout (single frames and BAMs alike): every DM1 on the 1 s grid
        # of the first one (within 0.3 s: a stalled UML instance delays single ones), none
        # missing, none extra.
        starts = [f.t for f in gw if f.can_id == 0x18FECA80] + [f.t for f in cms]
        starts.sort()
        periods = [b - a for a, b in zip(starts, starts[1:])]
        slots = [round(t - starts[0]) for t in starts]
        print(f"{len(cms)} BAMs, packet spacing {spacing[0] * 1e3:.1f}..{spacing[-1] * 1e3:.1f} "
              f"ms; DM1 period {min(periods):.3f}..{max(periods):.3f} s")
        self.assertEqual(slots, list(range(len(starts))), periods)
        self.assertTrue(all(abs(t - starts[0] - k) < 0.3 for t, k in zip(starts, slots)), periods)
        # Nothing else from 128 is multi-packet, and nothing is addressed by TP to anyone.
        self.assertFalse([f for f in raw if f.pgn in (PGN_TP_CM, PGN_TP_DT)
                          and f.sa == GW_ADDRESS and f.da != GLOBAL])


if __name__ == "__main__":
    unittest.main(verbosity=2)
