#!/usr/bin/env python3
"""End-to-end tests of gnclab compare (tests/compare/CMakeLists.txt runs each case).

  cli_test.py CASE     with GNCLAB (the executable) and OUT (an output folder of its own) set;
                       GNC_PLUGIN_PATH names the fixture plugins (tests/compare/fixtures).
"""
import csv
import glob
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

GNCLAB, OUT = os.environ["GNCLAB"], os.environ["OUT"]
SCENARIOS = "tests/compare/scenarios"


def fail(message):
    print(message)
    sys.exit(1)


def compare(*args, expect=0):
    r = subprocess.run([GNCLAB, "compare", *args], capture_output=True, text=True)
    if r.returncode != expect:
        fail(f"gnclab compare {' '.join(args)}: exit {r.returncode}, expected {expect}\n{r.stdout}\n{r.stderr}")
    return r


def rows(folder):
    with open(os.path.join(folder, "runs.csv"), newline="") as f:
        return list(csv.DictReader(f))


def flight_table(run_folder):
    """A run's log (log.ulg, or log.ulg.partial when it was stopped) as `gnclab log export --csv`
    gives its wide flight-tick table: the lines of log.csv."""
    out = f"{run_folder}/export"
    r = subprocess.run([GNCLAB, "log", "export", run_folder, "--csv", "-o", out], capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"gnclab log export {run_folder}: exit {r.returncode}\n{r.stderr}")
    with open(f"{out}/log.csv") as f:
        return [line for line in f.read().split("\n") if line]


def by_variant(folder, variant):
    """The variant's rows without the variant column, in file order."""
    found = [{k: v for k, v in r.items() if k != "variant"} for r in rows(folder) if r["variant"] == variant]
    if not found:
        fail(f"{folder}/runs.csv: no rows for variant {variant}")
    return found


def identical_seeds_give_identical_metrics():
    compare(f"{SCENARIOS}/identical.toml", "-o", f"{OUT}/run")
    a, b = by_variant(f"{OUT}/run", "a"), by_variant(f"{OUT}/run", "b")
    if a != b:
        fail(f"a and b differ:\n{a}\n{b}")
    if any(r["outcome"] != "completed" for r in a):
        fail(f"not every run completed: {a}")
    # The dispersion is on: seeds that all flew alike would prove little.
    if len({r["position_rms_error_m"] for r in a}) < 3:
        fail(f"the seeds did not fly differently: {[r['position_rms_error_m'] for r in a]}")


def metrics_independent_of_jobs_and_other_variants():
    compare(f"{SCENARIOS}/identical.toml", "--jobs", "1", "-o", f"{OUT}/one")
    # reordered.toml: b before a, a third variant in front, two jobs.
    compare(f"{SCENARIOS}/reordered.toml", "--jobs", "2", "-o", f"{OUT}/two")
    for v in ("a", "b"):
        if by_variant(f"{OUT}/one", v) != by_variant(f"{OUT}/two", v):
            fail(f"variant {v} flew differently alongside other variants or with --jobs 2")
    # log.ulg's info names the scenario file too: the flights' values must not differ.
    if flight_table(f"{OUT}/one/a/seed_2") != flight_table(f"{OUT}/two/a/seed_2"):
        fail("a/seed_2/log.ulg's flight differs between the two compares")
    # metrics.json names its scenario file, which differs; what was flown must not.
    flown = []
    for run in ("one", "two"):
        with open(f"{OUT}/{run}/a/seed_2/metrics.json") as f:
            m = json.load(f)
        flown.append((m["seed"], m["draw"], m["metrics"], m["outcome"]))
    if flown[0] != flown[1]:
        fail(f"a/seed_2/metrics.json differs between the two compares: {flown}")


def file_variants_and_seed_list():
    compare(f"{SCENARIOS}/short_hover.toml", f"{SCENARIOS}/short_hover_inner.toml", "--seed-list", "4,7",
            "-o", f"{OUT}/run")
    for v in ("short_hover", "short_hover_inner"):
        got = [r["seed"] for r in by_variant(f"{OUT}/run", v)]
        if got != ["4", "7"]:
            fail(f"{v}: seeds {got}, expected 4, 7")
        if not os.path.isfile(f"{OUT}/run/{v}/seed_7/log.ulg"):
            fail(f"{v}/seed_7/log.ulg missing")


def no_log_writes_metrics_only():
    """--no-log: every run's metrics, the summaries and the report, no log.ulg; as run --no-log."""
    folder = f"{OUT}/compare"
    compare(f"{SCENARIOS}/short_hover.toml", "--seeds", "2", "--no-log", "-o", folder)
    for seed in ("1", "2"):
        run = f"{folder}/short_hover/seed_{seed}"
        if os.path.exists(f"{run}/log.ulg") or not os.path.isfile(f"{run}/metrics.json"):
            fail(f"{run}: a log.ulg written, or no metrics.json")
    if any(r["outcome"] != "completed" or not r["position_rms_error_m"] for r in rows(folder)):
        fail(f"runs.csv without the metrics: {rows(folder)}")
    if not os.path.isfile(f"{folder}/report.html"):
        fail("no report.html without logs")
    # gnclab run: a log from an earlier run in the folder goes too (it is not this run's).
    alone = f"{OUT}/alone"
    for extra in ([], ["--no-log"]):
        r = subprocess.run([GNCLAB, "run", f"{SCENARIOS}/short_hover.toml", "-o", alone, *extra],
                           capture_output=True, text=True)
        if r.returncode != 0:
            fail(f"gnclab run {' '.join(extra)}: exit {r.returncode}\n{r.stdout}\n{r.stderr}")
        if os.path.exists(f"{alone}/log.ulg") != (not extra):
            fail(f"gnclab run {' '.join(extra)}: log.ulg {'missing' if not extra else 'left behind'}")


