"""One case: mesh -> model -> integrator -> measurements -> results folder.

Every hold level is its own simulation from the undeformed state. summary.json is
rewritten after each level, so a run that stops keeps every level it finished.
"""

from __future__ import annotations

import gc
import math
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from mpi4py import MPI

from softfoam_app import log
from softfoam_app.case.geometry import is_lattice
from softfoam_app.case.schema import Case
from softfoam_app.errors import SoftfoamError
from softfoam_app.geometry.cache import build_domain
from softfoam_app.geometry.lattice_layout import band_start, cell_size
from softfoam_app.io import restart, results
from softfoam_app.io.checkpoint import readable
from softfoam_app.io.plots import plot_results
from softfoam_app.io.progress import Progress
from softfoam_app.io.restart import StopRequest
from softfoam_app.io.results import results_dir
from softfoam_app.measure import crack
from softfoam_app.measure.crack import front_events
from softfoam_app.measure.effective import (
    effective_energies_at,
    hold_levels,
    mirror_cell_caveat,
)
from softfoam_app.measure.homogenise import fit_for_case
from softfoam_app.measure.ruptures import RuptureTracker
from softfoam_app.measure.solid_fraction import lattice_report
from softfoam_app.models import StripModel, make_model
from softfoam_app.solve.integrator import StepTooSmall, TimeIntegrator
from softfoam_app.solve.treadmill import Treadmill
from softfoam_app.steady import run_steady

# Lattices whose reduced strip (geometry.resolved_rows) has been validated against the
# resolved one (docs/theory/reduced_strip.md).
VALIDATED_REDUCED = ("honeycomb_zigzag",)
# A treadmill's reduced band must start at least this fraction of the strip's height
# behind the pre-crack's tip, and the strip reach this far ahead of it, for the strips it
# is validated on (docs/theory/reduced_strip.md, "A treadmill").
TREADMILL_BEHIND = 0.28
TREADMILL_AHEAD = 0.5

# level_NN/history.csv, a row per accepted step: the time, the tip, the crack band's and
# the strain energy, and the energy the viscous stress and the phase kinetics have
# dissipated since the level began (time integrals of their power over the steps); a
# model with a dissipation of its own adds its column (the DN gel: first_network_dissipation,
# what its 1st network dissipated).
HISTORY_COLUMNS = (
    "t",
    "tip",
    "crack_energy",
    "strain_energy",
    "viscous_dissipation",
    "kinetic_dissipation",
)


@dataclass
class LevelControl:
    """What a level needs besides the physics: its index, stopping, checkpoints, progress."""

    index: int = 0
    stop: StopRequest | None = None
    progress: Progress | None = None
    resume: bool = False  # go on from the level's checkpoint.h5
    resumed_from: dict | None = field(default=None, init=False)


def resume_hint(command: str, folder) -> str:
    """The command that goes on with a stopped run: command --resume folder, or, for a sweep
    point, the sweep itself (run again, it resumes its stopped point)."""
    if command.startswith("softfoam sweep"):
        return command
    return f"{command} --resume {folder}"


