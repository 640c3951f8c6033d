#!/usr/bin/env python3
"""Flies SCENARIO for DURATION seconds as SITL and processor-in-the-loop under QEMU and checks
that the two flights agree: the same ticks and modes, and the truth position within TOLERANCE
metres on every tick. x86 and Cortex-M4F round single-precision maths differently (libm, fused
operations), so the flights differ a little; a real divergence (a protocol or board bug) grows
far past a few centimetres within a second.

usage: pil_tracks_sitl.py GNCLAB SCENARIO OUT DURATION TOLERANCE
"""
import csv
import subprocess
import sys


def fly(gnclab, action, scenario, out, duration):
    result = subprocess.run([gnclab, "firmware", action, scenario, "-o", out, "--duration", duration],
                            capture_output=True, text=True)
    sys.stdout.write(result.stdout)
    if result.returncode != 0:
        sys.exit(f"gnclab firmware {action} failed ({result.returncode}):\n{result.stderr}")
    subprocess.run([gnclab, "log", "export", out, "--csv"], check=True, capture_output=True)
    with open(f"{out}/log.csv", newline="") as f:
        return list(csv.DictReader(f))


def main():
    gnclab, scenario, out, duration, tolerance = sys.argv[1:6]
    sitl = fly(gnclab, "sitl", scenario, f"{out}/sitl", duration)
    pil = fly(gnclab, "pil", scenario, f"{out}/pil", duration)
    if len(sitl) != len(pil):
        sys.exit(f"SITL logged {len(sitl)} ticks, PIL {len(pil)}")
    worst = {axis: (0.0, 0.0) for axis in ("x_m", "y_m", "z_m")}
    for s, p in zip(sitl, pil):
        if s["t_s"] != p["t_s"] or s["mode"] != p["mode"]:
            sys.exit(f"tick {s['tick']}: SITL t={s['t_s']} mode={s['mode']}, "
                     f"PIL t={p['t_s']} mode={p['mode']}")
        for axis in worst:
            d = abs(float(s[axis]) - float(p[axis]))
            if d > worst[axis][0]:
                worst[axis] = (d, float(s["t_s"]))
    print("PIL - SITL, largest truth position difference over the flight:")
    for axis, (d, t) in worst.items():
        print(f"  {axis[0]}: {d:.3g} m (at t = {t:.3f} s)")
    final = max(abs(float(sitl[-1][a]) - float(pil[-1][a])) for a in worst)
    print(f"  at the end: {final:.3g} m; tolerance {float(tolerance):.3g} m")
    if max(d for d, _ in worst.values()) > float(tolerance):
        sys.exit("PIL diverged from SITL beyond the tolerance")


if __name__ == "__main__":
    main()