def resume_flies_only_what_is_missing():
    """--resume keeps the runs flown with the very same setup and flies the rest: same outputs."""
    folder = f"{OUT}/run"
    runs = [f"{v}/seed_{s}" for v in ("a", "b") for s in ("1", "2", "3")]
    compare(f"{SCENARIOS}/identical.toml", "-o", folder)
    def outputs():
        found = {}
        for name in ("runs.csv", "summary.csv", "summary.json", "summary.md"):
            with open(f"{folder}/{name}", "rb") as f:
                found[name] = f.read()
        return found
    def mark_runs():  # a flown run's folder is made anew: its marker goes
        for run in runs:
            if os.path.isdir(f"{folder}/{run}"):
                open(f"{folder}/{run}/kept", "w").close()
    def flown():
        return {run for run in runs if not os.path.exists(f"{folder}/{run}/kept")}
    before = outputs()
    mark_runs()
    shutil.rmtree(f"{folder}/b/seed_2")  # never flown
    with open(f"{folder}/a/seed_1/metrics.json") as f:
        metrics = json.load(f)
    metrics["fingerprint"] = "0" * 16  # flown with another setup
    with open(f"{folder}/a/seed_1/metrics.json", "w") as f:
        json.dump(metrics, f)
    r = compare(f"{SCENARIOS}/identical.toml", "--resume", "-o", folder)
    if "kept 4 of 6 runs" not in r.stderr:
        fail(f"--resume did not keep the 4 untouched runs:\n{r.stderr}")
    if outputs() != before:
        fail("runs.csv or the summaries differ after --resume")
    if flown() != {"a/seed_1", "b/seed_2"}:
        fail(f"--resume flew {sorted(flown())}, expected a/seed_1 and b/seed_2")
    # A log cut short, or a metric edited by hand, is flown again (metrics.json records the log's
    # size and hash, and ends with its own checksum).
    mark_runs()
    log = f"{folder}/a/seed_2/log.ulg"
    with open(log, "r+b") as f:
        f.truncate(os.path.getsize(log) - 1)
    with open(f"{folder}/b/seed_3/metrics.json") as f:
        text = f.read()
    edited = re.sub(r'("position_rms_error": \{\s*"value": )[-0-9.e]+', r'\g<1>0.001', text)
    if edited == text:
        fail("the test could not edit b/seed_3's position_rms_error")
    with open(f"{folder}/b/seed_3/metrics.json", "w") as f:
        f.write(edited)
    r = compare(f"{SCENARIOS}/identical.toml", "--resume", "-o", folder)
    if "kept 4 of 6 runs" not in r.stderr or flown() != {"a/seed_2", "b/seed_3"}:
        fail(f"--resume kept a truncated log or an edited metric: flew {sorted(flown())}\n{r.stderr}")
    if outputs() != before:
        fail("runs.csv or the summaries differ after --resume flew the damaged runs again")
    # Other seeds are flown, seed 2 of both variants kept.
    mark_runs()
    r = compare(f"{SCENARIOS}/identical.toml", "--resume", "--seed-list", "2,9", "-o", folder)
    if "kept 2 of 4 runs" not in r.stderr or flown() & {"a/seed_2", "b/seed_2"}:
        fail(f"--resume --seed-list 2,9 did not keep seed 2 of both variants alone:\n{r.stderr}")
    # With --no-log the runs are kept without their logs, as a --no-log compare leaves them.
    r = compare(f"{SCENARIOS}/identical.toml", "--resume", "--no-log", "-o", folder)
    if "kept 6 of 6 runs" not in r.stderr or any(os.path.exists(f"{folder}/{run}/log.ulg") for run in runs):
        fail(f"--resume --no-log: not every run kept, or a log left:\n{r.stderr}")
    # A run without its log is flown again when the scenario logs; another setup keeps nothing.
    r = compare(f"{SCENARIOS}/identical.toml", "--resume", "-o", folder)
    if "kept 0 of 6 runs" not in r.stderr:
        fail(f"--resume kept runs whose logs are gone:\n{r.stderr}")
    # The same file with one value changed keeps nothing.
    with open(f"{SCENARIOS}/identical.toml") as f:
        original = f.read()
    setup, other = f"{OUT}/setup.toml", f"{OUT}/other"
    with open(setup, "w") as f:
        f.write(original)
    compare(setup, "-o", other)
    with open(setup, "w") as f:
        f.write(original.replace("position_m = [0.2, 0.0, -0.5]", "position_m = [0.3, 0.0, -0.5]"))
    r = compare(setup, "--resume", "-o", other)
    if "kept 0 of 6 runs" not in r.stderr:
        fail(f"--resume kept runs of another setup:\n{r.stderr}")


