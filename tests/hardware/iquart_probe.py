#!/usr/bin/env python3
"""An IQUART client written from the public protocol alone (reference: the vendor's
protocol documentation; framing 0x55 | len | type | payload | crc16 little-endian,
CRC-16/CCITT-FALSE over len, type and payload). It shares no code with tippick: it
checks that the simulated arm answers what a third-party client asks.

Usage: iquart_probe.py DEVICE [--modules 0,1] [--coast]
Asks every module for its angle, speed (type 59) and torque estimate (type 50),
prints one JSON object of the replies, and exits 0 when every request got a reply
whose CRC, length and addressing are right, 1 otherwise. With --coast it also sends
ctrl_coast to every module.
"""
import argparse
import json
import os
import select
import struct
import sys
import termios
import time
import tty

START = 0x55
GET, SET, REPLY = 0, 1, 3
ANGLE_CONTROL, BRUSHLESS_DRIVE = 59, 50
REQUESTS = [(ANGLE_CONTROL, 11, "angle_rad"), (ANGLE_CONTROL, 12, "velocity_rad_s"),
            (BRUSHLESS_DRIVE, 37, "torque_nm")]


def crc16(data: bytes) -> int:
    crc = 0xFFFF
    for byte in data:
        crc ^= byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) if crc & 0x8000 else (crc << 1)
            crc &= 0xFFFF
    return crc


def frame(msg_type: int, payload: bytes) -> bytes:
    body = bytes([len(payload), msg_type]) + payload
    crc = crc16(body)
    return bytes([START]) + body + bytes([crc & 0xFF, crc >> 8])


def request(msg_type: int, sub_id: int, obj_id: int, access: int, data: bytes = b"") -> bytes:
    return frame(msg_type, bytes([sub_id, (obj_id << 2) | access]) + data)


def parse(buffer: bytearray):
    """Yields (type, payload) of every valid frame; drops bytes it has judged."""
    while True:
        try:
            start = buffer.index(START)
        except ValueError:
            buffer.clear()
            return
        del buffer[:start]
        if len(buffer) < 2:
            return
        length = buffer[1]
        if length > 59:
            del buffer[0]
            continue
        if len(buffer) < length + 5:
            return
        body = bytes(buffer[1:3 + length])
        crc = buffer[3 + length] | (buffer[4 + length] << 8)
        if crc != crc16(body):
            del buffer[0]
            continue
        del buffer[:5 + length]
        yield body[1], body[2:]


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("device")
    parser.add_argument("--modules", default="0,1")
    parser.add_argument("--coast", action="store_true")
    parser.add_argument("--timeout", type=float, default=3.0)
    args = parser.parse_args()
    modules = [int(m) for m in args.modules.split(",")]
    fd = os.open(args.device, os.O_RDWR | os.O_NOCTTY)
    tty.setraw(fd)
    termios.tcflush(fd, termios.TCIOFLUSH)
    wanted = {}
    for module in modules:
        for msg_type, sub_id, name in REQUESTS:
            wanted[(msg_type, sub_id, module)] = name
            os.write(fd, request(msg_type, sub_id, module, GET))
        if args.coast:
            os.write(fd, request(ANGLE_CONTROL, 2, module, SET))
    got = {}
    buffer = bytearray()
    deadline = time.monotonic() + args.timeout
    while len(got) < len(wanted) and time.monotonic() < deadline:
        ready, _, _ = select.select([fd], [], [], 0.05)
        if not ready:
            continue
        buffer += os.read(fd, 256)
        for msg_type, payload in parse(buffer):
            if len(payload) != 6:
                continue
            sub_id, address = payload[0], payload[1]
            key = (msg_type, sub_id, address >> 2)
            if address & 3 == REPLY and key in wanted:
                got[key] = struct.unpack("<f", payload[2:6])[0]
    os.close(fd)
    out = {str(m): {wanted[k]: got[k] for k in got if k[2] == m} for m in modules}
    print(json.dumps(out, sort_keys=True))
    return 0 if len(got) == len(wanted) else 1


if __name__ == "__main__":
    sys.exit(main())
