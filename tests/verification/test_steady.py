"""The steady-state scene (softfoam_app/steady.py) on the small strip of
tests/cases/steady_strip.yaml (band 0.5 r, about 2.4k dofs), against:

- a time-stepping run on the same mesh at one hold stretch: G at the speed it measured;
- its own energy balance: G = W_eff H equals what the wake keeps plus what was dissipated
  on the way, per unit crack advance, and the far-ahead column holds W_eff H;
- its two modes: G given returns the speed at which the speed-given solve found that G;
- the v -> 0 limit: G approaches the wake's energy (the 2D crack profile), which lies
  above the 1D closed form 2.0268 by the band excess of this mesh and converges to it
  with h (benchmarks/steady_gamma0.py; docs/steady_state.md);
and the cases that have no steady state stop with one clear message.
"""

import json
import subprocess
from pathlib import Path

import pytest
from conftest import set_args, softfoam

import softfoam_app  # noqa: F401  (dolfinx_solver before dolfinx)
from softfoam_app.case.loading import case_from_dict, load_case
from softfoam_app.errors import CaseError

CASE = Path(__file__).parents[1] / "cases" / "steady_strip.yaml"
GAMMA_BULK = 2.0268
# The time-stepping level the speeds are checked at (BDF2, small damage steps: its crack
# speed is within about 1 % of the time-converged one; docs/steady_state.md).
TS_STRETCH = 2.3
TS_SOLVER = [
    "solver.time_scheme=bdf2",
    "solver.damage_increment=0.03",
    "solver.dt_max=0.1",
    "solver.target_iterations=4",
]


def steady_case(tmp_path, *overrides):
    return load_case(CASE, [f"mesh.cache_dir={tmp_path / 'meshes'}", *overrides])


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("steady")


@pytest.fixture(scope="module")
def time_stepped(cache):
    """One time-stepping level on the same mesh (the steady section removed)."""
    from softfoam_app.runner import run_case

    case = steady_case(
        cache,
        "steady=null",
        f"loading.hold_stretches=[{TS_STRETCH}]",
        "loading.ramp_time=0.5",
        "loading.max_time=200",
        "loading.stop_before_end=4",
        "loading.arrest_time=20",
        *TS_SOLVER,
    )
    summary = run_case(case, str(cache / "ts"), progress=False)
    level = summary["levels"][0]
    assert level["status"] == "steady", level
    return level


@pytest.fixture(scope="module")
def steady_points(cache, time_stepped):
    from softfoam_app.steady import solve_points

    case = steady_case(cache, f"steady.speeds=[2.44, {time_stepped['v']}, 0.01]")
    return {round(p["v"], 6): p for p in solve_points(case)["points"]}


@pytest.mark.slow
def test_G_at_the_time_stepped_speed(cache, time_stepped, steady_points):
    from softfoam_app.steady import solve_points

    point = steady_points[round(time_stepped["v"], 6)]
    # Measured 2026-12-22 (h = 0.5 r): SUPG 0.42 % below time stepping at v = 0.589;
    # plain Galerkin 1.10 % below (it loses part of the tip's streamwise dissipation;
    # docs/steady_state.md, "Against time stepping").
    assert point["G"] == pytest.approx(time_stepped["G"], rel=0.005)
    case = steady_case(cache, f"steady.speeds=[{time_stepped['v']}]", "steady.streamwise=galerkin")
    (galerkin,) = solve_points(case)["points"]
    assert galerkin["G"] < point["G"] < time_stepped["G"]
    assert galerkin["G"] == pytest.approx(time_stepped["G"], rel=0.02)


@pytest.mark.slow
def test_energy_balance(steady_points):
    for point in steady_points.values():
        assert point["ahead_column_energy"] == pytest.approx(point["G"], rel=2e-3)
        # wake energy + dissipation / v (SUPG): 0.48 % above G at v = 0.01, 0.78 % at
        # 0.59, 1.35 % at 2.44 (Galerkin: 0.5, 1.4, 3.8 %)
        assert point["G_balance"] == pytest.approx(point["G"], rel=0.007 + 0.003 * point["v"])