def isolates_segfault_hang_and_nan():
    folder = f"{OUT}/run"
    r = compare(f"{SCENARIOS}/isolation.toml", "--jobs", "2", "--timeout", "3", "-o", folder, expect=3)
    runs = rows(folder)
    expected = {"good": "completed", "segfault": "signal", "hang": "timeout", "nan": "non_finite", "killed": "killed"}
    if sorted((x["variant"], x["seed"]) for x in runs) != sorted((v, s) for v in expected for s in ("1", "2")):
        fail(f"runs.csv does not hold every run once: {[(x['variant'], x['seed']) for x in runs]}")
    for x in runs:
        v, message = x["variant"], x["message"]
        if x["outcome"] != expected[v]:
            fail(f"{v} seed {x['seed']}: {x['outcome']} ({message}), expected {expected[v]}")
        if v == "segfault" and "SIGSEGV" not in message:
            fail(f"the segfault's message does not name the signal: {message}")
        if v == "hang" and "no result after 3 s" not in message:
            fail(f"the hang's message does not say it timed out: {message}")
        if v == "nan" and ("test.nan_after_1s" not in message or "NaN" not in message):
            fail(f"the NaN's message does not name the plugin: {message}")
        if v == "good" and (message or x["end_time_s"] != "2" or not x["position_rms_error_m"]):
            fail(f"a good run is incomplete: {x}")
        with open(f"{folder}/{v}/seed_{x['seed']}/metrics.json") as f:
            if json.load(f)["outcome"] != x["outcome"]:
                fail(f"{v}/seed_{x['seed']}/metrics.json disagrees with runs.csv")
        if v == "good" and os.path.getsize(f"{folder}/good/seed_{x['seed']}/log.ulg") == 0:
            fail("a good run's log is empty")
        if v == "killed" and "SIGKILL" not in message:
            fail(f"the killed run's message does not name the signal: {message}")
        if v == "killed":
            continue  # SIGKILL cannot be caught: its log holds what was written before it
        # A crashed or stopped run keeps its log up to the moment it misbehaved (t = 1 s): its
        # log.ulg.partial, complete messages only (the signal handler wrote what was buffered).
        run = f"{folder}/{v}/seed_{x['seed']}"
        if v in ("segfault", "hang") and (os.path.exists(f"{run}/log.ulg") or not os.path.isfile(f"{run}/log.ulg.partial")):
            fail(f"{v} seed {x['seed']}: not a log.ulg.partial alone")
        lines = flight_table(run)
        last_t = float(lines[-1].split(",")[0]) if len(lines) > 1 else -1.0
        if v in ("segfault", "hang") and not 0.95 <= last_t < 1.0:
            fail(f"{v} seed {x['seed']}: its log ends at t = {last_t} s, not just before 1 s")
    with open(f"{folder}/summary.json") as f:
        variants = {v["name"]: v for v in json.load(f)["variants"]}
    if (variants["good"]["outcomes"]["completed"], variants["segfault"]["outcomes"]["signal"],
            variants["hang"]["outcomes"]["timeout"], variants["nan"]["outcomes"]["non_finite"],
            variants["killed"]["outcomes"]["killed"]) != (2, 2, 2, 2, 2):
        fail(f"summary.json counts are wrong: {variants}")
    if variants["good"]["figures"]["position_rms_error"]["mean"] == "NaN":
        fail("summary.json has no statistics for the good variant")
    if variants["nan"]["figures"]["position_rms_error"]["mean"] != "NaN":  # the JSON rule's NaN
        fail("a variant without completed runs has statistics")
    for name in ("summary.csv", "summary.md"):
        if os.path.getsize(f"{folder}/{name}") == 0:
            fail(f"{name} is empty")
    with open(f"{folder}/report.html") as f:
        report = f.read()
    if any(name not in report for name in expected) or "SIGSEGV" not in report:
        fail("report.html does not show every variant and the failures' causes")
    if "runs that did not complete" not in r.stdout or "SIGSEGV" not in r.stdout:
        fail(f"stdout does not list the failed runs:\n{r.stdout}")


def interrupted_compare_summarises_what_flew():
    """Ctrl-C while a run hangs: that run stopped with its log, no more started, the rest summarised.
    Once to the parent alone (it stops its children itself), once to the process group (as a
    terminal sends it: the children get it too)."""
    for case, group in (("parent", False), ("group", True)):
        folder = f"{OUT}/{case}"
        # An earlier compare's run in the folder, which this one will not fly.
        os.makedirs(f"{folder}/hang/seed_3")
        with open(f"{folder}/hang/seed_3/log.ulg", "w") as f:
            f.write("t_s\n0\n")
        hanging_log = f"{folder}/hang/seed_1/log.ulg.partial"
        p = subprocess.Popen([GNCLAB, "compare", f"{SCENARIOS}/interrupt.toml", "--jobs", "1", "-o", folder],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=group)
        deadline = time.monotonic() + 60
        while not os.path.exists(hanging_log) and time.monotonic() < deadline and p.poll() is None:
            time.sleep(0.05)
        time.sleep(1.5)  # into the hang, which starts 1 s into the flight
        if group:
            os.killpg(p.pid, signal.SIGINT)
        else:
            p.send_signal(signal.SIGINT)
        try:
            stdout, stderr = p.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            p.kill()
            fail(f"{case}: gnclab compare did not stop within 20 s of SIGINT")
        if p.returncode != 130 or "interrupted by SIGINT" not in stderr:
            fail(f"{case}: interrupted compare: exit {p.returncode}, expected 130\n{stdout}\n{stderr}")
        outcomes = {(x["variant"], x["seed"]): (x["outcome"], x["message"]) for x in rows(folder)}
        expected = {("good", s): "completed" for s in ("1", "2", "3")}
        expected.update({("hang", s): "interrupted" for s in ("1", "2", "3")})
        if {k: v[0] for k, v in outcomes.items()} != expected:
            fail(f"{case}: runs.csv outcomes: {outcomes}")
        if "stopped" not in outcomes[("hang", "1")][1] or "not flown" not in outcomes[("hang", "3")][1]:
            fail(f"{case}: the interrupted runs' messages do not say what happened: {outcomes}")
        last_t = float(flight_table(f"{folder}/hang/seed_1")[-1].split(",")[0])
        if not 0.95 <= last_t < 1.0:
            fail(f"{case}: the stopped run's log ends at t = {last_t} s, not just before its hang at 1 s")
        if os.path.exists(f"{folder}/hang/seed_3/log.ulg"):
            fail(f"{case}: a run not flown keeps an earlier compare's log")
        with open(f"{folder}/hang/seed_3/metrics.json") as f:
            if json.load(f)["outcome"] != "interrupted":
                fail(f"{case}: a run not flown has no metrics.json saying so")
        with open(f"{folder}/summary.json") as f:
            variants = {v["name"]: v for v in json.load(f)["variants"]}
        if (variants["good"]["outcomes"]["completed"], variants["hang"]["outcomes"]["interrupted"]) != (3, 3):
            fail(f"{case}: summary.json counts are wrong: {variants}")
        if variants["good"]["figures"]["position_rms_error"]["mean"] == "NaN":
            fail(f"{case}: summary.json has no statistics for the runs that completed")
        if not os.path.isfile(f"{folder}/report.html") or "wrote" not in stdout:
            fail(f"{case}: the report was not written:\n{stdout}")


