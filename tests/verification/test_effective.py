"""W_eff of a mirror cell (softfoam_app.effective) against what it must reproduce.

- A full rectangle (no pores) deforms homogeneously: W_eff, s_yy and the lateral stretch
  are the closed-form plane-strain uniaxial state.
- A cell with quarter holes at its corners (0, 0) and (a, b) gives the same W_eff as the
  2 x 2 block made of it and its mirror images (quarter holes at the four corners, a full
  one at the centre) under the same conditions: the mirror cell is the smallest model.
  The block's mesh is the cell's mesh mirrored, so the two agree to solver precision and
  any difference would be the model's, not the discretisation's.
- s_yy is dW_eff/dstretch, the right edge carries no net force and the energy is minimal
  in its displacement c, W_eff lies between 0 and the bulk value, and W_eff grows
  quadratically from stretch 1 once the source's small prestress (order mu^2/K) is
  taken out.

Under `mpiexec -n 2 python -m mpi4py -m pytest -m mpi tests/verification/test_effective.py`
the mpi-marked tests check that the results do not depend on the number of ranks.
"""

import basix.ufl
import numpy as np
import pytest
from dolfinx import mesh as dmesh
from dolfinx.io import gmsh as dolfinx_gmsh
from mpi4py import MPI

import softfoam_app  # noqa: F401  (imports dolfinx_solver, where present, before dolfinx)
from softfoam_app.case.material import Foam
from softfoam_app.materials.closed_form import uniaxial_state
from softfoam_app.measure.effective import REACTION_TOL, MirrorCell, effective_energy_curve

MATERIAL = Foam()
MU, K = MATERIAL.shear_modulus, MATERIAL.bulk_modulus
MARKERS = {"left": 1, "right": 2, "bottom": 3, "top": 4, "pore": 5}

# The porous cell: quarter holes of radius R at (0, 0) and (A, B).
A, B, R, H = 1.0, 1.5, 0.6, 0.08
CURVE = [1.0, 1.01, 1.02, 1.499, 1.5, 1.501, 2.0]
BLOCK_STRETCHES = [1.5, 2.0]


def edge_tags(msh, width, height):
    """Facet tags of the straight edges of [0, width] x [0, height], found by coordinates."""
    where = {
        "left": lambda x: np.isclose(x[0], 0.0),
        "right": lambda x: np.isclose(x[0], width),
        "bottom": lambda x: np.isclose(x[1], 0.0),
        "top": lambda x: np.isclose(x[1], height),
    }
    fdim = msh.topology.dim - 1
    found = [(dmesh.locate_entities_boundary(msh, fdim, f), MARKERS[k]) for k, f in where.items()]
    facets = np.concatenate([f for f, _ in found])
    values = np.concatenate([np.full(f.size, v, dtype=np.int32) for f, v in found])
    order = np.argsort(facets)
    return dmesh.meshtags(msh, fdim, facets[order], values[order])


def _draw_cell(gmsh):
    """Mesh the porous cell in the current gmsh model; physical groups by coordinates."""
    occ = gmsh.model.occ
    rect = occ.addRectangle(0, 0, 0, A, B)
    holes = [occ.addDisk(x, y, 0, R, R) for x, y in ((0, 0), (A, B))]
    (solid, *_), _ = occ.cut([(2, rect)], [(2, h) for h in holes])
    occ.synchronize()
    edges = {name: [] for name in MARKERS}
    for _, curve in gmsh.model.getBoundary([solid], oriented=False):
        x0, y0, _, x1, y1, _ = gmsh.model.getBoundingBox(1, curve)
        tol = 1e-6  # OCC pads bounding boxes by about 1e-7
        if abs(x1 - x0) < tol and abs(x0) < tol:
            edges["left"].append(curve)
        elif abs(x1 - x0) < tol and abs(x0 - A) < tol:
            edges["right"].append(curve)
        elif abs(y1 - y0) < tol and abs(y0) < tol:
            edges["bottom"].append(curve)
        elif abs(y1 - y0) < tol and abs(y0 - B) < tol:
            edges["top"].append(curve)
        else:
            edges["pore"].append(curve)
    assert all(edges.values()), edges
    gmsh.model.addPhysicalGroup(2, [solid[1]], 1, name="solid")
    for name, curves in edges.items():
        gmsh.model.addPhysicalGroup(1, curves, MARKERS[name], name=name)
    gmsh.option.setNumber("Mesh.MeshSizeMax", H)
    gmsh.option.setNumber("Mesh.MeshSizeMin", H / 2)
    gmsh.model.mesh.generate(2)