def run_level(
    model: StripModel,
    integrator: TimeIntegrator,
    stretch: float,
    folder: Path,
    w_eff: float,
    tracker: RuptureTracker | None = None,
    control: LevelControl | None = None,
    treadmill: Treadmill | None = None,
) -> dict:
    """Ramp to stretch, hold, track the tip until it nears the far end or arrests.

    Writes a checkpoint at every field write and every output.checkpoint_interval wall
    seconds; raises restart.Interrupted at the first step boundary after a signal.
    """
    control = control or LevelControl()
    case = model.case
    load, geo = case.loading, case.geometry
    comm = model.mesh.comm
    model.initial_state()
    integrator.reset()
    if tracker:
        tracker.reset()
    if treadmill:
        treadmill.reset(model, tracker)
    own = tuple(getattr(model, "step_dissipation", {}))  # a model's own dissipations
    columns = (*HISTORY_COLUMNS, *own)
    history = {name: [] for name in columns}
    end = geo.length - load.stop_before_end
    if tracker:  # a lattice's crack has reached the end when its last ligament broke
        end = min(end, tracker.last_on_crack_line())
    if treadmill:
        end = path_end(case)
    t, next_output, status, message = 0.0, 0.0, "max_time", None
    hold_start = None  # index of the first record of the hold
    far_field = None  # the strip's own G ahead of the crack at the end of the ramp
    if control.resume:
        state = restart.load_level(folder, model, integrator, tracker)
        t, next_output, hold_start = state["t"], state["next_output"], state["hold_start"]
        far_field = state.get("far_field_G")
        if state.get("far_field_window"):
            model.far_field_window = tuple(state["far_field_window"])
        history = state["history"]
        if treadmill:
            treadmill.restore(state["treadmill"], model, tracker)
        for name in columns:  # a checkpoint written before a column existed
            history.setdefault(name, [float("nan")] * len(history["t"]))
        attempts = results.read_columns(folder / "steps.csv", integrator.attempts)
        if state.get("attempts") is not None:  # rows written after the checkpoint: again
            attempts = {k: v[: state["attempts"]] for k, v in attempts.items()}
        integrator.attempts = attempts
        control.resumed_from = {"t": t, "wall_seconds": state["wall_seconds"]}
    prior_wall = control.resumed_from["wall_seconds"] if control.resumed_from else 0.0
    started = time.perf_counter()
    writer = (
        results.FieldWriter(
            folder / "fields.xdmf",
            model,
            append=control.resume,
            resume_time=t if control.resume else None,
        )
        if case.output.fields
        else None
    )

    def record(t: float, dt: float = 0.0) -> float:
        if tracker:
            tracker.update(t)
            tip = tracker.tip()
        else:
            tip = crack.crack_tip(*model.crack_line(), load.tip_threshold)
        history["t"].append(t)
        history["tip"].append(max(tip, geo.precrack_length))
        for name in ("crack_energy", "strain_energy"):  # a treadmill's jumps added back
            offset = treadmill.offsets[name] if treadmill else 0.0
            history[name].append(model.assemble_scalar(getattr(model, f"{name}_form")) + offset)
        spent = {  # this step's, from the time integrals of the powers and the model's own
            **{name: dt * model.assemble_scalar(f) for name, f in model.dissipation_forms.items()},
            **{name: model.step_dissipation[name] if dt > 0 else 0.0 for name in own},
        }
        for name, value in spent.items():
            history[name].append((history[name][-1] if history[name] else 0.0) + value)
        return tip

    def save() -> None:
        # The tables first, then the checkpoint: a run killed between the two resumes from
        # the earlier checkpoint and cuts steps.csv back to the rows that one counted.
        results.write_history(folder / "history.csv", history, comm)
        results.write_history(folder / "steps.csv", integrator.attempts, comm)
        restart.save_level(
            folder,
            model,
            integrator,
            tracker,
            {
                "level": control.index,
                "stretch": stretch,
                "t": t,
                "next_output": next_output,
                "hold_start": hold_start,
                "far_field_G": far_field,
                "far_field_window": list(model.far_field_window or []),
                "history": history,
                "attempts": len(next(iter(integrator.attempts.values()), [])),
                "wall_seconds": prior_wall + time.perf_counter() - started,
                **({"treadmill": treadmill.state()} if treadmill else {}),
            },
        )

    if not control.resume:
        record(0.0)
        if writer:
            writer.write(0.0)
            next_output = case.output.field_interval
    if control.progress:
        control.progress.start_level(
            control.index,
            stretch,
            geo.precrack_length,
            end,
            load.max_time,
            integrator.stats.newton_iterations,
        )
    last_checkpoint = time.perf_counter()
    while t < load.max_time - 1e-12:
        t_stop = min(load.max_time, next_output if writer else load.max_time)
        if t < load.ramp_time:
            t_stop = min(t_stop, load.ramp_time)
        try:
            t, dt = integrator.advance(t, stretch, t_stop)
        except StepTooSmall as exc:
            status, message = "solver_failed", str(exc)
            break
        start = time.perf_counter()
        tip = record(t, dt)
        integrator.stats.add_time("measure", time.perf_counter() - start)
        wrote = False
        if writer and t >= next_output - 1e-12:
            start = time.perf_counter()
            writer.write(t)
            next_output += case.output.field_interval
            wrote = True
            integrator.stats.add_time("output", time.perf_counter() - start)
        if tip >= end:
            status = "reached_end"
            break
        if hold_start is None and t >= load.ramp_time:
            hold_start = len(history["t"]) - 1
            far_field = model.far_field_G(tip)
        while treadmill and hold_start is not None and treadmill.due(tracker):
            start = time.perf_counter()
            treadmill.shift(model, integrator, tracker)
            integrator.stats.add_time("treadmill", time.perf_counter() - start)
        if hold_start is not None and crack.arrested(
            history["t"][hold_start:],
            history["tip"][hold_start:],
            load.arrest_time,
            load.arrest_distance,
        ):
            status = arrest_status(case, tracker, tip)
            break
        if control.progress:
            control.progress.step(
                t,
                dt,
                integrator.stats.newton_iterations,
                tip,
                len(tracker.events) if tracker else None,
            )
        due = time.perf_counter() - last_checkpoint >= case.output.checkpoint_interval
        signum, due = restart.agree(comm, control.stop.signum if control.stop else 0, due or wrote)
        if due or signum:
            start = time.perf_counter()
            save()
            last_checkpoint = time.perf_counter()
            integrator.stats.add_time("checkpoint", last_checkpoint - start)
        if signum:
            if writer:
                writer.close()
            raise restart.Interrupted(signum, control.index, t)
    if writer:
        writer.write(t)
        writer.close()
    results.write_history(folder / "history.csv", history, comm)
    results.write_history(folder / "steps.csv", integrator.attempts, comm)
    events = tracker.events if tracker else None
    level = summarise_level(
        case, stretch, w_eff, history, status, message, events, far_field, model.far_field_window
    )
    if treadmill:
        level["treadmill"] = treadmill.summary()
    model.level_extras(level)
    if control.resumed_from:
        level["resumed_from"] = control.resumed_from
    return level


