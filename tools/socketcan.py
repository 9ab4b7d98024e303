"""Raw SocketCAN for the Python clients (tools/cgw_client.py, the e2e tests' n2k_client): a
CAN_RAW socket of the standard library (socket.AF_CAN), with the kernel's receive timestamp.

Why not python-can: these clients run inside User-Mode Linux in the vcan tests, where every
system call is a ptrace round trip. python-can's import alone (pkg_resources scanning every
installed distribution) cost 2.4 s there, per test process, and its recv() made an ioctl
(SIOCGSTAMP) and several clock reads per frame. Here a queued frame costs one recvmsg, its
timestamp in it (SO_TIMESTAMP, as candump takes it), and the ioctl(SIOCGIFNAME) by which CPython
names the interface of every AF_CAN recvmsg.

Frame has the attribute names of python-can's Message, so decoders written for one read the
other.
"""

import select
import socket
import struct
import time

from socket import CAN_EFF_FLAG, CAN_EFF_MASK, CAN_ERR_FLAG, CAN_RTR_FLAG, CAN_SFF_MASK

SO_TIMESTAMP = 29  # <asm-generic/socket.h> SO_TIMESTAMP_OLD; the socket module does not export it

# struct can_frame: can_id, len, __pad, __res0, len8_dlc, data[8].
_FRAME = struct.Struct("=IB3x8s")
_TIMEVAL = struct.Struct("=qq")  # struct timeval on the 64-bit Linux the tests run on


class Frame:
    """A classic CAN frame. timestamp: the kernel's receive time, s since the epoch (0.0 for a
    frame built here)."""

    __slots__ = ("arbitration_id", "is_extended_id", "is_remote_frame", "is_error_frame", "dlc",
                 "data", "timestamp")

    def __init__(self, arbitration_id, is_extended_id=False, data=b"", is_remote_frame=False,
                 is_error_frame=False, dlc=None, timestamp=0.0):
        self.arbitration_id = arbitration_id
        self.is_extended_id = is_extended_id
        self.is_remote_frame = is_remote_frame
        self.is_error_frame = is_error_frame
        self.data = bytes(data)
        self.dlc = len(self.data) if dlc is None else dlc
        self.timestamp = timestamp

    def __repr__(self):
        ident = f"{self.arbitration_id:08X}" if self.is_extended_id else f"{self.arbitration_id:03X}"
        return f"Frame({ident}#{'R' if self.is_remote_frame else self.data.hex().upper()})"


class CanSocket:
    """A CAN_RAW socket bound to one interface: every frame on it but our own (the kernel's
    default: CAN_RAW_RECV_OWN_MSGS off, loopback to the other sockets on)."""

    def __init__(self, channel):
        self._sock = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
        try:
            self._sock.setsockopt(socket.SOL_SOCKET, SO_TIMESTAMP, 1)
            self._sock.bind((channel,))
            self._sock.setblocking(False)
        except OSError:
            self._sock.close()
            raise
        self._poll = select.poll()
        self._poll.register(self._sock, select.POLLIN)
        self._ancillary = socket.CMSG_SPACE(_TIMEVAL.size)

    def close(self):
        self._sock.close()

    def recv(self, timeout=None):
        """The next frame, or None when none came within `timeout` s (None: wait forever;
        0: only what is already queued)."""
        frame = self._read()
        if frame is not None or (timeout is not None and timeout <= 0):
            return frame
        # Round up: a timeout shorter than a millisecond must not become a busy poll(0).
        wait_ms = -1 if timeout is None else max(1, int(timeout * 1000.0 + 0.999))
        if not self._poll.poll(wait_ms):
            return None
        return self._read()

    def send(self, frame):
        can_id = frame.arbitration_id & (CAN_EFF_MASK if frame.is_extended_id else CAN_SFF_MASK)
        if frame.is_extended_id:
            can_id |= CAN_EFF_FLAG
        if frame.is_remote_frame:
            can_id |= CAN_RTR_FLAG
        data = b"" if frame.is_remote_frame else frame.data
        self._sock.send(_FRAME.pack(can_id, frame.dlc, data.ljust(8, b"\0")))

    def _read(self):
        try:
            raw, ancdata, _, _ = self._sock.recvmsg(_FRAME.size, self._ancillary)
        except BlockingIOError:
            return None
        if len(raw) != _FRAME.size:
            return None  # not a classic frame (CAN FD is not enabled on this socket)
        can_id, length, data = _FRAME.unpack(raw)
        stamp = None
        for level, kind, payload in ancdata:
            if level == socket.SOL_SOCKET and kind == SO_TIMESTAMP and len(payload) >= _TIMEVAL.size:
                sec, usec = _TIMEVAL.unpack_from(payload)
                stamp = sec + usec / 1e6
        extended = bool(can_id & CAN_EFF_FLAG)
        remote = bool(can_id & CAN_RTR_FLAG)
        return Frame(can_id & (CAN_EFF_MASK if extended else CAN_SFF_MASK), is_extended_id=extended,
                     data=b"" if remote else data[:min(length, 8)], is_remote_frame=remote,
                     is_error_frame=bool(can_id & CAN_ERR_FLAG), dlc=length,
                     timestamp=time.time() if stamp is None else stamp)