def _mirror_block(gmsh):
    """Nodes and triangles of the cell and its mirror images about x = A and y = B."""
    tags, coords, _ = gmsh.model.mesh.getNodes()
    index = np.zeros(int(tags.max()) + 1, dtype=np.int64)
    index[tags.astype(np.int64)] = np.arange(tags.size)
    x = coords.reshape(-1, 3)[:, :2]
    _, node_tags = gmsh.model.mesh.getElementsByType(2)
    triangles = index[node_tags.astype(np.int64)].reshape(-1, 3)
    points, cells = [], []
    for mx in (False, True):
        for my in (False, True):
            cells.append(triangles + sum(p.shape[0] for p in points))
            points.append(
                np.column_stack(
                    [2 * A - x[:, 0] if mx else x[:, 0], 2 * B - x[:, 1] if my else x[:, 1]]
                )
            )
    points, cells = np.vstack(points), np.vstack(cells)
    # Nodes on the mirror lines appear twice; merge them.
    _, first, inverse = np.unique(
        np.round(points, 10), axis=0, return_index=True, return_inverse=True
    )
    return points[first], inverse.reshape(-1)[cells]


def porous_meshes(comm):
    """(cell mesh, cell facet tags, block mesh, block facet tags) on comm; gmsh on rank 0."""
    import gmsh

    root = comm.rank == 0
    block = (np.zeros((0, 2)), np.zeros((0, 3), dtype=np.int64))
    if root:
        gmsh.initialize(interruptible=False)
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("mirror_cell")
    try:
        if root:
            _draw_cell(gmsh)
            block = _mirror_block(gmsh)
        data = dolfinx_gmsh.model_to_mesh(gmsh.model if root else None, comm, 0, gdim=2)
    finally:
        if root:
            gmsh.finalize()
    element = basix.ufl.element("Lagrange", "triangle", 1, shape=(2,))
    block_mesh = dmesh.create_mesh(comm, block[1], element, block[0])
    return data.mesh, data.facet_tags, block_mesh, edge_tags(block_mesh, 2 * A, 2 * B)


@pytest.fixture(scope="module")
def porous():
    cell_mesh, cell_tags, block_mesh, block_tags = porous_meshes(MPI.COMM_WORLD)
    cell = effective_energy_curve(cell_mesh, cell_tags, MARKERS, MATERIAL, CURVE, (A, B))
    block = effective_energy_curve(
        block_mesh, block_tags, MARKERS, MATERIAL, BLOCK_STRETCHES, (2 * A, 2 * B)
    )
    return {"cell": cell, "block": block, "mesh": cell_mesh, "tags": cell_tags}


def at(curve, stretch, key):
    return curve[key][curve["stretch"].index(stretch)]


@pytest.mark.mpi
@pytest.mark.parametrize("elements", ["P1P1", "P2P1"])
def test_rectangle_matches_closed_form(elements):
    width, height = 2.0, 3.0
    msh = dmesh.create_rectangle(
        MPI.COMM_WORLD, [[0.0, 0.0], [width, height]], [4, 6], dmesh.CellType.triangle
    )
    stretches = [1.2, 1.5, 2.0, 3.0]
    result = effective_energy_curve(
        msh,
        edge_tags(msh, width, height),
        MARKERS,
        MATERIAL,
        stretches[::-1],
        (width, height),
        elements=elements,
    )
    assert result["stretch"] == stretches
    for i, s in enumerate(stretches):
        exact = uniaxial_state(s, MU, K)
        assert result["W_eff"][i] == pytest.approx(exact["energy_density"], rel=1e-6)
        assert result["nominal_stress"][i] == pytest.approx(exact["nominal_stress"], rel=1e-6)
        assert result["lateral_stretch"][i] == pytest.approx(exact["lateral_stretch"], rel=1e-6)
        assert abs(result["horizontal_reaction"][i]) <= REACTION_TOL * MU * height


def test_block_of_mirrored_cells_matches_cell(porous):
    cell, block = porous["cell"], porous["block"]
    for s in BLOCK_STRETCHES:
        for key in ("W_eff", "nominal_stress", "lateral_stretch"):
            assert at(block, s, key) == pytest.approx(at(cell, s, key), rel=1e-8), (key, s)


