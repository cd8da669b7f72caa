#!/usr/bin/python3
"""Writes the hand-made seeds of fuzz_command_cdr: samples as quadmpc-ctl, ROS 2 tools and IMU
drivers put them on the wire (XCDR1 little and big endian, XCDR2), and a few broken ones. The
corpus also keeps inputs the fuzzer found (imu_xcdr2_short).

    transport/dds/fuzz/make_cdr_seeds.py OUT_DIR

Each file is the topic byte (0 Twist, 1 GaitCommand, 2 EStop, 3 Imu), the encapsulation header,
then the payload, laid out by hand from the IDL (transport/dds/idl)."""
import math
import struct
import sys
from pathlib import Path


class Cdr:
    def __init__(self, little=True, xcdr2=False):
        self.end = "<" if little else ">"
        self.max_align = 4 if xcdr2 else 8  # XCDR2 aligns 8-byte values to 4
        self.out = bytearray()
        self.header = bytes([0, (6 if xcdr2 else 0) + (1 if little else 0), 0, 0])

    def put(self, fmt, *values):
        align = min(struct.calcsize(fmt[0]), self.max_align)
        self.out += b"\0" * (-len(self.out) % align)
        self.out += struct.pack(self.end + fmt, *values)
        return self

    def string(self, text):
        data = text.encode() + b"\0"
        self.put("I", len(data))
        self.out += data
        return self

    def header_msg(self, sec=1766393000, nanosec=123456789, frame="base_link"):
        return self.put("i", sec).put("I", nanosec).string(frame)

    def doubles(self, *values):
        for v in values:
            self.put("d", v)
        return self

    def seed(self, topic):
        return bytes([topic]) + self.header + bytes(self.out)


def gait(cdr, mode, gait_type, params, twist):
    cdr.header_msg(frame="").put("B", mode).put("B", gait_type).doubles(*params, *twist)
    return cdr.seed(1)


def imu(cdr, q, gyro, accel, frame="imu_link"):
    cdr.header_msg(frame=frame).doubles(*q).doubles(0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.01)
    cdr.doubles(*gyro).doubles(*[0.0] * 9).doubles(*accel).doubles(-1.0, *[0.0] * 8)
    return cdr.seed(3)


def main(out):
    out.mkdir(parents=True, exist_ok=True)
    nan, inf = math.nan, math.inf
    seeds = {
        "twist_walk_le": Cdr().doubles(0.4, 0.0, 0.0, 0.0, 0.0, 0.2).seed(0),
        "twist_turn_be": Cdr(little=False).doubles(0, 0, 0, 0, 0, -0.5).seed(0),
        "twist_nan_xcdr2": Cdr(xcdr2=True).doubles(nan, 0, 0, 0, 0, inf).seed(0),
        "twist_short": Cdr().doubles(0.1, 0.2).seed(0),
        "gait_trot": gait(Cdr(), 4, 1, (0.5, 0.6, 0.08, 0.3), (0.5, 0, 0, 0, 0, 0)),
        "gait_stand_defaults": gait(Cdr(), 3, 0, (0, 0, 0, 0), (0,) * 6),
        "gait_bad_mode_be": gait(Cdr(little=False), 9, 7, (0.5, 0.6, 0.08, 0.3), (0,) * 6),
        "gait_huge_xcdr2": gait(Cdr(xcdr2=True), 4, 2, (1e308, -0.0, inf, -1), (1e9,) * 6),
        "estop_engage": Cdr().header_msg(frame="").put("B", 1).string("operator pressed").seed(2),
        "estop_clear_be": Cdr(little=False).header_msg().put("B", 0).string("").seed(2),
        "estop_bool_2": Cdr().header_msg().put("B", 2).string("x").seed(2),
        "estop_long_string": Cdr().header_msg().put("B", 1).put("I", 0xFFFFFFF0).seed(2),
        "imu_level": imu(Cdr(), (0, 0, 0, 1), (0.001, -0.002, 0.0005), (0.01, 0.02, 9.81)),
        "imu_nan_xcdr2": imu(Cdr(xcdr2=True), (nan, 0, 0, 1), (inf, 0, 0), (0, 0, -inf)),
    }
    for name, data in seeds.items():
        (out / name).write_bytes(data)


if __name__ == "__main__":
    main(Path(sys.argv[1]))
