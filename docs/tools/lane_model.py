"""How much a lane iteration of src/core/lane_rates/ is worth, counted on the starting lattice.

A square (2D) or cubic (3D) lattice of spacing dx, h = 1.3 dx, cells of the support 2h; the fluid
particles of each interior cell taken eight at a time, as src/core/grid/groups.rs groups them:
either within one cell only, or (what the build does) with a group begun in one cell and not
full taking the next cell along x too. Each group's `near` list is the candidates (the 3^D
cells around each of its cells) within 2h of any lane. Prints, per dimension and grouping, the
particles per cell, lanes per group, near entries per group, pairs per particle, lane
iterations per particle and useful lanes per iteration. A model of the grouping, not a run: no
walls, no free surface, no disorder.

    python3 docs/tools/lane_model.py
"""

import itertools


def model(dim, n, two_cells):
    h = 1.3
    support = 2 * h
    points = [tuple(i + 0.5 for i in idx) for idx in itertools.product(range(n), repeat=dim)]
    cells = {}
    for p in points:
        cells.setdefault(tuple(int(x // support) for x in p), []).append(p)
    last = int(n // support) - 3
    inner = [c for c in cells if all(2 <= ci <= last for ci in c)]
    # Rows along x (the build's cell order: x fastest).
    rows = {}
    for c in inner:
        rows.setdefault(c[1:], []).append(c)
    count = {"groups": 0, "near": 0, "hits": 0, "lanes": 0}

    def flush(group):
        own = {tuple(int(x // support) for x in p) for p in group}
        candidates = {
            q
            for c in own
            for off in itertools.product((-1, 0, 1), repeat=dim)
            for q in cells.get(tuple(ci + o for ci, o in zip(c, off)), [])
        }
        for q in candidates:
            k = sum(
                1
                for p in group
                if p != q and sum((a - b) ** 2 for a, b in zip(p, q)) < support**2
            )
            if k:
                count["near"] += 1
                count["hits"] += k
        count["groups"] += 1
        count["lanes"] += len(group)

    for row in rows.values():
        row.sort()
        group, began = [], None
        for c in row:
            for p in cells[c]:
                if not group:
                    began = c
                group.append(p)
                if len(group) == 8:
                    flush(group)
                    group = []
            if group and not (two_cells and began == c):
                flush(group)
                group = []
        if group:
            flush(group)
    g, lanes = count["groups"], count["lanes"]
    print(
        f"{dim}D, groups of {'one or two cells' if two_cells else 'one cell'}: "
        f"{lanes / len(inner):.1f} particles per cell, {lanes / g:.2f} lanes per group, "
        f"{count['near'] / g:.1f} near entries per group, {count['hits'] / lanes:.0f} pairs per "
        f"particle, {count['near'] / lanes:.2f} lane iterations per particle, "
        f"{count['hits'] / count['near']:.2f} useful lanes per iteration"
    )


for two in (False, True):
    model(2, 60, two)
    model(3, 24, two)
