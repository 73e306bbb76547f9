"""benchmarks/snes_cycles.py on a synthetic SNES log: each failed solve classed by its norms."""

from benchmarks import snes_cycles

LOG = """\
  0 SNES Function norm 1.0e-02
  1 SNES Function norm 1.0e-05
  2 SNES Function norm 1.0e-09
  Nonlinear softfoam_ solve converged due to CONVERGED_FNORM_RELATIVE iterations 2
  0 SNES Function norm 1.2e-02
  1 SNES Function norm 1.0e-04
{cycle}
  Nonlinear softfoam_ solve did not converge due to DIVERGED_MAX_IT iterations 12
  0 SNES Function norm 2.0e-02
  1 SNES Function norm 3.0e-01
  Nonlinear softfoam_ solve did not converge due to DIVERGED_FUNCTION_NANORINF iterations 1
  0 SNES Function norm 5.0e-02
{falling}
  Nonlinear softfoam_ solve did not converge due to DIVERGED_MAX_IT iterations 12
"""


def _log(tmp_path):
    cycle = "\n".join(
        f"  {i} SNES Function norm {5.3e-05 if i % 2 else 2.6e-05:.3e}" for i in range(2, 13)
    )
    falling = "\n".join(f"  {i} SNES Function norm {0.5**i:.3e}" for i in range(1, 13))
    path = tmp_path / "run.log"
    path.write_text(LOG.format(cycle=cycle, falling=falling))
    return path


def test_failed_solves_are_classed_by_their_norms(tmp_path, capsys):
    result = snes_cycles.main([str(_log(tmp_path)), "--json", str(tmp_path / "out.json")])
    assert result["solves"] == 4
    assert result["failed"] == 3
    assert result["kinds"] == {"two_cycle": 1, "not_a_number": 1, "other": 1}
    assert [f["kind"] for f in result["failures"]] == ["two_cycle", "not_a_number", "other"]
    assert (tmp_path / "out.json").exists()
    assert "4 solves, 3 failed" in capsys.readouterr().out


def test_a_two_cycle_needs_two_values_each_repeated():
    assert snes_cycles.two_cycle([1.0, 2.0, 1.0, 2.0, 1.0, 2.0])
    assert not snes_cycles.two_cycle([1.0, 1.0, 1.0, 1.0, 1.0, 1.0])  # stalled, not a cycle
    assert not snes_cycles.two_cycle([1.0, 2.0, 1.1, 2.0, 1.0, 2.0])  # 10 % apart
    assert not snes_cycles.two_cycle([1.0, 2.0, 1.0])  # too short to tell
