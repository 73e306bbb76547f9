"""A treadmill over a periodic lattice: the crack held near the pre-crack tip.

A lattice strip is periodic along the crack line with its cell width P. When the crack tip
has advanced one period, every field is shifted back by one: the state at X becomes the
state that was at X + P, so the tip is where it was one period earlier and the strip ahead
of it is as long as before. The wake's first period leaves the strip on the left; on the
right, where the image lies past the last full column, the field is extrapolated along x
from X and X - P (2 f(X) - f(X - P), the far field's own state where it is periodic), and
the partial column at the end keeps its own. So a strip a few cells longer than the tip's
zone holds a crack over any path (loading.treadmill_path).

The shift is the P1 interpolation of each field at X + P. On a mesh whose columns are
translates of one another (mesh.periodic, which a treadmill needs) every node of a full
column has a node at X + P, so the state moves exactly, up to the far field's uniform
sideways shrinking (u_x = e_x (x - L) from the right edge's rollers), taken off as a drift;
a node whose image is no node (in the partial columns at the ends, or in the wake where the
band starts) takes its cell's interpolant, or the nearest cell's just outside the walls.
The shifted state, its previous step and the predictor's rate all move; the material's
scatter is the same random field sampled at X + total shift, exactly. The strain and crack
energies jump at a shift (the wake's period leaves, a far-field period enters): the runner
adds each jump back (offsets), so their histories read as those of an infinitely long
strip, and G_released and the band energy are measured as without shifts.

A band that ends ahead of the tip (geometry.resolved_ahead), the continuum beyond it: its
last column's images lie in the continuum, so it takes the lattice's own extrapolation
from the column behind, tied to the continuum at the band's end (tie_band_end), and the
walls so entering the band are relaxed at once, the rest held (Relaxation), so that their
excess energy counts in the shift's jump, not as energy the crack released.
"""

from __future__ import annotations

import basix.ufl
import numpy as np
import scipy.sparse
import scipy.spatial
import ufl
from dolfinx import fem, geometry, mesh
from dolfinx.fem import petsc as fem_petsc
from mpi4py import MPI
from petsc4py import PETSc

from softfoam_app.geometry import lattice_layout
from softfoam_app.models.kernels import JIT_OPTIONS

ENERGIES = ("strain_energy", "crack_energy")


def period(case) -> float:
    """The strip's period along the crack line: one cell width."""
    geo = case.geometry
    return lattice_layout.cell_size(geo.kind, geo.ligament_length)[0]


def _barycentric(mesh, cells: np.ndarray, points: np.ndarray) -> np.ndarray:
    """(n, 3) barycentric coordinates of points in the triangles cells, clipped into them
    (a point outside its cell, the nearest one, takes the cell's closest convex weights)."""
    nodes = mesh.geometry.x[mesh.geometry.dofmaps[0][cells], :2]  # (n, 3, 2)
    v0 = nodes[:, 0]
    T = np.stack([nodes[:, 1] - v0, nodes[:, 2] - v0], axis=2)  # columns: edges
    xi = np.linalg.solve(T, (points[:, :2] - v0)[..., None])[..., 0]
    lam = np.column_stack([1.0 - xi.sum(axis=1), xi])
    lam = np.clip(lam, 0.0, None)
    return lam / lam.sum(axis=1, keepdims=True)


def _cells_of(mesh, points: np.ndarray) -> np.ndarray:
    """The cell each point lies in (the nearest cell where it lies in none)."""
    tdim = mesh.topology.dim
    tree = geometry.bb_tree(mesh, tdim)
    candidates = geometry.compute_collisions_points(tree, points)
    colliding = geometry.compute_colliding_cells(mesh, candidates, points)
    cells = np.full(points.shape[0], -1, dtype=np.int32)
    for i in range(points.shape[0]):
        links = colliding.links(i)
        if links.size:
            cells[i] = links[0]
    outside = np.nonzero(cells < 0)[0]
    if outside.size:
        n_local = mesh.topology.index_map(tdim).size_local
        midpoints = geometry.create_midpoint_tree(mesh, tdim, np.arange(n_local, dtype=np.int32))
        cells[outside] = geometry.compute_closest_entity(tree, midpoints, mesh, points[outside])
    return cells


