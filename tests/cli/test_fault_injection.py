"""Faults a real run meets, each followed by `--resume`: kill -9 at seeded random moments,
and a disk that fills during a level (a small tmpfs, where this machine may mount one).

After the last resume the folder must be as an uninterrupted run leaves it: every file
readable, the same results (history, steps, v, Gamma_0), no XDMF time listed twice, no
temporary file and no spent checkpoint left.
"""

from __future__ import annotations

import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml

CASE = Path(__file__).parents[1] / "cases" / "tiny_strip.yaml"
# One fast level with a field write (and so a checkpoint) every simulated time unit.
SETS = ["loading.hold_stretches=[2.6]", "output.field_interval=1.0"]
SEED = 20261221


def xdmf_times(path: Path) -> list[float]:
    """The times of the first series of an XDMF file, in the order listed."""
    import xml.etree.ElementTree as ET

    series = next(
        g for g in ET.parse(path).getroot().iter("Grid") if g.get("GridType") == "Collection"
    )
    return [float(g.find("Time").get("Value")) for g in series.findall("Grid")]


def _command(meshes: Path, *extra: str) -> list[str]:
    sets = [a for item in [*SETS, f"mesh.cache_dir={meshes}"] for a in ("--set", item)]
    return [sys.executable, "-m", "softfoam_app.cli", "run", str(CASE), "--quiet", *sets, *extra]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The uninterrupted run, and how long it runs once its folder exists (seconds)."""
    tmp = tmp_path_factory.mktemp("faults")
    out = tmp / "ref"
    proc = subprocess.Popen(
        _command(tmp / "meshes", "--out", str(out)), stderr=subprocess.PIPE, text=True
    )
    started = _wait_for(out / "level_00", proc)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    return tmp, out, time.monotonic() - started


def _wait_for(path: Path, proc: subprocess.Popen) -> float:
    deadline = time.monotonic() + 120
    while not path.exists():
        assert proc.poll() is None, proc.stderr.read() if proc.stderr else proc.returncode
        assert time.monotonic() < deadline, f"{path} did not appear"
        time.sleep(0.02)
    return time.monotonic()


def _wait_for_lock(out: Path, proc: subprocess.Popen) -> None:
    """Until proc holds the results folder's lock (it writes its pid into the lock file)."""
    deadline = time.monotonic() + 120
    lock = out / ".softfoam.lock"
    while not (lock.exists() and f"pid {proc.pid} " in lock.read_text()):
        assert proc.poll() is None, proc.stderr.read() if proc.stderr else proc.returncode
        assert time.monotonic() < deadline, "the run did not take its folder"
        time.sleep(0.02)


def _assert_like_reference(out: Path, ref: Path) -> None:
    summary = json.loads((out / "summary.json").read_text())
    expected = json.loads((ref / "summary.json").read_text())
    assert summary["status"] == "done", summary.get("message")
    assert summary["gamma_0"] == expected["gamma_0"] or (
        summary["gamma_0"] == pytest.approx(expected["gamma_0"], rel=1e-9)
    )
    for level, want in zip(summary["levels"], expected["levels"], strict=True):
        assert level["status"] == want["status"]
        assert level["solver"]["accepted_steps"] == want["solver"]["accepted_steps"]
        assert level["v"] == pytest.approx(want["v"], rel=1e-9)
    for name in ("history.csv", "steps.csv"):
        got = np.loadtxt(out / "level_00" / name, delimiter=",", skiprows=1)
        np.testing.assert_allclose(
            got,
            np.loadtxt(ref / "level_00" / name, delimiter=",", skiprows=1),
            rtol=1e-9,
            atol=1e-12,
        )
    times = xdmf_times(out / "level_00" / "fields.xdmf")
    assert len(times) == len(set(times)), f"an XDMF time listed twice: {times}"
    assert times == xdmf_times(ref / "level_00" / "fields.xdmf")
    with h5py.File(out / "level_00" / "fields.h5") as f:  # every dataset reads back
        assert sorted(f["Function/phi"]) == sorted(set(f["Function/phi"]))
        assert all(np.isfinite(f["Function/phi"][k][()]).all() for k in f["Function/phi"])
        assert len(f["Function/phi"]) == len(times)
    yaml.safe_load((out / "case.resolved.yaml").read_text())
    assert summary["figures_drawn"] == expected["figures_drawn"]
    for name in summary["figures_drawn"]:
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    leftovers = [
        p.name
        for p in out.rglob("*")
        if ".tmp" in p.name or p.suffix == ".prev" or p.name == "checkpoint.h5"
    ]
    assert not leftovers


