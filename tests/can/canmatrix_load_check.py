#!/usr/bin/python3
"""The shipped DBC loads in Debian's python3-canmatrix without a warning or error, and holds the
protocol's messages and signals with the names the protocol requires.

    canmatrix_load_check.py dbc/compass_gateway.dbc
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from canmatrix_strict import load_dbc, not_available_raw  # noqa: E402

REQUIRED = {
    "CompassHeading": ["Heading", "Pitch", "Roll", "HeadingReference", "Compensated",
                       "LevelAssumed", "SensorState", "Counter"],
    "CompassField": ["FieldX", "FieldY", "FieldZ"],
    "CompassFieldRaw": ["RawFieldX", "RawFieldY", "RawFieldZ"],
    "CalibrationStatus": ["State", "Progress", "CoverageDeg", "Samples", "Reason"],
    "CalibrationResult": ["Alpha", "Beta", "SigmaAlpha", "SigmaBeta", "Quality", "Active"],
    "GatewayCommand": ["Opcode", "Sequence", "Argument"],
    "GatewayCommandAck": ["Opcode", "Sequence", "Result"],
    "GatewayHealth": ["Uptime", "SensorState", "BusState", "CalibrationFile",
                      "SerialLinesAccepted", "SerialLinesRejected", "CanFramesDropped",
                      "CommandsRejected"],
    "GatewayCounters": ["SerialLinesAccepted", "SerialLinesRejected"],
    "GatewayDrops": ["CanRxDroppedKernel", "CommandsDroppedBudget", "CanFramesDropped",
                     "CommandsRejected"],
    "CompassIntegrity": ["Page", "MountState", "MountAlpha", "MountBeta", "MountSigmaAlpha",
                         "MountSigmaBeta", "WindowTurning", "TiltAlpha", "TiltBeta",
                         "TiltSigmaAlpha", "TiltSigmaBeta", "EstimatesDisagree", "Disturbed",
                         "MagnitudeDeviation", "InclinationDeviation", "HeadingSigma",
                         "Disturbances"],
}
# The multiplexed message: its multiplexor and which page (its value) each other signal is on.
MULTIPLEXED = {
    "CompassIntegrity": ("Page", {"MountState": 0, "MountAlpha": 0, "MountBeta": 0,
                                  "MountSigmaAlpha": 0, "MountSigmaBeta": 0, "WindowTurning": 0,
                                  "TiltAlpha": 1, "TiltBeta": 1, "TiltSigmaAlpha": 1,
                                  "TiltSigmaBeta": 1, "EstimatesDisagree": 1, "Disturbed": 2,
                                  "MagnitudeDeviation": 2, "InclinationDeviation": 2,
                                  "HeadingSigma": 2, "Disturbances": 2}),
}
CYCLE_MS = {"CompassHeading": 100, "CompassField": 100, "CompassFieldRaw": 100,
            "CalibrationStatus": 5000, "GatewayHealth": 1000, "GatewayCommand": 0,
            "GatewayCommandAck": 0, "CalibrationResult": 0, "GatewayCounters": 1000,
            "GatewayDrops": 1000, "CompassIntegrity": 1000}
# Cumulative wrapping counters: every raw value is a count, so they have no not-available value
# (their comment says so instead).
CUMULATIVE = {"GatewayCounters", "GatewayDrops"}


def main():
    path = sys.argv[1]
    db, failures = load_dbc(path)
    names = {f.name: f for f in db.frames}
    if set(names) != set(REQUIRED):
        failures.append(f"messages {sorted(names)} != {sorted(REQUIRED)}")
    for message, signals in REQUIRED.items():
        frame = names.get(message)
        if frame is None:
            continue
        have = {s.name for s in frame.signals}
        for s in signals:
            if s not in have:
                failures.append(f"{message}.{s} missing")
        if frame.cycle_time != CYCLE_MS[message]:
            failures.append(f"{message}: cycle time {frame.cycle_time}, expected {CYCLE_MS[message]}")
        if frame.size != 8 or frame.arbitration_id.extended:
            failures.append(f"{message}: size {frame.size}, extended {frame.arbitration_id.extended}")
        for s in frame.signals:
            if not s.comment:
                failures.append(f"{message}.{s.name}: no comment")
            elif message in CUMULATIVE:
                if "No not-available value" not in s.comment:
                    failures.append(f"{message}.{s.name}: comment does not say it has no "
                                    "not-available value")
                if not_available_raw(s) is not None:
                    failures.append(f"{message}.{s.name}: a NotAvailable VAL_ entry")
                if "wrap around modulo" not in s.comment:
                    failures.append(f"{message}.{s.name}: comment does not say it wraps")
            elif "Not available: raw" not in s.comment:
                failures.append(f"{message}.{s.name}: comment does not give the not-available value")
            if message not in CUMULATIVE and not_available_raw(s) is None:
                failures.append(f"{message}.{s.name}: no NotAvailable VAL_ entry")
            if not s.is_little_endian:
                failures.append(f"{message}.{s.name}: not little-endian")
    for message, (mux, pages) in MULTIPLEXED.items():
        frame = names.get(message)
        if frame is None:
            continue
        if not frame.is_multiplexed:
            failures.append(f"{message}: canmatrix does not see it multiplexed")
        for s in frame.signals:
            expected = "Multiplexor" if s.name == mux else pages.get(s.name)
            if s.multiplex != expected:
                failures.append(f"{message}.{s.name}: multiplex {s.multiplex!r}, expected "
                                f"{expected!r}")
    heading = names.get("CompassHeading")
    if heading is not None:
        ref = heading.signal_by_name("HeadingReference")
        if ref is not None and (ref.values.get(0) != "Magnetic" or ref.values.get(1) != "True"):
            failures.append(f"HeadingReference VAL_ {ref.values}")

    for f in failures:
        print("FAIL:", f)
    print(f"{path}: {len(db.frames)} messages, "
          f"{sum(len(f.signals) for f in db.frames)} signals, {len(failures)} problems")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
