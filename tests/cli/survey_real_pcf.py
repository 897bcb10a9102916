#!/usr/bin/env python3
"""Surveys every real plant PCF (../shared/data/pcf, or the files given) at every orientation and
checks the record against itself computed another way: the coverage fraction from the covered
components' lengths, the counts, a reason for every uncovered component and a launch point for
every covered one, the greedy picks ending at the coverage. With --markdown prints the README's
table of each file's coverage and recommended launch points.

Usage: survey_real_pcf.py PIPECLIMB FILE.pcf... [--markdown]"""
import json
import os
import subprocess
import sys
import time

args = [a for a in sys.argv[1:] if a != "--markdown"]
markdown = "--markdown" in sys.argv
binary, files = args[0], args[1:]
if not files:
    print("no PCF files: skipped")
    sys.exit(77)
problems = []
rows = []
for f in files:
    t0 = time.monotonic()
    p = subprocess.run([binary, "survey", f, "--json"], capture_output=True, text=True, timeout=1800)
    secs = time.monotonic() - t0
    name = os.path.basename(f)
    if p.returncode not in (0, 1):
        problems.append(f"{name}: exit {p.returncode}: {p.stderr[-400:]}")
        continue
    d = json.loads(p.stdout)
    cov = d["coverage"]
    comps = d["components"]
    total = sum(c["length_mm"] for c in comps)
    covered = sum(c["length_mm"] for c in comps if c["covered"])
    n_cov = sum(1 for c in comps if c["covered"])
    if abs(total - cov["total_length_mm"]) > 0.1 * len(comps) + 0.1:
        problems.append(f"{name}: total length {cov['total_length_mm']} != sum {total}")
    if n_cov != cov["components_covered"] or len(comps) != cov["components_total"]:
        problems.append(f"{name}: counts {cov} vs {n_cov}/{len(comps)}")
    frac = covered / total if total else 0
    if abs(frac - cov["length_fraction"]) > 1e-3:
        problems.append(f"{name}: fraction {cov['length_fraction']} != {frac}")
    if (p.returncode == 0) != (n_cov == len(comps)):
        problems.append(f"{name}: exit {p.returncode} with {n_cov} of {len(comps)} covered")
    for c in comps:
        if c["covered"] and not c["from"]:
            problems.append(f"{name}:{c['line']}: covered from nowhere")
        if not c["covered"] and not c["blocked_by"]:
            problems.append(f"{name}:{c['line']}: uncovered without a reason")
    picks = d["recommended_launch_points"]
    last = picks[-1]["covered_fraction"] if picks else 0.0
    if abs(last - cov["length_fraction"]) > 1e-3:
        problems.append(f"{name}: greedy picks end at {last}, coverage {cov['length_fraction']}")
    for r in d["routes"]:
        for o in r["orientations"]:
            if not o["complete"] and o["first_failure"] is None:
                problems.append(f"{name}: route from L{r['from']} at {o['mu_deg']} stops without a failure")
    lp = d["launch_points"]
    rec = "; ".join(
        f"L{k['launch_point']} ({lp[k['launch_point'] - 1]['component']} line "
        f"{lp[k['launch_point'] - 1]['line']}) at {k['mu_deg']:g}°" for k in picks) or "none"
    rows.append((name, len(comps), total / 1000, len(lp), 100 * cov["length_fraction"], rec, secs))
    print(f"{name}: {n_cov}/{len(comps)} components, {100 * frac:.1f} % of {total / 1000:.1f} m, "
          f"{len(lp)} launch points, {secs:.1f} s", file=sys.stderr)
if markdown:
    print("| file | components | length m | launch points | covered | recommended launch points | time s |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| `{r[0]}` | {r[1]} | {r[2]:.1f} | {r[3]} | {r[4]:.1f} % | {r[5]} | {r[6]:.1f} |")
for p in problems:
    print("FAIL", p)
print(f"{len(files)} files, {len(problems)} problems")
sys.exit(1 if problems else 0)