def test_porous_between_zero_and_bulk(porous):
    cell = porous["cell"]
    for s in (1.5, 2.0):
        assert 0 < at(cell, s, "W_eff") < uniaxial_state(s, MU, K)["energy_density"]
        assert 0 < at(cell, s, "nominal_stress") < uniaxial_state(s, MU, K)["nominal_stress"]
    assert all(np.diff(cell["W_eff"][1:]) > 0)


def test_quadratic_from_stretch_one(porous):
    """W_eff(s) - W_eff(1) - s_yy(1) (s - 1) ~ C (s - 1)^2, with W_eff(1), s_yy(1) ~ mu^2/K."""
    cell = porous["cell"]
    w1, s1 = at(cell, 1.0, "W_eff"), at(cell, 1.0, "nominal_stress")
    # The prestressed reference (README): bulk W(1) = -mu^2 / (2 (mu + K)) and
    # s_yy(1) ~ 2 mu^2/K; the foam's are smaller in size, of the same sign.
    assert uniaxial_state(1.0, MU, K)["energy_density"] < w1 < 0
    assert 0 < s1 < uniaxial_state(1.0, MU, K)["nominal_stress"]
    rise = [at(cell, s, "W_eff") - w1 - s1 * (s - 1) for s in (1.01, 1.02)]
    assert rise[0] > 0
    assert rise[1] / rise[0] == pytest.approx(4.0, rel=0.03)


def test_nominal_stress_is_energy_derivative(porous):
    cell = porous["cell"]
    difference = (at(cell, 1.501, "W_eff") - at(cell, 1.499, "W_eff")) / 0.002
    assert at(cell, 1.5, "nominal_stress") == pytest.approx(difference, rel=1e-5)


def test_right_edge_free_of_net_force(porous):
    """The reported reaction is below tolerance, and the energy is minimal in c there."""
    cell = porous["cell"]
    assert max(abs(r) for r in cell["horizontal_reaction"]) <= REACTION_TOL * MU * B
    # Independently of the secant iteration: solve at fixed c around the balanced one.
    model = MirrorCell(porous["mesh"], porous["tags"], MARKERS, MU, K, (A, B))
    c_star = (at(cell, 1.5, "lateral_stretch") - 1) * A
    for s in np.linspace(1.1, 1.5, 5):
        assert model.solve(s, c_star * (s - 1) / 0.5)
    assert abs(model.reaction("right")) <= REACTION_TOL * MU * B
    assert model.energy_density() == pytest.approx(at(cell, 1.5, "W_eff"), rel=1e-10)
    delta = 1e-3 * A
    energies = []
    for c in (c_star - delta, c_star + delta):
        assert model.solve(1.5, c)
        energies.append(model.energy_density())
    centre = at(cell, 1.5, "W_eff")
    curvature = (energies[0] + energies[1] - 2 * centre) / delta**2
    slope = (energies[1] - energies[0]) / (2 * delta)
    assert curvature > 0
    assert abs(slope) < 1e-3 * curvature * delta


def test_failed_steps_are_halved(porous):
    """Newton limited to 3 iterations cannot take 1 -> 2 at once; halved steps reach it."""
    result = effective_energy_curve(
        porous["mesh"],
        porous["tags"],
        MARKERS,
        MATERIAL,
        [2.0],
        (A, B),
        max_step=10.0,
        petsc_options={"snes_max_it": 3},
    )
    assert result["statistics"]["halved_steps"] > 0
    assert result["W_eff"][0] == pytest.approx(at(porous["cell"], 2.0, "W_eff"), rel=1e-9)


@pytest.mark.mpi
def test_same_on_every_rank_and_as_serial():
    world = MPI.COMM_WORLD
    stretches = [1.3]
    cell_mesh, cell_tags, _, _ = porous_meshes(world)
    result = effective_energy_curve(cell_mesh, cell_tags, MARKERS, MATERIAL, stretches, (A, B))
    gathered = world.allgather(result)
    assert all(g == gathered[0] for g in gathered)
    assert result["statistics"]["ranks"] == world.size
    if world.rank == 0:
        serial_mesh, serial_tags, _, _ = porous_meshes(MPI.COMM_SELF)
        serial = effective_energy_curve(
            serial_mesh, serial_tags, MARKERS, MATERIAL, stretches, (A, B)
        )
        for key in ("W_eff", "nominal_stress", "lateral_stretch"):
            np.testing.assert_allclose(result[key], serial[key], rtol=1e-8)
    world.Barrier()
