#!/usr/bin/env python3
"""`check --json` does not depend on the search spacing (issue: "a result does not depend on how
finely we look"): at --step-mm 1, 2, 5 and 10 every orientation of every network given has the
same verdict, the same first failure and the same status of each check, with margins within
0.05 mm, 0.05 deg, 1 N (counts exactly) and reaches within 0.05 mm; the pass bands agree to 0.1 deg.

Usage: step_independence.py PIPECLIMB NETWORK... [--steps 1,2,5,10] [--mu all]
Exit 0 when all agree, 1 with every difference listed.
"""
import argparse
import json
import subprocess
import sys
import time

TOL = {"mm": 0.05, "deg": 0.05, "N": 1.0, "rollers": 0.0, "turns": 0.0}


def run(binary, net, step, mu):
    t = time.perf_counter()
    p = subprocess.run([binary, "check", net, "--json", "--step-mm", str(step), "--mu", mu],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=3600)
    secs = time.perf_counter() - t
    if p.returncode not in (0, 1):
        raise SystemExit("%s: check --step-mm %s exited %d: %s" % (net, step, p.returncode, p.stderr))
    return json.loads(p.stdout), secs


def compare(net, a, b, sa, sb, problems):
    where = "%s: step %s vs %s" % (net, sa, sb)
    if a["verdict"] != b["verdict"]:
        problems.append("%s: verdict %s vs %s" % (where, a["verdict"], b["verdict"]))
    for oa, ob in zip(a["orientations"], b["orientations"]):
        mu = oa["mu_deg"]
        if oa["verdict"] != ob["verdict"]:
            problems.append("%s mu %s: verdict %s vs %s" % (where, mu, oa["verdict"], ob["verdict"]))
        fa, fb = oa["first_failure"], ob["first_failure"]
        if (fa is None) != (fb is None) or (fa and fa["name"] != fb["name"]):
            problems.append("%s mu %s: first failure %s vs %s" %
                            (where, mu, fa and fa["name"], fb and fb["name"]))
        if abs(oa["reach_mm"] - ob["reach_mm"]) > 0.05:
            problems.append("%s mu %s: reach %.3f vs %.3f mm" %
                            (where, mu, oa["reach_mm"], ob["reach_mm"]))
        for ca, cb in zip(oa["checks"], ob["checks"]):
            if ca["status"] != cb["status"]:
                problems.append("%s mu %s: %s %s vs %s (margins %s, %s)" %
                                (where, mu, ca["name"], ca["status"], cb["status"], ca["margin"],
                                 cb["margin"]))
                continue
            ma, mb = ca["margin"], cb["margin"]
            if (ma is None) != (mb is None):
                problems.append("%s mu %s: %s margin %s vs %s" % (where, mu, ca["name"], ma, mb))
            elif ma is not None and abs(ma - mb) > TOL[ca["unit"]] + 1e-9:
                problems.append("%s mu %s: %s margin %.4f vs %.4f %s" %
                                (where, mu, ca["name"], ma, mb, ca["unit"]))
    ba, bb = a["pass_band_deg"], b["pass_band_deg"]
    if len(ba) != len(bb) or any(abs(x - y) > 0.1 + 1e-9 for p, q in zip(ba, bb)
                                 for x, y in zip(p, q)):
        problems.append("%s: pass band %s vs %s" % (where, ba, bb))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("networks", nargs="+")
    ap.add_argument("--steps", default="1,2,5,10")
    ap.add_argument("--mu", default="all")
    args = ap.parse_args()
    steps = [float(s) for s in args.steps.split(",")]
    problems = []
    for net in args.networks:
        docs = []
        for st in steps:
            d, secs = run(args.binary, net, st, args.mu)
            docs.append(d)
            print("%s: step %g mm: %s in %.1f s" % (net, st, d["verdict"], secs), flush=True)
        for i in range(1, len(docs)):
            compare(net, docs[0], docs[i], steps[0], steps[i], problems)
    for p in problems:
        print("DIFFERS: " + p)
    print("%d networks, steps %s: %s" % (len(args.networks), args.steps,
                                         "all agree" if not problems else "%d differences" % len(problems)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