def _interpolation(V, points: np.ndarray, rows: np.ndarray) -> scipy.sparse.coo_matrix:
    """Rows `rows` of the map of V's dof values onto their P1 interpolant at points."""
    mesh = V.mesh
    cells = _cells_of(mesh, points)
    lam = _barycentric(mesh, cells, points)
    # P1 on triangles: a cell's dofs follow its geometry nodes' (reference vertex) order
    cols = V.dofmap.list[cells]  # (m, 3)
    n = V.dofmap.index_map.size_local * V.dofmap.index_map_bs
    return scipy.sparse.coo_matrix(
        (lam.reshape(-1), (np.repeat(rows, 3), cols.reshape(-1))), shape=(n, n)
    )


def shift_matrix(V, limit: float, shift: float) -> scipy.sparse.csr_matrix:
    """The map of a P1 space V's dof values onto their values at X + shift (along x): row
    i interpolates dof i's image. Where the image lies beyond x = limit (where the last
    full column ends), the field is extrapolated along x from X and X - shift:
    2 f(X) - f(X - shift), exact for a field linear in x, and the far field's own value
    where it is periodic in x up to a drift; dofs beyond the limit themselves (the partial
    column at the end, whose nodes are no translates) keep their values."""
    X = V.tabulate_dof_coordinates()
    n = X.shape[0]
    step = np.array([shift, 0.0, 0.0])
    tol = 1e-9 * shift
    beyond = X[:, 0] + shift > limit + tol
    end = X[:, 0] > limit + tol
    inside = np.nonzero(~beyond)[0]
    outside = np.nonzero(beyond & ~end)[0]
    kept = np.nonzero(end)[0]
    M = _interpolation(V, X[inside] + step, inside)
    back = _interpolation(V, X[outside] - step, outside)
    twice = scipy.sparse.coo_matrix((np.full(outside.size, 2.0), (outside, outside)), (n, n))
    twice += scipy.sparse.coo_matrix((np.ones(kept.size), (kept, kept)), (n, n))
    return (M + twice - back).tocsr()


