#!/usr/bin/env python3
"""Compare one LIGGGHTS example deck's outputs from mcdem and LIGGGHTS (tests/examples-compare.sh).

    examples_compare.py MCDEM_DIR LIGGGHTS_DIR DECK_FILE

MCDEM_DIR and LIGGGHTS_DIR are the copies tests/examples.sh --out made for the deck's folder
(DIR/mcdem/NAME, DIR/liggghts/NAME); DECK_FILE is the deck's file name (in.packing).
Prints one line per quantity: name, LIGGGHTS value, mcdem value, relative difference.
    examples_compare.py --r2 LIGGGHTS_FILE MCDEM_FILE COLUMN

compares one column (1-based after TimeStep) of two `fix ave/time` files at their common steps:
R² = 1 − Σ(m − l)²/Σ(l − l̄)², LIGGGHTS the reference, and the peak values.
    examples_compare.py --stl LIGGGHTS_STL MCDEM_STL

the largest node distance between two mesh dumps (`dump mesh/stl`, ASCII or binary).
    examples_compare.py --released VTK...

per custom/vtk snapshot: the particle count and how many have vy < -0.25 (insert_stream's
released particles: LIGGGHTS dumps waiting ones too, at vy = 0).

Quantities: the last thermo row (each column by position), the particles and mass inserted so
far (the last "a total of" line), and from the last custom/vtk snapshot of each engine with the
same step: the particle count, mean height, total particle volume, and the mean `f_Temp[0]` of
the particles with x < 0 and x >= 0 when the dump has it.
"""
import glob
import math
import os
import re
import sys


def thermo_rows(path):
    rows, width = [], None
    try:
        lines = open(path, errors="replace").read().splitlines()
    except OSError:
        return rows
    for line in lines:
        w = line.split()
        if w[:1] == ["Step"]:
            width = len(w)
            continue
        if width and len(w) == width:
            try:
                rows.append([float(x) for x in w])
            except ValueError:
                width = None
        elif width and w and not re.match(r"^-?[0-9]", w[0]):
            width = None
    return rows


def inserted(path):
    n = m = None
    try:
        for line in open(path, errors="replace"):
            g = re.search(r"a total of (\d+) particle templates \(mass ([0-9.eE+-]+)\)", line)
            if g:
                n, m = int(g.group(1)), float(g.group(2))
    except OSError:
        pass
    return n, m


def vtk(path):
    tok = open(path, errors="replace").read().split()
    out, i = {}, 0
    while i < len(tok):
        t = tok[i]
        if t == "POINTS":
            n = int(tok[i + 1])
            out["x"] = [float(v) for v in tok[i + 3:i + 3 + 3 * n]]
            out["n"] = n
            i += 3 + 3 * n
            continue
        if (t in ("radius", "f_Temp[0]") and i + 3 < len(tok) and tok[i + 1] == "1"
                and tok[i + 2].isdigit()):
            n = int(tok[i + 2])
            out[t] = [float(v) for v in tok[i + 4:i + 4 + n]]
            i += 4 + n
            continue
        i += 1
    return out


def snapshots(d):
    found = {}
    for f in glob.glob(os.path.join(d, "post", "*.vtk")):
        b = os.path.basename(f)
        if "boundingBox" in b or "mesh" in b:
            continue
        g = re.search(r"(\d+)\.vtk$", b)
        if g:
            found[int(g.group(1))] = f
    return found


def ave_time(path):
    rows = {}
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        w = line.split()
        rows[int(float(w[0]))] = [float(x) for x in w[1:]]
    return rows


def r2(lfile, mfile, column):
    a, b = ave_time(lfile), ave_time(mfile)
    steps = sorted(set(a) & set(b))
    l = [a[s][column - 1] for s in steps]
    m = [b[s][column - 1] for s in steps]
    mean = sum(l) / len(l)
    ss_res = sum((x - y) ** 2 for x, y in zip(m, l))
    ss_tot = sum((y - mean) ** 2 for y in l)
    print(f"{len(steps)} common steps {steps[0]}..{steps[-1]}: R2 = {1 - ss_res / ss_tot:.6f}; "
          f"peak |value| liggghts {max(map(abs, l)):.6g} mcdem {max(map(abs, m)):.6g}")