def treadmill_problems(case: Case) -> list[str]:
    """Where a treadmill's strip is laid out unlike the ones it is validated on
    (docs/theory/reduced_strip.md, "A treadmill"): a reduced band that starts less than
    TREADMILL_BEHIND H behind the pre-crack's tip (each shift moves the state of its loaded
    first walls onto the continuum left of its start, whose bottom edge is free, and the
    crack slows), or less than TREADMILL_AHEAD H of strip ahead of it (the far end, always
    that close to the tip, speeds the crack up)."""
    geo = case.geometry
    if case.loading.treadmill_path is None:
        return []
    H = geo.height
    width = cell_size(geo.kind, geo.ligament_length)[0]
    problems = []
    if getattr(geo, "resolved_behind", None) is not None:
        behind = geo.precrack_length - band_start(geo)
        if behind < TREADMILL_BEHIND * H:
            needed = math.ceil(TREADMILL_BEHIND * H / width - 1e-9)
            problems.append(
                f"geometry.resolved_behind ({geo.resolved_behind}): a treadmill's band starts "
                f"{behind:.3g} r behind the pre-crack's tip, {behind / H:.2f} H; it is "
                f"validated from {TREADMILL_BEHIND:g} H behind, and 0.08-0.15 H behind ran "
                f"the crack 10-35 % slow on 16 and 32 rows: set resolved_behind to {needed} "
                f"or more (docs/theory/reduced_strip.md, 'A treadmill')"
            )
    ahead = geo.length - geo.precrack_length
    if ahead < TREADMILL_AHEAD * H:
        needed = math.ceil(TREADMILL_AHEAD * H / width - 1e-9)
        problems.append(
            f"geometry.cells_x ({geo.cells_x}): a treadmill's strip runs {ahead:.3g} r ahead "
            f"of the pre-crack's tip, {ahead / H:.2f} H; it is validated from "
            f"{TREADMILL_AHEAD:g} H ahead on 8 and 16 rows, and 0.22 H ahead ran the crack "
            f"22 % fast on 32 rows (0.5 H ahead 10 %): give cells_x of precrack_cells + "
            f"{needed} or more "
            f"(docs/theory/reduced_strip.md, 'A treadmill')"
        )
    return problems