def run_flies_one_compare_run_alone():
    """gnclab run --variant --seed reproduces compare's run of that variant and seed byte for byte."""
    compare(f"{SCENARIOS}/identical.toml", "-o", f"{OUT}/compare")
    r = subprocess.run([GNCLAB, "run", f"{SCENARIOS}/identical.toml", "--variant", "b", "--seed", "2",
                        "-o", f"{OUT}/alone"], capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"gnclab run --variant b --seed 2: exit {r.returncode}\n{r.stdout}\n{r.stderr}")
    with open(f"{OUT}/compare/b/seed_2/log.ulg", "rb") as a, open(f"{OUT}/alone/log.ulg", "rb") as b:
        if a.read() != b.read():
            fail("the log of gnclab run --variant b --seed 2 differs from compare's b/seed_2/log.ulg")
    # The dispersion is drawn: another seed flies another vehicle.
    other = subprocess.run([GNCLAB, "run", f"{SCENARIOS}/identical.toml", "--variant", "b", "--seed", "3",
                            "-o", f"{OUT}/other"], capture_output=True, text=True)
    with open(f"{OUT}/other/log.ulg", "rb") as a, open(f"{OUT}/alone/log.ulg", "rb") as b:
        if other.returncode != 0 or a.read() == b.read():
            fail("seed 3 did not fly, or flew exactly as seed 2")
    # Without --variant, a scenario with variants is refused, naming them.
    r = subprocess.run([GNCLAB, "run", f"{SCENARIOS}/identical.toml"], capture_output=True, text=True)
    if r.returncode != 1 or "'a', 'b'" not in r.stderr or "--variant" not in r.stderr:
        fail(f"gnclab run on a scenario with variants: exit {r.returncode}\n{r.stderr}")
    # gnclab check validates every variant.
    r = subprocess.run([GNCLAB, "check", f"{SCENARIOS}/identical.toml"], capture_output=True, text=True)
    if r.returncode != 0 or "variant 'a': valid" not in r.stdout or "variant 'b': valid" not in r.stdout:
        fail(f"gnclab check on a scenario with variants: exit {r.returncode}\n{r.stdout}\n{r.stderr}")


def report_data(html_file):
    """The data page.js draws, embedded in a report."""
    with open(html_file) as f:
        found = re.search(r'<script type="application/json" id="report-data">(.*?)</script>', f.read(), re.S)
    if not found:
        fail(f"{html_file}: no embedded report data")
    return json.loads(found.group(1))


def own_reports_for_traced_and_first_failed_runs():
    """120 runs, the 60 of 'nan' failing: own reports for the traced runs (25 per variant, the
    first and last seed included) and the first 50 failed runs, no others; the runs table flags
    exactly those, and each is that run's report."""
    folder = f"{OUT}/run"
    compare(f"{SCENARIOS}/own_reports.toml", "-o", folder, expect=3)
    runs = rows(folder)
    failed = [(x["variant"], int(x["seed"])) for x in runs if x["outcome"] != "completed"]
    if failed != [("nan", seed) for seed in range(1, 61)]:
        fail(f"expected nan's 60 runs to fail, and only those: {failed}")
    written = {(x["variant"], int(x["seed"])) for x in runs
               if os.path.exists(os.path.join(folder, x["variant"], f"seed_{x['seed']}", "report.html"))}
    good = sorted(seed for variant, seed in written if variant == "good")
    nan = sorted(seed for variant, seed in written if variant == "nan")
    # 50 traces over 2 variants: 25 each, spread over the seeds.
    if len(good) != 25 or good[0] != 1 or good[-1] != 60:
        fail(f"good: own reports for seeds {good}, expected 25 traced from 1 to 60")
    # The first 50 failed runs, then nan's traced ones among seeds 51-60 (60 among them).
    if nan[:50] != list(range(1, 51)) or 60 not in nan or len(nan) > 50 + 10:
        fail(f"nan: own reports for seeds {nan}, expected 1-50 and its traced seeds above 50")
    if len(written) > 100:
        fail(f"{len(written)} own reports, more than the 100 at most")
    data = report_data(f"{folder}/report.html")["runs"]
    flagged = {(data["variants"][r[0]], r[1]) for r in data["rows"] if r[5]}
    if flagged != written:
        fail(f"the runs table links the own reports of {sorted(flagged ^ written)} wrongly")
    for variant, seed in [("good", good[1]), ("nan", 7)]:
        with open(os.path.join(folder, variant, f"seed_{seed}", "report.html")) as f:
            if f"<title>gnclab report: {variant} seed {seed}</title>" not in f.read():
                fail(f"{variant}/seed_{seed}/report.html is not that run's report")
    print(f"own reports: good seeds {good}, nan seeds {nan}")