def tie_band_end(V, S, end: float, edge: float, shift: float) -> scipy.sparse.csr_matrix:
    """S with the rows of a band's last column replaced, for a band that ends at x = end
    ahead of the tip (geometry.resolved_ahead), the continuum beyond it; y <= edge.

    The last column's images lie in the continuum, whose interpolant alone would stretch
    the walls entering the band affinely, far out of balance (the band's end then
    relaxes, viscously, after every shift). Its dofs (those with a node a period behind
    them) take instead the lattice's own extrapolation E = 2 f(X) - f(X - P) from the
    column behind, which keeps the walls' state, plus a smooth tie to the continuum:
    w (I - E)(y) with w rising linearly in x from 0 at the column's left cut (whose nodes
    move exactly) to 1 at the band's end, and (I - E)(y) the difference between the
    continuum's interpolant I = f(X + P) and E at the walls' ends on x = end,
    interpolated linearly in y between them (the nearest one's beyond them). So the walls'
    ends take the continuum's own image, where E alone leaves them P^2 f'' apart from the
    continuum's nodes beside them, enough to fold the thin cells between a wall's end
    and the continuum, and a field linear in x moves exactly."""
    X = V.tabulate_dof_coordinates()
    n = X.shape[0]
    P, tol = shift, 1e-9 * shift
    step = np.array([shift, 0.0, 0.0])
    last = (X[:, 0] + P > end + tol) & (X[:, 0] <= end + tol) & (X[:, 1] <= edge + tol)
    miss, _ = scipy.spatial.cKDTree(X[:, :2]).query(X[:, :2] - [P, 0.0])
    last = np.nonzero(last & (miss < 1e-6 * P))[0]
    ends = last[np.abs(X[last, 0] - end) < tol]
    ends = ends[np.argsort(X[ends, 1])]
    if ends.size == 0:
        raise ValueError("geometry.resolved_ahead: no walls' ends on the band's end")
    rows = np.arange(last.size)

    def at(dofs, offset):
        """The interpolation rows of f(X + offset) at these dofs: (len(dofs), n)."""
        return _interpolation(V, X[dofs] + offset, np.arange(dofs.size)).tocsr()[: dofs.size]

    E = scipy.sparse.csr_matrix((np.full(last.size, 2.0), (rows, last)), (last.size, n))
    E = E - at(last, -step)
    gap = at(ends, step) - E[np.searchsorted(last, ends)]
    # (I - E)(y): linear in y between the walls' ends, the nearest one's beyond them
    y, ye = X[last, 1], X[ends, 1]
    k = np.clip(np.searchsorted(ye, y) - 1, 0, ye.size - 1)
    k1 = np.minimum(k + 1, ye.size - 1)
    span = np.where(ye[k1] - ye[k] > tol, ye[k1] - ye[k], np.inf)
    a = np.clip((y - ye[k]) / span, 0.0, 1.0)
    w = np.clip((X[last, 0] - (end - P)) / P, 0.0, 1.0)
    Y = scipy.sparse.csr_matrix(
        (
            np.concatenate([w * (1 - a), w * a]),
            (np.concatenate([rows, rows]), np.concatenate([k, k1])),
        ),
        (last.size, ends.size),
    )
    tied = (E + Y @ gap).tocoo()
    others = np.ones(n)
    others[last] = 0.0
    S = scipy.sparse.diags(others) @ S
    return (S + scipy.sparse.coo_matrix((tied.data, (last[tied.row], tied.col)), (n, n))).tocsr()


RELAXED = 1
"""Relaxation: the window about a band's end that is brought to equilibrium after each shift,
in periods on each side: the band's last column and the continuum's first (two periods
reach within a cell or two of the tip, whose viscous state they would take away)."""
# Relaxation's pseudo-time steps (in the model's time unit): from PSEUDO_FIRST, each
# PSEUDO_GROWTH times the last (twice, after a step failed), a failed one retried
# PSEUDO_BACK times shorter, to the quasi-static PSEUDO_LAST (straight there once a step
# starts at rest); given up after PSEUDO_TRIES steps. Newton in each: at most
# PSEUDO_ITS iterations to a residual PSEUDO_RTOL of its first (the last step: NEWTON_ITS
# to NEWTON_RTOL), an update halved up to HALVINGS times where it folds a cell. On the
# 8-row strip's checkpoint every setting tried gives the same state to 3e-13 (2026-12-25).
PSEUDO_FIRST, PSEUDO_LAST, PSEUDO_GROWTH, PSEUDO_BACK, PSEUDO_TRIES = 1e-3, 1e6, 10.0, 100.0, 300
NEWTON_ITS, NEWTON_RTOL, PSEUDO_ITS, PSEUDO_RTOL, HALVINGS = 8, 1e-9, 4, 0.3, 6


# the tag of a window cell that had none (a strip without cell tags)
UNTAGGED = 1_000_000


