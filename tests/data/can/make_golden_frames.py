#!/usr/bin/python3
"""Writes golden_frames.txt: frames of the native protocol <-> physical values, produced by an
encoder that is NOT ours (canmatrix, from the shipped DBC), so the C++ codec is checked against
an independent implementation of the same DBC. Run once by hand when the protocol changes:

    /usr/bin/python3 tests/data/can/make_golden_frames.py dbc/compass_gateway.dbc \
        > tests/data/can/golden_frames.txt

Unused bits are set to 1 afterwards (canmatrix leaves them 0; the protocol sends 1s).
"""
import decimal
import logging
import sys

logging.disable(logging.WARNING)  # import-time notes about optional formats Debian lacks
import canmatrix.formats  # noqa: E402
logging.disable(logging.NOTSET)

NA = None
# (message, {signal: physical value or NA}) -- every signal of the message, exact raw steps.
CASES = [
    ("CompassHeading", dict(Heading="123.45", Pitch="-1.5", Roll="12.34", HeadingReference=0,
                            Compensated=1, LevelAssumed=0, SensorState=0, Counter=17)),
    ("CompassHeading", dict(Heading="0", Pitch="-90", Roll="-180", HeadingReference=1,
                            Compensated=0, LevelAssumed=1, SensorState=3, Counter=0)),
    ("CompassHeading", dict(Heading="359.99", Pitch="90", Roll="180", HeadingReference=0,
                            Compensated=1, LevelAssumed=0, SensorState=0, Counter=254)),
    ("CompassHeading", dict(Heading=NA, Pitch=NA, Roll=NA, HeadingReference=0, Compensated=0,
                            LevelAssumed=NA, SensorState=2, Counter=5)),
    # SensorState FieldDisturbed (4): a valid, degraded heading.
    ("CompassHeading", dict(Heading="271.3", Pitch="2.5", Roll="-1.25", HeadingReference=0,
                            Compensated=1, LevelAssumed=0, SensorState=4, Counter=42)),
    ("CompassField", dict(FieldX="18.52", FieldY="-3.07", FieldZ="44.91", Counter=17)),
    ("CompassField", dict(FieldX="-327.68", FieldY="327.66", FieldZ=NA, Counter=254)),
    ("CompassFieldRaw", dict(RawFieldX="18.77", RawFieldY="-2.95", RawFieldZ="44.63", Counter=17)),
    ("CompassFieldRaw", dict(RawFieldX=NA, RawFieldY=NA, RawFieldZ=NA, Counter=NA)),
    ("GatewayCommand", dict(Opcode=1, Sequence=9, Argument=120)),
    ("GatewayCommand", dict(Opcode=7, Sequence=254, Argument=-1250)),
    ("GatewayCommand", dict(Opcode=3, Sequence=0, Argument=NA)),
    ("GatewayCommand", dict(Opcode=6, Sequence=200, Argument=-2147483648)),
    ("GatewayCommandAck", dict(Opcode=1, Sequence=9, Result=0)),
    ("GatewayCommandAck", dict(Opcode=NA, Sequence=NA, Result=5)),
    ("CalibrationStatus", dict(State=1, Progress="37.5", CoverageDeg="182.25", Samples=1234,
                               Reason=0)),
    ("CalibrationStatus", dict(State=4, Progress=NA, CoverageDeg=NA, Samples=NA, Reason=2)),
    ("CalibrationStatus", dict(State=5, Progress="100", CoverageDeg="360", Samples=65534,
                               Reason=0)),
    # Reason values appended after 9 (calib's not_converged and non_finite_input).
    ("CalibrationStatus", dict(State=3, Progress="100", CoverageDeg="360", Samples=400,
                               Reason=10)),
    ("CalibrationStatus", dict(State=4, Progress="12.5", CoverageDeg="45", Samples=60,
                               Reason=12)),
    ("CalibrationResult", dict(Alpha="5", Beta="-10", SigmaAlpha="0.0075", SigmaBeta="0.008",
                               Quality=0, Active=1)),
    ("CalibrationResult", dict(Alpha="-32.768", Beta="32.766", SigmaAlpha="4.095",
                               SigmaBeta="0", Quality=2, Active=0)),
    ("CalibrationResult", dict(Alpha=NA, Beta=NA, SigmaAlpha=NA, SigmaBeta=NA, Quality=NA,
                               Active=NA)),
    ("GatewayHealth", dict(Uptime=86400, SensorState=0, BusState=0, CalibrationFile=0,
                           SerialLinesAccepted=10,
                           SerialLinesRejected=1, CanFramesDropped=0, CommandsRejected=2)),
    ("GatewayHealth", dict(Uptime=16777214, SensorState=1, BusState=4, CalibrationFile=3,
                           SerialLinesAccepted=254, SerialLinesRejected=0, CanFramesDropped=254,
                           CommandsRejected=126)),
    ("GatewayHealth", dict(Uptime=NA, SensorState=NA, BusState=NA, CalibrationFile=NA,
                           SerialLinesAccepted=NA,
                           SerialLinesRejected=NA, CanFramesDropped=NA, CommandsRejected=NA)),
    # Cumulative counters: no not-available value, the top raw value is a count.
    ("GatewayCounters", dict(SerialLinesAccepted=72000000, SerialLinesRejected=17)),
    ("GatewayCounters", dict(SerialLinesAccepted=4294967295, SerialLinesRejected=0)),
    ("GatewayDrops", dict(CanRxDroppedKernel=1, CommandsDroppedBudget=300, CanFramesDropped=0,
                          CommandsRejected=2)),
    ("GatewayDrops", dict(CanRxDroppedKernel=65535, CommandsDroppedBudget=0,
                          CanFramesDropped=65535, CommandsRejected=65534)),
    # Multiplexed: the signals of the page the multiplexor Page names (0 Mount, 1 Tilt,
    # 2 Disturbance), the other pages' bits stay 1.
    ("CompassIntegrity", dict(Page=0, MountState=2, MountAlpha="2.61", MountBeta="-0.68",
                              MountSigmaAlpha="0.14", MountSigmaBeta="0.12",
                              WindowTurning=4320)),
    ("CompassIntegrity", dict(Page=0, MountState=3, MountAlpha=NA, MountBeta=NA,
                              MountSigmaAlpha=NA, MountSigmaBeta=NA, WindowTurning=NA)),
    ("CompassIntegrity", dict(Page=0, MountState=1, MountAlpha="-81.92", MountBeta="81.9",
                              MountSigmaAlpha="2.54", MountSigmaBeta="0", WindowTurning=8190)),
    ("CompassIntegrity", dict(Page=1, TiltAlpha="1.05", TiltBeta="-0.47", TiltSigmaAlpha="0.31",
                              TiltSigmaBeta="0.22", EstimatesDisagree=0)),
    ("CompassIntegrity", dict(Page=1, TiltAlpha=NA, TiltBeta=NA, TiltSigmaAlpha=NA,
                              TiltSigmaBeta=NA, EstimatesDisagree=1)),
    ("CompassIntegrity", dict(Page=2, Disturbed=1, MagnitudeDeviation="4.9",
                              InclinationDeviation="-2.1", HeadingSigma="14.2", Disturbances=1)),
    ("CompassIntegrity", dict(Page=2, Disturbed=0, MagnitudeDeviation="-102.4",
                              InclinationDeviation="204.7", HeadingSigma="102.3",
                              Disturbances=65534)),
    ("CompassIntegrity", dict(Page=2, Disturbed=NA, MagnitudeDeviation=NA,
                              InclinationDeviation=NA, HeadingSigma=NA, Disturbances=NA)),
]


