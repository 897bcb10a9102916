#!/usr/bin/env python3
"""Writes the plant PCFs of the survey tests (NPS 10, DN 250, LR elbows R = 381 mm) and, with
--bench-line OUT, the benchmark's plant line (277 components, ~486 m, 6 open ends, 4 tees).

  plant-riser-cap.pcf       flange, run, elbow down, 6 m riser down, elbow, run, CAP: one open end
  plant-tee-branch-cap.pcf  flange, run, tee, run, flange; the tee's branch: pipe and CAP
  plant-two-a.pcf, plant-two-b.pcf
                            one line in two files (pipelines LINE-A and LINE-B) that meet at the
                            continuation point (6381, 2381, 0)

Usage: make_plants.py [DIR]  |  make_plants.py --bench-line OUT.pcf
"""
import pathlib
import sys

R = 381.0  # LR elbow, NPS 10: centre to end = 1.5 x 254 mm
FLANGE = 100.0
CAP = 152.0
BORE = 250


def fmt(p):
    return " ".join(f"{v:.4f}" for v in p)


def add(a, b, k=1.0):
    return tuple(x + k * y for x, y in zip(a, b))


class Pcf:
    def __init__(self, pipeline):
        self.lines = ["ISOGEN-FILES ISOGEN.FLS", "UNITS-BORE MM", "UNITS-CO-ORDS MM",
                      "UNITS-WEIGHT KGS", f"PIPELINE-REFERENCE {pipeline}"]
        self.count = 0

    def comp(self, kw, a, b, centre=None, branch=None, skey=None, angle=None):
        self.count += 1
        self.lines.append(kw)
        self.lines.append(f"    END-POINT {fmt(a)} {BORE}")
        self.lines.append(f"    END-POINT {fmt(b)} {BORE}")
        if centre is not None:
            self.lines.append(f"    CENTRE-POINT {fmt(centre)}")
        if branch is not None:
            self.lines.append(f"    BRANCH1-POINT {fmt(branch)} {BORE}")
        if skey:
            self.lines.append(f"    SKEY {skey}")
        if angle is not None:
            self.lines.append(f"    ANGLE {angle}")

    def text(self):
        return "\n".join(self.lines) + "\n"


def line_through(pcf, corners, first_open="FLANGE", last="FLANGE", valves=None,
                 tees=(), branch_len=3000.0, branch_dir=(0, 0, 1), branch_end="FLANGE"):
    """A line through `corners` (its straight legs joined by 90° elbows at the inner corners),
    starting with `first_open` at corners[0] and ending with `last` at corners[-1]. `tees`: legs
    (index) that get a tee in their middle with a branch of branch_len along branch_dir ending in
    a flange; `valves`: leg -> how many valves along it."""
    pos = corners[0]
    legs = list(zip(corners[:-1], corners[1:]))
    for k, (a, b) in enumerate(legs):
        d = tuple(y - x for x, y in zip(a, b))
        n = sum(v * v for v in d) ** 0.5
        u = tuple(v / n for v in d)
        start = a if k == 0 else add(a, u, R)
        end = b if k == len(legs) - 1 else add(b, u, -R)
        if k == 0 and first_open:
            nxt = add(start, u, FLANGE)
            pcf.comp(first_open, start, nxt, skey="FLWN")
            start = nxt
        stop = end
        if k == len(legs) - 1 and last:
            stop = add(end, u, -(CAP if last == "CAP" else FLANGE))
        # The leg's straight: pipes, with valves every valves_every mm, a tee in the middle.
        length = sum((y - x) * uu for x, y, uu in zip(start, stop, u))
        pieces = []
        if k in tees:
            half = 0.5 * length - R
            pieces = [("PIPE", half), ("TEE", 2 * R), ("PIPE", half)]
        elif valves and valves.get(k, 0) > 0:
            m = valves[k]
            seg = (length - m * 400.0) / (m + 1)
            for _ in range(m):
                pieces += [("PIPE", seg), ("VALVE", 400.0)]
            pieces.append(("PIPE", seg))
        else:
            pieces = [("PIPE", length)]
        p = start
        for kw, ln in pieces:
            q = add(p, u, ln)
            if kw == "TEE":
                c = add(p, u, R)
                br = add(c, branch_dir, R)
                pcf.comp("TEE", p, q, centre=c, branch=br, skey="TEBW")
                e = CAP if branch_end == "CAP" else FLANGE
                bq = add(br, branch_dir, branch_len - e)
                pcf.comp("PIPE", br, bq)
                pcf.comp(branch_end, bq, add(bq, branch_dir, e),
                         skey="KABW" if branch_end == "CAP" else "FLWN")
            elif kw == "VALVE":
                pcf.comp("VALVE", p, q, skey="VVFL")
            else:
                pcf.comp("PIPE", p, q)
            p = q
        if k == len(legs) - 1:
            if last:
                pcf.comp(last, p, end, skey="KABW" if last == "CAP" else "FLWN")
        else:
            # The elbow at corner b into the next leg.
            nb = corners[k + 2]
            d2 = tuple(y - x for x, y in zip(b, nb))
            n2 = sum(v * v for v in d2) ** 0.5
            u2 = tuple(v / n2 for v in d2)
            pcf.comp("ELBOW", end, add(b, u2, R), centre=b, skey="ELBW", angle=9000)