def restricted(form: ufl.Form, msh, cells: np.ndarray, tags) -> ufl.Form:
    """The form's cell integrals over the given (owned, local) cells alone, each over those
    of its own cell tag: the integrals are the form's own, tagged by a new meshtags that
    marks the given cells with their tags (UNTAGGED where tags is None or has none), and
    those over every cell take every tag the window has."""
    values = np.full(cells.size, UNTAGGED, dtype=np.int32)
    if tags is not None:
        where = np.searchsorted(tags.indices, cells)
        found = where < tags.indices.size
        found[found] = tags.indices[where[found]] == cells[found]
        values[found] = tags.values[where[found]]
    order = np.argsort(cells)
    window = mesh.meshtags(msh, msh.topology.dim, cells[order], values[order])
    every = tuple(sorted({int(v) for part in msh.comm.allgather(np.unique(values)) for v in part}))
    integrals = []
    for integral in form.integrals():
        if integral.integral_type() != "cell":
            integrals.append(integral)
            continue
        sid = integral.subdomain_id()
        integrals.append(
            integral.reconstruct(
                subdomain_id=every if sid in ("everywhere", "otherwise") else sid,
                subdomain_data=window,
            )
        )
    return ufl.Form(integrals)


class Relaxation:
    """Brings the displacement (and pressure) in a window x0 <= x <= x1 to quasi-static
    equilibrium, everything else held: the phase field, the rest of the strip, the
    boundary conditions. A band that ends ahead of the tip (geometry.resolved_ahead)
    takes, at each shift, walls from the continuum's state, which are out of balance with
    it; relaxed at once, their excess energy counts in the shift's jump (the treadmill's
    offsets), where relaxing through the viscous steps would count it as energy the crack
    released, and dissipated (on 8 rows, 24 x 8 cells, 4 ahead: G_released 1.5-2.1 G
    unrelaxed, 2026-12-25), and the next step starts from a balanced state."""

    def __init__(self, model, x0: float, x1: float):
        W = model.W
        self.x0, self.x1 = x0, x1
        n = W.dofmap.index_map.size_local + W.dofmap.index_map.num_ghosts
        free = np.zeros(n * W.dofmap.index_map_bs, dtype=bool)
        for name in ("u", "p"):
            index = model.fields.get(name)
            if index is None:
                continue
            sub = W.sub(index)
            leaves = (
                [sub.sub(c) for c in range(sub.num_sub_spaces)] if sub.num_sub_spaces else [sub]
            )
            for leaf in leaves:
                V, parent = leaf.collapse()
                x = V.tabulate_dof_coordinates()[:, 0]
                parent = np.asarray(parent, dtype=np.int64).reshape(-1)
                free[parent[(x >= x0) & (x <= x1)]] = True
        self.held_values = fem.Function(W)
        held = np.nonzero(~free)[0].astype(np.int32)
        self.bcs = [*model.bcs, fem.dirichletbc(self.held_values, held)]
        owned = W.dofmap.index_map.size_local * W.dofmap.index_map_bs
        self.free = free
        self.fixed = np.zeros(owned, dtype=bool)
        for bc in self.bcs:
            dofs, count = bc.dof_indices()
            self.fixed[dofs[:count]] = True
        self.owned = owned
        self.solved_local = np.nonzero(free[:owned] & ~self.fixed)[0].astype(np.int32)
        first = W.dofmap.index_map.local_range[0] * W.dofmap.index_map_bs
        self.solved = PETSc.IS().createGeneral(
            (first + self.solved_local).astype(PETSc.IntType), comm=model.mesh.comm
        )
        # the cells the window's residual and Jacobian need: those with a free dof
        dofmap, bs = W.dofmap.list, W.dofmap.index_map_bs
        touched = free.reshape(-1, bs).any(axis=1)[dofmap].any(axis=1)
        n_cells = model.mesh.topology.index_map(model.mesh.topology.dim).size_local
        self.cells = np.nonzero(touched[:n_cells])[0].astype(np.int32)
        self._forms = None

    def forms(self, model) -> tuple:
        """The residual and Jacobian over the window's cells (compiled once)."""
        if self._forms is None:
            tags = getattr(getattr(model, "domain", None), "cell_tags", None)
            self._forms = tuple(
                fem.form(restricted(form, model.mesh, self.cells, tags), jit_options=JIT_OPTIONS)
                for form in (model.residual, model.jacobian)
            )
        return self._forms

    def relax(self, model) -> dict:
        """Viscous relaxation in the window by implicit steps of growing length (pseudo-time,
        from dt_first by a factor PSEUDO_GROWTH to a quasi-static step), each solved by
        Newton; w_old takes the relaxed state there. Returns the steps, Newton iterations
        and the quasi-static residual's norm before and after; the state is left as it was
        where a step fails."""
        residual, jacobian = self.forms(model)
        saved = {c: c.value.copy() for c in (model.dt, model.bdf_a, model.bdf_c)}
        start = model.w.x.array.copy()
        model.bdf_a.value, model.bdf_c.value = 1.0, 0.0
        self.held_values.x.array[:] = model.w.x.array
        ksp = PETSc.KSP().create(model.mesh.comm)
        ksp.setType("preonly")
        ksp.getPC().setType("lu")
        ksp.getPC().setFactorSolverType("mumps")

        def assembled() -> np.ndarray:
            """The residual's owned entries, zero at the held and boundary dofs."""
            b = fem_petsc.assemble_vector(residual)
            b.ghostUpdate(PETSc.InsertMode.ADD, PETSc.ScatterMode.REVERSE)
            r = b.array.copy()
            b.destroy()
            r[self.fixed] = 0.0
            return r

        def norm_of(r: np.ndarray) -> float:
            return float(np.sqrt(model.mesh.comm.allreduce(float(np.dot(r, r)))))

        def newton(dt: float, rtol: float, limit: int) -> tuple[bool, int]:
            """One implicit step of length dt from w_old = w in the window."""
            model.dt.value = dt
            model.w_old.x.array[self.free] = model.w.x.array[self.free]
            r = assembled()
            first = None
            for its in range(limit + 1):
                norm = norm_of(r)
                first = norm if first is None else first
                if not np.isfinite(norm):
                    return False, its
                if norm <= rtol * first or norm < 1e-12:
                    return True, its
                if its == limit:
                    break
                # the window's own block: its free dofs' rows and columns (the held dofs'
                # rows and columns, which boundary conditions would zero, are left out)
                A = fem_petsc.assemble_matrix(jacobian)
                A.assemble()
                block = A.createSubMatrix(self.solved, self.solved)
                ksp.setOperators(block)
                rhs, dx = block.createVecs()
                rhs.array[:] = r[self.solved_local]
                ksp.solve(rhs, dx)
                base = model.w.x.array[self.solved_local].copy()
                step = dx.array.copy()
                for obj in (A, block, rhs, dx):
                    obj.destroy()
                for _ in range(HALVINGS):  # a full step may fold a cell: no finite residual
                    model.w.x.array[self.solved_local] = base - step
                    model.w.x.scatter_forward()
                    r = assembled()
                    if np.isfinite(norm_of(r)):
                        break
                    step /= 2
            return False, limit

        model.dt.value = 1e12
        before = norm_of(assembled())
        steps, its_total, ok = 0, 0, True
        try:
            dt, failed_at, tries = PSEUDO_FIRST, np.inf, 0
            while dt < PSEUDO_LAST * PSEUDO_GROWTH:
                kept = model.w.x.array.copy()
                last = dt >= PSEUDO_LAST
                converged, its = newton(
                    min(dt, PSEUDO_LAST),
                    NEWTON_RTOL if last else PSEUDO_RTOL,
                    NEWTON_ITS if last else PSEUDO_ITS,
                )
                its_total += its
                tries += 1
                if not converged:
                    model.w.x.array[:] = kept
                    failed_at = min(failed_at, dt)
                    dt /= PSEUDO_BACK
                    if dt < PSEUDO_FIRST / 1e3 or tries >= PSEUDO_TRIES:
                        ok = False
                        break
                    continue
                steps += 1
                if last:
                    break
                if its == 0:  # at rest already: straight to the quasi-static step
                    dt = PSEUDO_LAST
                    continue
                # after a failed step, slowly: the state passes a snap (Newton cycles there)
                dt *= PSEUDO_GROWTH if failed_at == np.inf else 2.0
            model.dt.value = 1e12
            after = norm_of(assembled())
        finally:
            ksp.destroy()
            for c, value in saved.items():
                c.value = value
        if not ok:
            model.w.x.array[:] = start
            after = before
        model.w_old.x.array[self.free] = model.w.x.array[self.free]
        return {"steps": steps, "its": its_total, "before": before, "after": after, "ok": ok}


