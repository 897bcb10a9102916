#!/usr/bin/env python3
"""Command-line option fuzzer: drives the pipeclimb binary with boundary and random values for
every numeric option of every command, and asserts the README's contract for each run:

- the exit code is 0, 1 or 2 (never a signal, never 3 = internal error),
- exit 2 comes with a "pipeclimb: error:" message on stderr,
- the run ends within a time bound and within an address-space bound (RLIMIT_AS),
- nothing is left behind but the outputs asked for (no temporary files).

First every option gets every boundary value (NaN, inf, 0, -0, 1e-300, 1e300, hex, empty, ...),
then random values for --seconds more. Fixed seed; a failure prints the command to rerun.

Usage: option_fuzz.py BINARY SOURCE_DIR [--seconds N] [--seed S] [--jobs J] [--boundary-only|--random-only]
"""
import argparse
import json
import os
import random
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

TIME_LIMIT_S = 60
MEMORY_LIMIT = 4 << 30

BOUNDARY = ["nan", "-nan", "inf", "-inf", "infinity", "0", "-0", "1e-300", "1e300", "-1e300",
            "1e-9", "1e9", "0x1e", "", " 1", "1e", "+", "1,2", "3.0000000001", "-1", "1", "0.5", "120",
            "361", "12345678901234567890", "1" * 300, "1e-324", "1.7976931348623157e308"]


def network(path):
    """A short route with a bend, so every command is quick and still meets an arc."""
    json.dump({"format": "pipeclimb-network/1", "name": "fuzz",
               "pipe": {"nps": "10", "schedule": "40"},
               "start": {"point_mm": [0, 0, 0], "direction": "+z"},
               "route": [{"type": "pipe", "length_mm": 300},
                         {"type": "elbow", "angle_deg": 90, "toward": "+x"},
                         {"type": "pipe", "length_mm": 300}]}, open(path, "w"))


# command -> (base arguments, numeric options). NET and OUT are replaced per run.
COMMANDS = {
    "export": (["export", "NET", "--centerline", "OUT/c.csv", "--mesh", "OUT/m.ply"],
               ["--tolerance-mm", "--step-mm"]),
    "export-glb": (["export", "NET", "--mesh", "OUT/m.glb"], ["--mu", "--tolerance-mm"]),
    "paths": (["paths", "NET", "--json"], ["--sweep", "--mu"]),
    "envelope": (["envelope", "NET", "--json"], ["--step-mm", "--sweep", "--tolerance-mm", "--mu"]),
    "check": (["check", "NET", "--json"], ["--step-mm", "--sweep", "--jobs", "--tolerance-mm", "--mu"]),
    "simulate": (["simulate", "NET", "--json", "--dt-ms", "20"],
                 ["--mu", "--design-mu", "--dt-ms", "--tolerance-mm"]),
    "render": (["render", "NET", "--out", "OUT/r", "--what", "overview,frames", "--frames", "2",
                "--size", "64x64"], ["--mu", "--frames", "--size", "--tolerance-mm", "--video-seconds"]),
    "report": (["report", "NET", "--out", "OUT/rep", "--frames", "1"],
               ["--jobs", "--render-mu", "--frames", "--mu", "--video-seconds"]),
    "import": (["import", "PCF", "-o", "OUT/n.json"], ["--tolerance-mm", "--schedule"]),
    # --samples is left out: a million variants is a valid (cluster-sized) plan, not a bad value.
    "design": (["design", "NET", "--vary", "stroke_mm=10:16:3", "--json", "--results", "OUT/d"],
               ["--sweep", "--step-mm", "--jobs", "--seed", "--tolerance-mm", "--mu"]),
    "survey": (["survey", "PLANT", "--json", "--mu", "0", "--out", "OUT/s"],
               ["--mu", "--step-mm", "--jobs", "--pcf-tolerance-mm", "--tolerance-mm", "--schedule"]),
}


