#!/usr/bin/env python3
"""Quick look at a run: per drone, error over time and summary metrics. Usage: peek.py OUTDIR"""
import csv, json, math, sys
from collections import defaultdict
d = sys.argv[1]
rows = defaultdict(list)
with open(d + "/telemetry.csv") as f:
    for r in csv.DictReader(f):
        rows[r["drone"]].append(r)
for name, rs in rows.items():
    line = []
    for r in rs[:: max(1, len(rs) // 16)]:
        e = math.dist([float(r[k]) for k in "xyz"], [float(r[k + "_ref"]) for k in "xyz"])
        line.append(f"{float(r['t']):.1f}:{e:.3f}/{float(r['att_err']):.2f}")
    print(name, " ".join(line))
s = json.load(open(d + "/summary.json"))
for dr in s["drones"]:
    print({k: (round(v, 4) if isinstance(v, float) else v) for k, v in dr.items() if k not in ("model",)})