def check_honest_summary(folder):
    """The summary's counts are the runs' own outcomes (runs.csv), every statistic says over how
    many runs it is taken, and no variant with a run that did not complete is marked best, in
    summary.json, summary.md or report.html."""
    outcomes, missions_done = {}, {}
    for x in rows(folder):
        outcomes.setdefault(x["variant"], []).append(x["outcome"])
        # A guidance reporting its mission (ABI 1.1) ranks a variant only when every run completed it.
        done = x.get("mission_completed", "")
        missions_done.setdefault(x["variant"], []).append(done in ("", "1"))
    with open(f"{folder}/summary.json") as f:
        summary = json.load(f)
    vocabulary = [o["id"] for o in summary["outcomes"]]
    failed = set()
    for v in summary["variants"]:
        ran = outcomes[v["name"]]
        counted = {o: ran.count(o) for o in vocabulary}
        if v["outcomes"] != counted or v["runs"] != len(ran):
            fail(f"{folder}: {v['name']}: summary counts {v['outcomes']}, runs.csv {counted}")
        if abs(v["success_rate"] - counted["completed"] / len(ran)) > 1e-12:
            fail(f"{folder}: {v['name']}: success rate {v['success_rate']}, runs.csv {counted}")
        if v["ranked"] != (counted["completed"] == len(ran) and all(missions_done[v["name"]])):
            fail(f"{folder}: {v['name']}: ranked {v['ranked']} with outcomes {counted}")
        for name, s in v["figures"].items():
            if s["runs"] != len(ran) or s["count"] > counted["completed"]:
                fail(f"{folder}: {v['name']} {name}: over {s['count']} of {s['runs']} runs, runs.csv {counted}")
            if s["best"] and not v["ranked"]:
                fail(f"{folder}: {v['name']} has a run that did not complete and is best on {name}")
        if not v["ranked"]:
            failed.add(v["name"])
    with open(f"{folder}/summary.md") as f:
        md = [line.split("|")[1:-1] for line in f if line.startswith("| ")]
    header = next(r for r in md if r[0].strip() == "figure")
    for r in md[md.index(header) + 1:]:
        for title, cell in zip(header, r):
            if "**" in cell and title.split()[0].rstrip("!") in failed:
                fail(f"{folder}/summary.md: {title.strip()} is bold on {r[0].strip()}")
    with open(f"{folder}/report.html") as f:
        report = f.read()
    heads = re.findall(r"<th(?: class=\"unranked\"[^>]*)?>([^<]*)</th>", report.split("</thead>")[0])[2:]
    for row in re.findall(r'<tr data-metric="([^"]*)">(.*?)</tr>', report):
        cells = re.findall(r"<td([^>]*)>", row[1])[1:]  # after the unit
        for head, cell in zip(heads, cells):
            if 'class="best"' in cell and head.rstrip("!") in failed:
                fail(f"{folder}/report.html: {head} is shaded best on {row[0]}")
    success = re.search(r'<tr data-metric="success">(.*?)</tr>', report)
    if not success:
        fail(f"{folder}/report.html has no success row")
    for v in summary["variants"]:
        if f"{v['outcomes']['completed']}/{v['runs']}" not in success.group(1):
            fail(f"{folder}/report.html: the success row lacks {v['name']}'s {v['outcomes']['completed']}/{v['runs']}")
    # The missions completed, counted from the runs' own mission_completed, in summary.json and
    # in the report's row (where a guidance reports its mission).
    mission_row = re.search(r'<tr data-metric="missions_completed">(.*?)</tr>', report)
    for v in summary["variants"]:
        reported = [x for x in rows(folder) if x["variant"] == v["name"] and x.get("mission_completed", "") != ""]
        done = sum(x["mission_completed"] == "1" for x in reported)
        if (v["missions_reported"], v["missions_completed"]) != (len(reported), done):
            fail(f"{folder}: {v['name']}: summary.json missions {v['missions_completed']}/{v['missions_reported']}, "
                 f"runs.csv {done}/{len(reported)}")
        if reported and (not mission_row or f"{done}/{v['runs']}" not in mission_row.group(1)):
            fail(f"{folder}/report.html: no mission row with {v['name']}'s {done}/{v['runs']}")
    # Each run's own report, linked from the runs table: here every run with a log has one (at
    # most 50 traced runs and 50 failed ones get one; these compares are smaller).
    for x in rows(folder):
        run = os.path.join(folder, x["variant"], f"seed_{x['seed']}")
        if os.path.exists(os.path.join(run, "log.csv")) and os.path.getsize(os.path.join(run, "log.csv")) > 0:
            if not os.path.exists(os.path.join(run, "report.html")):
                fail(f"{run}: no report.html of its own")
    return failed


