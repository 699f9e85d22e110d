#!/usr/bin/env python3
"""Writes the handmade seeds of fuzz_controller_cycle into fuzz/corpus/fuzz_controller_cycle/.

The input layout is documented at the top of fuzz/fuzz_controller_cycle.cpp. Run again after
changing it:  python3 fuzz/make_controller_seeds.py
"""
import math
import pathlib
import random
import struct

OUT = pathlib.Path(__file__).resolve().parent / "corpus" / "fuzz_controller_cycle"
FIELDS = ["time", "com_x", "com_y", "com_z", "vel_x", "vel_y", "yaw", "yaw_rate", "lf_x", "lf_y",
          "lf_yaw", "rf_x", "rf_y", "rf_yaw", "cmd_vx", "cmd_vy", "cmd_wz"]


def header(warmup, vx=0, vy=0, wz=0):
    return bytes([warmup]) + struct.pack("<bbb", vx, vy, wz)


def cycle(walk=1, **fields):
    """One hostile cycle: fields given as ("small"|"large", int16) or ("raw", float)."""
    b = bytes([walk])
    for name in FIELDS:
        if name not in fields:
            b += bytes([0])
            continue
        kind, value = fields[name]
        if kind == "small":
            b += bytes([1]) + struct.pack("<h", value)
        elif kind == "large":
            b += bytes([2]) + struct.pack("<h", value)
        else:
            b += bytes([3]) + struct.pack("<d", value)
    return b


SEEDS = {
    "standing": header(0),
    "walking_forward": header(40, 42) + cycle(),
    "walking_turning": header(50, 20, 10, 60) + cycle() + cycle(),
    "nan_com": header(24, 30) + cycle(com_x=("raw", math.nan)),
    "inf_velocity": header(30) + cycle(vel_y=("raw", math.inf)),
    "inf_time": header(20) + cycle(time=("raw", math.inf)) + cycle(),
    "time_backwards": header(35, 40) + cycle(time=("large", -20)) + cycle(time=("large", -20)),
    "time_jump": header(18) + cycle(time=("large", 3600)),
    "feet_apart": header(28) + cycle(lf_x=("large", 30), rf_y=("large", -30)),
    "feet_swapped": header(22) + cycle(lf_y=("small", -32767), rf_y=("small", 32767)),
    "far_away_robot": header(12) + cycle(com_x=("raw", 1e300), lf_x=("raw", 1e300),
                                         rf_x=("raw", 1e300)),
    "huge_yaw": header(40, 0, 0, 100) + cycle(yaw=("raw", 1e17), yaw_rate=("raw", 1e10)),
    "denormals": header(16) + cycle(com_y=("raw", 5e-324), vel_x=("raw", -5e-324)),
    "push": header(45) + cycle(vel_x=("small", 32767), vel_y=("small", -20000)) + cycle(),
    "stop_walking": header(40, 40) + cycle(walk=0) + cycle(walk=0),
    "command_limits": header(30) + cycle(cmd_vx=("large", 1000), cmd_wz=("raw", -1e308)),
    "com_height": header(10) + cycle(com_z=("raw", -1e308)),
}


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    for name, data in SEEDS.items():
        (OUT / name).write_bytes(data)
    rng = random.Random(6)
    (OUT / "random_bytes").write_bytes(bytes(rng.randrange(256) for _ in range(400)))
    print(f"wrote {len(SEEDS) + 1} seeds to {OUT}")


if __name__ == "__main__":
    main()
