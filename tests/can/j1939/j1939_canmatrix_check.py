#!/usr/bin/python3
"""The J1939 DBC in Debian's python3-canmatrix:

1. it loads without a warning or error, with ProtocolType J1939, and every message is a J1939
   parameter group (VFrameFormat J1939PG -> canmatrix's frame.is_j1939) whose identifier
   canmatrix splits into the expected PGN, source, destination and priority;
2. every standard parameter carries its SPN, and the layouts of 65256 and 61459 (start bit,
   length, SPN of every parameter) agree with the J1939 database canmatrix ships
   (canmatrix/j1939.dbc, a third-party source: names and positions, no scaling);
3. canmatrix decodes every frame j1939_emitter wrote (our C++ encoders) to the values the
   encoder was given, within half a resolution step (not available = the NotAvailable raw value):
   by identifier (Matrix.decode finds the frame by its exact id), and -- for the standard PGNs
   65256 and 61459 -- the same payload from another source address and priority, which canmatrix
   matches by PGN (Matrix.decode falls back to frame_by_pgn for J1939 databases).

canmatrix's PGN fallback is blind to addresses: it would also take a Proprietary B 0xFF40 frame of
another maker for CompassHeading, and any 61184 frame (one PGN for commands and acks) for whichever
of GatewayCommand/GatewayCommandAck comes first. So only the standard PGNs are checked by PGN;
frames on 61184 between other addresses need a DBC generated for them (--gateway-address,
--tool-address).

    j1939_canmatrix_check.py dbc/compass_gateway_j1939.dbc EXPECT.json
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from canmatrix_strict import load_dbc, not_available_raw  # noqa: E402  (first: quiet import)
import canmatrix  # noqa: E402
import canmatrix.formats  # noqa: E402

# message -> (CAN ID with the default addresses, PGN, source, destination, priority, cycle time)
MESSAGES = {
    "VehicleDirectionSpeed": (0x18FEE880, 65256, 128, None, 6, 100),
    "SlopeSensorInformation": (0x0CF01380, 61459, 128, None, 3, 100),
    "CompassHeading": (0x0CFF4080, 0xFF40, 128, None, 3, 100),
    "CompassField": (0x18FF4180, 0xFF41, 128, None, 6, 100),
    "CompassFieldRaw": (0x18FF4280, 0xFF42, 128, None, 6, 100),
    "CalibrationStatus": (0x18FF4580, 0xFF45, 128, None, 6, 5000),
    "CalibrationResult": (0x18FF4680, 0xFF46, 128, None, 6, 0),
    "GatewayHealth": (0x18FF4780, 0xFF47, 128, None, 6, 1000),
    "GatewayCounters": (0x18FF4880, 0xFF48, 128, None, 6, 1000),
    "GatewayDrops": (0x18FF4980, 0xFF49, 128, None, 6, 1000),
    "CompassIntegrity": (0x18FF4A80, 0xFF4A, 128, None, 6, 1000),
    "GatewayCommand": (0x18EF80F9, 0xEF00, 249, 128, 6, 0),
    "GatewayCommandAck": (0x18EFF980, 0xEF00, 128, 249, 6, 0),
}
SPNS = {
    "VehicleDirectionSpeed": {"CompassBearing": 165, "NavigationBasedVehicleSpeed": 517,
                              "Pitch": 583, "Altitude": 580},
    "SlopeSensorInformation": {"PitchAngle": 3318, "RollAngle": 3319, "PitchRate": 3322,
                               "PitchAngleFigureOfMerit": 3323, "RollAngleFigureOfMerit": 3324,
                               "PitchRateFigureOfMerit": 3325, "PitchAndRollCompensated": 3326,
                               "RollAndPitchMeasurementLatency": 3327},
}
STANDARD_PGNS = (65256, 61459)
# The native cumulative counters (wrapping; no not-available value).
CUMULATIVE = {"GatewayCounters", "GatewayDrops"}
OTHER_SOURCE = 0x23
OTHER_PRIORITY = 7


def check_structure(db, failures):
    if db.attributes.get("ProtocolType") != "J1939":
        failures.append(f"ProtocolType {db.attributes.get('ProtocolType')!r}, expected 'J1939'")
    if not db.contains_j1939:
        failures.append("canmatrix does not see a J1939 database")
    names = {f.name: f for f in db.frames}
    if set(names) != set(MESSAGES):
        failures.append(f"messages {sorted(names)} != {sorted(MESSAGES)}")
    for name, (ident, pgn, src, dst, prio, cycle) in MESSAGES.items():
        frame = names.get(name)
        if frame is None:
            continue
        a = frame.arbitration_id
        if not frame.is_j1939 or frame.attributes.get("VFrameFormat") != "J1939PG":
            failures.append(f"{name}: not a J1939PG frame ({frame.attributes.get('VFrameFormat')})")
        if not a.extended or a.id != ident:
            failures.append(f"{name}: id {a.id:#x}, expected {ident:#x} extended")
        got = (a.pgn, a.j1939_source, a.j1939_destination, a.j1939_priority)
        if got != (pgn, src, dst, prio):
            failures.append(f"{name}: canmatrix reads PGN/SA/DA/prio {got}, expected "
                            f"{(pgn, src, dst, prio)}")
        if frame.cycle_time != cycle:
            failures.append(f"{name}: cycle time {frame.cycle_time}, expected {cycle}")
        if frame.size != 8:
            failures.append(f"{name}: size {frame.size}")
        for s in frame.signals:
            if name in CUMULATIVE:
                # Every raw value is a count: no not-available value, and the comment says so.
                if not s.comment or "No not-available value" not in s.comment:
                    failures.append(f"{name}.{s.name}: comment does not say it has no "
                                    "not-available value")
                if not_available_raw(s) is not None:
                    failures.append(f"{name}.{s.name}: a NotAvailable VAL_ entry")
            else:
                if not s.comment or "Not available: raw" not in s.comment:
                    failures.append(f"{name}.{s.name}: comment does not give the not-available "
                                    "value")
                if not_available_raw(s) is None:
                    failures.append(f"{name}.{s.name}: no NotAvailable VAL_ entry")
            if not s.is_little_endian:
                failures.append(f"{name}.{s.name}: not little-endian")
            expected_spn = SPNS.get(name, {}).get(s.name)
            spn = int(s.spn) if s.spn is not None else None
            if spn != expected_spn:
                failures.append(f"{name}.{s.name}: SPN {spn}, expected {expected_spn}")
    return names


def check_against_canmatrix_j1939_db(names, failures):
    """Our 65256 and 61459 against canmatrix's bundled J1939 database, SPN by SPN."""
    path = os.path.join(os.path.dirname(canmatrix.__file__), "j1939.dbc")
    ref, _ = load_dbc(path)  # its own complaints are not ours
    compared = 0
    for name in SPNS:
        ours = names.get(name)
        if ours is None:
            continue
        theirs = ref.frame_by_pgn(ours.arbitration_id.pgn)
        if theirs is None:
            failures.append(f"{name}: PGN {ours.arbitration_id.pgn} not in canmatrix's j1939.dbc")
            continue
        by_spn = {int(s.spn): s for s in theirs.signals if s.spn is not None}
        for s in ours.signals:
            t = by_spn.get(int(s.spn))
            if t is None:
                failures.append(f"{name}.{s.name}: SPN {s.spn} not in canmatrix's {theirs.name}")
                continue
            compared += 1
            if (s.start_bit, s.size) != (t.start_bit, t.size):
                failures.append(f"{name}.{s.name}: bits {s.start_bit}+{s.size}, canmatrix's "
                                f"{theirs.name}.{t.name} has {t.start_bit}+{t.size}")
        if len(by_spn) != len(ours.signals):
            failures.append(f"{name}: {len(ours.signals)} parameters, canmatrix's {theirs.name} "
                            f"has {len(by_spn)}")
    return compared


