#!/usr/bin/env python3
"""Writes the seed corpus of fuzz_app.cpp into fuzz_app_corpus/ (committed; rerun after a
change to the link's messages). Each input is a list of [type u8][length u8][payload] records,
what the host sends a board: flights that calibrate, start and fly, so the fuzzer starts from
inputs that reach every state instead of having to find a calibrated flight itself."""
import math
import os
import struct

START, STOP, SELECT, TELEMETRY, SENSORS = 1, 2, 3, 4, 5
RATE_HZ, CALIBRATION_S = 100.0, 0.05  # fuzz_app.cpp's image


def record(kind, payload=b""):
    return bytes([kind, len(payload)]) + payload


def sensors(tick, time_s, truth=True, value=None, time_poison=None):
    accel = (0.0, 0.0, -9.81)  # at rest, z down: specific force points up
    gyro, mag = (0.001, -0.002, 0.0), (20.0, 0.0, 40.0)
    baro, rng, flow = 0.25, 0.5, (0.0, 0.0)
    values = list(accel + gyro + mag) + [baro, rng] + list(flow)
    if value is not None:
        values[0] = value
    p = struct.pack("<If", tick, time_s if time_poison is None else time_poison)
    p += bytes([0x3F, 0x3F])
    p += struct.pack("<13f", *values)
    p += bytes([1 if truth else 0])
    if truth:
        p += struct.pack("<12f", *([0.0] * 12))
    return record(SENSORS, p)


def flight(ticks, poison_at=None, poison=math.nan, in_time=False):
    """A start, then `ticks` sensor frames; frame `poison_at` carries `poison` as its time or
    as its first accelerometer value."""
    out = record(START)
    for k in range(ticks):
        t = k / RATE_HZ
        hit = k == poison_at
        out += sensors(k, t, truth=t >= CALIBRATION_S, value=poison if hit and not in_time else None,
                       time_poison=poison if hit and in_time else None)
    return out


corpus = {
    "calibrate_start_fly": flight(20),
    "nan_time_before_flight": flight(20, poison_at=2, in_time=True),
    "time_jump_before_flight": flight(20, poison_at=2, poison=1000.0, in_time=True),
    "nan_in_flight": flight(30, poison_at=10),
    "lost_in_flight": flight(10) + b"".join(sensors(k, math.inf) for k in range(10, 25)),
    "out_of_range_in_flight": flight(30, poison_at=12, poison=1.0e30),
    "commands": record(SELECT, bytes([2])) + record(TELEMETRY, struct.pack("<HQ", 1, 1)) +
                flight(12) + record(STOP) + sensors(12, 0.12),
}
here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "fuzz_app_corpus")
os.makedirs(here, exist_ok=True)
for name, data in corpus.items():
    with open(os.path.join(here, name), "wb") as f:
        f.write(data)
