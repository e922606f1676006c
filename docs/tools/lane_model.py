"""How much a lane iteration of src/core/lane_rates/ is worth, counted on the starting lattice.

A square (2D) or cubic (3D) lattice of spacing dx, h = 1.3 dx, cells of the support 2h; the fluid
particles of each interior cell taken eight at a time (as src/core/grid/groups.rs groups them);
each group's `near` list is the candidates (the 3^D cells around) within 2h of any lane. Prints,
per dimension, the particles per cell, lanes per group, near entries per group, pairs per
particle, lane iterations per particle and useful lanes per iteration. A model of the grouping,
not a run: no walls, no free surface, no disorder.

    python3 docs/tools/lane_model.py
"""

import itertools


def model(dim, n):
    h = 1.3
    support = 2 * h
    points = [tuple(i + 0.5 for i in idx) for idx in itertools.product(range(n), repeat=dim)]
    cells = {}
    for p in points:
        cells.setdefault(tuple(int(x // support) for x in p), []).append(p)
    last = int(n // support) - 3
    inner = [c for c in cells if all(2 <= ci <= last for ci in c)]
    groups = near = hits = lanes = 0
    for c in inner:
        members = cells[c]
        candidates = [
            q
            for off in itertools.product((-1, 0, 1), repeat=dim)
            for q in cells.get(tuple(ci + o for ci, o in zip(c, off)), [])
        ]
        for g in range(0, len(members), 8):
            group = members[g : g + 8]
            for q in candidates:
                k = sum(
                    1
                    for p in group
                    if p != q and sum((a - b) ** 2 for a, b in zip(p, q)) < support**2
                )
                if k:
                    near += 1
                    hits += k
            groups += 1
            lanes += len(group)
    print(
        f"{dim}D: {lanes / len(inner):.1f} particles per cell, {lanes / groups:.2f} lanes per group, "
        f"{near / groups:.1f} near entries per group, {hits / lanes:.0f} pairs per particle, "
        f"{near / lanes:.1f} lane iterations per particle, {hits / near:.2f} useful lanes per iteration"
    )


model(2, 60)
model(3, 24)