def last_column_end(length: float, period: float, offset: float) -> float:
    """Where the last full column of a periodic mesh ends (mesh.periodic cuts its lattice
    at x = offset + k period): the limit of shift_matrix."""
    return offset + np.floor((length - offset) / period - 1e-9) * period


def _leaves(W, fields: dict) -> list:
    """The scalar P1 subspaces of the mixed space W (each component of a vector field)."""
    leaves = []
    for index in fields.values():
        if index is None:
            continue
        sub = W.sub(index)
        size = sub.num_sub_spaces
        leaves.extend([sub.sub(c) for c in range(size)] if size else [sub])
    return leaves


def _node_of_dof(V) -> np.ndarray:
    """The geometry node of each of a P1 space's dofs (local numbering): a cell's dofs
    follow its geometry nodes' (reference vertex) order."""
    node = np.empty(V.dofmap.index_map.size_local + V.dofmap.index_map.num_ghosts, np.int64)
    node[V.dofmap.list] = V.mesh.geometry.dofmaps[0]
    return node


def _whole_mesh(msh):
    """The whole of a (distributed) mesh on rank 0, on COMM_SELF, and the sorted input
    indices of the nodes it was made from (its geometry's input index k is the input node
    ids[k]); (None, None) elsewhere."""
    comm, tdim = msh.comm, msh.topology.dim
    ids = np.asarray(msh.geometry.input_global_indices, dtype=np.int64)
    n_cells = msh.topology.index_map(tdim).size_local
    cells = ids[msh.geometry.dofmaps[0][:n_cells]]
    parts = comm.gather((ids, msh.geometry.x[:, : msh.geometry.dim], cells), root=0)
    if comm.rank:
        return None, None
    ids, x, cells = (np.concatenate(p) for p in zip(*parts))
    ids, first = np.unique(ids, return_index=True)
    # a new coordinate element: msh's own ufl domain would make the two meshes one to ufl
    element = basix.ufl.element("Lagrange", msh.basix_cell(), 1, shape=(msh.geometry.dim,))
    cells = np.searchsorted(ids, cells)
    whole = mesh.create_mesh(MPI.COMM_SELF, cells, element, np.ascontiguousarray(x[first]))
    return whole, ids