def stl_vertices(path):
    data = open(path, "rb").read()
    if data[:5] == b"solid" and b"vertex" in data[:2000]:
        return [tuple(map(float, l.split()[1:4])) for l in data.decode().splitlines()
                if l.strip().startswith("vertex")]
    import struct
    n = struct.unpack("<I", data[80:84])[0]
    out = []
    for k in range(n):
        v = struct.unpack("<12f", data[84 + 50 * k:84 + 50 * k + 48])
        out += [tuple(v[3 + 3 * j:6 + 3 * j]) for j in range(3)]
    return out


def vtk_vectors(path, name):
    tok = open(path, errors="replace").read().split()
    for k in range(len(tok) - 3):
        if tok[k] == name and tok[k + 1] == "3" and tok[k + 3] == "double":
            n = int(tok[k + 2])
            return [float(x) for x in tok[k + 4:k + 4 + 3 * n]]
    return []


def main():
    if sys.argv[1] == "--r2":
        r2(sys.argv[2], sys.argv[3], int(sys.argv[4]))
        return
    if sys.argv[1] == "--stl":
        a, b = stl_vertices(sys.argv[2]), stl_vertices(sys.argv[3])
        d = max(max(abs(x - y) for x, y in zip(p, q)) for p, q in zip(a, b))
        print(f"{len(a)} and {len(b)} vertices: largest node distance {d:.3g} m")
        return
    if sys.argv[1] == "--released":
        for f in sys.argv[2:]:
            v = vtk_vectors(f, "v")
            vy = v[1::3]
            print(f"{f}: {len(vy)} particles, {sum(1 for x in vy if x < -0.25)} with vy < -0.25")
        return
    mdir, ldir, deck = sys.argv[1:4]
    values = []
    mlog = os.path.join(mdir, f"log.{deck}.cut.mcdem")
    if not os.path.exists(mlog):
        mlog = os.path.join(mdir, f"log.{deck}.mcdem")
    mrows, lrows = thermo_rows(mlog), thermo_rows(os.path.join(ldir, "log.liggghts"))
    if mrows and lrows:
        for k, (lv, mv) in enumerate(zip(lrows[-1], mrows[-1])):
            values.append((f"thermo[{k}] at step {int(lrows[-1][0])}", lv, mv))
    (ln, lm), (mn, mm) = inserted(os.path.join(ldir, "log.liggghts")), inserted(mlog)
    if ln is not None and mn is not None:
        values.append(("inserted particles", ln, mn))
        values.append(("inserted mass (kg)", lm, mm))
    ms, ls = snapshots(mdir), snapshots(ldir)
    common = sorted(set(ms) & set(ls))
    if common:
        s = common[-1]
        a, b = vtk(ls[s]), vtk(ms[s])
        values.append((f"vtk step {s}: particles", a.get("n", 0), b.get("n", 0)))
        for name, v in (("liggghts", a), ("mcdem", b)):
            x = v.get("x", [])
            v["zmean"] = sum(x[2::3]) / max(1, len(x) // 3)
            r = v.get("radius")
            v["volume"] = sum(4.0 / 3.0 * math.pi * q ** 3 for q in r) if r else None
            t = v.get("f_Temp[0]")
            if t:
                lo = [t[k] for k in range(len(t)) if x[3 * k] < 0]
                hi = [t[k] for k in range(len(t)) if x[3 * k] >= 0]
                v["tlo"] = sum(lo) / max(1, len(lo))
                v["thi"] = sum(hi) / max(1, len(hi))
        values.append((f"vtk step {s}: mean z (m)", a["zmean"], b["zmean"]))
        if a["volume"] is not None and b["volume"] is not None:
            values.append((f"vtk step {s}: particle volume (m^3)", a["volume"], b["volume"]))
        if "tlo" in a and "tlo" in b:
            values.append((f"vtk step {s}: mean T, x < 0 (K)", a["tlo"], b["tlo"]))
            values.append((f"vtk step {s}: mean T, x >= 0 (K)", a["thi"], b["thi"]))
    for name, lv, mv in values:
        rel = abs(mv - lv) / abs(lv) if lv else abs(mv - lv)
        print(f"{deck}\t{name}\tliggghts {lv:.6g}\tmcdem {mv:.6g}\trel {rel:.3g}")


if __name__ == "__main__":
    main()