def carried(frame, values):
    """The signals a frame carries: all, or in a multiplexed message the multiplexor, the
    signals of every page and those of the page it names."""
    mux = next((s for s in frame.signals if s.multiplex == "Multiplexor"), None)
    if mux is None:
        return list(frame.signals)
    page = values[mux.name]
    return [s for s in frame.signals if s.multiplex in (None, "Multiplexor") or s.multiplex == page]


def na_raw(signal):
    for raw, name in signal.values.items():
        if name == "NotAvailable":
            return int(raw)
    raise SystemExit(f"{signal.name}: no NotAvailable value in the DBC")


def main():
    db = canmatrix.formats.loadp_flat(sys.argv[1])
    print("# Golden frames of the native protocol (node 0, standard IDs) <-> physical values.")
    print("# Generated by make_golden_frames.py with canmatrix from dbc/compass_gateway.dbc,")
    print("# independently of the C++ encoder. Format: <ID>#<DATA>  <Message>  <Signal>=<value|NA>")
    for name, values in CASES:
        frame = db.frame_by_name(name)
        signals = carried(frame, values)
        assert sorted(values) == sorted(s.name for s in signals), name
        raw = {}
        used = 0
        for s in signals:
            v = values[s.name]
            # canmatrix's own scaling (Signal.phys2raw, decimal arithmetic); NA is a raw value.
            raw[s.name] = na_raw(s) if v is NA else int(s.phys2raw(decimal.Decimal(str(v))))
            used |= ((1 << s.size) - 1) << s.start_bit
        data = bytearray(frame.encode(raw))
        word = int.from_bytes(data, "little") | (~used & ((1 << 64) - 1))
        data = word.to_bytes(8, "little")
        text = " ".join(f"{k}={'NA' if v is NA else v}" for k, v in values.items())
        print(f"{frame.arbitration_id.id:03X}#{data.hex().upper()}  {name}  {text}")


if __name__ == "__main__":
    main()
