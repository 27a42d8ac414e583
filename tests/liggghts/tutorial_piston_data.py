#!/usr/bin/env python3
"""The initial state of tutorial_piston.in, in two stages (it stands in for LIGGGHTS'
`fix insert/pack`, which mcdem does not have):

1. `lattice`: a loose lattice of spheres of two sizes (radius 4 and 5 mm, 30/70 by number as in
   LIGGGHTS' packing tutorial, density 2500 kg/m^3) at rest in the 0.1 x 0.1 x 0.15 m box, with
   small deterministic offsets so that the pile settles irregularly;
2. `from-vtk FILE`: the data file of a dumped state (mcdem's `dump custom/vtk` with the columns
   id radius), positions at full precision, velocities dropped.

tutorial_piston.data is the lattice after 40000 steps of settling in mcdem, so that both engines
start the pressing from the same pile (the settling itself is chaotic: rounding differences
between the engines grow into a different pile):

    cd tests/liggghts
    python3 tutorial_piston_data.py lattice > /tmp/lattice.data
    mcdem run tutorial_piston.in -var data /tmp/lattice.data -var settle 40000 -var save 1 \
        -var npress 0 -var nhold 0 -var nlift 0
    python3 tutorial_piston_data.py from-vtk settled_40000.vtk > tutorial_piston.data
"""
import random
import sys

BOX = ("-0.05 0.05 xlo xhi", "-0.05 0.05 ylo yhi", "0 0.15 zlo zhi")


def write(title, atoms):
    """atoms: (id, diameter, x, y, z) with the numbers already formatted."""
    print(f"LIGGGHTS data file: {title}")
    print()
    print(f"{len(atoms)} atoms")
    print("1 atom types")
    print()
    print("\n".join(BOX))
    print()
    print("Atoms")
    print()
    for a in atoms:
        print(f"{a[0]} 1 {a[1]} 2500 {a[2]} {a[3]} {a[4]}")


def lattice():
    rng = random.Random(20240521)
    spacing = 0.0115  # m, lattice spacing (> the largest diameter: nothing overlaps)
    atoms = []
    for k in range(9):
        for j in range(8):
            for i in range(8):
                radius = 0.004 if rng.random() < 0.3 else 0.005
                x = -0.04025 + i * spacing + rng.uniform(-7e-4, 7e-4)
                y = -0.04025 + j * spacing + rng.uniform(-7e-4, 7e-4)
                z = 0.006 + k * spacing + rng.uniform(-7e-4, 7e-4)
                atoms.append((len(atoms) + 1, f"{2 * radius:.4g}", f"{x:.6f}", f"{y:.6f}", f"{z:.6f}"))
    write("tutorial_piston.in loose lattice (tutorial_piston_data.py lattice)", atoms)


def from_vtk(path):
    lines = open(path).read().split("\n")
    start = next(k for k, l in enumerate(lines) if l.startswith("POINTS"))
    n = int(lines[start].split()[1])
    points = [lines[start + 1 + k].split() for k in range(n)]

    def array(name):
        k = next(k for k, l in enumerate(lines) if l.startswith(name + " "))
        return lines[k + 1 : k + 1 + n]

    ids, radii = array("id"), array("radius")
    atoms = [(ids[k], repr(2 * float(radii[k])), *points[k]) for k in range(n)]
    atoms.sort(key=lambda a: int(a[0]))
    write(f"tutorial_piston.in settled pile ({path.split('/')[-1]})", atoms)


if __name__ == "__main__":
    if sys.argv[1:2] == ["lattice"]:
        lattice()
    elif sys.argv[1:2] == ["from-vtk"] and len(sys.argv) == 3:
        from_vtk(sys.argv[2])
    else:
        sys.exit(__doc__)