@pytest.mark.slow
def test_slow_limit_is_the_wake_energy(steady_points):
    slow = steady_points[0.01]
    wake = slow["wake_crack_energy"] + slow["wake_strain_energy"]
    assert slow["kinetic_dissipation_per_v"] < 0.01
    assert slow["G"] == pytest.approx(wake, rel=5e-3)
    # above the 1D closed form by this mesh's band excess (h = 0.5 r), and G rises with v
    assert 1.0 < slow["wake_crack_energy"] / GAMMA_BULK < 1.25
    speeds = sorted(steady_points)
    assert all(steady_points[a]["G"] < steady_points[b]["G"] for a, b in zip(speeds, speeds[1:]))


@pytest.mark.slow
def test_G_given_returns_the_speed(cache, steady_points):
    from softfoam_app.steady import solve_points

    fast = steady_points[2.44]
    case = steady_case(cache, "steady.speeds=null", f"steady.hold_G=[{fast['G']}]")
    (point,) = solve_points(case)["points"]
    assert point["v"] == pytest.approx(2.44, rel=1e-4)


@pytest.mark.slow
def test_below_the_arrest_threshold_stops_with_a_message(tmp_path):
    from softfoam_app.solve.steady import NoSteadyState
    from softfoam_app.steady import solve_points

    case = steady_case(tmp_path, "steady.speeds=null", "steady.hold_G=[1.5]")
    with pytest.raises(NoSteadyState, match="below the arrest threshold"):
        solve_points(case)


def _case_dict(**changes):
    import yaml

    data = yaml.safe_load(CASE.read_text())
    for key, value in changes.items():
        data[key] = value
    return data


def test_lattice_is_rejected_before_meshing():
    data = _case_dict(
        geometry={"kind": "honeycomb_zigzag", "ligament_length": 4.2, "cells_x": 6, "cells_y": 4}
    )
    with pytest.raises(CaseError, match="no steady state in the tip's frame"):
        case_from_dict(data, "lattice.yaml")


def test_scatter_and_modes_are_checked():
    data = _case_dict(material={"scatter": {"relative_std": 0.01}})
    with pytest.raises(CaseError, match="relative_std must be 0"):
        case_from_dict(data, "scatter.yaml")
    data = _case_dict(steady={"speeds": [1.0], "hold_G": [3.0]})
    with pytest.raises(CaseError, match="either speeds or hold_G"):
        case_from_dict(data, "both.yaml")


@pytest.mark.slow
def test_cli_run_writes_the_summary(tmp_path):
    out = tmp_path / "res"
    cmd = softfoam(
        "run", CASE, "--out", out, "--quiet", *set_args(f"mesh.cache_dir={tmp_path / 'meshes'}")
    )
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "done" and summary["scene"] == "steady"
    assert summary["v"] == sorted(summary["v"], reverse=True)  # fast to slow
    assert len(summary["G"]) == 3 and summary["continuation"]["points"] == 3
    assert summary["continuation"]["newton_iterations"] > 0
    for point in summary["points"]:
        assert point["newton_iterations"] >= 1 and point["cell_peclet"] < 1
    # the strip's own v -> 0 value (its wake column), below the 1D profile; this mesh's
    # band excess (h = 0.5 r) keeps every G above it
    limit = summary["strip_limit"]
    assert summary["gamma_bulk_analytic"] == pytest.approx(GAMMA_BULK, rel=1e-4)
    assert 0.95 * GAMMA_BULK < limit["gamma_0"] < GAMMA_BULK
    assert min(summary["G"]) > limit["gamma_0"]
    # G(v) drawn at the end, and again from summary.json by `softfoam plot` and `report`
    figure = out / "figures" / "G_v.png"
    assert figure.is_file()
    figure.unlink()
    for command in ("plot", "report"):
        proc = subprocess.run(softfoam(command, out), capture_output=True, text=True, timeout=120)
        assert proc.returncode == 0, proc.stderr
    assert figure.is_file() and "wake column" in proc.stdout


@pytest.mark.slow
def test_cli_reports_a_missing_steady_state_in_one_line(tmp_path):
    sets = set_args(
        f"mesh.cache_dir={tmp_path / 'meshes'}", "steady.speeds=null", "steady.hold_G=[1.5]"
    )
    cmd = softfoam("run", CASE, "--quiet", "--out", tmp_path / "res", *sets)
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 2
    lines = [ln for ln in proc.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and "below the arrest threshold" in lines[0], proc.stderr
