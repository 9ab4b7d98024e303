"""A small CAN client of compass-gateway for tests and the demo: it speaks to the gateway over
SocketCAN (tools/socketcan.py, the standard library's CAN_RAW socket) and decodes every frame
with the SHIPPED DBC through a third-party DBC library (canmatrix), so what it reports is what
any DBC-based tool on the bus would see.

The DBC is one of node 0 (the shipped one, or `compass-decode --print-dbc --extended` for 29-bit
identifiers); the client moves its identifiers to `node_id`. With 29-bit identifiers the command
pair is addressed (J1939 Proprietary A, PGN 0xEF00): the client sends GatewayCommand from its own
`source_address` to the node and takes only the GatewayCommandAcks addressed back to it.

Run with Debian's interpreter (/usr/bin/python3), which has python3-canmatrix.
"""

import contextlib
import io
import math
import os
import sys
import time

from socketcan import CanSocket, Frame  # noqa: E402 (tools/, next to this file)

with contextlib.redirect_stderr(io.StringIO()):  # canmatrix lists its optional formats on import
    import canmatrix.formats

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_DBC = os.path.join(HERE, "..", "dbc", "compass_gateway.dbc")

# The service tool's address in a 29-bit DBC (can/id_scheme.hpp kDefaultToolAddress).
DBC_TOOL_ADDRESS = 249

OPCODES = {
    "StartCalibration": 1,
    "FinishCalibration": 2,
    "AbortCalibration": 3,
    "CommitCalibration": 4,
    "RevertCalibration": 5,
    "RequestStatus": 6,
    "SetDeclination": 7,
    "AdoptMonitorEstimate": 8,
}


class Decoded:
    """One received frame: message name, physical values, VAL_ names where the DBC has them."""

    def __init__(self, name, values, named, timestamp, raw):
        self.name = name
        self.values = values  # signal -> physical value (float) or None when not-available
        self.named = named  # signal -> VAL_ name (str) for enumerated signals
        self.timestamp = timestamp
        self.raw = raw

    def __getitem__(self, signal):
        return self.values[signal]

    def __repr__(self):
        return f"{self.name}({self.values})"


def node_frame_id(frame, node_id, source_address=DBC_TOOL_ADDRESS):
    """The identifier of a node-0 DBC frame for gateway `node_id` (and, for the addressed 29-bit
    pair, the tool at `source_address`)."""
    ident = frame.arbitration_id.id
    if not frame.arbitration_id.extended or ((ident >> 16) & 0xFF) >= 240:
        return ident + node_id  # standard, or J1939 PDU2 (broadcast): the node is in the low bits
    # PDU1, addressed: destination in bits 15..8, source in 7..0.
    high = ident & ~0xFFFF
    if "ServiceTool" in frame.transmitters:
        return high | (node_id << 8) | source_address  # GatewayCommand: tool -> node
    return high | (source_address << 8) | node_id  # GatewayCommandAck: node -> tool