def path_end(case: Case) -> float:
    """Where the crack's path ends, in the material's frame: the strip's far end, or on a
    treadmill the pre-crack tip plus loading.treadmill_path."""
    geo, path = case.geometry, case.loading.treadmill_path
    return geo.length if path is None else geo.precrack_length + path


def arrest_status(case: Case, tracker: RuptureTracker | None, tip: float) -> str:
    """Why an arrested level stopped: arrested, or arrested_past_window when the crack
    crossed the whole steady window first (on a lattice: broke every watched ligament up
    to its end) and stopped beyond it, near the far end, where v is not measured."""
    geo = case.geometry
    end = crack.steady_window(geo.precrack_length, path_end(case), case.loading.steady_window)[1]
    treadmill = case.loading.treadmill_path is not None
    crossed = not tracker.unbroken_before(end) if tracker and not treadmill else tip >= end
    return "arrested_past_window" if crossed else "arrested"


def summarise_level(
    case: Case,
    stretch: float,
    w_eff: float,
    history: dict,
    status: str,
    message,
    events: list[dict] | None = None,
    far_field: float | None = None,
    far_field_window: tuple[float, float] | None = None,
) -> dict:
    geo, load = case.geometry, case.loading
    level = {
        "stretch": stretch,
        "W_eff": w_eff,
        "G": w_eff * geo.height,
        "end_time": history["t"][-1],
        "final_tip": history["tip"][-1],
        "run_status": status,
    }
    if far_field is not None:
        level["G_far_field"] = far_field
        level["far_field_window"] = list(far_field_window)
        off = crack.far_field_message(level["G"], far_field)
        if off:
            level["far_field_mismatch"] = off
            log.warn(f"stretch {stretch:.6g}: {off}")
    if message:
        level["message"] = message
    window = crack.steady_window(geo.precrack_length, path_end(case), load.steady_window)
    if events is not None:
        level["ruptures"] = events
    if status == "arrested":
        level["status"] = "arrested"
        return level
    if status == "arrested_past_window":
        level["message"] = (
            f"the crack arrested at x = {level['final_tip']:.6g}, beyond the "
            f"steady window [{window[0]:.6g}, {window[1]:.6g}], which it "
            "crossed; v is fitted there"
        )
    if events is not None:  # a lattice: v from the ruptures that advanced the crack
        front = front_events(events)
        vel = crack.crack_velocity(
            [e["t"] for e in front], [e["x"] for e in front], window, min_points=3
        )
    else:
        vel = crack.crack_velocity(history["t"], history["tip"], window)
    level["velocity_fit"] = vel
    if vel["status"] != "ok":
        level["status"] = "no_steady_window" if status != "solver_failed" else "solver_failed"
        return level
    level["v"] = vel["v"]
    unsteady = crack.unsteady_message(vel.get("speed_change"))
    if unsteady:
        level["unsteady"] = unsteady
        log.warn(f"stretch {stretch:.6g}: {unsteady}")
    sides = 2 if geo.half_model else 1
    released = crack.released_per_length(history["t"], history["strain_energy"], vel, sides)
    if released:
        level["G_released"] = released["value"]
        level["G_released_stderr"] = released["stderr"]
        off = crack.release_message(level.get("G"), released["value"])
        if off:
            level["release_mismatch"] = off
            log.warn(f"stretch {stretch:.6g}: {off}")
    if events is None:
        band = crack.energy_per_length(history["tip"], history["crack_energy"], window)
        if band:
            level["band_energy"] = band["value"] * sides
            level["band_energy_stderr"] = (band["stderr"] or 0.0) * sides
    else:  # a lattice's tip moves in steps: the band's energy at the ruptures v used
        band = crack.released_per_length(history["t"], history["crack_energy"], vel, sides)
        if band:
            level["band_energy"] = -band["value"]
            level["band_energy_stderr"] = band["stderr"] or 0.0
    for name in crack.DISSIPATIONS:
        # per unit advance, at the times v was fitted from, as G_released
        spent = history.get(name) and crack.released_per_length(
            history["t"], history[name], vel, sides
        )
        if spent and np.isfinite(spent["value"]):
            level[name] = -spent["value"]
    balance = crack.energy_balance(level)
    if balance is not None:
        level["energy_balance"] = balance
    # A level the solver could not finish is reported with its v, never fitted: what it
    # measured before it stopped is not known to be right.
    level["status"] = "solver_failed" if status == "solver_failed" else "steady"
    return level