def test_kill_9_at_random_moments_then_resume(reference):
    tmp, ref, seconds = reference
    out = tmp / "killed"
    rng = random.Random(SEED)
    kills = []
    for attempt in range(2):
        extra = ["--out", str(out)] if attempt == 0 else ["--resume", str(out)]
        proc = subprocess.Popen(_command(tmp / "meshes", *extra), stderr=subprocess.PIPE, text=True)
        _wait_for_lock(out, proc)  # this process has the folder: it is past its imports
        delay = rng.uniform(0.1, 0.9) * seconds
        time.sleep(delay)
        if proc.poll() is None:
            proc.send_signal(signal.SIGKILL)
        proc.communicate(timeout=300)
        kills.append((round(delay, 2), proc.returncode))
    assert any(code == -signal.SIGKILL for _, code in kills), kills
    final = subprocess.run(
        _command(tmp / "meshes", "--resume", str(out)), capture_output=True, text=True, timeout=300
    )
    assert final.returncode == 0, (kills, final.stderr)
    assert "Traceback" not in final.stderr
    _assert_like_reference(out, ref)


def test_figures_lost_to_a_kill_are_drawn_on_resume(reference):
    """A run killed while drawing its figures has status done in summary.json, but does
    not list them there: --resume draws them."""
    tmp, ref, _ = reference
    out = tmp / "figures_lost"
    shutil.copytree(ref, out)
    summary = json.loads((out / "summary.json").read_text())
    names = summary.pop("figures_drawn")
    (out / "summary.json").write_text(json.dumps(summary))
    (out / names[-1]).unlink()
    (out / "figures" / "half.tmp.png").write_bytes(b"\x89PNG")  # the one being drawn
    proc = subprocess.run(
        _command(tmp / "meshes", "--resume", str(out)), capture_output=True, text=True, timeout=300
    )
    assert proc.returncode == 0, proc.stderr
    _assert_like_reference(out, ref)


def _mount_tmpfs(where: Path, size: str) -> str | None:
    """Mount a tmpfs at where; None, or why it cannot be done here."""
    if sys.platform != "linux":
        return "tmpfs is Linux only"
    if os.geteuid() != 0:
        return "mounting a tmpfs needs root"
    if shutil.which("mount") is None:
        return "no mount command"
    where.mkdir(parents=True, exist_ok=True)
    proc = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(where)],
        capture_output=True,
        text=True,
    )
    return None if proc.returncode == 0 else f"mount -t tmpfs failed: {proc.stderr.strip()}"


def test_disk_full_during_a_level_then_resume(reference):
    tmp, ref, _ = reference
    disk = tmp / "disk"
    why = _mount_tmpfs(disk, "4m")
    if why:
        pytest.skip(f"no small file system to fill: {why}")
    try:
        # Leave 250 kB: the first checkpoint fits, the level's fields and checkpoints (two at
        # once while one replaces the other) then fill the disk.
        free = shutil.disk_usage(disk).free
        (disk / "filler").write_bytes(b"\0" * (free - 250_000))
        out = disk / "run"
        full = subprocess.run(
            _command(tmp / "meshes", "--out", str(out)), capture_output=True, text=True, timeout=300
        )
        lines = full.stderr.strip().splitlines()
        assert full.returncode == 4, full.stderr
        assert "Traceback" not in full.stderr and "Segmentation" not in full.stderr
        assert lines and lines[-1].startswith("softfoam: error: ") and "disk" in lines[-1]
        assert not [p for p in out.rglob("*") if ".tmp" in p.name]
        summary = json.loads((out / "summary.json").read_text())
        assert summary["status"] == "interrupted"
        assert "--resume" in summary["resume_command"]

        (disk / "filler").unlink()  # space freed: the same run goes on
        resumed = subprocess.run(
            _command(tmp / "meshes", "--resume", str(out)),
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert resumed.returncode == 0, resumed.stderr
        _assert_like_reference(out, ref)
    finally:
        subprocess.run(["umount", "-l", str(disk)], capture_output=True)
