#!/usr/bin/env python3
"""Runs every benchmark once (Google Benchmark means of 3, and the command-line timings) and writes
the README's benchmark table from that one run, with its date, machine and commit, between the
markers <!-- bench:begin --> and <!-- bench:end -->. Never edit that table by hand: run this.

Usage: bench/run_all.py [--build DIR] [--readme README.md] [--dry-run]
"""
import argparse
import datetime
import json
import os
import pathlib
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent


def machine():
    model = "unknown CPU"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = 0
    try:
        for line in open("/proc/meminfo"):
            if line.startswith("MemTotal"):
                mem = int(line.split()[1]) / 1024 / 1024
    except OSError:
        pass
    return "%s, %d cores, %.0f GB, %s" % (model, os.cpu_count(), mem, platform.system())


def gbench(binary, filt=None):
    """Means of 3 repetitions, in ms, by benchmark name."""
    if not binary.exists():
        return {}
    cmd = [str(binary), "--benchmark_format=json", "--benchmark_repetitions=3",
           "--benchmark_report_aggregates_only=true"]
    if filt:
        cmd.append("--benchmark_filter=" + filt)
    out = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, check=True).stdout
    res = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") != "mean":
            continue
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
        res[b["run_name"]] = {"ms": b["real_time"] * scale, "counters": b}
    return res


def timed(cmd, repeat=1, cpus=None, stdout=subprocess.DEVNULL):
    """Best wall time (s) of `repeat` runs and the peak resident memory (MB) of the best."""
    best = None
    for _ in range(repeat):
        os.sync()  # the files earlier rows wrote are on disk: their write-back is not timed here
        full = (["taskset", "-c", cpus] if cpus else []) + [str(c) for c in cmd]
        t = time.perf_counter()
        p = subprocess.Popen(full, cwd=ROOT, stdout=stdout, stderr=subprocess.DEVNULL)
        _, status, usage = os.wait4(p.pid, 0)
        secs = time.perf_counter() - t
        code = os.waitstatus_to_exitcode(status)
        if code not in (0, 1):
            raise SystemExit("benchmark command failed (exit %d): %s" % (code, " ".join(full)))
        if best is None or secs < best[0]:
            best = (secs, usage.ru_maxrss / 1024)
    return best


def meander(n, path):
    route, turns, k, i = [], ["+y", "+x", "-y", "+x"], 0, 0
    while len(route) < n:
        route.append({"type": "tee", "branch_toward": "+z"} if i % 25 == 24 else
                     {"type": "pipe", "length_mm": 600 + 10 * (i % 7)})
        if len(route) >= n:
            break
        route.append({"type": "elbow", "angle_deg": 90, "toward": turns[k % 4]} if i % 2 == 0 else
                     {"type": "bend", "angle_deg": 90, "radius_d": 3, "toward": turns[k % 4]})
        k += 1
        i += 1
    json.dump({"format": "pipeclimb-network/1", "name": "meander %d" % n,
               "pipe": {"nps": "10", "schedule": "40"},
               "start": {"point_mm": [0, 0, 0], "direction": "+x"}, "route": route}, open(path, "w"))


def plant_line(path):
    """A 480 m plant line of 85 fittings: 43 straights of 10.6 m joined by 42 long-radius elbows
    that turn it across, up and down while it runs on along +x (no self-intersection)."""
    turns = ["+y", "+x", "+z", "+x", "-y", "+x", "-z", "+x"]
    route = []
    for i in range(43):
        route.append({"type": "pipe", "length_mm": 10600})
        if i < 42:
            route.append({"type": "elbow", "angle_deg": 90, "radius": "long", "toward": turns[i % 8]})
    json.dump({"format": "pipeclimb-network/1", "name": "plant line, 85 fittings",
               "pipe": {"nps": "10", "schedule": "40"},
               "start": {"point_mm": [0, 0, 1000], "direction": "+x"}, "route": route},
              open(path, "w"))


