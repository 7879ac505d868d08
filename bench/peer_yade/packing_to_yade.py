#!/usr/bin/env python3
"""Read a LIGGGHTS `write_data` packing (atom_style granular) as written by inputs/in.triaxial.

The file has a header with the counts and the box bounds (`xlo xhi`, `ylo yhi`, `zlo zhi`, an orthogonal
box), then an `Atoms` section with one line per particle:

    id type diameter density x y z [ix iy iz]

(LAMMPS' atom_style sphere layout, which LIGGGHTS' granular style uses; the image flags are optional), and
usually a `Velocities` section (id vx vy vz wx wy wz), which the peer run does not use: the specimen is at
rest after the confinement (kinetic energy below 1e-9 J per particle).

Plain python3 (no YADE, no numpy), so it is imported by triaxial_yade.py inside YADE and can be run alone:

    python3 packing_to_yade.py PACKING.data            # summary: N, box, radius classes, porosity
    python3 packing_to_yade.py PACKING.data OUT.txt    # also: "x y z r rho" per line, box origin moved to 0
"""
import argparse
import math
import sys


class Packing:
    """box lengths L (3), box origin lo (3), particles as lists id, r, rho, pos (positions relative to lo,
    wrapped into [0, L))."""

    def __init__(self):
        self.lo = [0.0, 0.0, 0.0]
        self.L = [0.0, 0.0, 0.0]
        self.ids, self.r, self.rho, self.pos = [], [], [], []

    @property
    def n(self):
        return len(self.r)

    def volume(self):
        return self.L[0] * self.L[1] * self.L[2]

    def solid_volume(self):
        return sum(4.0 / 3.0 * math.pi * r ** 3 for r in self.r)

    def porosity(self):
        return 1.0 - self.solid_volume() / self.volume()

    def radius_classes(self, rel_tol=1e-6):
        """distinct radii (the Toyoura x12 distribution has 17) -> count"""
        classes = {}
        for r in self.r:
            for c in classes:
                if abs(r - c) <= rel_tol * c:
                    classes[c] += 1
                    break
            else:
                classes[r] = 1
        return dict(sorted(classes.items()))


def _section_name(line):
    """'Atoms # granular' -> 'Atoms'; None for a data or header line"""
    word = line.split('#')[0].strip()
    if word in ('Atoms', 'Velocities', 'Masses', 'Bonds', 'Angles', 'Dihedrals', 'Impropers', 'Ellipsoids',
                'Lines', 'Triangles', 'Bodies', 'Pair Coeffs', 'PairIJ Coeffs'):
        return word
    return None


def read_packing(path):
    """Parse the write_data file; raise ValueError with the reason for anything unexpected."""
    with open(path) as f:
        lines = f.read().splitlines()
    p = Packing()
    natoms = None
    bounds = {}
    i = 1  # the first line is a free-form title
    # header: until the first section name
    while i < len(lines):
        line = lines[i].split('#')[0].strip()
        if _section_name(lines[i]):
            break
        w = line.split()
        if len(w) == 2 and w[1] == 'atoms':
            natoms = int(w[0])
        elif len(w) == 4 and w[2:] in (['xlo', 'xhi'], ['ylo', 'yhi'], ['zlo', 'zhi']):
            bounds[w[2][0]] = (float(w[0]), float(w[1]))
        elif len(w) == 6 and w[3:] == ['xy', 'xz', 'yz']:
            if any(float(v) != 0.0 for v in w[:3]):
                raise ValueError('%s: a triclinic box (tilt %s) is not supported' % (path, ' '.join(w[:3])))
        i += 1
    if natoms is None or set(bounds) != {'x', 'y', 'z'}:
        raise ValueError('%s: header without "N atoms" or without the three box bounds' % path)
    for k, a in enumerate('xyz'):
        p.lo[k] = bounds[a][0]
        p.L[k] = bounds[a][1] - bounds[a][0]
        if p.L[k] <= 0:
            raise ValueError('%s: box length %s <= 0' % (path, a))
    # the Atoms section
    while i < len(lines) and _section_name(lines[i]) != 'Atoms':
        i += 1
    if i == len(lines):
        raise ValueError('%s: no Atoms section' % path)
    style = lines[i].split('#')[1].strip() if '#' in lines[i] else ''
    if style and style not in ('granular', 'sphere'):
        raise ValueError('%s: Atoms section of style "%s", expected granular' % (path, style))
    i += 1
    while i < len(lines) and not lines[i].strip():
        i += 1
    for k in range(natoms):
        if i + k >= len(lines):
            raise ValueError('%s: Atoms section has %d lines, header says %d atoms' % (path, k, natoms))
        w = lines[i + k].split()
        if len(w) not in (7, 10):
            raise ValueError('%s: Atoms line %d has %d columns, expected id type diameter density x y z '
                             '[ix iy iz]: %r' % (path, k + 1, len(w), lines[i + k]))
        d, rho = float(w[2]), float(w[3])
        if d <= 0 or rho <= 0:
            raise ValueError('%s: atom %s with diameter %g, density %g' % (path, w[0], d, rho))
        x = [float(w[4 + a]) - p.lo[a] for a in range(3)]
        x = [xa - math.floor(xa / p.L[a]) * p.L[a] for a, xa in enumerate(x)]   # wrap into [0, L)
        p.ids.append(int(w[0]))
        p.r.append(0.5 * d)
        p.rho.append(rho)
        p.pos.append(x)
    return p


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('packing', help='a LIGGGHTS write_data file')
    ap.add_argument('out', nargs='?', help='also write "x y z r rho" per line here')
    a = ap.parse_args(argv[1:])
    p = read_packing(a.packing)
    cls = p.radius_classes()
    print('%s: %d particles, box %.6e x %.6e x %.6e m (origin %s), porosity %.4f' %
          (a.packing, p.n, p.L[0], p.L[1], p.L[2], ' '.join('%.3e' % v for v in p.lo), p.porosity()))
    print('radius classes: %d, %.4e .. %.4e m; densities %s kg/m3' %
          (len(cls), min(p.r), max(p.r), ' '.join('%g' % v for v in sorted(set(p.rho)))))
    if a.out:
        with open(a.out, 'w') as f:
            f.write('# box %.16e %.16e %.16e\n# x y z r rho (m, kg/m3)\n' % tuple(p.L))
            for x, r, rho in zip(p.pos, p.r, p.rho):
                f.write('%.16e %.16e %.16e %.16e %g\n' % (x[0], x[1], x[2], r, rho))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
