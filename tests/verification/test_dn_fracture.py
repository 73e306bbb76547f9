"""The double-network gel fracture model (softfoam_app/models/dn_gel.py, docs/theory/dn_gel.md).

Requirements checked here, on a tiny pre-cracked strip:
- the phase field never decreases (phi_n <= phi, the DN convention) and some node rises;
- the history xi never decreases and changes only when a step is accepted;
- the residual's 1st-network term is g(phi) dmg(max(xi_n, I1 - 3)) dW1st/dF (W1st with
  the reference correction -mu1 ln J), dmg not
  differentiated (against numpy values of the same cells), and 0 where phi = 1;
- without the 1st network the residual is that of a pure 2nd-network phase-field model;
- a level stopped at a checkpoint and resumed ends as the uninterrupted level does;
- a tiny DN case runs end to end through softfoam_app.cli.main.
"""

import json
from pathlib import Path

import numpy as np
import pytest
import ufl
from conftest import set_args
from dolfinx import fem
from dolfinx.fem import petsc as fem_petsc

import softfoam_app  # noqa: F401  (imports dolfinx_solver, where present, before dolfinx)
from softfoam_app.case.loading import load_case
from softfoam_app.case.material import DNGel, Scatter
from softfoam_app.geometry.cache import build_domain
from softfoam_app.materials import dn_gel as law
from softfoam_app.materials.dn_gel import strip_loading
from softfoam_app.models.dn_gel import DNGelModel
from softfoam_app.solve.integrator import TimeIntegrator

CASE = Path(__file__).parents[1] / "cases" / "tiny_dn_strip.yaml"
STRETCH = 1.25


def tiny_case(tmp_path, **material):
    case = load_case(CASE, [f"mesh.cache_dir={tmp_path / 'meshes'}", "output.fields=false"])
    if material:
        data = {**case.material.model_dump(), **material}
        case = case.model_copy(update={"material": DNGel.model_validate(data)})
    return case


def _random_state(model, seed=3, amplitude=0.04):
    """A smooth, non-homogeneous state: u from a few modes, p and phi in their ranges."""
    V, dofs = model.W.sub(0).collapse()
    u = fem.Function(V)
    rng = np.random.default_rng(seed)
    a = rng.normal(size=6)
    u.interpolate(
        lambda x: np.vstack(
            [
                amplitude * (a[0] * x[0] + a[1] * np.sin(x[1]) + a[2] * x[0] * x[1] / 10),
                amplitude * (a[3] * x[1] + a[4] * np.cos(x[0]) + a[5] * x[1] ** 2 / 10),
            ]
        )
    )
    model.w.x.array[np.asarray(dofs)] = u.x.array
    phi = rng.uniform(0.0, 0.9, size=model.phi_dofs.size)
    model.w.x.array[model.phi_dofs] = phi
    p_dofs = np.asarray(model.W.sub(1).collapse()[1]).reshape(-1)
    model.w.x.array[p_dofs] = rng.uniform(-1, 1, size=p_dofs.size)
    model.w.x.scatter_forward()
    model.w_old.x.array[:] = model.w.x.array


def _assemble(form):
    vec = fem_petsc.assemble_vector(fem.form(form))
    vec.ghostUpdate(addv=2, mode=1)  # ADD, REVERSE
    out = vec.getArray().copy()
    vec.destroy()
    return out


def test_phase_field_rises_only_and_history_follows_accepted_steps(tmp_path):
    case = tiny_case(tmp_path)
    model = DNGelModel(build_domain(case), case)
    integrator = TimeIntegrator(model, prefix="dn_irrev_")
    model.initial_state()
    integrator.reset()

    xi_seen, accepted = [], []
    original_step, original_accept = integrator.step, model.accept_step

    def step(*args):  # a step attempt (accepted or not) must leave xi alone
        before = model.xi.x.array.copy()
        result = original_step(*args)
        np.testing.assert_array_equal(model.xi.x.array, before)
        xi_seen.append(before)
        return result

    def accept():
        before = model.xi.x.array.copy()
        original_accept()
        accepted.append((before, model.xi.x.array.copy()))

    integrator.step, model.accept_step = step, accept
    load = case.loading
    t, total_rise = 0.0, 0.0
    for _ in range(25):
        t_stop = min(load.ramp_time, load.max_time) if t < load.ramp_time else load.max_time
        phi_before = model.w.x.array[model.phi_dofs].copy()
        t, _ = integrator.advance(t, STRETCH, t_stop)
        rise = model.w.x.array[model.phi_dofs] - phi_before
        assert rise.min() >= -1e-14, "phi decreased somewhere"
        assert model.w.x.array[model.phi_dofs].max() <= 1 + 1e-14
        total_rise += rise.max()
        before, after = accepted[-1]
        assert (after >= before).all(), "xi decreased"
        # xi after the step is max(xi_n, I1 - 3) of the accepted state, cell by cell.
        trial = fem.Function(model.xi.function_space)
        trial.interpolate(model._invariant_excess)
        np.testing.assert_allclose(after, np.maximum(before, trial.x.array), rtol=0, atol=0)
    assert len(accepted) == 25 and len(xi_seen) >= 25
    assert total_rise > 0.1, "the crack never grew: the irreversibility check is vacuous"
    assert any((a > b).any() for b, a in accepted), "xi never grew"