class GatewayClient:
    def __init__(self, channel="vcan0", dbc_path=DEFAULT_DBC, node_id=0,
                 source_address=DBC_TOOL_ADDRESS):
        with contextlib.redirect_stderr(io.StringIO()):
            self.db = canmatrix.formats.loadp_flat(dbc_path)
        self.node_id = node_id
        self.source_address = source_address  # 29-bit identifiers only
        self.bus = CanSocket(channel)
        self.frames = {}
        for f in self.db.frames:
            ident = node_frame_id(f, node_id, source_address)
            self.frames[(ident, f.arbitration_id.extended)] = f
        self._na = {}  # (message, signal) -> raw not-available value, from the DBC comments
        for f in self.db.frames:
            for s in f.signals:
                na = _not_available_raw(s)
                if na is not None:
                    self._na[(f.name, s.name)] = na
        self.sequence = 0

    def close(self):
        self.bus.close()

    def frame(self, name):
        return self.db.frame_by_name(name)

    def _frame_of(self, msg):
        """The DBC frame of a received frame, or None (not ours, remote, wrong length)."""
        f = self.frames.get((msg.arbitration_id, msg.is_extended_id))
        if f is None or msg.is_error_frame or msg.is_remote_frame or len(msg.data) != f.size:
            return None
        return f

    def decode(self, msg):
        f = self._frame_of(msg)
        return None if f is None else self._decode(f, msg)

    def _decode(self, f, msg):
        decoded = f.decode(bytes(msg.data))
        values, named = {}, {}
        for sig_name, d in decoded.items():
            na = self._na.get((f.name, sig_name))
            if na is not None and int(d.raw_value) == na:
                values[sig_name] = None
                continue
            values[sig_name] = float(d.phys_value)
            if d.signal.values:
                named[sig_name] = d.signal.values.get(int(d.raw_value), str(int(d.raw_value)))
        return Decoded(f.name, values, named, msg.timestamp, bytes(msg.data))

    def receive(self, timeout=1.0):
        msg = self.bus.recv(timeout)
        if msg is None:
            return None
        return self.decode(msg)

    def wait_for(self, predicate, timeout):
        """Frames until predicate(decoded) is true; returns it, or None after `timeout` s."""
        deadline = time.monotonic() + timeout
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            d = self.receive(min(left, 0.5))
            if d is not None and predicate(d):
                return d

    def collect(self, seconds, names=None):
        """Every frame of the next `seconds` s (of the messages `names` only, when given). One
        clock read per frame, and only the kept frames decoded: inside the vcan runner a clock
        read is a system call, and the decode is most of this process's CPU."""
        out = []
        deadline = time.monotonic() + seconds
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                return out
            msg = self.bus.recv(min(0.2, left))
            f = None if msg is None else self._frame_of(msg)
            if f is not None and (names is None or f.name in names):
                out.append(self._decode(f, msg))

    def send_raw(self, data, dlc=None, remote=False):
        f = self.frame("GatewayCommand")
        can_id = node_frame_id(f, self.node_id, self.source_address)
        msg = Frame(can_id, is_extended_id=f.arbitration_id.extended,
                    data=b"" if remote else bytes(data), is_remote_frame=remote,
                    dlc=dlc if dlc is not None else (0 if remote else len(data)))
        self.bus.send(msg)

    def encode_command(self, opcode, sequence, argument=0):
        f = self.frame("GatewayCommand")
        op = OPCODES[opcode] if isinstance(opcode, str) else int(opcode)
        raw = {"Opcode": op, "Sequence": sequence, "Argument": argument}
        return _pack(f, raw)

    def command(self, opcode, argument=0, timeout=3.0, sequence=None):
        """Send a GatewayCommand and wait for its GatewayCommandAck; returns the Result name."""
        if sequence is None:
            self.sequence = (self.sequence + 1) % 255
            sequence = self.sequence
        self.send_raw(self.encode_command(opcode, sequence, argument))
        ack = self.wait_for(lambda d: d.name == "GatewayCommandAck"
                            and d.values.get("Sequence") == sequence, timeout)
        if ack is None:
            raise TimeoutError(f"no GatewayCommandAck for {opcode} seq {sequence}")
        return ack.named.get("Result", str(ack.values.get("Result")))


# Small statistics the clients (demo, e2e tests) use on decoded values.
def mean(xs):
    xs = list(xs)
    return sum(xs) / len(xs) if xs else float("nan")


def mean_angle_deg(xs):
    """Circular mean: 359.9 and 0.1 average to 0, not 180."""
    xs = list(xs)
    s = sum(math.sin(math.radians(x)) for x in xs)
    c = sum(math.cos(math.radians(x)) for x in xs)
    return math.degrees(math.atan2(s, c)) % 360.0 if xs else float("nan")


def angle_diff_deg(a, b):
    return (a - b + 180.0) % 360.0 - 180.0


def _pack(frame, raw_values):
    """Pack raw (integer) signal values little-endian (Intel) as the DBC lays them out."""
    word = 0
    for s in frame.signals:
        if s.name not in raw_values:
            continue
        v = int(raw_values[s.name]) & ((1 << s.size) - 1)
        word |= v << s.start_bit
    return word.to_bytes(frame.size, "little")


def _not_available_raw(signal):
    """The raw not-available value a signal's DBC comment documents ("not available: raw N")."""
    text = (signal.comment or "").lower()
    marker = "not available: raw "
    i = text.find(marker)
    if i < 0:
        return None
    digits = ""
    for ch in text[i + len(marker):]:
        if ch.isdigit() or (ch in "-x" and not digits) or (digits.startswith("0x") and ch in "abcdef"):
            digits += ch
        else:
            break
    try:
        return int(digits, 0)
    except ValueError:
        return None


if __name__ == "__main__":
    c = GatewayClient(sys.argv[1] if len(sys.argv) > 1 else "vcan0")
    while True:
        d = c.receive(1.0)
        if d:
            print(d.name, d.values, d.named)
