"""A small NMEA 2000 service-tool client of compass-gateway for the e2e tests: a raw SocketCAN
socket (tools/socketcan.py), sending the proprietary calibration commands (PGN 61184 addressed to
the gateway) from a tool address and decoding the gateway's proprietary PGNs with the SHIPPED
NMEA 2000 DBC (dbc/compass_gateway_nmea2000.dbc) through canmatrix.

Frames are matched to DBC messages by PGN, never by the full CAN ID: the DBC IDs carry the default
addresses (gateway 35, tool 249), but the gateway's source address is whatever it claimed. A
proprietary frame is only taken as ours when its header carries our manufacturer code and
industry code 4 (Marine); another maker's frame on the same PGN is not decoded.

Run with Debian's interpreter (/usr/bin/python3), which has python3-canmatrix.
"""

import contextlib
import io
import os
import sys
import time


with contextlib.redirect_stderr(io.StringIO()):  # canmatrix lists its optional formats on import
    import canmatrix.formats

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.environ.get("CGW_SOURCE_DIR", os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(SOURCE_DIR, "tools"))
from socketcan import CanSocket, Frame  # noqa: E402
DEFAULT_DBC = os.path.join(SOURCE_DIR, "dbc", "compass_gateway_nmea2000.dbc")

OPCODES = {
    "StartCalibration": 1,
    "FinishCalibration": 2,
    "AbortCalibration": 3,
    "CommitCalibration": 4,
    "RevertCalibration": 5,
    "RequestStatus": 6,
    "SetDeclination": 7,
}

PGN_PROPRIETARY_ADDRESSED = 61184  # 0xEF00
PGN_ISO_REQUEST = 59904  # 0xEA00
PGN_ADDRESS_CLAIM = 60928  # 0xEE00
GLOBAL = 255
INDUSTRY_MARINE = 4
DEFAULT_MANUFACTURER_CODE = 2046
DEFAULT_TOOL_ADDRESS = 249


def parse_id(can_id):
    """(priority, pgn, source, destination) of a 29-bit NMEA 2000 / J1939 CAN ID."""
    priority = (can_id >> 26) & 0x7
    dp = (can_id >> 24) & 0x3  # EDP and DP
    pf = (can_id >> 16) & 0xFF
    ps = (can_id >> 8) & 0xFF
    sa = can_id & 0xFF
    if pf < 240:  # PDU1: PS is the destination
        return priority, (dp << 16) | (pf << 8), sa, ps
    return priority, (dp << 16) | (pf << 8) | ps, sa, GLOBAL


def make_id(priority, pgn, source, destination=GLOBAL):
    pf = (pgn >> 8) & 0xFF
    if pf < 240:
        pgn = (pgn & 0x3FF00) | destination
    return (priority << 26) | (pgn << 8) | source


def proprietary_header(manufacturer_code, industry_code=INDUSTRY_MARINE):
    """The 16-bit header of a proprietary PGN: code (11 bits), 2 reserved bits (1s), industry."""
    word = (manufacturer_code & 0x7FF) | (0x3 << 11) | ((industry_code & 0x7) << 13)
    return word.to_bytes(2, "little")


def name_fields(name):
    """The ISO 11783-5 NAME fields of a 64-bit NAME."""
    return {
        "unique_number": name & 0x1FFFFF,
        "manufacturer_code": (name >> 21) & 0x7FF,
        "device_instance": (name >> 32) & 0xFF,
        "device_function": (name >> 40) & 0xFF,
        "device_class": (name >> 49) & 0x7F,
        "system_instance": (name >> 56) & 0xF,
        "industry_group": (name >> 60) & 0x7,
        "arbitrary_address_capable": bool(name >> 63),
    }


class N2kDecoded:
    """One received frame: DBC message name, PGN, addresses, physical values (None when
    not-available), VAL_ names of enumerated signals."""

    def __init__(self, name, pgn, priority, source, destination, values, named, timestamp, raw):
        self.name = name
        self.pgn = pgn
        self.priority = priority
        self.source = source
        self.destination = destination
        self.values = values
        self.named = named
        self.timestamp = timestamp
        self.raw = raw

    def __getitem__(self, signal):
        return self.values[signal]

    def __repr__(self):
        return f"{self.name}(src {self.source}, dst {self.destination}, {self.values})"