def test_first_network_term_is_dmg_times_its_stress(tmp_path):
    case = tiny_case(tmp_path, scatter=Scatter(relative_std=0.0).model_dump())
    mat = case.material
    model = DNGelModel(build_domain(case), case)
    _random_state(model, amplitude=0.08)
    model.w.x.array[model.phi_dofs] = 0.0  # intact: g(phi) = 1 (its factor is tested below)
    # Numpy, per cell (P1: F is constant in a cell): S1 = dmg(max(xi_n, I1 - 3)) mu1 F.
    V0 = model.xi.function_space
    T0 = fem.functionspace(model.mesh, ("DG", 0, (2, 2)))
    u = ufl.split(model.w)[0]
    F_cell = fem.Function(T0)
    F_cell.interpolate(
        fem.Expression(ufl.Identity(2) + ufl.grad(u), T0.element.interpolation_points)
    )
    F = F_cell.x.array.reshape(-1, 2, 2)
    I1 = (F**2).sum(axis=(1, 2)) + 1
    # Histories below (loading) and above (unloading) the current I1 - 3, cell by cell.
    factor = np.random.default_rng(5).choice([0.5, 1.5], size=I1.size)
    model.xi.x.array[:] = factor * np.clip(I1 - 3, 0, None)
    d = law.damage(
        np.maximum(model.xi.x.array, I1 - 3),
        mat.damage_onset_value,
        mat.damage_final_value,
        mat.damage_shape,
    )
    loading = (
        (I1 - 3 > model.xi.x.array)
        & (I1 - 3 > mat.damage_onset_value)
        & (I1 - 3 < mat.damage_final_value)
    )
    assert ((d > 0) & (d < 1)).sum() > 5 and loading.sum() > 5
    S1 = fem.Function(T0)
    F_inv_T = np.linalg.inv(F).transpose(0, 2, 1)
    S1.x.array[:] = (d[:, None, None] * mat.first_network_modulus * (F - F_inv_T)).reshape(-1)
    v = ufl.TestFunctions(model.W)[0]
    dx = ufl.dx(model.mesh, metadata={"quadrature_degree": 4})
    expected = _assemble(ufl.inner(S1, ufl.grad(v)) * dx)
    got = _assemble(ufl.inner(model.first_network_stress, ufl.grad(v)) * dx)
    np.testing.assert_allclose(got, expected, atol=1e-12 * np.abs(expected).max())
    # and not the derivative of an energy with dmg inside: that differs on loading.
    test = ufl.TestFunction(model.W)
    F2 = ufl.Identity(2) + ufl.grad(u)
    I1u = ufl.inner(F2, F2) + 1
    mu1 = mat.first_network_modulus
    wrong = ufl.derivative(
        mat.history_damage(I1u, model.xi)
        * (law.first_network_energy(I1u, mu1) - mu1 * ufl.ln(ufl.det(F2)))
        * dx,
        model.w,
        test,
    )
    assert np.abs(_assemble(wrong) - got).max() > 1e-3 * np.abs(got).max()
    # Where the 2nd network is broken (phi = 1, g = 0) the 1st network carries nothing.
    model.w.x.array[model.phi_dofs] = 1.0
    assert np.abs(_assemble(ufl.inner(model.first_network_stress, ufl.grad(v)) * dx)).max() < 1e-14
    assert V0.dofmap.index_map.size_local == F.shape[0]


