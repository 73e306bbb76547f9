"""`softfoam plot DIR`: PNG figures of a results folder, drawn from its files alone.

Reads summary.json, level_NN/history.csv and level_NN/fields.xdmf/.h5 with json, numpy and
h5py and draws with matplotlib (Agg): no solver import, so it runs wherever the folder is
copied. Figures of a fracture run, written into OUT (default DIR/figures):

    G_v.png                   G against v over the hold levels, the fit G = Gamma_0 + c v
    crack_tip.png             crack tip (bulk) or ligament ruptures (lattice) against time,
                              one panel per level, with the steady window and the v fit
    fields_level_NN_tT.png    phi and W/Wc on the undeformed and the deformed (x + u) mesh

A scene's folder (summary "scene" other than fracture) has its line figures redrawn from
summary["figures"] by figures.draw.
"""

from __future__ import annotations

import json
import os
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from softfoam_app.errors import SoftfoamError
from softfoam_app.io.figures import draw
from softfoam_app.measure.crack import front_events

FIELDS = ("phi", "W_over_Wc", "u")


def plot_results(folder, out=None, times=None, levels=None) -> list[Path]:
    """Write the figures of a results folder; returns the PNGs' paths.

    Field snapshots: with neither times nor levels, three spread times of one representative
    level (the first steady one, else the last); times: the snapshots nearest to them in
    every level whose fields cover them; levels: "all" or a list of level indices.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise SoftfoamError(f"{folder}: no such results folder")
    summary = read_summary(folder / "summary.json")
    out = Path(out) if out is not None else folder / "figures"
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SoftfoamError(f"{out}: cannot create the figure folder ({exc.strerror})") from None
    if summary.get("scene", "fracture") != "fracture":
        return scene_figures(summary, folder / "summary.json", out)
    try:
        paths = [
            plot_G_v(summary, out / "G_v.png"),
            plot_crack_tip(summary, folder, out / "crack_tip.png"),
        ]
    except (KeyError, TypeError, ValueError) as exc:  # a hand-edited or foreign summary
        raise SoftfoamError(
            f"{folder / 'summary.json'}: unexpected content ({type(exc).__name__}: {exc})"
        ) from None
    return paths + plot_fields(summary, folder, out, times, levels)


def read_summary(path: Path) -> dict:
    try:
        summary = json.loads(path.read_text())
    except FileNotFoundError:
        raise SoftfoamError(
            f"{path}: missing; is {path.parent} the folder of a softfoam run?"
        ) from None
    except OSError as exc:
        raise SoftfoamError(f"{path}: cannot read ({exc.strerror})") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise SoftfoamError(f"{path}: not valid JSON, corrupt or truncated ({exc})") from None
    if not isinstance(summary, dict):
        raise SoftfoamError(f"{path}: not a softfoam summary (a JSON object is expected)")
    if summary.get("scene", "fracture") == "fracture":
        levels = summary.get("levels")
        if not isinstance(levels, list) or not all(
            isinstance(lv, dict) and {"stretch", "G", "status"} <= set(lv) for lv in levels
        ):
            raise SoftfoamError(
                f"{path}: levels: missing or without stretch, G and status; "
                "not the summary of a softfoam run"
            )
        if not levels:
            raise SoftfoamError(f"{path}: no finished level yet, nothing to plot")
    return summary


def scene_figures(summary: dict, path: Path, out: Path) -> list[Path]:
    figures = summary.get("figures")
    if not isinstance(figures, list) or not figures:
        raise SoftfoamError(f"{path}: figures: none stored for scene {summary['scene']}")
    written = []
    for index, figure in enumerate(figures):
        if not (
            isinstance(figure, dict)
            and isinstance(figure.get("file"), str)
            and isinstance(figure.get("series"), list)
        ):
            raise SoftfoamError(f"{path}: figures[{index}]: needs a file name and a series list")
        try:
            written.append(draw(figure, out))
        except (KeyError, TypeError, ValueError) as exc:
            raise SoftfoamError(
                f"{path}: figures[{index}] ({figure['file']}): cannot be "
                f"drawn ({type(exc).__name__}: {exc})"
            ) from None
    return written


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path, dpi: int = 110) -> Path:
    """Through a temporary file, so a reader never sees half a PNG (one per process, so
    that ranks drawing the same figure under mpiexec cannot mix their bytes)."""
    tmp = path.with_name(f"{path.stem}.{os.getpid()}.tmp.png")
    try:
        fig.savefig(tmp, dpi=dpi)
        os.replace(tmp, path)
    except OSError as exc:
        raise SoftfoamError(f"{path}: cannot write ({exc.strerror or exc})") from None
    finally:
        _pyplot().close(fig)
    return path


def plot_G_v(summary: dict, path: Path) -> Path:
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    fit = summary.get("fit") or {}
    used = set(fit.get("levels_used", []))
    levels = summary["levels"]
    steady = [lv for lv in levels if "v" in lv]
    fitted = [lv for lv in steady if lv["stretch"] in used]
    others = [lv for lv in steady if lv["stretch"] not in used]
    arrested = [lv for lv in levels if lv["status"] == "arrested"]
    unshown = [lv for lv in levels if "v" not in lv and lv["status"] != "arrested"]
    for group, style, label in (
        (fitted, dict(fmt="o", color="C0"), "steady (fitted)"),
        (others, dict(fmt="s", color="C1", mfc="none"), "not fitted"),
    ):
        if group:
            ax.errorbar(
                [lv["v"] for lv in group],
                [lv["G"] for lv in group],
                xerr=[lv.get("velocity_fit", {}).get("v_stderr") or 0 for lv in group],
                capsize=3,
                label=label,
                **style,
            )
    if arrested:
        ax.plot(
            [0] * len(arrested),
            [lv["G"] for lv in arrested],
            "v",
            color="C3",
            mfc="none",
            ms=8,
            label="arrested (v = 0, not fitted)",
        )
    v_max = max([lv["v"] for lv in steady], default=1.0)
    if summary.get("gamma_0") is not None:
        gamma_0, slope = summary["gamma_0"], summary["slope"]
        v = np.array([0.0, 1.05 * v_max])
        ax.plot(
            v, gamma_0 + slope * v, "--", color="C0", lw=1, label=f"G = Gamma_0 + {slope:.4g} v"
        )
        stderr = summary.get("gamma_0_stderr")
        ax.errorbar(
            [0],
            [gamma_0],
            yerr=[stderr or 0],
            fmt="*",
            ms=12,
            color="k",
            capsize=3,
            label=f"Gamma_0 = {gamma_0:.4f}" + (f" +- {stderr:.4f}" if stderr else ""),
        )
    else:
        ax.text(
            0.02,
            0.97,
            f"no Gamma_0: {fit.get('status', 'no fit')}",
            transform=ax.transAxes,
            va="top",
            fontsize="small",
        )
    if "lattice" not in summary and summary.get("gamma_bulk_analytic"):
        ax.axhline(
            summary["gamma_bulk_analytic"],
            color="0.4",
            ls=":",
            lw=1,
            label=f"bulk analytic {summary['gamma_bulk_analytic']:.4f}",
        )
    if unshown:
        ax.text(
            0.98,
            0.03,
            "no v: " + ", ".join(f"stretch {lv['stretch']:g} ({lv['status']})" for lv in unshown),
            transform=ax.transAxes,
            ha="right",
            fontsize="x-small",
        )
    for lv in steady + arrested:
        ax.annotate(
            f"{lv['stretch']:g}",
            (lv.get("v", 0.0), lv["G"]),
            fontsize="x-small",
            xytext=(4, -10),
            textcoords="offset points",
        )
    ax.set_xlim(left=-0.05 * v_max)
    ax.set_xlabel("crack velocity v [r m Wc]")
    ax.set_ylabel("G = W_eff H [r Wc]")
    ax.set_title(f"{_name(summary)}: G against v (labels: hold stretch)")
    ax.grid(alpha=0.3)
    if ax.get_legend_handles_labels()[0]:  # nothing to list where no level ran
        ax.legend(
            fontsize="small",
            loc="upper left" if summary.get("gamma_0") is not None else "lower right",
        )
    fig.tight_layout()
    return _save(fig, path)


def _name(summary: dict) -> str:
    return (summary.get("case") or {}).get("name", "run")


def read_history(path: Path) -> dict[str, np.ndarray]:
    try:
        text = path.read_text()
        if not text.endswith("\n"):  # every row is written whole, newline included
            raise ValueError("the last line is incomplete")
        header, _, rows = text.partition("\n")
        names = header.strip().split(",")
        data = np.loadtxt(rows.splitlines(), delimiter=",", ndmin=2)
    except FileNotFoundError:
        raise SoftfoamError(f"{path}: missing (each level folder holds one)") from None
    except OSError as exc:
        raise SoftfoamError(f"{path}: cannot read ({exc.strerror})") from None
    except (ValueError, UnicodeDecodeError) as exc:
        raise SoftfoamError(f"{path}: corrupt or truncated ({exc})") from None
    if "t" not in names or "tip" not in names or data.shape[1] != len(names):
        raise SoftfoamError(
            f"{path}: header {','.join(names)!r} does not match the data (t, tip, ... expected)"
        )
    return {name: data[:, i] for i, name in enumerate(names)}


def _steady_window(summary: dict, level: dict) -> list[float] | None:
    if "window" in level.get("velocity_fit", {}):
        return level["velocity_fit"]["window"]
    case = summary.get("case") or {}
    geo = summary.get("lattice") or case.get("geometry") or {}
    fractions = (case.get("loading") or {}).get("steady_window")
    if not fractions or "length" not in geo or "precrack_length" not in geo:
        return None
    start, end = geo["precrack_length"], geo["length"]
    return [start + fractions[0] * (end - start), start + fractions[1] * (end - start)]


def plot_crack_tip(summary: dict, folder: Path, path: Path) -> Path:
    plt = _pyplot()
    levels = summary["levels"]
    columns = min(3, len(levels))
    rows = -(-len(levels) // columns)
    fig, axes = plt.subplots(
        rows, columns, figsize=(4.2 * columns, 3.4 * rows), sharey=True, squeeze=False
    )
    for ax, level in zip(axes.flat, levels):
        history = read_history(folder / level.get("folder", "") / "history.csv")
        ax.plot(
            history["t"],
            history["tip"],
            "-",
            color="0.5" if "ruptures" in level else "C0",
            lw=1,
            label="tip" + (" (tracker)" if "ruptures" in level else ""),
        )
        if "ruptures" in level:
            events = level["ruptures"]
            precrack = [e for e in events if e.get("precracked")]
            front = [e for e in front_events(events) if not e.get("precracked")]
            behind = [e for e in events if e not in front and e not in precrack]
            for group, style, label in (
                (front, "o", "rupture (advanced the crack)"),
                (behind, "x", "rupture (behind the front)"),
                (precrack, "s", "precracked ligament"),
            ):
                if group:
                    ax.plot(
                        [e["t"] for e in group],
                        [e["x"] for e in group],
                        style,
                        ms=5,
                        color="0.5" if group is precrack else "C0",
                        mfc="C0" if style == "o" else "none",
                        label=label,
                    )
        window = _steady_window(summary, level)
        if window:
            ax.axhspan(*window, color="C2", alpha=0.12, label="steady window")
        vel = level.get("velocity_fit", {})
        if vel.get("status") == "ok" and vel.get("t_used"):
            t = np.asarray(vel["t_used"], float)
            # The least-squares line passes through the centroid of the fitted points.
            x0 = np.mean(vel["tip_used"]) - vel["v"] * t.mean()
            t_line = np.array([t.min(), t.max()])
            ax.plot(
                t_line,
                x0 + vel["v"] * t_line,
                "--",
                color="C3",
                lw=1.5,
                label=f"v = {vel['v']:.4g}"
                + (f" +- {vel['v_stderr']:.2g}" if vel.get("v_stderr") else ""),
            )
        ax.set_title(f"stretch {level['stretch']:g}: {level['status']}", fontsize="medium")
        ax.set_xlabel("t [1/(m Wc)]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize="x-small", loc="upper left")
    for ax in axes[:, 0]:
        ax.set_ylabel("crack tip x [r]")
    for ax in list(axes.flat)[len(levels) :]:
        ax.set_visible(False)
    fig.suptitle(f"{_name(summary)}: crack advance (undeformed x)")
    fig.tight_layout()
    return _save(fig, path)


class FieldSeries:
    """One level's fields.xdmf and its HDF5 file: the mesh, and per field (time, dataset)."""

    def __init__(self, xdmf: Path):
        self.xdmf = xdmf
        try:
            root = ET.parse(xdmf).getroot()
        except FileNotFoundError:
            raise SoftfoamError(f"{xdmf}: missing") from None
        except OSError as exc:
            raise SoftfoamError(f"{xdmf}: cannot read ({exc.strerror})") from None
        except ET.ParseError as exc:
            raise SoftfoamError(f"{xdmf}: not valid XDMF, corrupt or truncated ({exc})") from None
        mesh = root.find("Domain/Grid[@GridType='Uniform']")
        topology = None if mesh is None else mesh.find("Topology")
        if topology is None or mesh.find("Geometry/DataItem") is None:
            raise SoftfoamError(f"{xdmf}: no mesh grid (Topology and Geometry)")
        if topology.get("TopologyType") != "Triangle":
            raise SoftfoamError(
                f"{xdmf}: cells are {topology.get('TopologyType')}; only triangle meshes are drawn"
            )
        self.topology = topology.find("DataItem").text.strip()
        self.geometry = mesh.find("Geometry/DataItem").text.strip()
        self.series: dict[str, list[tuple[float, str]]] = {}
        for grid in root.iterfind("Domain/Grid[@CollectionType='Temporal']"):
            steps = []
            for step in grid.iterfind("Grid"):
                time, item = step.find("Time"), step.find("Attribute/DataItem")
                if time is None or item is None:
                    raise SoftfoamError(
                        f"{xdmf}: grid {grid.get('Name')}: a step without Time or data"
                    )
                steps.append((float(time.get("Value")), item.text.strip()))
            # A resumed run may add a collection, or write a time again: the last one wins.
            merged = self.series.get(grid.get("Name"), []) + steps
            self.series[grid.get("Name")] = sorted(merged, key=lambda step: step[0])
        missing = [name for name in FIELDS if name not in self.series]
        if missing:
            raise SoftfoamError(f"{xdmf}: no {', '.join(missing)} time series")
        self.times = np.unique([t for t, _ in self.series["phi"]])
        self._files: dict[str, object] = {}

    def _read(self, ref: str) -> np.ndarray:
        import h5py

        name, _, dataset = ref.partition(":")
        path = self.xdmf.parent / name
        try:
            if name not in self._files:
                self._files[name] = h5py.File(path, "r")
            return np.asarray(self._files[name][dataset])
        except FileNotFoundError:
            raise SoftfoamError(f"{path}: missing (named by {self.xdmf.name})") from None
        except KeyError:
            raise SoftfoamError(
                f"{path}: no dataset {dataset} (named by {self.xdmf.name}); "
                "the file is truncated or from another run"
            ) from None
        except OSError as exc:
            raise SoftfoamError(
                f"{path}: not a readable HDF5 file, corrupt or truncated ({exc})"
            ) from None

    def mesh(self) -> tuple[np.ndarray, np.ndarray]:
        points, cells = self._read(self.geometry)[:, :2], self._read(self.topology)
        if (
            cells.ndim != 2
            or cells.shape[1] != 3
            or cells.size
            and (cells.min() < 0 or cells.max() >= len(points))
        ):
            raise SoftfoamError(f"{self.xdmf}: topology does not index the geometry")
        return points, cells.astype(np.int64)

    def at(self, name: str, time: float) -> np.ndarray:
        """The snapshot of a field at a stored time (matched within round-off)."""
        for t, ref in reversed(self.series[name]):
            if abs(t - time) <= 1e-9 * max(1.0, abs(time)):
                return self._read(ref)
        raise SoftfoamError(f"{self.xdmf}: no {name} at t = {time:g}")

    def close(self) -> None:
        for f in self._files.values():
            f.close()