def random_value(rng):
    kind = rng.random()
    if kind < 0.35:
        return repr(rng.uniform(-400, 400))
    if kind < 0.6:
        return "%.6g" % (10 ** rng.uniform(-12, 12) * rng.choice([1, -1]))
    if kind < 0.75:
        return str(rng.randint(-5, 20000))
    if kind < 0.85:
        return rng.choice(BOUNDARY)
    alphabet = "0123456789.eE+-x, nai"
    return "".join(rng.choice(alphabet) for _ in range(rng.randint(0, 12)))


def limit_resources():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))
    os.setsid()


def run_case(binary, src, command, option, value):
    base, _ = COMMANDS[command]
    work = tempfile.mkdtemp(prefix="pipeclimb-optfuzz.")
    try:
        net = os.path.join(work, "net.json")
        network(net)
        out = os.path.join(work, "out")
        os.mkdir(out)
        args = [a.replace("NET", net).replace("PCF", os.path.join(src, "tests/pcf/tee-reducer.pcf"))
                .replace("PLANT", os.path.join(src, "tests/pcf/plant-two-a.pcf"))
                .replace("OUT", out) for a in base]
        # The option under test replaces any value the base gives it.
        if option in args:
            i = args.index(option)
            del args[i:i + 2]
        args += [option, value]
        cmd = [binary] + args
        t0 = time.monotonic()
        try:
            p = subprocess.run(cmd, cwd=work, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, timeout=TIME_LIMIT_S, preexec_fn=limit_resources)
        except subprocess.TimeoutExpired:
            return cmd, "ran past %d s" % TIME_LIMIT_S
        secs = time.monotonic() - t0
        err = p.stderr.decode("utf-8", "replace")
        if p.returncode < 0:
            return cmd, "killed by signal %d after %.1f s: %s" % (-p.returncode, secs, err[-300:])
        if p.returncode not in (0, 1, 2):
            return cmd, "exit %d: %s" % (p.returncode, err[-300:])
        if p.returncode == 2 and "pipeclimb: error:" not in err:
            return cmd, "exit 2 without an error message: %s" % err[-300:]
        left = [f for f in os.listdir(work) if ".pipeclimb-" in f]
        for root, dirs, files in os.walk(out):
            left += [f for f in files + dirs if ".pipeclimb-tmp" in f or ".pipeclimb-old" in f]
        if left:
            return cmd, "left temporaries: %s" % left[:3]
        return cmd, None
    finally:
        shutil.rmtree(work, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("source")
    ap.add_argument("--seconds", type=float, default=60)
    ap.add_argument("--seed", type=int, default=13)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--boundary-only", action="store_true")
    ap.add_argument("--random-only", action="store_true")
    a = ap.parse_args()
    binary = os.path.abspath(a.binary)
    src = os.path.abspath(a.source)
    rng = random.Random(a.seed)
    cases = [] if a.random_only else [(c, o, v) for c, (_, opts) in COMMANDS.items() for o in opts for v in BOUNDARY]
    rng.shuffle(cases)  # the slow commands spread over the run
    failures, runs = [], 0
    with ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futures = [pool.submit(run_case, binary, src, *c) for c in cases]
        for f in futures:
            cmd, why = f.result()
            runs += 1
            if why:
                failures.append((cmd, why))
        deadline = time.monotonic() + a.seconds  # the random phase, after the boundary values
        while not a.boundary_only and time.monotonic() < deadline:
            batch = []
            for _ in range(a.jobs):
                c = rng.choice(list(COMMANDS))
                batch.append(pool.submit(run_case, binary, src, c, rng.choice(COMMANDS[c][1]),
                                         random_value(rng)))
            for f in batch:
                cmd, why = f.result()
                runs += 1
                if why:
                    failures.append((cmd, why))
    for cmd, why in failures:
        print("FAIL %s\n  rerun: %s" % (why, " ".join(repr(x) if " " in x or not x else x for x in cmd)))
    print("option fuzz: %d runs (%d boundary), %d failures" % (runs, len(cases), len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