def test_without_first_network_it_is_a_second_network_phase_field_model(tmp_path):
    case = tiny_case(tmp_path, first_network_modulus=1e-12, damage_onset=1.0)
    mat = case.material
    model = DNGelModel(build_domain(case), case)
    _random_state(model)
    model.w_old.x.array[model.phi_dofs] *= 0.9  # a phase-field rate, so kinetics count
    model.dt.value = 0.1
    # The same problem written from scratch: g W2nd + (1 - g) Wc + kappa/2 |Grad phi|^2
    # + (5.10), the viscous and the kinetic terms; only the scatter fields are shared.
    u, p, phi = ufl.split(model.w)
    u_old, _, phi_old = ufl.split(model.w_old)
    v, _, psi = ufl.TestFunctions(model.W)
    mu2 = mat.second_network_modulus * model.modulus_factor
    Wc, kappa = mat.fracture_energy_density * model.toughness, mat.kappa * model.toughness
    F2 = ufl.Identity(2) + ufl.grad(u)
    x = ufl.inner(F2, F2) - 2
    g = 1 - 3 * phi**2 + 2 * phi**3
    J = ufl.det(F2)
    energy = (
        g * (mu2 / 2 * (x + mat.yeoh_c2 * x**2 + mat.yeoh_c3 * x**3) - mu2 * ufl.ln(J))
        + (1 - g) * Wc
        + kappa / 2 * ufl.inner(ufl.grad(phi), ufl.grad(phi))
        - p * g * (J - 1)
        - phi**2 * p**2 / (2 * ((1 - phi) ** 4 + mat.compliance_floor))
    )
    dx = ufl.dx(model.mesh, metadata={"quadrature_degree": 4})
    dxv = ufl.dx(model.mesh, metadata={"quadrature_rule": "vertex", "quadrature_degree": 1})
    reference = (
        ufl.derivative(energy * dx, model.w, ufl.TestFunction(model.W))
        + mat.viscosity / 2 * ufl.inner(ufl.grad(u - u_old) / model.dt, ufl.grad(v)) * dx
        + (phi - phi_old) / (mat.mobility * model.dt) * psi * dxv
    )
    expected, got = _assemble(reference), _assemble(model.residual)
    np.testing.assert_allclose(got, expected, atol=1e-9 * np.abs(expected).max())


def test_pressure_stabilisation_adds_the_brezzi_pitkaranta_term(tmp_path):
    """P1P1 with solver.pressure_stabilisation = alpha: the residual gains exactly the
    derivative of -alpha h^2 / (2 (mu1 + mu2)) |Grad p|^2, and nothing else changes."""
    base = tiny_case(tmp_path)
    alpha = 0.3
    stabilised = base.model_copy(
        update={"solver": base.solver.model_copy(update={"pressure_stabilisation": alpha})}
    )
    plain, model = (DNGelModel(build_domain(c), c) for c in (base, stabilised))
    for m in (plain, model):
        _random_state(m)
    p = ufl.split(model.w)[1]
    mu = base.material.first_network_modulus + base.material.second_network_modulus
    h = ufl.CellDiameter(model.mesh)
    term = -alpha * h**2 / (2 * mu) * ufl.inner(ufl.grad(p), ufl.grad(p))
    dx = ufl.dx(model.mesh, metadata={"quadrature_degree": 4})
    extra = _assemble(ufl.derivative(term * dx, model.w, ufl.TestFunction(model.W)))
    assert np.abs(extra).max() > 1e-6  # the random pressure has a gradient
    difference = _assemble(model.residual) - _assemble(plain.residual)
    np.testing.assert_allclose(difference, extra, atol=1e-10 * np.abs(extra).max())


def test_resumed_level_matches_uninterrupted(tmp_path):
    from softfoam_app.io import restart
    from softfoam_app.runner import LevelControl, run_level

    case = tiny_case(tmp_path)
    case = case.model_copy(
        update={
            "loading": case.loading.model_copy(update={"max_time": 4.0}),
            "output": case.output.model_copy(update={"fields": True, "field_interval": 1.5}),
        }
    )
    model = DNGelModel(build_domain(case), case)
    integrator = TimeIntegrator(model, prefix="dn_restart_")
    w_eff = strip_loading(case.material, [STRETCH])["W_eff"][0]
    ref_dir, cut_dir = tmp_path / "ref", tmp_path / "cut"
    for folder in (ref_dir, cut_dir):
        folder.mkdir()
    reference = run_level(model, integrator, STRETCH, ref_dir, w_eff)
    ref_w, ref_xi = model.w.x.array.copy(), model.xi.x.array.copy()
    # The last checkpoint of the reference level (its last field write before the end)
    # is where an interrupted run would go on from.
    checkpoint = ref_dir / restart.CHECKPOINT
    assert checkpoint.is_file()
    state = restart.checkpoint.read_state(checkpoint)
    assert 0 < state["t"] < reference["end_time"]
    (cut_dir / restart.CHECKPOINT).write_bytes(checkpoint.read_bytes())
    model.xi.x.array[:] = -1.0  # the checkpoint must bring the history back
    resumed = run_level(
        model, integrator, STRETCH, cut_dir, w_eff, control=LevelControl(resume=True)
    )
    assert resumed["resumed_from"]["t"] == state["t"]
    np.testing.assert_allclose(model.w.x.array, ref_w, rtol=1e-10, atol=1e-12)
    np.testing.assert_array_equal(model.xi.x.array, ref_xi)
    assert resumed["final_tip"] == pytest.approx(reference["final_tip"], rel=1e-10)
    assert resumed["process_zone"] == reference["process_zone"]


