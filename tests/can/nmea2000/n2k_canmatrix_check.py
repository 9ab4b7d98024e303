#!/usr/bin/python3
"""The NMEA 2000 DBC loads in Debian's python3-canmatrix without a warning or error, describes
exactly the profile's DBC messages as 29-bit frames with the expected cycle times and
not-available values, and decodes every single frame n2k_emitter wrote for them to the values
the encoder was given.

    n2k_canmatrix_check.py dbc/compass_gateway_nmea2000.dbc EXPECT.json
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from canmatrix_strict import load_dbc, not_available_raw  # noqa: E402  (first: quiet import)
import canmatrix  # noqa: E402

# message -> (CAN ID with the default addresses, GenMsgCycleTime)
MESSAGES = {
    "VesselHeading": (0x09F11223, 100),
    "RateOfTurn": (0x09F11323, 100),
    "Attitude": (0x0DF11923, 1000),
    "MagneticVariation": (0x1DF11A23, 1000),
    "CalibrationCommand": (0x18EF23F9, 0),
    "CalibrationCommandAck": (0x18EFF923, 0),
    "CalibrationStatus": (0x18FF0523, 5000),
    "CalibrationResult": (0x18FF0623, 0),
    "CalibrationResultSigma": (0x18FF0823, 0),
    "CompassField": (0x0CFF0123, 100),
    "CompassFieldRaw": (0x0CFF0223, 100),
}


def main():
    dbc_path, expect_path = sys.argv[1:3]
    db, failures = load_dbc(dbc_path)
    names = {f.name: f for f in db.frames}
    if set(names) != set(MESSAGES):
        failures.append(f"messages {sorted(names)} != {sorted(MESSAGES)}")
    for name, (ident, cycle) in MESSAGES.items():
        frame = names.get(name)
        if frame is None:
            continue
        if not frame.arbitration_id.extended or frame.arbitration_id.id != ident:
            failures.append(f"{name}: id {frame.arbitration_id.id:#x}, expected {ident:#x} extended")
        if frame.cycle_time != cycle:
            failures.append(f"{name}: cycle time {frame.cycle_time}, expected {cycle}")
        if frame.size != 8:
            failures.append(f"{name}: size {frame.size}")
        for s in frame.signals:
            if not s.comment or "Not available: raw" not in s.comment:
                failures.append(f"{name}.{s.name}: comment does not give the not-available value")
            if not_available_raw(s) is None:
                failures.append(f"{name}.{s.name}: no NotAvailable VAL_ entry")
            if not s.is_little_endian:
                failures.append(f"{name}.{s.name}: not little-endian")
    heading = names.get("VesselHeading")
    if heading is not None:
        ref = heading.signal_by_name("Reference")
        if ref is None or ref.values.get(0) != "True" or ref.values.get(1) != "Magnetic":
            failures.append(f"Reference VAL_ {ref.values if ref else None}")

    with open(expect_path) as f:
        expected = [e for e in json.load(f) if "signals" in e]
    seen = set()
    values = 0
    for exp in expected:
        (line,) = exp["lines"]
        ident, data = line.split(" ")[2].split("#")
        where = f"{exp['case']} ({line})"
        frame = db.frame_by_id(canmatrix.ArbitrationId(int(ident, 16), extended=True))
        if frame is None or frame.name != exp["message"]:
            failures.append(f"{where}: canmatrix finds {frame.name if frame else 'no message'}")
            continue
        seen.add(frame.name)
        decoded = frame.decode(bytes.fromhex(data))
        for name, given in exp["signals"].items():
            signal = frame.signal_by_name(name)
            if signal is None or name not in decoded:
                failures.append(f"{where}: signal {name} missing in the DBC")
                continue
            values += 1
            d = decoded[name]
            if given["value"] is None:
                if d.raw_value != not_available_raw(signal):
                    failures.append(f"{where}: {name} raw {d.raw_value}, expected not available")
                continue
            if abs(float(d.phys_value) - given["value"]) > float(signal.factor) / 2 + 1e-9:
                failures.append(f"{where}: {name} = {d.phys_value}, encoder was given {given['value']}")
            if "name" in given and d.named_value != given["name"]:
                failures.append(f"{where}: {name} named {d.named_value!r}, expected {given['name']!r}")
    for name in sorted(set(MESSAGES) - seen):
        failures.append(f"{name}: no frame of it was checked")

    for f in failures:
        print("FAIL:", f)
    print(f"canmatrix {canmatrix.__version__}: {dbc_path}: {len(db.frames)} messages, "
          f"{len(expected)} frames, {values} signal values, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
