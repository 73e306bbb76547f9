"""The magnet-chain scene against closed forms that follow from the cell law s(lambda) alone.

The references here are written independently of the scene's solver: the cell law, its
trough (ds/dlambda = 0), the stretch at which one open cell is back at the contact attraction
16, the uniform-branch relation Lambda = 1 + (M/N)(lambda - 1) (Eq. 4.7), and the energy
released at each jump, U(lambda) being the antiderivative of s. The scene integrates the loop
area as the path integral of s dLambda over its computed path; the reference sums the stored
energy dropped at the jumps. They agree only if the path is the right one.
"""

import json
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

from softfoam_app.scenes import magnet_chain
from softfoam_app.scenes.magnet_chain import CASE, equilibrium_path

ALPHA = 0.57


def s(x, alpha=ALPHA):
    return (x - 0.5) ** -4 + alpha * (x - x**-2)


def energy(x, alpha=ALPHA):  # U(lambda) = int_1^lambda s, by quadrature: independent of the scene
    return quad(lambda y: s(y, alpha), 1.0, x, limit=200)[0]


def trough(alpha=ALPHA):
    return brentq(lambda x: -4 * (x - 0.5) ** -5 + alpha * (1 + 2 * x**-3), 1.0 + 1e-9, 50.0)


def reopen(alpha=ALPHA):  # the rising root of s = 16: one open cell back at contact force
    return brentq(lambda x: s(x, alpha) - 16.0, trough(alpha), 16.0 / alpha + 2.0)


def case(cells, **loading):
    return CASE.model_validate(
        {
            "scene": "magnet_chain",
            "chain": {"cells": cells},
            "loading": {"max_stretch": 30.0, "steps": 1500, **loading},
        }
    )


def test_cell_law_trough_and_peak():
    lam_m = trough()
    assert 1.8 < lam_m < 2.0  # the source's Fig. 4.5: the minimum near strain 0.9
    assert magnet_chain.trough_stretch(ALPHA) == pytest.approx(lam_m, rel=1e-10)
    assert float(magnet_chain.cell_stress(1.0, ALPHA)) == 16.0  # Eq. 4.8: contact attraction
    x = np.linspace(1.0, 40.0, 20001)  # no interior maximum: 16 at contact is the branch peak
    inside = s(x)[x < reopen()]
    assert inside.max() == pytest.approx(16.0) and np.argmax(inside) == 0
    assert float(magnet_chain.cell_energy(7.3, ALPHA)) == pytest.approx(energy(7.3), rel=1e-10)


@pytest.mark.parametrize("cells", [1, 5, 20])
def test_jump_stretches_troughs_and_loop_area(cells):
    case_ = case(cells)
    path = equilibrium_path(case_.chain, case_.loading)
    lam_m, lam_star, n = trough(), reopen(), cells
    # loading: the M-th open link reopens the next at Lambda_M = 1 + M (lambda* - 1) / N,
    # where the stress drops from 16 to s((M lambda* + 1) / (M + 1))
    opens = path["opens"][1:]
    assert len(opens) == n - 1
    for m, event in enumerate(opens, start=1):
        assert event["stretch"] == pytest.approx(1 + m * (lam_star - 1) / n, rel=1e-9)
        assert event["stress"] == pytest.approx(16.0, rel=1e-12)
        assert event["stress_after"] == pytest.approx(s((m * lam_star + 1) / (m + 1)), rel=1e-8)
    # unloading: with M open the uniform branch ends at its trough, Lambda = 1 + M (lambda_m - 1)/N
    closes = path["closes"]
    assert [c["open_after"] for c in closes] == list(range(n - 1, 0, -1))
    for event in closes:
        m = event["open_after"] + 1
        assert event["stretch"] == pytest.approx(1 + m * (lam_m - 1) / n, rel=1e-9)
        assert event["stress"] == pytest.approx(s(lam_m), rel=1e-9)
        assert event["stress_after"] == pytest.approx(s((m * lam_m - 1) / (m - 1)), rel=1e-8)
    # loop area = the stored energy dropped at every jump (no external work at fixed Lambda)
    released = sum(
        m * energy(lam_star) - (m + 1) * energy((m * lam_star + 1) / (m + 1)) for m in range(1, n)
    )
    released += sum(
        m * energy(lam_m) - (m - 1) * energy((m * lam_m - 1) / (m - 1)) for m in range(2, n + 1)
    )
    released /= n
    stretch, stress = path["stretch"], path["stress"]
    loop = float(np.sum(0.5 * (stress[1:] + stress[:-1]) * np.diff(stretch)))
    if n == 1:
        assert abs(loop) < 1e-9  # one cell under displacement control: reversible
    else:
        assert released > 1.0
        assert loop == pytest.approx(released, rel=2e-4)


def test_scatter_opens_the_weakest_first_and_peaks_rise():
    case_ = CASE.model_validate(
        {
            "scene": "magnet_chain",
            "chain": {"cells": 12, "strength_scatter": 0.2, "seed": 3},
            "loading": {"steps": 400},
        }
    )
    path = equilibrium_path(case_.chain, case_.loading)
    peaks = [e["stress"] for e in path["opens"]]
    assert peaks == sorted(peaks) and len(peaks) == 12  # the rising plateau of the source
    assert peaks == pytest.approx(sorted(16.0 * path["strengths"]), rel=1e-12)


def test_softfoam_run_end_to_end(tmp_path):
    from softfoam_app.cli import main

    case_file = Path(__file__).parents[2] / "cases" / "magnet_chain.yaml"
    assert main(["run", str(case_file), "--out", str(tmp_path / "mc")]) == 0
    summary = json.loads((tmp_path / "mc" / "summary.json").read_text())
    assert summary["status"] == "done" and summary["scene"] == "magnet_chain"
    assert summary["all_open"] and len(summary["opening_stretches"]) == 19
    assert summary["loop_area"] > 0 and 0 < summary["dissipated_fraction"] < 1
    for figure in summary["figures"]:
        assert (tmp_path / "mc" / figure["file"]).stat().st_size > 1000


def test_bad_values_name_the_key(tmp_path):
    from softfoam_app.case.loading import load_case
    from softfoam_app.errors import CaseError

    bad = tmp_path / "bad.yaml"
    bad.write_text("scene: magnet_chain\nchain:\n  cells: 0\n  alpha: 50\nloading: {steps: 3}\n")
    with pytest.raises(CaseError) as info:
        load_case(bad)
    text = str(info.value)
    assert "chain.cells" in text and "chain.alpha" in text and "loading.steps" in text