def test_tiny_dn_case_end_to_end(tmp_path):
    from softfoam_app.cli import main

    out = tmp_path / "run"
    sets = set_args(
        f"mesh.cache_dir={tmp_path / 'meshes'}",
        "loading.hold_stretches=[1.25]",
        "loading.max_time=6.0",
    )
    rc = main(["run", str(CASE), "--out", str(out), "--quiet", *sets])
    assert rc == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["case"]["material"]["kind"] == "dn_gel"
    level = summary["levels"][0]
    assert level["G"] == pytest.approx(level["W_eff"] * 6.0)
    assert level["process_zone"]["damaged_cells"] > 0
    dn = summary["dn_gel"]
    assert dn["gamma_second_network_bulk"] == pytest.approx(1.808, abs=1e-3)
    assert dn["damage_onset"] == pytest.approx(case_onset())
    xdmf = (out / "level_00" / "fields.xdmf").read_text()
    assert 'Name="xi"' in xdmf and 'Name="dmg"' in xdmf


def case_onset():
    """The uniaxial calibration's onset for mu2 = 0.05 (cases/dn_gel_uniaxial.yaml)."""
    return DNGel(second_network_modulus=0.05).damage_onset_value


def test_loading_work_is_the_integral_of_the_stress():
    mat = DNGel()
    stretches = [1.1, 1.2, 1.3, 1.5]
    curve = strip_loading(mat, stretches, points=8001)
    # Incompressible plane strain before the onset: W = (mu1/2 + W2') ... exactly the energy.
    lam = 1.1
    x = lam**2 + lam**-2 - 2
    assert curve["W_eff"][0] == pytest.approx(
        law.elastic_energy(x + 3, 1.0, mat.first_network_modulus, *mat.yeoh), rel=1e-6
    )
    # Past the onset the loading work exceeds the stored energy by the dissipation.
    assert curve["W_eff"][-1] > curve["stored_energy"][-1] + 1e-3
    assert curve["far_field_damage"][0] == 1.0 and curve["far_field_damage"][-1] == 0.0


def test_power_fit_recovers_a_known_power():
    from softfoam_app.materials.dn_gel import hysteresis_energy
    from softfoam_app.studies.dn_whys import power_fit

    w = np.array([0.05, 0.08, 0.12, 0.16])
    noise = np.array([1.01, 0.99, 1.0, 1.005])
    fit = power_fit(w, 3.0 * w**0.52 * noise, [0.05, 0.05, 0.05, 0.05])
    assert fit["power"] == pytest.approx(0.52, abs=0.03)
    assert 0 < fit["power_stderr"] < 0.05 and fit["power_stderr_from_gamma_0"] > 0
    # W_hys of the law is mu1/2 (xi_on + xi_f)/2 for the symmetric cubic step (uniaxial.md).
    mat = DNGel(second_network_modulus=0.05)
    assert hysteresis_energy(mat) == pytest.approx(
        0.5 * (mat.damage_onset_value + mat.damage_final_value) / 2, rel=1e-9
    )


