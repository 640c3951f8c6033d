"""check_stop.py STATION_JSON COMMAND_CSV [MOTORS_CSV]: the emergency stop, measured from the recording.

station.json names the flight tick the stop preceded (its sensor frame went to the board after
the stop); the command topic holds the board's motor commands for each tick. Passes when the
vehicle was flying with the motors on before the stop and every motor command is 0 from that
tick (or the next: "within one flight tick") to the end of the log. With MOTORS_CSV (the thrust
the simulated rotors deliver), also that it never rises after the stop: it decays with the
scenario's motor time constant (the plant's lag, not the board's), printed.
"""
import csv
import json
import sys

events = json.load(open(sys.argv[1]))
stop = events["stop"]
if stop["sent_before_tick"] is None or not stop["acknowledged"]:
    sys.exit(f"FAIL: no acknowledged stop in station.json: {stop}")
stop_tick = stop["sent_before_tick"]
rows = list(csv.DictReader(open(sys.argv[2])))
motors = ["motor1_cmd_N", "motor2_cmd_N", "motor3_cmd_N", "motor4_cmd_N"]
by_tick = {int(r["tick"]): [float(r[m]) for m in motors] for r in rows}
before = by_tick.get(stop_tick - 1)
if before is None or min(before) <= 0:
    sys.exit(f"FAIL: tick {stop_tick - 1}, before the stop, has motor commands {before}: not flying")
first_zero = next((t for t in sorted(by_tick) if t >= stop_tick and all(v == 0 for v in by_tick[t])), None)
if first_zero is None:
    sys.exit("FAIL: the motors never went to 0 after the stop")
latency = first_zero - stop_tick
if latency > 1:
    sys.exit(f"FAIL: motors 0 only at tick {first_zero}, {latency} ticks after the stop (before tick {stop_tick})")
after = [t for t in sorted(by_tick) if t >= first_zero and any(v != 0 for v in by_tick[t])]
if after:
    sys.exit(f"FAIL: motors on again at tick {after[0]} after the stop")
print(f"stop ({stop['source']}) before tick {stop_tick}: motor commands {before} N at tick {stop_tick - 1}, "
      f"0 from tick {first_zero} ({latency} ticks after) to the log's end (tick {max(by_tick)}); "
      f"sent {stop['sends']}x, acknowledged")

if len(sys.argv) > 3:
    command_time = {int(r["tick"]): r["timestamp"] for r in rows}
    delivered = {r["timestamp"]: [float(r[f"motor{i}_N"]) for i in range(1, 5)] for r in csv.DictReader(open(sys.argv[3]))}
    after = [max(delivered[command_time[t]]) for t in sorted(by_tick) if t >= first_zero and command_time[t] in delivered]
    if any(b > a for a, b in zip(after, after[1:])):
        sys.exit(f"FAIL: the delivered thrust rose after the stop: {after[:10]}")
    below = next((i for i, v in enumerate(after) if v < 0.01 * after[0]), None)
    print(f"delivered rotor thrust (motor lag in the plant), the largest motor: "
          f"{', '.join(f'{v:.3f}' for v in after[:4])} N at ticks {first_zero}.., below 1 % after {below} ticks")