def run_case(
    case: Case,
    out: str | None = None,
    comm: MPI.Comm = MPI.COMM_WORLD,
    resume: str | None = None,
    command: str = "softfoam run CASE",
    progress: bool = True,
) -> dict:
    """Run every hold level of case into its results folder; summary.json after each.

    resume: a results folder of an earlier run of this same case; its finished levels are
    kept, the level it stopped in goes on from its checkpoint, the rest run. command: how
    the user ran this case (for the resume hint of an interrupted run).
    """
    folder = Path(resume) if resume else results_dir(case, out)
    with collective_gc(), results.locked_folder(folder, comm, create=not resume):
        if case.steady is not None:  # the crack solved in its own frame (steady.py)
            return run_steady(case, folder, comm)
        return _run_case(case, folder, comm, resume, command, progress)


@contextmanager
def collective_gc():
    """Python's cycle collector frees PETSc objects, and destroying those is collective:
    left to itself it runs when one rank's allocations say so, and a rank that destroys a
    solver while the others assemble deadlocks the run. So: collect on entry (every rank
    is here), then only at level starts (gc.collect in _run_case), and restore on exit."""
    enabled = gc.isenabled()
    gc.collect()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def _run_case(
    case: Case, folder: Path, comm: MPI.Comm, resume, command: str, progress: bool
) -> dict:
    start = time.perf_counter()
    previous = restart.previous_run(folder, case) if resume else None
    levels = case.loading.hold_G or case.loading.hold_stretches
    if previous and previous.get("status") == "done" and len(previous["levels"]) >= len(levels):
        if _figures_missing(folder, previous):  # stopped while drawing them: draw them now
            log.info(f"{folder}: the run is complete; drawing its missing figures")
            _draw_figures(folder, previous, comm)
        else:
            log.info(f"{folder}: this run is complete already; nothing to resume")
        return previous
    results.prepare_folder(folder, case.model_dump(mode="json"), comm, fresh=not resume)
    t0 = time.perf_counter()
    stretches, from_G = hold_levels(case, comm)
    caveat = mirror_cell_caveat(case.geometry.kind)
    if caveat:
        log.warn(caveat)
    if case.mesh.continuum_growth > 0:
        log.warn(
            f"mesh.continuum_growth ({case.mesh.continuum_growth:g}): a graded continuum is "
            f"not validated; on the 32-row zigzag strip it ran the crack 6-10 % slower than "
            f"the uniform one (growth 0.01-0.2), 4.6-15 % with mesh.continuum_growth_from "
            f"4-8 rows (docs/theory/reduced_strip.md, 'A graded continuum')"
        )
    for problem in treadmill_problems(case):
        log.warn(problem)
    continuum = None
    if getattr(case.geometry, "reduced", False):  # refused before meshing if it misses
        continuum = fit_for_case(case, stretches, comm)
        errors = continuum.errors["uniaxial"]
        log.info(
            f"continuum beyond {case.geometry.resolved_rows} resolved row(s): "
            f"{len(continuum.law.knots)} knots to stretch {max(continuum.stretches):.3g}, "
            + ", ".join(f"{k} {100 * v:.2g} %" for k, v in errors.items())
            + ", lateral stiffness on the path {:.3g}-{:.3g} times the cell's".format(
                *continuum.errors["lateral"]["stiffness_ratio"]
            )
        )
        if case.geometry.kind not in VALIDATED_REDUCED:
            log.warn(
                f"geometry.resolved_rows: the reduced strip is validated against the resolved "
                f"lattice for {', '.join(VALIDATED_REDUCED)} only; for {case.geometry.kind} it "
                f"is not (docs/theory/reduced_strip.md): compare with a resolved strip before "
                f"trusting it"
            )
    mesh_start = time.perf_counter()
    domain = build_domain(case, comm)
    log.info(
        f"mesh {domain.mesh_file} ({'generated' if domain.generated else 'cached'}, "
        f"{domain.seconds:.1f} s)"
    )
    t0 += time.perf_counter() - mesh_start
    if previous:
        restart.check_levels(folder, previous, stretches)
        if len(previous["levels"]) and len(stretches) > len(previous["levels"]):
            log.info(
                f"keeping the {len(previous['levels'])} finished level(s) of {folder}; "
                f"running the {len(stretches) - len(previous['levels'])} added"
            )
    effective = effective_energies_at(case, stretches, comm)
    w_eff = dict(zip(effective["stretch"], effective["W_eff"]))
    log.info(
        f"W_eff ({effective['method']}): " + ", ".join(f"{s:g}: {w:.4g}" for s, w in w_eff.items())
    )
    model = make_model(domain, case, continuum.law if continuum else None)
    tracker = None
    if is_lattice(case.geometry.kind):
        tracker = RuptureTracker(model, case.loading.tip_threshold, case.mesh.band_half_height)
    integrator = TimeIntegrator(model)
    treadmill = Treadmill(model, tracker) if case.loading.treadmill_path is not None else None
    setup_seconds = time.perf_counter() - t0
    mat = case.material
    summary = {
        "softfoam_summary_version": 1,
        "versions": results.versions(),
        "case": case.model_dump(mode="json"),
        "ranks": comm.size,
        "mesh": {
            "file": str(domain.mesh_file),
            "cells": model.num_cells(),
            "dofs": model.num_dofs(),
        },
        "units": "lengths in r, energies in Wc, time in 1/(m Wc); Gamma in r Wc",
        "gamma_bulk_analytic": type(model).bulk_fracture_energy()
        * mat.intrinsic_length
        * mat.fracture_energy_density,
        "effective_energy": effective,
        "levels": [],
        "status": "running",
    }
    if previous and previous.get("resumes"):
        summary["resumes"] = previous["resumes"]
    if tracker:
        summary["lattice"] = lattice_report(case, model)
    if continuum:
        summary["continuum"] = {"resolved_rows": case.geometry.resolved_rows, **continuum.summary()}
    log.info(f"{model.num_cells()} cells, {model.num_dofs()} dofs on {comm.size} rank(s)")
    if from_G:
        summary["hold_levels_from_G"] = from_G
        log.info(
            "hold stretches for G = "
            + ", ".join(f"{g:g}: {x:.4f}" for g, x in zip(from_G["hold_G"], stretches))
        )
    finished = previous["levels"] if previous else []
    meter = Progress(len(stretches)) if progress and not log.quiet() else None
    index = 0
    try:
        with StopRequest() as stop:
            for index, stretch in enumerate(stretches):
                level_dir = folder / f"level_{index:02d}"
                if index < len(finished):
                    summary["levels"].append(finished[index])
                    continue
                if comm.rank == 0:
                    level_dir.mkdir(parents=True, exist_ok=True)
                gc.collect()  # every rank at once (see collective_gc)
                comm.Barrier()
                control = LevelControl(
                    index,
                    stop,
                    meter,
                    resume=bool(resume)
                    and (_usable_checkpoint(level_dir / restart.CHECKPOINT, index, comm)),
                )
                if control.resume:
                    summary.setdefault("resumes", []).append({"level": index})
                t_level = time.perf_counter()
                level = run_level(
                    model,
                    integrator,
                    stretch,
                    level_dir,
                    w_eff[stretch],
                    tracker,
                    control,
                    treadmill,
                )
                if control.resume:
                    summary["resumes"][-1]["t"] = level["resumed_from"]["t"]
                level["solver"] = integrator.stats.as_dict()
                level["wall_seconds"] = (
                    time.perf_counter()
                    - t_level
                    + level.get("resumed_from", {}).get("wall_seconds", 0)
                )
                level["folder"] = level_dir.name
                summary["levels"].append(level)
                if meter:
                    meter.end_level(level["wall_seconds"])
                log.info(_describe(level))
                _finish(summary, case, type(model), start, setup_seconds, domain.seconds)
                results.write_json_atomic(folder / "summary.json", summary, comm)
                if comm.rank == 0:  # the level is in summary.json: its checkpoint is spent
                    (level_dir / restart.CHECKPOINT).unlink(missing_ok=True)
    except BaseException as exc:  # keep what finished, say how to go on, re-raise
        done = len(summary["levels"])
        hint = resume_hint(command, folder)
        kept = {0: "no level is complete", 1: "level 0 is complete"}.get(
            done, f"levels 0-{done - 1} are complete"
        )
        checkpointed = (folder / f"level_{index:02d}" / restart.CHECKPOINT).is_file()
        if checkpointed:
            kept += f"; level {index} has a checkpoint"
        if isinstance(exc, SoftfoamError) and not exc.resumable:
            hint = None  # the case or the folder is at fault: going on would fail again
            how = "fix what the error names, then run again"
        elif not done and not checkpointed:
            hint = command  # nothing to go on from: the same command, from the start
            how = f"nothing to resume; run again: {hint}"
        else:
            how = f"To go on: {hint}"
        summary["status"] = "interrupted"
        summary["resume_command"] = hint
        reason = str(exc) if isinstance(exc, SoftfoamError) else f"{type(exc).__name__}: {exc}"
        summary["message"] = f"stopped during level {index} ({reason}); {kept}. {how}"
        _finish(summary, case, type(model), start, setup_seconds, domain.seconds)
        try:
            results.write_json_atomic(folder / "summary.json", summary, comm)
        except SoftfoamError as write_error:  # the disk that stopped the run refuses it too
            log.warn(f"summary.json not updated: {write_error}")
        if isinstance(exc, SoftfoamError):
            exc.args = (summary["message"],)  # the CLI prints it as the run's one line
        else:
            log.error(summary["message"])
        raise
    failed = [lv["stretch"] for lv in summary["levels"] if lv["run_status"] == "solver_failed"]
    summary["status"] = "incomplete" if failed else "done"
    if failed:
        reasons = "; ".join(
            f"stretch {lv['stretch']:g}: {lv.get('message', 'solver failed')}"
            for lv in summary["levels"]
            if lv["run_status"] == "solver_failed"
        )
        summary["message"] = (
            f"the solver could not finish {len(failed)} level(s) ({reasons}); their results so "
            f"far are kept and not fitted. Rerun them with "
            f"{_rerun_option(failed, stretches, from_G)} and other solver settings (see "
            f"docs/stability.md)."
        )
    _finish(summary, case, type(model), start, setup_seconds, domain.seconds)
    results.write_json_atomic(folder / "summary.json", summary, comm)
    if failed:
        log.error(summary["message"])
    _draw_figures(folder, summary, comm)
    if summary.get("gamma_0") is not None:
        against = (
            ""
            if summary["gamma_0_error"] is None
            else f" (error against the bulk analytic {summary['gamma_0_error']:+.1%})"
        )
        stderr = summary["gamma_0_stderr"]
        spread = f" +- {stderr:.4f}" if stderr else ""
        speeds = summary["fit"].get("gamma_0_speed_error")
        if speeds is not None:
            spread += f" (+- {speeds:.4f} from the speeds' batch means)"
        log.info(f"Gamma_0 = {summary['gamma_0']:.4f}{spread} r Wc{against}; results in {folder}")
    else:
        log.info(f"no Gamma_0: {summary['fit']['status']}; results in {folder}")
    return summary


