"""solver.strategy = staggered: alternate minimisation against the monolithic solve.

Both strategies solve the same residual at each step; a converged alternation is a
solution of the coupled problem, so with a tight staggered_tolerance the two must agree
step by step (to a few times that tolerance). The intact uniaxial state must be exact, and
the statistics must count alternations and linear solves.

The tests marked mpi pass under `mpiexec -n 2 python -m mpi4py -m pytest -m mpi FILE`.
"""

import numpy as np
import pytest
from conftest import STEPS, STRETCH, fixed_steps, intact_case, solve_intact, tiny_strip

import softfoam_app  # noqa: F401  (imports dolfinx_solver, where present, before dolfinx)
from softfoam_app.geometry.cache import build_domain
from softfoam_app.models.foam import FoamModel
from softfoam_app.solve.integrator import FailureDetected, TimeIntegrator


@pytest.mark.mpi
def test_staggered_matches_monolithic(tmp_path):
    mono_model, mono, phi_mono = fixed_steps(tiny_strip(tmp_path, {}), "stag_mono_")
    tol = 1e-9
    stag_model, stag, phi_stag = fixed_steps(
        tiny_strip(tmp_path, {"strategy": "staggered", "staggered_tolerance": tol}), "stag_alt_"
    )
    drops = [float((phi_mono[0] - h).max()) for h in phi_mono]
    assert drops[-1] > 1e-3  # the damage moved: the comparison is not vacuous
    for k, (a, b) in enumerate(zip(phi_mono, phi_stag)):
        # A few alternations' worth of the tolerance (the contraction is slow near the tip)
        np.testing.assert_allclose(b, a, atol=1e-6, err_msg=f"step {k}")
    np.testing.assert_allclose(stag_model.w.x.array, mono_model.w.x.array, atol=1e-5)
    s, m = stag.stats.as_dict(), mono.stats.as_dict()
    assert m["alternate_iterations"] == 0
    assert s["alternate_iterations"] >= STEPS
    # Two SNES solves per alternation, every Newton iteration one linear solve / LU.
    assert s["linear_solves"] == s["newton_iterations"] >= 2 * s["alternate_iterations"]
    assert s["lu_factorisations"] == s["linear_solves"]
    assert s["linear_solves"] > m["linear_solves"]


@pytest.mark.mpi
def test_too_few_alternations_are_reported(tmp_path):
    case = tiny_strip(
        tmp_path, {"strategy": "staggered", "staggered_max_iterations": 1, "on_failure": "warn"}
    )
    model = FoamModel(build_domain(case), case)
    integrator = TimeIntegrator(model, prefix="stag_few_")
    model.initial_state()
    t = 0.0
    for _ in range(4):
        t, _ = integrator.advance(t, STRETCH, 10.0)
    stats = integrator.stats.as_dict()
    assert (
        stats["alternate_iterations"]
        == stats["accepted_steps"] + stats["rejected_steps"] - stats["rejected_not_converged"]
    )
    assert stats["staggered_unconverged_steps"] > 0
    failure = stats["failures"]["staggered_unconverged"]
    assert failure["count"] == stats["staggered_unconverged_steps"]
    assert "staggered alternation stopped after 1 iterations" in failure["message"]

    # on_failure = stop (the default): the level ends at the first such step.
    case = tiny_strip(tmp_path, {"strategy": "staggered", "staggered_max_iterations": 1})
    model = FoamModel(build_domain(case), case)
    integrator = TimeIntegrator(model, prefix="stag_few_stop_")
    model.initial_state()
    with pytest.raises(FailureDetected, match="staggered alternation"):
        t = 0.0
        for _ in range(4):
            t, _ = integrator.advance(t, STRETCH, 10.0)


@pytest.mark.mpi
def test_staggered_intact_uniaxial_is_exact(tmp_path):

    from softfoam_app.materials import closed_form

    case = intact_case(tmp_path, {"strategy": "staggered"})
    model, integrator = solve_intact(case, "stag_intact_")
    exact = closed_form.uniaxial_state(1.5, case.material.shear_modulus, case.material.bulk_modulus)
    energy = model.assemble_scalar(model.strain_energy_form)
    area = case.geometry.length * case.geometry.height
    assert energy / area == pytest.approx(exact["energy_density"], rel=1e-7)
    # phi = 1 does not move: one alternation a step suffices.
    assert integrator.stats.alternate_iterations == 6


def _advance(case, prefix, t_end=1.5):
    """integrator.advance (step control on) from t = 0 to t_end; (model, integrator)."""
    model = FoamModel(build_domain(case), case)
    integrator = TimeIntegrator(model, prefix=prefix)
    model.initial_state()
    t = 0.0
    while t < t_end - 1e-12:
        t, _ = integrator.advance(t, STRETCH, t_end)
    return model, integrator


def test_linear_predictor_starts_from_the_last_rate(tmp_path):
    """solver.predictor linear: Newton starts at w_n + dt (w_n - w_n-1)/dt_n, constant at
    w_n; both converge to the same states, the linear one in fewer Newton iterations."""
    lin_model, lin = _advance(tiny_strip(tmp_path, {}), "pred_lin_")
    const_model, const = _advance(tiny_strip(tmp_path, {"predictor": "constant"}), "pred_const_")
    # The guess it builds is exactly the extrapolation of the last accepted step.
    w_n = lin_model.w.x.array.copy()
    lin_model.w_old.x.array[:] = w_n
    lin._predict(0.3)
    np.testing.assert_array_equal(lin_model.w.x.array, w_n + 0.3 * lin.rate.x.array)
    assert np.abs(lin.rate.x.array).max() > 0
    const_model.w_old.x.array[:] = const_model.w.x.array
    before = const_model.w.x.array.copy()
    const._predict(0.3)
    np.testing.assert_array_equal(const_model.w.x.array, before)
    # Same physics: the damage the two reach agrees to the step control's resolution.
    phi_lin, phi_const = w_n[lin_model.phi_dofs], before[const_model.phi_dofs]
    assert float(phi_const.min()) < 0.9  # the crack moved
    assert np.abs(phi_lin - phi_const).max() < 1e-3  # 2e-5 measured
    assert (
        lin.stats.newton_iterations / lin.stats.accepted
        < const.stats.newton_iterations / const.stats.accepted
    )