def write_tests(out):
    out.mkdir(parents=True, exist_ok=True)
    # The riser: 2 m run at z = 7000, down 7 m, a 2 m run at z = 0 to a cap.
    p = Pcf("RISER-CAP")
    line_through(p, [(0, 0, 7000), (2381, 0, 7000), (2381, 0, 0), (4762, 0, 0)], last="CAP")
    (out / "plant-riser-cap.pcf").write_text(p.text())
    # A run of 8 m with a tee in its middle; the branch (up) 3 m and capped.
    p = Pcf("TEE-BRANCH-CAP")
    line_through(p, [(0, 0, 0), (4000, 0, 0), (4000, 4000, 0)], tees=(0,), last="FLANGE",
                 branch_end="CAP")
    (out / "plant-tee-branch-cap.pcf").write_text(p.text())
    # One line in two files meeting at (6381, 2381, 0).
    a = Pcf("LINE-A")
    line_through(a, [(0, 0, 0), (6381, 0, 0), (6381, 2381, 0)], last=None)
    (out / "plant-two-a.pcf").write_text(a.text())
    b = Pcf("LINE-B")
    line_through(b, [(6381, 2381, 0), (6381, 6000, 0), (9000, 6000, 0)], first_open=None,
                 last="FLANGE")
    (out / "plant-two-b.pcf").write_text(b.text())


def write_bench_line(path):
    # 486 m along +x (18 legs of 22 m) with jogs of 4 m in y and 6 m in z between them (risers up
    # and down), 4 tees with 3 m branches down ending in flanges: 6 open ends. Valves along the
    # x legs make the count 277: 36 legs give 36 pipes, 35 elbows and 2 flanges, each tee 4 more
    # (tee, a second pipe, the branch's pipe and flange), each valve 2 (itself and a pipe).
    corners = [(0.0, 0.0, 0.0)]
    jogs = [(0, 4000, 0), (0, 0, 6000), (0, -4000, 0), (0, 0, -6000)]
    for k in range(18):
        c = corners[-1]
        corners.append((c[0] + 22000, c[1], c[2]))
        corners.append(add(corners[-1], jogs[k % 4]))
    tees = (4, 12, 20, 28)
    x_legs = [k for k in range(0, 36, 2) if k not in tees]
    total = (277 - (36 + 35 + 2 + 4 * len(tees))) // 2
    valves = {k: total // len(x_legs) + (1 if i < total % len(x_legs) else 0)
              for i, k in enumerate(x_legs)}
    p = Pcf("BENCH-LINE")
    line_through(p, corners, valves=valves, tees=tees, branch_len=3000.0, branch_dir=(0, 0, -1))
    pathlib.Path(path).write_text(p.text())
    return p.count


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--bench-line":
        n = write_bench_line(sys.argv[2])
        print(f"{sys.argv[2]}: {n} components", file=sys.stderr)
    elif len(sys.argv) <= 2 and not (len(sys.argv) == 2 and sys.argv[1].startswith("-")):
        write_tests(pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parent))
    else:
        sys.exit(__doc__)
