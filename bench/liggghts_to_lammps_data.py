#!/usr/bin/env python3
"""Converts a LIGGGHTS 3.8 write_data file (atom_style granular) to a LAMMPS data file (atom_style sphere), so
bench/contact_kernel.sh can run the very same packing in LAMMPS' pair_style granular.

Both styles use the same Atoms columns (id type diameter density x y z [ix iy iz]) and the same Velocities columns
(id vx vy vz wx wy wz), so the atoms are copied line by line; only the header is rewritten: LAMMPS reads the box
and the counts but rejects LIGGGHTS' extra sections and keywords (coefficient sections, bond/angle counts of a
granular system), and a fresh header keeps that independent of what write_data happened to emit.
usage: liggghts_to_lammps_data.py IN.data OUT.data
"""
import sys


def sections(lines):
    """Yields (name, body lines) for every section after the header."""
    name, body = None, []
    for line in lines:
        s = line.split("#")[0].strip()
        if s and s[0].isalpha():
            if name is not None:
                yield name, body
            name, body = s, []
        elif name is not None and s:
            body.append(s)
    if name is not None:
        yield name, body


def main(src, dst):
    with open(src) as f:
        lines = f.readlines()
    header = {}
    first_section = len(lines)
    for k, line in enumerate(lines[1:], start=1):
        s = line.split("#")[0].strip()
        if not s:
            continue
        if s[0].isalpha():
            first_section = k
            break
        words = s.split()
        if s.endswith("atoms"):
            header["atoms"] = int(words[0])
        elif s.endswith("atom types"):
            header["types"] = int(words[0])
        elif s.endswith(("xlo xhi", "ylo yhi", "zlo zhi")):
            header[words[2]] = (words[0], words[1])
        elif s.endswith("xy xz yz"):
            header["tilt"] = words[:3]
    body = dict(sections(lines[first_section:]))
    atoms = body["Atoms"]
    if len(atoms) != header["atoms"]:
        sys.exit(f"{src}: header says {header['atoms']} atoms, Atoms section has {len(atoms)}")
    for row in atoms[:1]:
        if len(row.split()) not in (7, 10):
            sys.exit(f"{src}: Atoms rows have {len(row.split())} columns, expected granular's 7 (+3 image flags)")
    with open(dst, "w") as out:
        out.write(f"LAMMPS data file converted from {src} (LIGGGHTS atom_style granular -> sphere)\n\n")
        out.write(f"{header['atoms']} atoms\n{header['types']} atom types\n\n")
        for lo, d in (("xlo", "x"), ("ylo", "y"), ("zlo", "z")):
            a, b = header[lo]
            out.write(f"{a} {b} {d}lo {d}hi\n")
        if "tilt" in header:
            out.write(" ".join(header["tilt"]) + " xy xz yz\n")
        out.write("\nAtoms # sphere\n\n")
        out.write("\n".join(atoms) + "\n")
        if "Velocities" in body:
            out.write("\nVelocities\n\n")
            out.write("\n".join(body["Velocities"]) + "\n")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