def check_values(db, name, decoded, exp, where, failures):
    frame = db.frame_by_name(name)
    values = 0
    for sig_name, given in exp["signals"].items():
        signal = frame.signal_by_name(sig_name)
        if signal is None or sig_name not in decoded:
            failures.append(f"{where}: signal {sig_name} missing")
            continue
        values += 1
        d = decoded[sig_name]
        if given["value"] is None:
            if d.raw_value != not_available_raw(signal):
                failures.append(f"{where}: {sig_name} raw {d.raw_value}, expected not available")
            continue
        if abs(float(d.phys_value) - given["value"]) > float(signal.factor) / 2 + 1e-9:
            failures.append(f"{where}: {sig_name} = {d.phys_value}, encoder was given "
                            f"{given['value']}")
        if "name" in given and d.named_value != given["name"]:
            failures.append(f"{where}: {sig_name} named {d.named_value!r}, expected "
                            f"{given['name']!r}")
    return values


def main():
    dbc_path, expect_path = sys.argv[1:3]
    db, failures = load_dbc(dbc_path)
    names = check_structure(db, failures)
    compared = check_against_canmatrix_j1939_db(names, failures)

    with open(expect_path) as f:
        expected = json.load(f)
    seen = set()
    values = 0
    by_pgn = 0
    for exp in expected:
        line = exp["line"]
        ident, data = line.split(" ")[2].split("#")
        payload = bytes.fromhex(data)
        where = f"{exp['case']} ({line})"
        arb = canmatrix.ArbitrationId(int(ident, 16), extended=True)
        frame = db.frame_by_id(arb)
        if frame is None or frame.name != exp["message"]:
            failures.append(f"{where}: canmatrix finds {frame.name if frame else 'no message'}")
            continue
        if (arb.pgn, arb.j1939_source) != (exp["pgn"], exp["src"]):
            failures.append(f"{where}: canmatrix reads PGN {arb.pgn} SA {arb.j1939_source}")
        seen.add(frame.name)
        values += check_values(db, frame.name, db.decode(arb, payload), exp, where, failures)
        if exp["pgn"] in STANDARD_PGNS:
            # Another node, another priority: a J1939 database matches the PGN.
            other = canmatrix.ArbitrationId(
                (OTHER_PRIORITY << 26) | (exp["pgn"] << 8) | OTHER_SOURCE, extended=True)
            if db.frame_by_id(other) is not None:
                failures.append(f"{where}: {other.id:#x} matched by id, expected by PGN only")
            values += check_values(db, frame.name, db.decode(other, payload), exp,
                                   f"{where} from SA {OTHER_SOURCE:#x}", failures)
            by_pgn += 1
    for name in sorted(set(MESSAGES) - seen):
        failures.append(f"{name}: no frame of it was checked")

    for f in failures:
        print("FAIL:", f)
    print(f"canmatrix {canmatrix.__version__}: {dbc_path}: {len(db.frames)} J1939 messages, "
          f"{compared} parameters compared with canmatrix's j1939.dbc, {len(expected)} frames "
          f"({by_pgn} also from SA {OTHER_SOURCE:#x} by PGN), {values} signal values, "
          f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
