#!/usr/bin/env python3
"""init.csv (chuteflow export-state) -> data.deep (LAMMPS atom_style sphere), same numbers."""
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
rho = 6.0 / math.pi
zmax = max(float(r["z"]) for r in rows)
with open(sys.argv[2], "w") as f:
    f.write("LAMMPS data file: chuteflow deep bed, %d grains\n\n%d atoms\n1 atom types\n\n" % (len(rows), len(rows)))
    f.write("0.0 20.0 xlo xhi\n0.0 68.0 ylo yhi\n0.0 %.3f zlo zhi\n\nAtoms # sphere\n\n" % (zmax + 2))
    for i, r in enumerate(rows, 1):
        f.write("%d 1 %s %.15f %s %s %s\n" % (i, r["d"], rho, r["x"], r["y"], r["z"]))
    f.write("\nVelocities\n\n")
    for i, r in enumerate(rows, 1):
        f.write("%d %s %s %s %s %s %s\n" % (i, r["vx"], r["vy"], r["vz"], r["wx"], r["wy"], r["wz"]))
print("wrote", len(rows))