def _draw_figures(folder: Path, summary: dict, comm: MPI.Comm) -> None:
    """The default figures, from the folder's files alone; summary.json lists them under
    figures_drawn once drawn, so that a run stopped while drawing them draws them on
    --resume."""
    names = None
    if comm.rank == 0:
        for tmp in (folder / "figures").glob("*.tmp.png"):  # left by a run killed drawing
            tmp.unlink(missing_ok=True)
        try:
            paths = plot_results(folder)
            names = [str(p.relative_to(folder)) for p in paths]
            log.info(f"{len(paths)} figures in {paths[0].parent}" if paths else "no figures")
        except SoftfoamError as exc:  # a finished run is never failed by its figures
            log.warn(f"figures not drawn: {exc}")
    names = comm.bcast(names, root=0)
    if names is not None:
        summary["figures_drawn"] = names
        results.write_json_atomic(folder / "summary.json", summary, comm)


def _figures_missing(folder: Path, summary: dict) -> bool:
    names = summary.get("figures_drawn")
    return names is None or not all((folder / name).is_file() for name in names)


def _usable_checkpoint(path: Path, index: int, comm: MPI.Comm) -> bool:
    """Whether level index goes on from path: it exists and reads back. A damaged one (a
    truncated copy, a disk that filled while it was renamed) is removed, with a warning,
    and the level runs again from its start."""
    problem = "missing"
    if comm.rank == 0 and path.is_file():
        problem = readable(path)
        if problem:
            log.warn(
                f"{path}: the checkpoint is damaged ({problem}); level {index} runs "
                f"again from its start"
            )
            path.unlink(missing_ok=True)
    problem = comm.bcast(problem, root=0)
    return problem is None


