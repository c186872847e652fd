#!/usr/bin/env python3
"""The roof impact of a tank run, from its run directory (probes.csv, snapshots/*.vtp).

Prints, over a window of simulated time:
  run-up     the highest wave_right (free surface at the right wall above the still level) and
             the roof's height above the still level, for comparison;
  p_right    the largest right-wall sensor pressure among the rows nearest each multiple of
             0.01 s, and the mean over the roll cycles of each cycle's largest;
  dt         the smallest step between consecutive probe rows (the run's step only where every
             step was recorded: --set output.probe_interval=1e-5);
  walls      the largest pressure on the first wall layer of the roof, the right and the left
             wall, and the floor, over the snapshots in the window (sampled, not every step).

usage: scripts/roof-impact.py RUN_DIR [--start 3] [--end 10]
"""
import argparse
import csv
import json
import math
import os
import re
import struct
import sys

KINDS = {"fluid": 0, "wall": 1, "dummy": 2, "solid": 3}


def read_vtp(path):
    """(t, x, y, p, kind) lists from a slosh snapshot (raw appended, UInt64 headers)."""
    with open(path, "rb") as f:
        data = f.read()
    start = data.find(b"<AppendedData")
    base = data.find(b"_", start) + 1
    header = data[:start].decode("utf-8", "replace")
    t = float(re.search(r'Name="TimeValue"[^>]*>([^<]*)<', header).group(1))
    count = int(re.search(r'NumberOfPoints="(\d+)"', header).group(1))
    arrays = {}
    for tag in re.finditer(r"<DataArray ([^>]*)/>", header):
        attrs = dict(re.findall(r'(\w+)="([^"]*)"', tag.group(1)))
        if "offset" not in attrs:
            continue
        at = base + int(attrs["offset"])
        nbytes = struct.unpack_from("<Q", data, at)[0]
        fmt = {"Float32": "f", "Float64": "d", "UInt8": "B", "Int32": "i", "Int64": "q"}[attrs["type"]]
        n = nbytes // struct.calcsize(fmt)
        arrays[attrs["Name"]] = struct.unpack_from("<%d%s" % (n, fmt), data, at + 8)
    pts = arrays["Points"]
    return t, pts[0::3], pts[1::3], arrays["pressure"], arrays["kind"], count


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--start", type=float, default=3.0, help="window start, s (default 3)")
    ap.add_argument("--end", type=float, default=10.0, help="window end, s (default 10)")
    a = ap.parse_args()
    run = json.load(open(os.path.join(a.run_dir, "run.json")))
    sc = run["scene"]
    l0 = sc["resolution"]["l0"]
    width = round(sc["tank"]["width"] / l0) * l0
    height = round(sc["tank"]["height"] / l0) * l0
    period = (sc["tank"].get("motion") or {}).get("period", 1.4)
    top = max(b["max"][1] for b in sc["fluid"]["blocks"])
    still = math.ceil(top / l0 - 0.5) * l0

    rows = [r for r in csv.DictReader(open(os.path.join(a.run_dir, "probes.csv")))]
    t = [float(r["t"]) for r in rows]
    win = [i for i in range(len(t)) if a.start <= t[i] <= a.end]
    if not win:
        sys.exit("roof-impact: %s: no probe rows in %g-%g s" % (a.run_dir, a.start, a.end))
    wave = max(float(rows[i]["wave_right"]) for i in win)
    print("window %g-%g s, l0 %g m, tank interior %.3f x %.3f m" % (a.start, a.end, l0, width, height))
    print("run-up: highest wave_right %.1f mm above the still level (the roof is %.1f mm above it)"
          % (1e3 * wave, 1e3 * (height - still)))
    # p_right at the rows nearest each multiple of 0.01 s
    samples = {}
    for i in win:
        k = round(t[i] / 0.01)
        if k not in samples or abs(t[i] - 0.01 * k) < abs(t[samples[k]] - 0.01 * k):
            samples[k] = i
    pr = [(t[i], float(rows[i]["p_right"])) for i in sorted(samples.values())]
    peak = max(pr, key=lambda x: x[1])
    cycles = {}
    for tt, p in pr:
        c = int((tt - a.start) // period)
        cycles[c] = max(cycles.get(c, 0.0), p)
    full = [cycles[c] for c in cycles if a.start + (c + 1) * period <= a.end + 1e-9]
    print("p_right at 0.01 s: peak %.0f Pa at t = %.2f s; per-cycle peaks %s Pa (mean %.0f)"
          % (peak[1], peak[0], " ".join("%.0f" % v for v in full), sum(full) / max(1, len(full))))
    steps = [(t[i + 1] - t[i], t[i + 1]) for i in range(len(t) - 1)
             if a.start <= t[i] and t[i + 1] <= a.end]
    if steps:
        dmin = min(steps)
        print("dt between probe rows: smallest %.4f ms at t = %.4f s over %d rows"
              % (1e3 * dmin[0], dmin[1], len(steps)))
    # wall pressures in the snapshots
    snap_dir = os.path.join(a.run_dir, "snapshots")
    best = {"roof": (0.0, 0.0), "right wall": (0.0, 0.0), "left wall": (0.0, 0.0), "floor": (0.0, 0.0)}
    used = 0
    for name in sorted(os.listdir(snap_dir)):
        if not name.endswith(".vtp"):
            continue
        st, xs, ys, ps, ks, n = read_vtp(os.path.join(snap_dir, name))
        if not a.start <= st <= a.end:
            continue
        used += 1
        for i in range(n):
            if ks[i] != KINDS["wall"]:
                continue
            x, y = xs[i], ys[i]
            if y > height and 0 < x < width:
                where = "roof"
            elif x > width and 0 < y < height:
                where = "right wall"
            elif x < 0 and 0 < y < height:
                where = "left wall"
            elif y < 0 and 0 < x < width:
                where = "floor"
            else:
                continue
            if ps[i] > best[where][0]:
                best[where] = (ps[i], st)
    print("wall particles' largest pressure over %d snapshots: %s" % (used, "; ".join(
        "%s %.0f Pa (t = %.3f s)" % (k, v[0], v[1]) for k, v in best.items())))


if __name__ == "__main__":
    main()
