"""Stopping a run cleanly and going on with it: signals, level checkpoints, --resume.

A running hold level writes level_NN/checkpoint.h5 (see checkpoint.py) at every field
write and every output.checkpoint_interval wall seconds: the fields w = (u, p, phi), the
time, the step controller (step size, cap, statistics), the level's history so far, the
next output time, the start of the hold, and the ligament ruptures. The material scatter
is a pure function of its seed and the undeformed coordinates, so it has no state to keep;
the seed is stored and checked.

SIGTERM (a batch system's time limit) and SIGINT (Ctrl-C) only raise a flag. At the next
step boundary every rank agrees on it, the level writes its checkpoint, run_case writes
summary.json with status "interrupted", and the command exits with 128 + the signal's
number, saying how to resume. A second signal stops at once (KeyboardInterrupt).
"""

from __future__ import annotations

import dataclasses
import json
import signal
import threading
from pathlib import Path

import numpy as np
import yaml
from mpi4py import MPI

from softfoam_app import log
from softfoam_app.errors import CaseError, DamagedResults
from softfoam_app.io import checkpoint

CHECKPOINT = "checkpoint.h5"
# the keys a resumed run may change: hold levels appended to a run keep its finished ones
HOLD_KEYS = ("loading.hold_stretches", "loading.hold_G")
SIGNALS = (signal.SIGTERM, signal.SIGINT)


class Interrupted(Exception):
    """A signal stopped the run at a step boundary, after its checkpoint was written."""

    def __init__(self, signum: int, level: int, t: float):
        self.signum, self.level, self.t = signum, level, t
        super().__init__(f"{signal.Signals(signum).name} at level {level}, t = {t:.6g}")

    @property
    def exit_code(self) -> int:
        return 128 + self.signum


class StopRequest:
    """Installs SIGTERM and SIGINT handlers for the duration of a with-block."""

    def __init__(self):
        self.signum = 0
        self._previous = {}

    def __enter__(self) -> StopRequest:

        if threading.current_thread() is threading.main_thread():
            for sig in SIGNALS:
                self._previous[sig] = signal.signal(sig, self._handle)
        return self

    def __exit__(self, *exc) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
        self._previous = {}

    def _handle(self, signum, frame) -> None:
        if self.signum:  # asked twice: stop now, without waiting for the step
            raise KeyboardInterrupt
        self.signum = signum
        log.warn(
            f"{signal.Signals(signum).name} received: stopping after this step with a "
            f"checkpoint (send it again to stop at once, without one)"
        )


def agree(comm: MPI.Comm, signum: int, due: bool) -> tuple[int, bool]:
    """Every rank's view of (a signal arrived, a checkpoint is due): the largest of each."""
    flags = np.array([signum, int(due)], dtype=np.int64)
    comm.Allreduce(MPI.IN_PLACE, flags, op=MPI.MAX)
    return int(flags[0]), bool(flags[1])


def save_level(folder: Path, model, integrator, tracker, state: dict) -> None:
    """Write the level's checkpoint: model.w and the state of the run around it."""
    state = {
        **state,
        "dt": integrator.dt,
        "dt_cap": integrator.dt_cap,
        "dt_last": integrator.dt_last,
        "statistics": dataclasses.asdict(integrator.stats),
        "scatter_seed": model.case.material.scatter.seed,
    }
    if tracker is not None:
        state["ruptured"] = tracker.ruptured.tolist()
        state["events"] = tracker.events
    checkpoint.save(folder / CHECKPOINT, _functions(model, integrator), state, model.mesh.comm)


def load_level(folder: Path, model, integrator, tracker) -> dict:
    """Restore what save_level wrote; returns the state."""
    from softfoam_app.solve.integrator import Statistics

    path = folder / CHECKPOINT
    state = checkpoint.load(
        path, _functions(model, integrator), model.mesh.comm, optional=("rate",)
    )
    if "rate" not in checkpoint.stored_names(path):  # written before the linear predictor
        integrator.rate.x.array[:] = 0.0
        log.info(
            f"{path}: no predictor rate in this checkpoint (an earlier version wrote "
            f"it); the first step resumed starts from the constant guess"
        )
    if state["scatter_seed"] != model.case.material.scatter.seed:
        raise CaseError(
            f"{path}: written with material.scatter.seed = "
            f"{state['scatter_seed']}, the case has "
            f"{model.case.material.scatter.seed}"
        )
    model.w_old.x.array[:] = model.w.x.array
    integrator.dt, integrator.dt_cap = state["dt"], state["dt_cap"]
    # None (the first step's backward Euler, no error estimate) in an earlier checkpoint
    integrator.dt_last = state.get("dt_last")
    integrator.stats = Statistics(**state["statistics"])
    if tracker is not None:
        tracker.ruptured[:] = np.asarray(state["ruptured"], dtype=bool)
        tracker.events = list(state["events"])
    return state


