"""The real integrator never lets phi grow back and keeps it non-negative.

A tiny pre-cracked bulk strip is ramped quickly to a large hold stretch and stepped with
TimeIntegrator.advance exactly as runner.run_level does. At every accepted step the phase
field at every node must satisfy 0 <= phi_new <= phi_old (to 1e-14), and some node must
actually decrease (so the check is not vacuous).
"""

import numpy as np
import pytest
from conftest import STRETCH, tiny_strip

import softfoam_app  # noqa: F401  (imports dolfinx_solver, where present, before dolfinx)
from softfoam_app.geometry.cache import build_domain
from softfoam_app.models.foam import FoamModel
from softfoam_app.solve.integrator import TimeIntegrator

STEPS = 12


@pytest.mark.parametrize("elements", ["P1P1", "P2P1"])
def test_phase_field_never_increases(tmp_path, elements):
    case = tiny_strip(
        tmp_path, {"elements": elements}, loading={"hold_stretches": [STRETCH], "ramp_time": 0.05}
    )
    model = FoamModel(build_domain(case), case)
    integrator = TimeIntegrator(model, prefix=f"irrev_{elements}_")
    model.initial_state()
    integrator.dt = case.solver.dt_initial
    load = case.loading
    dofs = model.phi_dofs
    phi0 = model.w.x.array[dofs].copy()
    assert (phi0 == 0.0).any() and phi0.max() == case.material.initial_phase

    t, total_drop, ramp_done = 0.0, 0.0, False
    for _ in range(STEPS):
        t_stop = load.max_time
        if t < load.ramp_time:
            t_stop = min(t_stop, load.ramp_time)
        phi_before = model.w.x.array[dofs].copy()
        t, dt = integrator.advance(t, STRETCH, t_stop)
        assert dt > 0
        phi_old = model.w_old.x.array[dofs]
        phi_new = model.w.x.array[dofs]
        # advance() starts from the state it was given.
        np.testing.assert_array_equal(phi_old, phi_before)
        assert np.isfinite(phi_new).all()
        increase = phi_new - phi_old
        assert increase.max() <= 1e-14, (t, increase.max(), np.argmax(increase))
        assert phi_new.min() >= -1e-14, (t, phi_new.min())
        total_drop = max(total_drop, float((phi0 - phi_new).max()))
        ramp_done = ramp_done or t >= load.ramp_time
    assert ramp_done
    assert model.top_displacement.value == pytest.approx((STRETCH - 1) * case.geometry.height / 2)
    assert integrator.stats.accepted == STEPS
    # Not vacuous: the field did drop somewhere (well beyond rounding).
    assert total_drop > 1e-3
    # The pre-broken line stays broken, and nothing exceeds the initial value.
    final = model.w.x.array[dofs]
    assert (final[phi0 == 0.0] == 0.0).all()
    assert final.max() <= case.material.initial_phase