class N2kClient:
    def __init__(self, channel="vcan0", dbc_path=DEFAULT_DBC, address=DEFAULT_TOOL_ADDRESS,
                 gateway_address=None, manufacturer_code=DEFAULT_MANUFACTURER_CODE):
        with contextlib.redirect_stderr(io.StringIO()):
            self.db = canmatrix.formats.loadp_flat(dbc_path)
        self.address = address
        self.gateway_address = gateway_address  # None: take frames from any source address
        self.manufacturer_code = manufacturer_code
        self.bus = CanSocket(channel)
        # PGN -> DBC frames (61184 has two: the command to the gateway, the ack to the tool).
        self.by_pgn = {}
        for f in self.db.frames:
            _, pgn, _, _ = parse_id(f.arbitration_id.id)
            self.by_pgn.setdefault(pgn, []).append(f)
        self.sequence = 0
        self.claims = {}  # source address -> NAME, of every 60928 seen

    def close(self):
        self.bus.close()

    def frame(self, name):
        return self.db.frame_by_name(name)

    # --- receiving -------------------------------------------------------------------------

    def _dbc_frame_for(self, pgn, destination):
        frames = self.by_pgn.get(pgn)
        if not frames:
            return None
        if len(frames) == 1:
            return frames[0]
        # Two messages on one addressed PGN: tell them apart by where the frame goes.
        to_tool = destination == self.address
        for f in frames:
            _, _, _, dbc_dst = parse_id(f.arbitration_id.id)
            if (dbc_dst == DEFAULT_TOOL_ADDRESS) == to_tool:
                return f
        return None

    def decode(self, msg):
        if msg.is_error_frame or msg.is_remote_frame or not msg.is_extended_id:
            return None
        priority, pgn, source, destination = parse_id(msg.arbitration_id)
        data = bytes(msg.data)
        if pgn == PGN_ADDRESS_CLAIM and len(data) == 8:
            self.claims[source] = int.from_bytes(data, "little")
        if self.gateway_address is not None and source != self.gateway_address:
            return None
        f = self._dbc_frame_for(pgn, destination)
        if f is None or len(data) != f.size:
            return None
        decoded = f.decode(data)
        if "ManufacturerCode" in decoded:  # proprietary: only our maker's frames are ours
            if (int(decoded["ManufacturerCode"].raw_value) != self.manufacturer_code
                    or int(decoded["IndustryCode"].raw_value) != INDUSTRY_MARINE):
                return None
        values, named = {}, {}
        for sig_name, d in decoded.items():
            raw = int(d.raw_value)
            label = d.signal.values.get(raw) if d.signal.values else None
            if label == "NotAvailable":
                values[sig_name] = None
                continue
            values[sig_name] = float(d.phys_value)
            if label is not None:
                named[sig_name] = label
        return N2kDecoded(f.name, pgn, priority, source, destination, values, named,
                          msg.timestamp, data)

    def receive(self, timeout=1.0):
        msg = self.bus.recv(timeout)
        if msg is None:
            return None
        return self.decode(msg)

    def receive_raw(self, timeout=1.0):
        return self.bus.recv(timeout)

    def wait_for(self, predicate, timeout):
        """Decoded frames until predicate(decoded) is true; returns it, or None after timeout."""
        deadline = time.monotonic() + timeout
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            d = self.receive(min(left, 0.5))
            if d is not None and predicate(d):
                return d

    # One clock read per frame: inside the vcan runner each is a system call.
    def collect(self, seconds, names=None):
        out = []
        deadline = time.monotonic() + seconds
        while (left := deadline - time.monotonic()) > 0:
            d = self.receive(min(0.2, left))
            if d is not None and (names is None or d.name in names):
                out.append(d)
        return out

    def collect_raw(self, seconds):
        out = []
        deadline = time.monotonic() + seconds
        while (left := deadline - time.monotonic()) > 0:
            m = self.bus.recv(min(0.2, left))
            if m is not None:
                out.append(m)
        return out

    def drain(self):
        while self.bus.recv(0.0) is not None:
            pass

    # --- network management ----------------------------------------------------------------

    def send_request(self, pgn, destination=GLOBAL):
        msg = Frame(make_id(6, PGN_ISO_REQUEST, self.address, destination),
                    is_extended_id=True, data=pgn.to_bytes(3, "little"))
        self.bus.send(msg)

    def discover_gateway(self, timeout=2.0, device_function=160):
        """Requests every address claim and returns the address of the node whose NAME carries
        our manufacturer code, industry Marine and the gateway's function (None if none
        answered). Sets gateway_address."""
        self.send_request(PGN_ADDRESS_CLAIM)
        deadline = time.monotonic() + timeout
        found = None
        while time.monotonic() < deadline:
            m = self.bus.recv(min(0.2, max(0.0, deadline - time.monotonic())))
            if m is None or not m.is_extended_id:
                continue
            _, pgn, source, _ = parse_id(m.arbitration_id)
            if pgn != PGN_ADDRESS_CLAIM or len(m.data) != 8 or source >= 254:
                continue
            n = name_fields(int.from_bytes(bytes(m.data), "little"))
            if (n["manufacturer_code"] == self.manufacturer_code
                    and n["industry_group"] == INDUSTRY_MARINE
                    and n["device_function"] == device_function):
                found = source
                break
        self.gateway_address = found
        return found

    # --- commands --------------------------------------------------------------------------

    def encode_command(self, opcode, sequence, argument=0, manufacturer_code=None):
        f = self.frame("CalibrationCommand")
        op = OPCODES[opcode] if isinstance(opcode, str) else int(opcode)
        word = 0
        raw = {"Opcode": op, "Sequence": sequence, "Argument": argument}
        for s in f.signals:
            if s.name in raw:
                word |= (int(raw[s.name]) & ((1 << s.size) - 1)) << s.start_bit
        data = bytearray(word.to_bytes(f.size, "little"))
        code = self.manufacturer_code if manufacturer_code is None else manufacturer_code
        data[0:2] = proprietary_header(code)  # the DBC does not describe the reserved bits
        return bytes(data)

    def send_raw(self, data, destination=None, remote=False, dlc=None):
        dst = self.gateway_address if destination is None else destination
        if dst is None:
            raise RuntimeError("gateway address unknown (discover_gateway first)")
        msg = Frame(make_id(6, PGN_PROPRIETARY_ADDRESSED, self.address, dst),
                    is_extended_id=True, data=b"" if remote else bytes(data),
                    is_remote_frame=remote,
                    dlc=dlc if dlc is not None else (0 if remote else len(data)))
        self.bus.send(msg)

    def next_sequence(self):
        self.sequence = (self.sequence + 1) % 255  # 255 is not-available
        return self.sequence

    def wait_ack(self, sequence, timeout=3.0):
        return self.wait_for(lambda d: d.name == "CalibrationCommandAck"
                             and d.destination == self.address
                             and d.values.get("Sequence") == sequence, timeout)

    def command(self, opcode, argument=0, timeout=3.0, sequence=None):
        """Sends a CalibrationCommand to the gateway and waits for its CalibrationCommandAck
        (addressed to us, same Sequence); returns the Result name."""
        if sequence is None:
            sequence = self.next_sequence()
        self.send_raw(self.encode_command(opcode, sequence, argument))
        ack = self.wait_ack(sequence, timeout)
        if ack is None:
            raise TimeoutError(f"no CalibrationCommandAck for {opcode} seq {sequence}")
        return ack.named.get("Result", str(ack.values.get("Result")))


if __name__ == "__main__":
    c = N2kClient(sys.argv[1] if len(sys.argv) > 1 else "vcan0")
    while True:
        d = c.receive(1.0)
        if d:
            print(d)
