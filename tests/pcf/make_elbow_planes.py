#!/usr/bin/env python3
"""Writes elbow-planes.pcf (MM, LF) and elbow-planes-inch-crlf.pcf (INCH, CRLF): the same NPS 10
route with elbows turning in the XY, YZ and XZ planes, a rolling (skew-plane) elbow, a 45-degree
elbow and a 30-degree 5D bend. Corners are exact; co-ordinates are printed to 4 (mm) or 6 (inch)
decimals. Run from this folder; the files are checked in."""
import math


def norm(v):
    n = math.sqrt(sum(x * x for x in v))
    return [x / n for x in v]


def add(a, b, k=1.0):
    return [a[i] + k * b[i] for i in range(3)]


def dot(a, b):
    return sum(a[i] * b[i] for i in range(3))


def rot(d, theta, toward):
    t = norm(toward)
    n = norm(add(t, d, -dot(t, d)))
    return [math.cos(theta) * d[i] + math.sin(theta) * n[i] for i in range(3)]


MOVES = [('pipe', 1000), ('elbow', 90, 381, [0, 1, 0], 'ELBOW'), ('pipe', 1000),
         ('elbow', 90, 381, [0, 0, 1], 'ELBOW'), ('pipe', 1000),
         ('elbow', 90, 381, [-1, 0, 0], 'ELBOW'), ('pipe', 1000),
         ('elbow', 90, 381, [0, -0.6, -0.8], 'ELBOW'), ('pipe', 1000),
         ('elbow', 45, 381, [1, 0, 0], 'ELBOW'), ('pipe', 1000),
         ('elbow', 30, 1270, [0, 0, -1], 'BEND'), ('pipe', 800),
         ('elbow', 90, 381, [0, 0, 1], 'ELBOW'), ('pipe', 1200)]


def build():
    p, d, comps = [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], []
    for m in MOVES:
        if m[0] == 'pipe':
            q = add(p, d, m[1])
            comps.append(('PIPE', [p, q], None, None, None))
        else:
            _, deg, r, toward, kw = m
            th = math.radians(deg)
            t = r * math.tan(th / 2)
            cp = add(p, d, t)
            d = rot(d, th, toward)
            q = add(cp, d, t)
            comps.append((kw, [p, q], cp, deg, r))
        p = q
    return comps


def write(name, scale, bore, units, eol, decimals):
    f = '%.' + str(decimals) + 'f'
    xyz = lambda v: ' '.join(f % (x / scale) for x in v)
    out = ['ISOGEN-FILES ISOGEN.FLS', 'UNITS-BORE ' + units, 'UNITS-CO-ORDS ' + units,
           'UNITS-WEIGHT KGS', 'PIPELINE-REFERENCE PLANES-1', '    PIPING-SPEC CS150']
    for kw, pts, cp, deg, r in build():
        out.append(kw)
        out += ['    END-POINT %s %s BW' % (xyz(q), bore) for q in pts]
        if cp is None:
            out.append('    SKEY PIPE')
            continue
        out += ['    CENTRE-POINT ' + xyz(cp), '    SKEY ' + ('ELBW' if kw == 'ELBOW' else 'BEBW'),
                '    ANGLE %d' % round(deg * 100)]
        if kw == 'BEND':
            out.append('    BEND-RADIUS ' + f % (r / scale))
    out += ['SUPPORT', '    CO-ORDS ' + xyz([500, 0, 0]), '    SKEY ANCH', 'MATERIALS',
            'ITEM-CODE P1', '    DESCRIPTION PIPE SMLS A106-B']
    with open(name, 'w', newline='') as fh:
        fh.write(eol.join(out) + eol)


write('elbow-planes.pcf', 1.0, '250', 'MM', '\n', 4)
write('elbow-planes-inch-crlf.pcf', 25.4, '10', 'INCH', '\r\n', 6)