def fmt_time(s):
    return "%.2f s" % s if s >= 1 else "%.1f ms" % (1e3 * s)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=str(ROOT / "build"))
    ap.add_argument("--readme", default=str(ROOT / "README.md"))
    ap.add_argument("--dry-run", action="store_true", help="print the table, leave the README")
    a = ap.parse_args()
    build = pathlib.Path(a.build)
    cli = build / "src/cli/pipeclimb"
    rows = []  # capability, what, figure, target (s or None), value (s)

    def row(cap, what, value_s, target_s=None, extra=""):
        rows.append((cap, what, fmt_time(value_s) + extra, target_s, value_s))

    g = gbench(build / "bench/pipeclimb_bench")
    def gb(name):
        return g[name]["ms"] / 1e3 if name in g else None
    if gb("BM_Route1000/1000") is not None:
        row("network → route", "1,000-fitting route: parse, validate, centreline, self-intersection (`BM_Route1000`)", gb("BM_Route1000/1000"))
        row("bore mesh", "route + bore mesh of 1,000 fittings at 0.2 mm (`BM_RouteAndBoreMesh1000`)", gb("BM_RouteAndBoreMesh1000/1000"), 1.0)
        row("paths", "`--mu all` computation on 1,000 fittings (`BM_PathsMuAll1000`)", gb("BM_PathsMuAll1000"), 0.1)
        row("simulate", "paper network, 56 s of robot time, 3-OOD, the reduced model (`BM_SimulatePaper/0`)", gb("BM_SimulatePaper/0"), 0.05)
        if gb("BM_PcfImportLargest") is not None:
            row("PCF import", "the largest real PCF file, in process (`BM_PcfImportLargest`)", gb("BM_PcfImportLargest"))
    paper = "networks/mpc3-paper.json"
    secs, _ = timed([cli, "simulate", paper, "--mu", "60", "--engine", "multibody"], cpus="0")
    row("simulate, multibody", "paper network at μ 60, 56 s of robot time, Bullet, 1 ms steps (`simulate --engine multibody`), one core", secs, 60.0)
    secs, _ = timed([cli, "simulate", paper, "--mu", "30", "--engine", "multibody", "--mb-lateral-friction", "off"], cpus="0")
    row("simulate, multibody, no friction across", "paper network at μ 30, omni rollers (`--mb-lateral-friction off`, the like-for-like check), one core", secs, 60.0)
    secs, _ = timed([cli, "check", paper, "--mu", "all"], repeat=3)
    row("check", "paper network, `check networks/mpc3-paper.json --mu all` (120 rolls, located events and extremes, pass band), both cores, best of 3", secs, 0.2)
    with tempfile.TemporaryDirectory() as tmp:
        line = os.path.join(tmp, "plant-line.json")
        plant_line(line)
        secs, _ = timed([cli, "check", line, "--mu", "all"], repeat=3)
        row("check, plant line", "480 m, 85 fittings (`bench/run_all.py` `plant_line`), `check --mu all`, both cores, best of 3", secs, 3.0)
    with tempfile.TemporaryDirectory() as tmp:
        line = os.path.join(tmp, "plant-line.pcf")
        subprocess.run([sys.executable, str(ROOT / "tests/pcf/make_plants.py"), "--bench-line", line],
                       check=True, stderr=subprocess.DEVNULL)
        secs, mb = timed([cli, "survey", line])
        row("survey, plant line", "277 components, 486 m end to end (498 m with the branches), 6 open "
            "ends (`make_plants.py --bench-line`), `survey` at all 120 rolls there and back, both cores",
            secs, 20.0, ", %.0f MB" % mb)
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="pipeclimb-bench."))
    try:
        secs, _ = timed([cli, "render", paper, "--mu", "30", "--frames", "24", "--size", "1280x720",
                         "--out", tmp / "render", "--what", "frames,video"])
        row("render", "24 frames at 1280×720 + video, paper network (`render --what frames,video`)", secs, 10.0)
        nets = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "networks").glob("*.json"))
        secs, mb = timed([cli, "report", *nets, "--out", tmp / "report"])
        row("report (main job)", "six networks, both cores (`report networks/*.json --out DIR`)", secs, 60.0,
            ", %.0f MB" % mb)
        # A design sweep: 1,000 variants (stroke x module length x spring rate, 10 values each)
        # x the six shipped networks, every 10° (design's default), both cores.
        design = ["design", *nets, "--vary", "stroke_mm=4:22:2", "--vary", "module_length_mm=100:190:10",
                  "--vary", "spring_rate_n_per_mm=10:28:2", "--json"]
        secs, mb = timed([cli, *design])
        per_variant = secs * (os.cpu_count() or 1) / 1000
        row("design sweep", "1,000 variants (stroke × module length × spring rate) × the six networks, 12 "
            "rolls each, both cores (`design networks/*.json --vary ... x3`)", secs, 300.0,
            ", %.2f core-s per variant (%.0f ms per variant and network), %.0f MB"
            % (per_variant, 1e3 * per_variant / len(nets), mb))
        # The paper page's 3-D view in headless chromium (WebGL on SwiftShader): median of 5 loads.
        out = subprocess.run(["node", str(ROOT / "bench/page_interactive.mjs"),
                              str(tmp / "report/mpc3-paper/index.html"), "5"], cwd=ROOT,
                             stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, check=True).stdout
        view = json.loads(out)
        row("3-D view", "paper page to its first drawn, interactive 3-D view in headless chromium "
            "(WebGL on the CPU, SwiftShader), median of 5 loads (`bench/page_interactive.mjs`)",
            view["median_ms"] / 1e3, 2.0, " (best %.2f s)" % (view["best_ms"] / 1e3))
        glb_route = tmp / "meander1000.json"
        meander(1000, glb_route)
        secs, mb = timed([cli, "export", glb_route, "--mesh", tmp / "meander1000.glb"], repeat=3)
        row("GLB export", "1,000-fitting route (`bench/run_all.py` `meander`): route, bore mesh, the "
            "traverse and envelope at μ 30, per-fitting verdicts, GLB written (`export --mesh F.glb`), "
            "best of 3 (the 70 MB file's write varies with the disk's state)",
            secs, 2.0, ", %.0f MB, %.1f MB file" % (mb, (tmp / "meander1000.glb").stat().st_size / 1e6))
        largest = ROOT.parent / "shared/data/pcf/stress-export_opps_teste2.pcf"
        if largest.exists():
            secs, _ = timed([cli, "check", largest], repeat=3)
            row("PCF import + check", "the largest real PCF file as `check F.pcf`, best of 3", secs, 1.0)
        mfile = tmp / "meander.json"
        meander(10000, mfile)
        for what, cmd, target, mem_target in [
                ("info", ["info", mfile], None, None),
                ("paths --mu all (table)", ["paths", mfile, "--mu", "all"], 10.0, 1024),
                ("paths --mu all --json (870 MB)", ["paths", mfile, "--mu", "all", "--json"], 5.0, None),
                ("check --mu 0", ["check", mfile, "--mu", "0"], 60.0, None)]:
            secs, mb = timed([cli, *cmd])
            row("scale: " + what, "10,000-fitting route (`bench/run_all.py`)", secs, target, ", %.0f MB" % mb)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    r = gbench(build / "bench/pipeclimb_bench_rays", "BM_Rays(Analytic|Embree|CgalPerFitting|CgalWholeRoute)$")

    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, stdout=subprocess.PIPE,
                            text=True).stdout.strip() or "unknown"
    lines = ["Measured %s on %s, Release build, commit %s, by `bench/run_all.py` (one run; Google "
             "Benchmark figures are means of 3)." % (datetime.date.today().isoformat(), machine(), commit), "",
             "| capability | what is timed | figure | target | figure / target |", "|---|---|---|---|---|"]
    for cap, what, fig, target, value in rows:
        lines.append("| %s | %s | %s | %s | %s |" % (cap, what, fig, fmt_time(target) if target else "—",
                                                   "%.2f" % (value / target) if target else "—"))
    if r:
        lines += ["", "Wall distances three ways (`bench/bench_rays.cpp`, the same rays, one thread):", "",
                  "| ray casts | time per ray | relative to analytic |", "|---|---|---|"]
        base = None
        for name, label in [("BM_RaysAnalytic", "analytic closed forms (`WallModel`, the default)"),
                            ("BM_RaysEmbree", "Embree 3, one BVH over the route mesh"),
                            ("BM_RaysCgalPerFitting", "CGAL AABB trees, one per fitting (`--wall mesh`)"),
                            ("BM_RaysCgalWholeRoute", "CGAL AABB tree over the whole route")]:
            if name not in r:
                continue
            c = r[name]["counters"]
            per = r[name]["ms"] * 1e6 / c.get("rays", 1) if "rays" in c else None
            ns = 1e9 / c["items_per_second"] if "items_per_second" in c else per
            base = base or ns
            lines.append("| %s | %.1f ns | %.1f× |" % (label, ns, ns / base))
    table = "\n".join(lines)
    if a.dry_run:
        print(table)
        return 0
    text = pathlib.Path(a.readme).read_text()
    begin, end = "<!-- bench:begin -->", "<!-- bench:end -->"
    if begin not in text or end not in text:
        raise SystemExit("the README has no %s ... %s markers" % (begin, end))
    new = re.sub(re.escape(begin) + ".*?" + re.escape(end), begin + "\n" + table + "\n" + end, text, flags=re.S)
    pathlib.Path(a.readme).write_text(new)
    print(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
