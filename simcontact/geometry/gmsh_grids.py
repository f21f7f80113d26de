"""A mapped body's nodes read from a gmsh mesh (``.msh``): a structured (transfinite,
recombined) quadrilateral mesh of one logically rectangular surface, through the gmsh Python
package (``pip install simcontact[mesh]``).

gmsh stores the quadrilaterals as a list, each with its four nodes counter-clockwise; the logical
(i, j) grid is found again from how they share edges: starting at a corner cell, the next cell in
i shares the cell's right edge and the next in j its top edge. The corner is the corner node with
the smallest x + y (then the smallest x): there i = 0 and j = 0, so a mesh of a rectangle has its
``left``, ``right``, ``bottom`` and ``top`` where a block has them; i runs from that corner along
the boundary so that the cells turn counter-clockwise. Whether the cells are folded or inverted
is not judged here: :func:`.mapped_grids.grid_problems` judges the node array as for a ``.npy``
file.
"""

from __future__ import annotations

import numpy as np

# gmsh's element type of the 4-node quadrilateral, and the other 2D types it may hold
QUAD4 = 3
OTHER_2D = {2: "3-node triangles", 9: "6-node triangles", 10: "9-node quadrilaterals",
            16: "8-node quadrilaterals"}


def load_gmsh_grid(path: str) -> np.ndarray:
    """The node array (2, ny + 1, nx + 1) float64, m, of the structured quadrilateral mesh in
    the gmsh file ``path``; ValueError naming what is wrong."""
    try:
        import gmsh
    except ImportError:
        raise ValueError(f"reading {path!r} needs the gmsh Python package; allowed: install it "
                         "(pip install 'simcontact[mesh]'), or a .npy node file") from None
    from pathlib import Path

    if not Path(path).is_file():
        raise ValueError(f"cannot read {path!r}: no such file")
    # no option files, no signal handler of gmsh's own (the runner keeps SIGINT), nothing printed
    gmsh.initialize(readConfigFiles=False, interruptible=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        try:
            gmsh.open(path)
        except Exception as e:  # gmsh raises a bare Exception with its parser's message
            raise ValueError(f"cannot read {path!r} as a gmsh mesh ({e})") from None
        types = gmsh.model.mesh.getElementTypes(2)
        others = [OTHER_2D.get(int(t), f"element type {int(t)}") for t in types if int(t) != QUAD4]
        if others:
            raise ValueError(f"{path!r} holds {', '.join(others)}; allowed: 4-node quadrilaterals only (a "
                             "transfinite surface with Recombine, first order)")
        if QUAD4 not in [int(t) for t in types]:
            raise ValueError(f"{path!r} holds no quadrilaterals; allowed: a structured quadrilateral mesh "
                             "(a transfinite surface with Recombine)")
        _, quad_nodes = gmsh.model.mesh.getElementsByType(QUAD4)
        tags, xyz, _ = gmsh.model.mesh.getNodes()
    finally:
        gmsh.finalize()
    quads = np.asarray(quad_nodes, dtype=np.int64).reshape(-1, 4)
    where = {int(t): k for k, t in enumerate(tags)}
    coords = np.asarray(xyz, dtype=np.float64).reshape(-1, 3)
    index = np.vectorize(where.__getitem__, otypes=[np.int64])(quads)
    xy = coords[:, :2]
    # a surface meshed with its normal along -z lists its cells clockwise: turn all of them
    p = xy[index]
    signed = 0.5 * np.sum(p[:, :, 0] * np.roll(p[:, :, 1], -1, axis=1) - np.roll(p[:, :, 0], -1, axis=1) * p[:, :, 1])
    if signed.sum() < 0.0:
        index = index[:, ::-1]
    return _structured(index, xy, path)


def _structured(quads: np.ndarray, xy: np.ndarray, path: str) -> np.ndarray:
    """The (2, ny + 1, nx + 1) node array of the quadrilaterals ``quads`` (n_cells, 4) (node
    indices into ``xy``, counter-clockwise); ValueError where they do not form one logically
    rectangular grid."""
    not_structured = (f"{path!r}: the quadrilaterals do not form one logically rectangular grid "
                      "({}); allowed: a structured mesh of one four-sided surface (transfinite, recombined)")
    edges: dict[tuple[int, int], list[int]] = {}
    for c, q in enumerate(quads):
        for k in range(4):
            a, b = int(q[k]), int(q[(k + 1) % 4])
            edges.setdefault((min(a, b), max(a, b)), []).append(c)
    if any(len(cs) > 2 for cs in edges.values()):
        raise ValueError(not_structured.format("an edge shared by more than two cells"))
    count = np.bincount(quads.ravel(), minlength=xy.shape[0])
    corners = [n for n in np.unique(quads) if count[n] == 1]
    if len(corners) != 4:
        raise ValueError(not_structured.format(f"{len(corners)} corner nodes (in one cell only), not 4"))
    start = min(corners, key=lambda n: (xy[n, 0] + xy[n, 1], xy[n, 0]))
    cell = int(np.nonzero((quads == start).any(axis=1))[0][0])

    def turned(c: int, first: int) -> list[int]:
        """Cell ``c``'s nodes counter-clockwise from node ``first``: (i, j), (i+1, j), (i+1, j+1), (i, j+1)."""
        q = [int(n) for n in quads[c]]
        k = q.index(first)
        return q[k:] + q[:k]

    def across(c: int, a: int, b: int) -> int | None:
        """The cell on the other side of cell ``c``'s edge (a, b), or None at the boundary."""
        others = [o for o in edges[(min(a, b), max(a, b))] if o != c]
        return others[0] if others else None

    rows = []
    first, first_cell = turned(cell, start), cell
    while True:
        row, c, cur = [first], first_cell, first
        while (nxt := across(c, cur[1], cur[2])) is not None:  # the right edge
            cur, c = turned(nxt, cur[1]), nxt
            if cur[3] != row[-1][2]:
                raise ValueError(not_structured.format("a cell turned against its neighbour"))
            row.append(cur)
        rows.append(row)
        up = across(first_cell, first[3], first[2])  # the top edge of the row's first cell
        if up is None:
            break
        first, first_cell = turned(up, first[3]), up
        if len(rows) > quads.shape[0]:
            raise ValueError(not_structured.format("the rows do not end"))
    nx, ny = len(rows[0]), len(rows)
    if any(len(r) != nx for r in rows) or nx * ny != quads.shape[0]:
        raise ValueError(not_structured.format(f"rows of {sorted({len(r) for r in rows})} cells, {ny} rows, "
                                               f"{quads.shape[0]} cells"))
    for j in range(ny - 1):  # each row's top nodes are the next row's bottom ones
        if [q[3] for q in rows[j]] != [q[0] for q in rows[j + 1]]:
            raise ValueError(not_structured.format(f"rows {j} and {j + 1} do not share their nodes"))
    nodes = np.empty((ny + 1, nx + 1), dtype=np.int64)
    for j, row in enumerate(rows):
        for i, q in enumerate(row):
            nodes[j, i], nodes[j, i + 1], nodes[j + 1, i + 1], nodes[j + 1, i] = q
    return np.ascontiguousarray(np.stack([xy[nodes, 0], xy[nodes, 1]]))