def field_levels(summary: dict, folder: Path, times, levels) -> list[tuple[dict, Path]]:
    """The levels to draw fields of, each with its fields.xdmf."""
    written = [(lv, folder / lv.get("folder", "") / "fields.xdmf") for lv in summary["levels"]]
    written = [(lv, xdmf) for lv, xdmf in written if xdmf.exists()]
    if levels == "all" or (levels is None and times is not None):
        return written
    if levels is None:
        steady = [item for item in written if item[0]["status"] == "steady"]
        return (steady or written[-1:])[:1]
    chosen = []
    for index in levels:
        name = f"level_{index:02d}"
        match = [item for item in written if item[0].get("folder") == name]
        if not match:
            raise SoftfoamError(
                f"{folder / name}: no fields.xdmf (no such level, or output.fields was false)"
            )
        chosen += match
    return chosen


def _snapshot_times(stored: np.ndarray, times) -> dict[float, float]:
    """Requested time -> nearest stored one, for those within the level's output times."""
    if times is None:  # three, spread over the level
        times = [stored[-1] / 3, 2 * stored[-1] / 3, stored[-1]]
    spacing = np.diff(stored).max() if stored.size > 1 else 0.0
    return {
        t: float(stored[np.abs(stored - t).argmin()])
        for t in times
        if stored[0] - spacing / 2 <= t <= stored[-1] + spacing / 2
    }


