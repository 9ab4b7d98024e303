#!/usr/bin/python3
"""A CAN bridge for the missing-ack test: copies every frame between two interfaces (vcan0 with
the gateway, vcan1 with the tool) and drops the first N GatewayCommandAck frames on their way to
the tool, so the tool sees a command go unanswered and must retry it.

Usage: ack_dropper.py GATEWAY_IFACE TOOL_IFACE ACK_ID_HEX [N]   (prints "ready" when bridging)
"""
import select
import socket
import struct
import sys

FRAME = struct.Struct("=IB3x8s")


def open_raw(iface):
    s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    s.bind((iface,))
    return s


def main():
    gw_iface, tool_iface, ack_hex = sys.argv[1:4]
    to_drop = int(sys.argv[4]) if len(sys.argv) > 4 else 1
    ack_id = int(ack_hex, 16)
    gw, tool = open_raw(gw_iface), open_raw(tool_iface)
    print("ready", flush=True)
    while True:
        ready, _, _ = select.select([gw, tool], [], [])
        for s in ready:
            frame = s.recv(FRAME.size)
            can_id = FRAME.unpack(frame)[0] & 0x1FFFFFFF
            if s is gw:
                if can_id == ack_id and to_drop > 0:
                    to_drop -= 1
                    print(f"dropped ack {frame[8:].hex()}", flush=True)
                    continue
                tool.send(frame)
            else:
                gw.send(frame)


if __name__ == "__main__":
    main()