def _functions(model, integrator) -> dict:
    """The fields a checkpoint holds: w, the predictor's rate, and a model's history
    variables where it has any (model.checkpoint_functions(), a dict name -> Function)."""
    extra = model.checkpoint_functions() if hasattr(model, "checkpoint_functions") else {}
    return {"w": model.w, "rate": integrator.rate, **extra}


def previous_run(folder: Path, case) -> dict:
    """The summary of the run to resume in folder, after checking it is this case's.

    Raises CaseError (before any meshing) when folder holds no run or another case's.
    """

    resolved = folder / "case.resolved.yaml"
    if not resolved.is_file():
        raise CaseError(
            f"--resume {folder}: no case.resolved.yaml there; not a results folder of softfoam run"
        )
    fresh = (
        "this folder cannot be resumed; run the case again into a new folder (--out) "
        "or remove this one"
    )
    try:
        before = yaml.safe_load(resolved.read_text())
    except (OSError, ValueError, yaml.YAMLError) as exc:
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise DamagedResults(
            f"--resume {folder}: case.resolved.yaml is damaged ({problem}); {fresh}"
        ) from None
    if not isinstance(before, dict) or not isinstance(before.get("loading"), dict):
        raise DamagedResults(
            f"--resume {folder}: case.resolved.yaml is damaged (not the "
            f"resolved case softfoam run writes); {fresh}"
        )
    now = case.model_dump(mode="json")
    changed = sorted(set(_differences(before, now)) - set(HOLD_KEYS))
    if changed:
        raise CaseError(
            f"--resume {folder}: the case differs from the one that run used, at "
            f"{', '.join(changed[:8])}; resume with the same case file and --set "
            f"options (only hold levels may be added: {', '.join(HOLD_KEYS)}; "
            f"compare {resolved})"
        )
    if before != now and not _appended(before, now):
        key = _hold_key(before)
        raise CaseError(
            f"--resume {folder}: loading.{key} {now['loading'].get(key)} does not "
            f"begin with the run's {before['loading'][key]}; new hold levels can "
            f"only be appended to the list"
        )
    path = folder / "summary.json"
    if not path.is_file():  # stopped before the first level finished
        return {"levels": [], "status": "interrupted"}
    try:
        summary = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise DamagedResults(
            f"--resume {folder}: summary.json is damaged ({exc}); {fresh}"
        ) from None
    if not isinstance(summary, dict) or not isinstance(summary.get("levels", []), list):
        raise DamagedResults(
            f"--resume {folder}: summary.json is damaged (not a summary of softfoam run); {fresh}"
        )
    summary.setdefault("levels", [])
    return summary


def check_levels(folder: Path, previous: dict, stretches: list[float]) -> None:
    """The finished levels must be the first hold levels of the case resumed: levels may be
    appended to a run (each is its own simulation from the undeformed state), not changed."""
    done = [level["stretch"] for level in previous["levels"]]
    if done != list(stretches[: len(done)]):
        raise CaseError(
            f"--resume {folder}: its finished levels {done} are not the first "
            f"hold levels of this case {list(stretches)}; new hold levels can "
            f"only be appended to the list"
        )


def only_levels_added(folder: Path, case) -> dict | None:
    """The summary of folder's run when it is a finished-levels run of case with fewer hold
    levels, all of them case's first (previous_run accepts it), so that resuming it runs
    only the levels added; None otherwise."""
    if not (folder / "summary.json").is_file():
        return None
    try:
        previous = previous_run(folder, case)
    except CaseError:
        return None
    before = previous.get("case")
    added = (
        before is not None
        and before != case.model_dump(mode="json")
        and len(previous["levels"]) == len(before["loading"][_hold_key(before)])
    )
    return previous if added else None


def _hold_key(resolved: dict) -> str:
    return "hold_G" if resolved["loading"].get("hold_G") else "hold_stretches"


def _appended(before: dict, now: dict) -> bool:
    """now's hold levels are before's with more after them (and nothing else differs)."""
    key = _hold_key(before)
    old, new = list(before["loading"][key]), list(now["loading"].get(key) or [])
    return len(new) > len(old) and new[: len(old)] == old


def _differences(a, b, prefix: str = "") -> list[str]:
    if isinstance(a, dict) and isinstance(b, dict):
        keys = set(a) | set(b)
        return [d for k in keys for d in _differences(a.get(k), b.get(k), f"{prefix}{k}.")]
    return [] if a == b else [prefix.rstrip(".")]