def plot_fields(summary: dict, folder: Path, out: Path, times=None, levels=None) -> list[Path]:
    chosen = field_levels(summary, folder, times, levels)
    if not chosen and (times is not None or levels is not None):
        raise SoftfoamError(f"{folder}: no level holds fields.xdmf (output.fields: false?)")
    series = [FieldSeries(xdmf) for _, xdmf in chosen]
    picks = [_snapshot_times(s.times, times) for s in series]
    unmatched = set(times or []).difference(*picks)
    if unmatched:  # before anything is drawn
        ranges = "; ".join(
            f"{s.xdmf.parent.name}: {s.times[0]:g} to {s.times[-1]:g}" for s in series
        )
        missing = ", ".join(f"{t:g}" for t in sorted(unmatched))
        raise SoftfoamError(f"{folder}: no fields at t = {missing} (stored: {ranges})")
    paths = []
    for (level, _), fields, level_picks in zip(chosen, series, picks):
        try:
            points, cells = fields.mesh()
            for t in sorted(set(level_picks.values())):
                paths.append(_draw_snapshot(summary, level, fields, points, cells, t, out))
        finally:
            fields.close()
    return paths


def _draw_snapshot(summary, level, series, points, cells, t, out) -> Path:
    from matplotlib.tri import Triangulation

    plt = _pyplot()
    case = summary.get("case") or {}
    threshold = (case.get("loading") or {}).get("tip_threshold", 0.5)
    phi = series.at("phi", t)[:, 0]
    energy = series.at("W_over_Wc", t)[:, 0]
    u = series.at("u", t)[:, :2]
    if not (len(phi) == len(energy) == len(u) == len(points)):
        raise SoftfoamError(
            f"{series.xdmf}: fields at t = {t:g} do not match the mesh's {len(points)} nodes"
        )
    mirrored = (case.get("geometry") or {}).get("half_model") and points[:, 1].min() > -1e-9
    if mirrored:  # draw the whole strip
        flip = np.array([1.0, -1.0])
        points, u = np.vstack([points, points * flip]), np.vstack([u, u * flip])
        cells = np.vstack([cells, cells[:, ::-1] + len(phi)])
        phi, energy = np.tile(phi, 2), np.tile(energy, 2)
    undeformed = Triangulation(points[:, 0], points[:, 1], cells)
    moved = points + u
    deformed = Triangulation(moved[:, 0], moved[:, 1], cells)
    # Broken cells are stretched without bound; hiding them opens the crack as in ParaView's
    # threshold filter (the undeformed panels keep every cell).
    deformed.set_mask(phi[cells].mean(axis=1) < threshold)
    widths = [np.ptp(points[:, 0]), np.ptp(moved[:, 0])]
    y_range = (
        min(points[:, 1].min(), moved[:, 1].min()),
        max(points[:, 1].max(), moved[:, 1].max()),
    )
    # One length scale for all four panels, so the stretch is seen as it is.
    panel_height = 9.0 * np.ptp(y_range) / sum(widths)
    fig, axes = plt.subplots(
        2,
        2,
        figsize=(10, 1.0 + 2 * (panel_height + 0.5)),
        squeeze=False,
        layout="constrained",
        gridspec_kw={"width_ratios": widths},
    )
    w_max = max(1.0, float(np.percentile(energy, 99.5)))
    for row, (values, label, cmap, top) in enumerate(
        ((phi, "phi", "inferno", 1.0), (energy, "W/Wc", "viridis", w_max))
    ):
        for col, tri in enumerate((undeformed, deformed)):
            ax = axes[row, col]
            image = ax.tripcolor(
                tri, values, shading="gouraud", cmap=cmap, vmin=0.0, vmax=top, rasterized=True
            )
            ax.set_aspect("equal")
            ax.set_ylim(*y_range)
            ax.set_title(
                f"{label}, "
                + (
                    "undeformed X"
                    if col == 0
                    else f"deformed x = X + u (phi < {threshold:g} hidden)"
                ),
                fontsize="medium",
            )
            ax.tick_params(labelsize="small")
        fig.colorbar(image, ax=axes[row, :].tolist(), shrink=0.9, label=label)
    fig.suptitle(
        f"{_name(summary)}, {level.get('folder')} (stretch {level['stretch']:g}, "
        f"{level['status']}): t = {t:.4g}" + (", mirrored at y = 0" if mirrored else "")
    )
    # Smooth colour fields compress poorly: a lower resolution keeps a PNG near 150 kB.
    return _save(fig, out / f"fields_{level.get('folder')}_t{t:.4g}.png", dpi=90)