def run_names_the_plugin_that_crashed_hung_or_threw():
    """gnclab run flies in a child process: a controller that crashes, aborts, hangs, is killed or
    throws at t = 1 s is named (slot, id, call, time) on stderr and in metrics.json, exit 3, and
    the log keeps the flight up to then. One that throws from init is an init error (exit 1)."""
    scenario = f"{SCENARIOS}/lost_flight.toml"
    expected = {  # variant: (outcome, words of the message)
        "segfault": ("signal", ["controller 'test.segfault_after_1s'", "SIGSEGV", "in its step at t = 1.0"]),
        "abort": ("signal", ["controller 'test.abort_after_1s'", "SIGABRT", "in its step at t = 1.0"]),
        "hang": ("timeout", ["controller 'test.hang_after_1s'", "no result after 2 s", "in its step at t = 1.0"]),
        "killed": ("killed", ["controller 'test.killed_after_1s'", "SIGKILL", "in its step at t = 1.0"]),
        "throw": ("plugin_failed", ["test.throw_after_1s", "gain schedule index 7 out of range"]),
    }
    for variant, (outcome, words) in expected.items():
        folder = f"{OUT}/{variant}"
        os.makedirs(folder)
        with open(f"{folder}/metrics.json", "w") as f:  # an earlier run's, which must not survive
            json.dump({"outcome": "completed"}, f)
        r = subprocess.run([GNCLAB, "run", scenario, "--variant", variant, "--seed", "1", "-o", folder],
                           capture_output=True, text=True)
        if r.returncode != 3 or "the flight ended early" not in r.stderr:
            fail(f"{variant}: exit {r.returncode}, expected 3\n{r.stdout}\n{r.stderr}")
        with open(f"{folder}/metrics.json") as f:
            metrics = json.load(f)
        if metrics["outcome"] != outcome:
            fail(f"{variant}: metrics.json outcome {metrics['outcome']}, expected {outcome}: {metrics}")
        for w in words:
            if w not in metrics["message"] or w not in r.stderr:
                fail(f"{variant}: '{w}' is not in the message\n{metrics['message']}\n{r.stderr}")
        if not 0.99 <= metrics["end_time_s"] <= 1.01 or metrics["ticks"] < 100:
            fail(f"{variant}: metrics.json says it ended at t = {metrics['end_time_s']} s after "
                 f"{metrics['ticks']} ticks, not at 1 s")
        if variant == "killed":
            continue  # SIGKILL cannot be caught: its log holds what was written before it
        # The child's log: log.ulg.partial when the child died (and metrics.json says so),
        # log.ulg when the flight ended itself (the exception caught: plugin_failed).
        log = "log.ulg" if variant == "throw" else "log.ulg.partial"
        if not os.path.isfile(f"{folder}/{log}"):
            fail(f"{variant}: no {log}: {os.listdir(folder)}")
        if variant != "throw" and f"{log} holds the flight up to then" not in metrics["message"]:
            fail(f"{variant}: metrics.json does not say the log keeps the flight: {metrics['message']}")
        last_t = float(flight_table(folder)[-1].split(",")[0])
        if not 0.95 <= last_t <= 1.0:
            fail(f"{variant}: its log ends at t = {last_t} s, not at the fault at 1 s")
    r = subprocess.run([GNCLAB, "run", scenario, "--variant", "throw_in_init", "--seed", "1", "-o", f"{OUT}/init"],
                       capture_output=True, text=True)
    if (r.returncode != 1 or "controller 'test.throw_in_init'" not in r.stderr or
            "init's table is missing" not in r.stderr):
        fail(f"throw_in_init: exit {r.returncode}, expected 1 naming the plugin and the exception\n{r.stderr}")
    # --timeout overrides the scenario's limit.
    r = subprocess.run([GNCLAB, "run", scenario, "--variant", "hang", "--seed", "1", "--timeout", "1.5",
                        "-o", f"{OUT}/hang_option"], capture_output=True, text=True)
    if r.returncode != 3 or "no result after 1.5 s" not in r.stderr:
        fail(f"hang with --timeout 1.5: exit {r.returncode}\n{r.stderr}")