def test_steady_state_fit_sets_aside_levels_whose_crack_slowed(tmp_path):
    from softfoam_app.measure.crack import crack_velocity
    from softfoam_app.studies.dn_whys import steady_state_fit

    # G = 2 + 4 v at three levels; the fastest one's crack slows to half its speed
    # over the window's far half (its fitted v then lies off the line).
    window = (55.0, 78.0)
    levels = []
    for k, (G, v, slow) in enumerate([(2.8, 0.2, 1.0), (3.2, 0.3, 1.0), (4.0, 0.5, 0.5)]):
        t = np.linspace(0.0, 400.0, 4001)
        tip = 50.0 + v * t
        turn = (66.5 - 50.0) / v  # the window's middle
        tip = np.where(t <= turn, tip, 66.5 + slow * v * (t - turn))
        folder = tmp_path / f"level_{k:02d}"
        folder.mkdir()
        np.savetxt(
            folder / "history.csv",
            np.column_stack([t, tip]),
            delimiter=",",
            header="t,tip",
            comments="",
        )
        vel = crack_velocity(t, tip, window)
        vel.pop("speed_change")  # as in summaries written before it was recorded
        levels.append(
            {
                "G": G,
                "v": vel["v"],
                "status": "steady",
                "velocity_fit": vel,
                "stretch": 1.1 + k,
                "folder": folder.name,
            }
        )
    levels.append({"G": 2.5, "status": "arrested", "stretch": 1.0})
    fit = steady_state_fit({"levels": levels}, tmp_path)
    assert [lv["status"] for lv in fit["levels"]] == ["steady", "steady", "not_steady", "arrested"]
    assert fit["levels"][2]["speed_change"] == pytest.approx(0.5, rel=1e-6)
    assert fit["gamma_0"] == pytest.approx(2.0, rel=1e-9)  # the line through the other two
    everything = steady_state_fit({"levels": levels}, tmp_path, tolerance=np.inf)
    # kept, the slowed level (its v is too low for its G) drags the intercept far off
    assert everything["levels_used"] == [1.1, 2.1, 3.1] and everything["gamma_0"] < 1.5


def test_first_network_dissipation_of_a_homogeneous_stretch_is_the_closed_form(tmp_path):
    """Loaded in incompressible pure shear, F = diag(1/s, s), in small steps: what
    accept_step books as the 1st network's dissipation (its stress's work less the change
    of its stored energy) adds up to
    int_0^xi W1st (-dmg') dxi = mu1/2 int_0^xi x (-dmg'(x)) dx per unit area (W1st =
    mu1/2 x with x = I1 - 3, J = 1), over the cells the pre-crack has not broken already;
    once the network is fully damaged that is mu1/2 (onset + final)/2 (a symmetric step).
    The work is taken at each step's end, as the residual is: an error of the order of the
    step, 0.1 % with these 3000 steps."""
    from scipy.integrate import quad

    case = tiny_case(tmp_path, scatter=Scatter(relative_std=0.0).model_dump())  # mu1 uniform
    mat = case.material
    model = DNGelModel(build_domain(case), case)
    model.initial_state()
    model.w.x.array[model.phi_dofs] = 0.0  # intact 2nd network: g = 1
    V, dofs = model.W.sub(0).collapse()
    u = fem.Function(V)
    onset, final = mat.damage_onset_value, mat.damage_final_value
    V0 = model.xi.function_space
    cell_area = fem.assemble_vector(fem.form(ufl.TestFunction(V0) * ufl.dx)).array
    n_owned = V0.dofmap.index_map.size_local
    broken = model.xi.x.array[:n_owned] >= final  # the pre-crack's cells
    free_area = model.mesh.comm.allreduce(cell_area[:n_owned][~broken].sum())
    mu1 = mat.first_network_modulus

    def density(xi):
        return quad(
            lambda x: mu1 / 2 * x * -law.damage_slope(x, onset, final, mat.damage_shape),
            0.0,
            xi,
            points=[onset, final],
        )[0]

    total, checked = 0.0, 0
    s_end = 1.5
    stretches = np.linspace(1.0, s_end, 3001)[1:]
    for s in stretches:
        model.w_old.x.array[:] = model.w.x.array  # the step from the last state, as advance()
        u.interpolate(lambda x, s=s: np.vstack([(1 / s - 1) * x[0], (s - 1) * x[1]]))
        model.w.x.array[np.asarray(dofs)] = u.x.array
        model.w.x.scatter_forward()
        model.accept_step()
        total += model.step_dissipation["first_network_dissipation"]
        xi = s**2 + s**-2 - 2
        if checked == 0 and onset < xi < final and density(xi) > 0.3 * density(final):
            # part way through the damage: the sum follows the integral
            assert total == pytest.approx(free_area * density(xi), rel=3e-3)
            checked += 1
    assert checked == 1
    assert s_end**2 + s_end**-2 - 2 > final  # fully damaged by the end
    assert total == pytest.approx(free_area * mu1 / 2 * (onset + final) / 2, rel=3e-3)