def _finish(
    summary: dict,
    case: Case,
    model_type: type[StripModel],
    start: float,
    setup: float,
    meshing: float,
) -> None:
    fit = crack.fracture_energy_fit(summary["levels"])
    summary["fit"] = fit
    summary["gamma_0"] = fit.get("gamma_0")
    summary["gamma_0_stderr"] = fit.get("gamma_0_stderr")
    summary["slope"] = fit.get("slope")
    exact = summary["gamma_bulk_analytic"]
    # the analytic value is the bulk solid's; a model whose analytic value is not its own
    # (the DN gel's is its 2nd network's, see "dn_gel") reports no error against it
    bulk = not is_lattice(case.geometry.kind) and model_type.analytic_is_bulk
    summary["gamma_0_error"] = (fit["gamma_0"] / exact - 1) if fit.get("gamma_0") and bulk else None
    bands = [lv["band_energy"] for lv in summary["levels"] if "band_energy" in lv]
    summary["band_energy_mean"] = sum(bands) / len(bands) if bands else None
    model_type.add_summary_extras(case, summary)
    totals = {"meshing": meshing, "setup": setup}
    for level in summary["levels"]:
        for phase, sec in level["solver"]["seconds"].items():
            totals[phase] = totals.get(phase, 0.0) + sec
    totals["total"] = time.perf_counter() - start
    summary["wall_seconds"] = totals


def _rerun_option(subset, stretches, from_G) -> str:
    """The --set option that reruns some of the levels, in the terms the case used."""
    subset = list(subset)
    if from_G:
        values = [g for g, s in zip(from_G["hold_G"], stretches) if s in subset]
        return f"--set 'loading.hold_G={values}'"
    return f"--set 'loading.hold_stretches={subset}'"


def _describe(level: dict) -> str:
    text = f"stretch {level['stretch']:.3f}: G = {level['G']:.3f}, {level['status']}"
    if "v" in level:
        text += f", v = {level['v']:.4g}"
    if "band_energy" in level:
        text += f", band energy {level['band_energy']:.4f}"
    s = level["solver"]
    return text + (
        f" ({s['accepted_steps']} steps, {s['rejected_steps']} rejected, "
        f"{level['wall_seconds']:.0f} s)"
    )