def plugin_messages_are_kept_and_bounded():
    """A plugin's log messages, every level, reach gnclab run's stderr and metrics.json and each
    compare run's metrics.json; one that warns every tick is cut to the first 20 and a count."""
    def check(metrics_file, where):
        with open(metrics_file) as f:
            messages = json.load(f)["plugin_messages"]
        if len(messages) != 21:
            fail(f"{where}: {len(messages)} plugin messages kept, expected 20 and a count: {messages}")
        if messages[0] != "info: controller 'test.chatty': trim thrust computed":
            fail(f"{where}: the info is not kept first: {messages[0]}")
        if messages[1] != "error: controller 'test.chatty': no gain schedule given: holding trim":
            fail(f"{where}: the error is not kept as an error: {messages[1]}")
        if messages[2] != "warning: controller 'test.chatty': still holding trim":
            fail(f"{where}: the warnings are not kept: {messages[2]}")
        m = re.fullmatch(r"warning: controller 'test.chatty': (\d+) more messages not shown \(the first 20 are\)",
                         messages[-1])
        if not m or int(m.group(1)) < 200:  # a warning per flight tick, 2 s at 119 Hz
            fail(f"{where}: the last message does not count the rest: {messages[-1]}")
    r = subprocess.run([GNCLAB, "run", f"{SCENARIOS}/chatty.toml", "--no-log", "-o", f"{OUT}/run"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"gnclab run chatty: exit {r.returncode}\n{r.stderr}")
    lines = r.stderr.splitlines()
    if len(lines) != 21 or not lines[1].startswith("gnclab: error: controller 'test.chatty'"):
        fail(f"gnclab run's stderr is not the 21 kept messages:\n{r.stderr}")
    check(f"{OUT}/run/metrics.json", "gnclab run")
    # With the log on, log.ulg holds the kept messages as ULog logged messages, with their levels.
    r = subprocess.run([GNCLAB, "run", f"{SCENARIOS}/chatty.toml", "-o", f"{OUT}/logged"], capture_output=True, text=True)
    info = subprocess.run([GNCLAB, "log", "info", f"{OUT}/logged"], capture_output=True, text=True)
    if r.returncode != 0 or info.returncode != 0 or "messages: 20\n" not in info.stdout:
        fail(f"gnclab log info of chatty's log.ulg does not list the 20 kept messages:\n{info.stdout}{info.stderr}")
    for said in ("info: controller 'test.chatty': trim thrust computed",
                 "error: controller 'test.chatty': no gain schedule given: holding trim",
                 "warning: controller 'test.chatty': still holding trim"):
        if said not in info.stdout:
            fail(f"chatty's log.ulg lacks '{said}':\n{info.stdout}")
    compare(f"{SCENARIOS}/chatty.toml", "--no-log", "-o", f"{OUT}/compare")
    for seed in (1, 2):
        check(f"{OUT}/compare/chatty/seed_{seed}/metrics.json", f"compare seed {seed}")


def one_compare_per_folder():
    """A second compare into a folder a compare is writing is refused, naming the first; a compare
    killed with SIGKILL leaves no earlier compare's tables beside its runs, and the next compare
    takes over the dead one's lock."""
    folder = f"{OUT}/shared"
    compare(f"{SCENARIOS}/identical.toml", "--seeds", "1", "-o", folder)  # an earlier compare's tables
    if not os.path.exists(f"{folder}/runs.csv"):
        fail("the earlier compare wrote no runs.csv")
    p = subprocess.Popen([GNCLAB, "compare", f"{SCENARIOS}/interrupt.toml", "--jobs", "1", "-o", folder],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 30
    while not os.path.exists(f"{folder}/hang/seed_1/log.ulg.partial") and time.monotonic() < deadline:
        time.sleep(0.05)
    r = compare(f"{SCENARIOS}/identical.toml", "--seeds", "1", "-o", folder, expect=1)
    if f"is in use by another gnclab (host " not in r.stderr or f"pid {p.pid})" not in r.stderr:
        p.kill()
        fail(f"the second compare's refusal does not name the first:\n{r.stderr}")
    for table in ("runs.csv", "summary.csv", "summary.json", "summary.md", "report.html"):
        if os.path.exists(f"{folder}/{table}"):
            p.kill()
            fail(f"the earlier compare's {table} is still beside the new compare's runs")
    p.kill()  # SIGKILL: no chance to release its lock
    p.wait()
    r = compare(f"{SCENARIOS}/identical.toml", "--seeds", "1", "-o", folder)
    if "took over the lock" not in r.stderr or "has ended" not in r.stderr:
        fail(f"the next compare did not say it took over the dead compare's lock:\n{r.stderr}")
    if os.path.exists(f"{folder}/.gnclab.lock"):
        fail("a finished compare left its lock behind")


def keep_logs_of_failed_runs_only():
    """--keep-logs failed: the runs that completed lose their log once their metrics are taken, the
    others keep it; --resume keeps them all under the same policy and flies the completed ones again
    when every log is asked for."""
    folder = f"{OUT}/campaign"
    compare(f"{SCENARIOS}/keep_logs.toml", "--keep-logs", "failed", "-o", folder, expect=3)
    for seed in (1, 2):
        good, nan = f"{folder}/good/seed_{seed}", f"{folder}/nan/seed_{seed}"
        if os.path.exists(f"{good}/log.ulg") or not os.path.getsize(f"{nan}/log.ulg"):
            fail(f"seed {seed}: a completed run kept its log, or a failed one lost it: {os.listdir(good)} {os.listdir(nan)}")
        with open(f"{good}/metrics.json") as f:
            if json.load(f)["log"] != {"dropped": "--keep-logs failed"}:
                fail(f"seed {seed}: metrics.json does not say the log was dropped")
    r = compare(f"{SCENARIOS}/keep_logs.toml", "--keep-logs", "failed", "--resume", "-o", folder, expect=3)
    if "kept 4 of 4 runs" not in r.stderr:
        fail(f"--resume under the same policy did not keep every run:\n{r.stderr}")
    r = compare(f"{SCENARIOS}/keep_logs.toml", "--resume", "-o", folder, expect=3)
    if "kept 2 of 4 runs" not in r.stderr or not os.path.getsize(f"{folder}/good/seed_1/log.ulg"):
        fail(f"--resume with every log asked for did not fly the completed runs again:\n{r.stderr}")


def shards_merge_into_the_unsharded_outputs():
    """Three shards (one flown from another folder) merged: the same runs.csv, summaries and report
    tables as the unsharded compare (the runs' folders aside); bad shard sets named; --resume on
    a shard flies only what that shard misses."""
    scenario = f"{SCENARIOS}/identical.toml"
    compare(scenario, "-o", f"{OUT}/full")
    for k in (1, 2):
        r = compare(scenario, "--shard", f"{k}/3", "-o", f"{OUT}/shard{k}")
        if f"shard {k}/3: flew 2 runs" not in r.stdout:
            fail(f"shard {k}/3 did not fly its 2 of the 6 runs:\n{r.stdout}")
    # The third from another folder, the scenario named by its absolute path.
    r = subprocess.run([GNCLAB, "compare", os.path.abspath(scenario), "--shard", "3/3", "-o", f"{OUT}/shard3"],
                       capture_output=True, text=True, cwd="/")
    if r.returncode != 0:
        fail(f"shard 3/3 from / failed:\n{r.stderr}")
    shards = [f"{OUT}/shard{k}" for k in (1, 2, 3)]
    r = subprocess.run([GNCLAB, "compare", "merge", f"{OUT}/merged", *shards], capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"compare merge: exit {r.returncode}\n{r.stderr}")
    for name in ("runs.csv", "summary.csv", "summary.md"):
        with open(f"{OUT}/full/{name}", "rb") as a, open(f"{OUT}/merged/{name}", "rb") as b:
            if a.read() != b.read():
                fail(f"the merged {name} differs from the unsharded compare's")
    def without_folders(path):
        with open(path) as f:
            return [line for line in f if '"folder":' not in line]
    if without_folders(f"{OUT}/full/summary.json") != without_folders(f"{OUT}/merged/summary.json"):
        fail("the merged summary.json differs from the unsharded compare's beyond the runs' folders")
    # Bad sets: a shard missing (its runs named), a shard twice, a shard of another plan.
    r = subprocess.run([GNCLAB, "compare", "merge", f"{OUT}/m2", shards[0], shards[2]], capture_output=True, text=True)
    if r.returncode != 1 or "2 of 6 runs missing: a seed 2 (shard 2/3, not given), b seed 2" not in r.stderr:
        fail(f"merge without shard 2: exit {r.returncode}\n{r.stderr}")
    r = subprocess.run([GNCLAB, "compare", "merge", f"{OUT}/m3", shards[0], shards[0]], capture_output=True, text=True)
    if r.returncode != 1 or "are both shard 1/3" not in r.stderr:
        fail(f"merge with shard 1 twice: exit {r.returncode}\n{r.stderr}")
    compare(scenario, "--seeds", "2", "--shard", "1/2", "-o", f"{OUT}/foreign")
    r = subprocess.run([GNCLAB, "compare", "merge", f"{OUT}/m4", shards[0], f"{OUT}/foreign"], capture_output=True, text=True)
    if r.returncode != 1 or "are shards of different plans" not in r.stderr:
        fail(f"merge with a foreign shard: exit {r.returncode}\n{r.stderr}")
    # A shard folder missing a run: named by merge, flown alone by --resume.
    shutil.rmtree(f"{OUT}/shard2/b/seed_2")
    r = subprocess.run([GNCLAB, "compare", "merge", f"{OUT}/m5", *shards], capture_output=True, text=True)
    if r.returncode != 1 or "1 of 6 runs missing: b seed 2 (shard 2/3)" not in r.stderr:
        fail(f"merge with a run missing: exit {r.returncode}\n{r.stderr}")
    r = compare(scenario, "--shard", "2/3", "--resume", "-o", f"{OUT}/shard2")
    if "kept 1 of 2 runs" not in r.stderr:
        fail(f"--resume on a shard did not fly only its missing run:\n{r.stderr}")
    r = subprocess.run([GNCLAB, "compare", "status", f"{OUT}/shard1", f"{OUT}/shard2"], capture_output=True, text=True)
    if (r.returncode != 0 or "shard 1/3  finished  2 of 2 runs done, 0 did not complete" not in r.stdout
            or "4 of 4 runs done in 2 shard folders" not in r.stdout):
        fail(f"compare status: exit {r.returncode}\n{r.stdout}{r.stderr}")
    compare(scenario, "--shard", "0/3", expect=2)
    compare(scenario, "--shard", "1/0", expect=2)


def shipped_scenarios_run():
    """Each shipped compare with few seeds: it runs, and its summaries are honest about failures.
    The failures themselves are not pinned (the plant changes): the test counts the runs' own."""
    files = sorted(glob.glob("scenarios/compare/*.toml"))
    if not files:
        fail("no scenarios in scenarios/compare")
    for f in files:
        name = os.path.splitext(os.path.basename(f))[0]
        r = subprocess.run([GNCLAB, "compare", f, "--seeds", "3", "-o", f"{OUT}/{name}"], capture_output=True, text=True)
        if r.returncode not in (0, 3) or "wrote" not in r.stdout:
            fail(f"{f}: exit {r.returncode}\n{r.stdout}\n{r.stderr}")
        failed = check_honest_summary(f"{OUT}/{name}")
        print(f"{f}: variants with failed runs or unfinished missions: {sorted(failed) or 'none'}")
        if name == "thesis_controllers":
            # pid_inner ignores the reference's x and y (scenario header): it never reaches the
            # square's first corner, so it is never ranked, let alone best, whatever it costs.
            inner = [x for x in rows(f"{OUT}/{name}") if x["variant"] == "pid_inner"]
            if any(x["mission_completed"] == "1" for x in inner) or "pid_inner" not in failed:
                fail(f"pid_inner: missions {[x['mission_completed'] for x in inner]}, ranked: {'pid_inner' not in failed}")


if __name__ == "__main__":
    shutil.rmtree(OUT, ignore_errors=True)
    os.makedirs(OUT)
    globals()[sys.argv[1]]()
