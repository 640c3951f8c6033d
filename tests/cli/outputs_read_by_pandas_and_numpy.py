#!/usr/bin/python3
"""Every versioned output reads in pandas and numpy as a plain table, and carries its version.

usage: outputs_read_by_pandas_and_numpy.py GNCLAB OUT_DIR   (Debian's python3, with pandas)
A comment line would have become pandas' header; the version is a column instead (CHANGELOG.md).
"""
import json
import math
import shutil
import subprocess
import sys

import numpy
import pandas

gnclab, out = sys.argv[1], sys.argv[2]
shutil.rmtree(out, ignore_errors=True)
subprocess.run([gnclab, "compare", "scenarios/verification/motors_1_2.toml", "-j", "2", "--seeds", "2",
                "-o", out], check=True, stdout=subprocess.DEVNULL)


def fail(message):
    print(f"FAIL: {message}")
    sys.exit(1)


runs = pandas.read_csv(f"{out}/runs.csv", na_values=["never"], float_precision="round_trip")
if len(runs) != 2 or list(runs["schema_version"]) != [1, 1]:
    fail(f"runs.csv: {len(runs)} rows, schema_version {list(runs.get('schema_version', []))}")
if runs["position_rms_error_m"].dtype.kind != "f" or not runs["position_rms_error_m"].notna().all():
    fail("runs.csv: position_rms_error_m is not a numeric column")
if not runs["shutdown_s"].isna().all():  # no shutdown in this run: "never", read as missing
    fail(f"runs.csv: shutdown_s {list(runs['shutdown_s'])}, expected never")

summary = pandas.read_csv(f"{out}/summary.csv")
if set(summary["schema_version"]) != {1} or summary["mean"].dtype.kind != "f":
    fail("summary.csv: schema_version or a non-numeric mean column")

with open(f"{out}/summary.json") as f:
    summary_json = json.load(f)
if summary_json["schema_version"] != 2:
    fail("summary.json: schema_version is not 2")
for seed, run in zip((1, 2), summary_json["runs"]):
    folder = run["folder"]
    # log.ulg's CSV export: the wide flight-tick log.csv and one file per topic.
    subprocess.run([gnclab, "log", "export", folder, "--csv"], check=True, stdout=subprocess.DEVNULL)
    for topic in ("imu", "ultrasonic", "command"):
        frame = pandas.read_csv(f"{folder}/log_{topic}_0.csv", float_precision="round_trip")
        array = numpy.genfromtxt(f"{folder}/log_{topic}_0.csv", delimiter=",", names=True)
        if list(array.dtype.names) != list(frame.columns) or array.shape[0] != len(frame) or len(frame) < 10:
            fail(f"{folder}/log_{topic}_0.csv: numpy names {array.dtype.names}, pandas {list(frame.columns)}")
        if not numpy.array_equal(array["t_s"], frame["t_s"].to_numpy()):
            fail(f"{folder}/log_{topic}_0.csv: numpy and pandas disagree on t_s")
    log = pandas.read_csv(f"{folder}/log.csv", float_precision="round_trip")
    if set(log["schema_version"]) != {1} or log["t_s"].dtype.kind != "f" or len(log) < 100:
        fail(f"{folder}/log.csv: {len(log)} rows, schema_version {set(log['schema_version'])}")
    table = numpy.genfromtxt(f"{folder}/log.csv", delimiter=",", names=True)
    if table.shape[0] != len(log) or not numpy.all(table["schema_version"] == 1):
        fail(f"{folder}/log.csv: numpy read {table.shape[0]} rows, pandas {len(log)}")
    if not numpy.array_equal(table["z_m"], log["z_m"].to_numpy()):
        fail(f"{folder}/log.csv: numpy and pandas disagree on z_m")
    with open(f"{folder}/metrics.json") as f:
        metrics = json.load(f)
    if metrics["schema_version"] != 1 or list(metrics)[0] != "schema_version":
        fail(f"{folder}/metrics.json: schema_version {metrics.get('schema_version')}")
    for name, m in metrics["metrics"].items():
        if not (isinstance(m["value"], (int, float)) or m["value"] in ("never", "NaN", "Infinity", "-Infinity")):
            fail(f"{folder}/metrics.json: {name} = {m['value']!r} breaks the JSON rule")
    if not math.isclose(metrics["metrics"]["position_rms_error"]["value"],
                        runs["position_rms_error_m"][seed - 1], rel_tol=0, abs_tol=0):
        fail(f"{folder}/metrics.json and runs.csv disagree on position_rms_error")

print(f"ok: runs.csv, summary.csv, 2 logs ({len(log)} rows each), metrics.json and summary.json read "
      f"by pandas {pandas.__version__} and numpy {numpy.__version__}, each with its schema_version")