def _global_dofs(leaf, W) -> tuple[np.ndarray, np.ndarray]:
    """Each owned dof of a scalar subspace of W, on this rank: its geometry node's input
    index and its global index in W (owned dofs are numbered rank after rank)."""
    V, parent = leaf.collapse()
    parent = np.asarray(parent, dtype=np.int64).reshape(-1)
    ids = np.asarray(V.mesh.geometry.input_global_indices, dtype=np.int64)[_node_of_dof(V)]
    imap, bs = W.dofmap.index_map, W.dofmap.index_map_bs
    owned = parent < imap.size_local * bs
    return ids[owned], imap.local_range[0] * bs + parent[owned]


class Treadmill:
    """Shifts a lattice strip's state back one period each time the tip advances one.

    The shift is built and applied on rank 0, over the whole mesh: the owned dof values
    of every rank are gathered there in W's global numbering, mapped, and scattered back,
    so a run on any number of ranks shifts exactly as on one."""

    def __init__(self, model, tracker):
        case = self.case = model.case
        self.period = period(case)
        self.length = case.geometry.length
        self.limit = last_column_end(
            self.length, self.period, lattice_layout.column_offset(case.geometry)
        )
        if getattr(case.geometry, "reduced", False):
            # the continuum's columns start at a wall's end, not where the lattice's do:
            # stop a period earlier, where both kinds of column are whole
            self.limit -= self.period
        self.shifts = 0
        self.offsets = dict.fromkeys(ENERGIES, 0.0)
        W, self.comm = model.W, model.mesh.comm
        imap, bs = W.dofmap.index_map, W.dofmap.index_map_bs
        self._owned = imap.size_local * bs
        self._sizes = self.comm.gather(self._owned, root=0)
        leaves = _leaves(W, model.fields)
        dofs = [self.comm.gather(_global_dofs(leaf, W), root=0) for leaf in leaves]
        ux_dofs = self.comm.gather(_global_dofs(W.sub(model.fields["u"]).sub(0), W), root=0)
        whole, ids = _whole_mesh(model.mesh)
        if self.comm.rank == 0:
            # one map of node values, the same for every scalar leaf
            self.matrix, self._ux, self._ux_far = self._build(whole, ids, dofs, ux_dofs)
        # the tip's anchor: the first ligament on the crack line beyond the pre-crack tip
        ahead = [x for x, y, _, _ in tracker.ligaments if abs(y) < 1e-9 and x > tracker.precrack]
        if not ahead:
            raise ValueError("loading.treadmill_path: no watched ligament ahead of the pre-crack")
        self.anchor = min(ahead)
        self._ligament_map = self._ligaments(tracker)
        end = lattice_layout.band_end(case.geometry)
        self._relaxed = None
        if end < self.length:
            self._relaxed = Relaxation(
                model, end - RELAXED * self.period, end + RELAXED * self.period
            )
        self.relaxed_record: dict | None = None  # the level's relaxations (Relaxation)

    def _build(self, whole, ids, dofs, ux_dofs):
        """On rank 0: W's shift matrix in its global numbering, the u_x dofs that move and
        those a period before the last full column (whose drift is taken off)."""
        V = fem.functionspace(whole, ("Lagrange", 1))
        S = shift_matrix(V, self.limit, self.period)
        geo = self.case.geometry
        end = lattice_layout.band_end(geo)
        if end < self.length:
            edge = lattice_layout.band_height(geo.kind, geo.ligament_length, geo.resolved_rows)
            S = tie_band_end(V, S, end, edge, self.period)
        S = S.tocoo()
        # each dof's node, numbered as ids (the whole mesh may have reordered them)
        inputs = np.asarray(whole.geometry.input_global_indices, dtype=np.int64)
        node = inputs[_node_of_dof(V)]
        rows, cols, vals = [], [], []
        n = sum(self._sizes)

        def numbering(parts):
            """The global W dof of each whole-mesh node, for one scalar leaf."""
            where = np.full(ids.size, -1, dtype=np.int64)
            for node_ids, global_dofs in parts:
                where[np.searchsorted(ids, node_ids)] = global_dofs
            assert (where >= 0).all()
            return where

        for parts in dofs:
            of_node = numbering(parts)
            rows.append(of_node[node[S.row]])
            cols.append(of_node[node[S.col]])
            vals.append(S.data)
        matrix = scipy.sparse.csr_matrix(
            (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)
        )
        # u_x: the dofs that move (not those past the limit), and those a period before
        # the last full one, whose drift measures the far field's sideways shrinking
        of_node = numbering(ux_dofs)
        x = np.empty(ids.size)
        x[inputs] = whole.geometry.x[:, 0]
        P, limit = self.period, self.limit
        moving = np.sort(of_node[x <= limit + 1e-9 * P])
        far = np.sort(of_node[(x >= limit - 2 * P) & (x < limit - P)])
        return matrix, moving, far

    @property
    def offset(self) -> float:
        """How far the material has moved back: shifts times the period."""
        return self.shifts * self.period

    def _ligaments(self, tracker) -> np.ndarray:
        """For each watched ligament, the one a period further along x (itself if none)."""
        keys = {}
        for k, (x, y, _, _) in enumerate(tracker.ligaments):
            keys.setdefault((round(x / self.period, 6), round(y / self.period, 6)), []).append(k)
        image = np.arange(len(tracker.ligaments))
        for k, (x, y, _, _) in enumerate(tracker.ligaments):
            found = keys.get((round((x + self.period) / self.period, 6), round(y / self.period, 6)))
            if found:
                image[k] = found[0]
        return image

    def due(self, tracker) -> bool:
        """The tip (in the mesh) has advanced a period past the anchor."""
        return tracker.tip() - tracker.offset >= self.anchor + self.period - 1e-9 * self.period

    def reset(self, model, tracker) -> None:
        """A new level: no shifts yet."""
        self.restore({"shifts": 0, "offsets": dict.fromkeys(ENERGIES, 0.0)}, model, tracker)

    def shift(self, model, integrator, tracker) -> None:
        """Shift the state back one period; the strain and crack energies' jumps go to the
        offsets."""
        forms = {name: getattr(model, f"{name}_form") for name in ENERGIES}
        before = {name: model.assemble_scalar(form) for name, form in forms.items()}
        for f in (model.w, model.w_old, integrator.rate):
            self._shift(f, drift=f is not integrator.rate)
        tracker.ruptured[:] = tracker.ruptured[self._ligament_map]
        self.shifts += 1
        tracker.offset = self.offset
        model.shift_material(self.offset)
        if self._relaxed is not None:
            self._record(self._relaxed.relax(model))
        integrator.shifted()
        for name, form in forms.items():
            self.offsets[name] += before[name] - model.assemble_scalar(form)

    def _shift(self, f, drift: bool) -> None:
        """Shift one function of W: gathered on rank 0, mapped, scattered back."""
        parts = self.comm.gather(f.x.array[: self._owned].copy(), root=0)
        pieces = None
        if self.comm.rank == 0:
            values = np.concatenate(parts)
            shifted = self.matrix @ values
            if drift:
                # The far field shrinks sideways (u_x = e_x (x - L) from the right edge's
                # rollers), so a period's image is e_x P further along x: take it off, or
                # the shifted strip would be displaced against the last period's.
                shifted[self._ux] -= np.mean(shifted[self._ux_far] - values[self._ux_far])
            pieces = np.split(shifted, np.cumsum(self._sizes)[:-1])
        f.x.array[: self._owned] = self.comm.scatter(pieces, root=0)
        f.x.scatter_forward()

    def _record(self, relaxed: dict) -> None:
        """Add one relaxation to the level's record (kept in checkpoints)."""
        record = self.relaxed_record or {
            "shifts_relaxed": 0,
            "failed": 0,
            "newton_max": 0,
            "residual_before_max": 0.0,
            "residual_after_max": 0.0,
        }
        record["shifts_relaxed"] += 1
        record["failed"] += int(not relaxed["ok"])
        record["newton_max"] = max(record["newton_max"], relaxed["its"])
        record["residual_before_max"] = max(record["residual_before_max"], relaxed["before"])
        record["residual_after_max"] = max(record["residual_after_max"], relaxed["after"])
        self.relaxed_record = record

    def summary(self) -> dict:
        """What a level's summary records of its treadmill."""
        out = {"period": self.period, "shifts": self.shifts}
        if self.relaxed_record:
            window = [self._relaxed.x0, self._relaxed.x1]
            out["relaxation"] = {"window": window, **self.relaxed_record}
        return out

    def state(self) -> dict:
        state = {"shifts": self.shifts, "offsets": dict(self.offsets)}
        if self.relaxed_record:
            state["relaxation"] = dict(self.relaxed_record)
        return state

    def restore(self, state: dict, model, tracker) -> None:
        self.shifts = int(state["shifts"])
        record = state.get("relaxation")
        self.relaxed_record = dict(record) if record else None
        self.offsets = {name: float(state["offsets"][name]) for name in ENERGIES}
        tracker.offset = self.offset
        model.shift_material(self.offset)
