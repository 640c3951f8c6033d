#!/usr/bin/env python3
"""check_charts.py DOM.html [LOG.csv | --monte-carlo]: checks the charts of a report as Chromium drew them.

With the one run's LOG.csv it also checks the x-y view's time marks against the log and the
demo's right turn; with --monte-carlo (a compare over seeds) that the time charts hold the
per-seed traces and the percentile bands.

page.js records on each chart element (uPlot draws on a canvas, so the DOM holds no labels):
data-axis<i>-size, -label-width (its widest tick label, measured in the axis font), -label-room,
-grows (right/left/up/down), -min, -max; data-plot-width/-height; data-points; on time charts
data-minimum-span, data-traces and data-bands; and on the x-y
chart data-horizontal, data-vertical and data-time-marks ([t, px, py] of each time label).
"""
import csv
import html.parser
import json
import sys


class Charts(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.charts = {}

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "div" and a.get("id", "").startswith("chart-"):
            self.charts[a["id"][6:]] = {k[5:]: v for k, v in a.items() if k.startswith("data-")}


def main(dom_file, log_file):
    parser = Charts()
    with open(dom_file) as f:
        parser.feed(f.read())
    problems = []
    for name, c in parser.charts.items():
        if int(c.get("points", "0")) == 0:
            problems.append(f"{name}: no data drawn")
        for axis in ("axis0", "axis1"):
            if f"{axis}-size" not in c:
                problems.append(f"{name}: {axis} not recorded")
                continue
            # Half a pixel of anti-aliasing is not clipping.
            if c[f"{axis}-grows"] in ("up", "down") and float(c[f"{axis}-label-width"]) > float(c[f"{axis}-label-room"]) + 0.5:
                problems.append(f"{name}: {axis}'s widest tick label is {c[f'{axis}-label-width']} px, "
                                f"its room {c[f'{axis}-label-room']} px: clipped")
        # A flat or zero series still spans its quantity's minimum (no 1e-12 noise blown up).
        if "minimum-span" in c and "axis1-min" in c:
            shown = float(c["axis1-max"]) - float(c["axis1-min"])
            if shown < float(c["minimum-span"]) * (1 - 1e-9):
                problems.append(f"{name}: its y axis spans {shown}, less than the minimum {c['minimum-span']}")
    if log_file == "--monte-carlo":
        for name in ("position_x", "position_height", "attitude_roll"):
            c = parser.charts.get(name, {})
            if int(c.get("traces", "0")) == 0 or int(c.get("bands", "0")) == 0:
                problems.append(f"{name}: {c.get('traces')} per-seed traces, {c.get('bands')} percentile bands")
    xy = parser.charts.get("trajectory_xy")
    if not xy:
        problems.append("no x-y chart")
    else:
        if (xy.get("horizontal"), xy.get("vertical"), xy.get("axis0-grows"), xy.get("axis1-grows")) != ("east", "north", "right", "up"):
            problems.append(f"x-y view: horizontal {xy.get('horizontal')} growing {xy.get('axis0-grows')}, vertical "
                            f"{xy.get('vertical')} growing {xy.get('axis1-grows')}; expected east right, north up")
        width, height = float(xy["plot-width"]), float(xy["plot-height"])
        east_m_px = (float(xy["axis0-max"]) - float(xy["axis0-min"])) / width
        north_m_px = (float(xy["axis1-max"]) - float(xy["axis1-min"])) / height
        if abs(east_m_px / north_m_px - 1) > 0.01:  # 1 %: a few pixels over the plot
            problems.append(f"x-y view: {east_m_px:.5f} m/px east, {north_m_px:.5f} m/px north: not equal aspect")
        if log_file == "--monte-carlo":
            return report(parser, problems)
        # Each time mark where the log's truth was at that time, mapped by the drawn scales.
        with open(log_file, newline="") as f:
            rows = [(float(r["t_s"]), float(r["x_m"]), float(r["y_m"])) for r in csv.DictReader(f)]
        marks = json.loads(xy.get("time-marks", "[]"))
        if len(marks) < 4:
            problems.append(f"x-y view: only {len(marks)} time marks")
        drawn = []
        for t, px, py in marks:
            _, north, east = min(rows, key=lambda r: abs(r[0] - t))
            ex = (east - float(xy["axis0-min"])) / east_m_px
            ey = (float(xy["axis1-max"]) - north) / north_m_px
            # Marks sit on the decimated truth (up to one display bin away): 3 px.
            if abs(ex - px) > 3 or abs(ey - py) > 3:
                problems.append(f"x-y view: the {t} s mark is at ({px}, {py}) px, the log puts it at ({ex:.1f}, {ey:.1f})")
            drawn.append((north, east, px, py))
        # The demo flies north to (1, 0), then east to (1, 1): up the page, then to the right.
        if drawn:
            start = drawn[0]
            corner = min(drawn, key=lambda d: (d[0] - 1) ** 2 + d[1] ** 2)
            east_end = min(drawn, key=lambda d: (d[0] - 1) ** 2 + (d[1] - 1) ** 2)
            if not (corner[3] < start[3] - 50 and east_end[2] > corner[2] + 50):
                problems.append(f"x-y view: the flight north then east is not drawn up then right: {start}, {corner}, {east_end}")
    return report(parser, problems)


def report(parser, problems):
    for p in problems:
        print(p)
    print(f"{len(parser.charts)} charts checked, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
