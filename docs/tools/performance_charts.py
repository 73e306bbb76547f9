"""Draw the performance page's charts from the study outputs kept in docs/results.

    python docs/tools/performance_charts.py

Writes docs/figures/performance/time_steps.png (wall time against the crack-speed error
of each step control, from benchmarks/time_steps.py's output) and ranks.png (where the
default honeycomb's time goes on 1 and 2 ranks, from benchmarks/bench.py's output).
Nothing is rerun.
"""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

DOCS = Path(__file__).resolve().parents[1]
OUT = DOCS / "figures" / "performance"
TIME_STEPS = DOCS / "results" / "time_steps" / "2026-12-15_fec5429" / "time_steps.json"
SCALING = DOCS / "results" / "scaling" / "2026-12-17_9a16b1a"


def time_steps() -> None:
    rows = [
        r for r in json.loads(TIME_STEPS.read_text())["rows"] if "reference" not in r["variant"]
    ]
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), constrained_layout=True)
    for ax, scene, title in (
        (axes[0], "honeycomb_P1P1_n3", "small honeycomb"),
        (axes[1], "bulk_P1P1_h0.5", "bulk strip, h = 0.5 r"),
    ):
        for scheme, marker in (("euler", "s"), ("bdf2", "o")):
            pts = [r for r in rows if r["name"] == scene and r["variant"].split(",")[0] == scheme]
            ax.plot(
                [100 * r["v_error_max"] for r in pts],
                [r["wall_seconds"] for r in pts],
                marker,
                ls="none",
                label=scheme,
            )
            for r in pts:
                tol = r["variant"].partition(", ")[2] or "no error control"
                ax.annotate(
                    tol,
                    (100 * r["v_error_max"], r["wall_seconds"]),
                    fontsize=7,
                    xytext=(3, 3),
                    textcoords="offset points",
                )
        ax.set_xscale("log")
        ax.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xlabel("largest crack-speed error against the time-converged run (%)")
        ax.set_ylabel("wall time (s)")
        ax.set_title(title)
        ax.legend(title="time_scheme", fontsize=8)
    fig.savefig(OUT / "time_steps.png", dpi=110)


def ranks() -> None:
    runs = [
        ("1 rank", "honeycomb_default_r1"),
        ("2 ranks", "honeycomb_default_r2"),
        ("2 ranks,\nfixed_pattern", "honeycomb_default_r2_fixed_pattern"),
    ]
    parts = [
        ("assembly_seconds", "assembly"),
        ("factorisation_seconds", "LU factorisation"),
        ("solve_seconds", "triangular solves"),
    ]
    rows = [json.loads((SCALING / f"{name}.json").read_text())["rows"][0] for _, name in runs]
    fig, ax = plt.subplots(figsize=(6, 3.6), constrained_layout=True)
    bottom = [0.0] * len(rows)
    for key, label in parts:
        values = [r[key] for r in rows]
        ax.bar([label_ for label_, _ in runs], values, bottom=bottom, label=label)
        bottom = [b + v for b, v in zip(bottom, values)]
    rest = [r["wall_seconds"] - b for r, b in zip(rows, bottom)]
    ax.bar([label_ for label_, _ in runs], rest, bottom=bottom, label="the rest", color="0.8")
    for i, r in enumerate(rows):
        ax.text(i, r["wall_seconds"] + 3, f"{r['wall_seconds']:.0f} s", ha="center", fontsize=8)
    ax.set_ylabel("wall time (s)")
    ax.set_title("default honeycomb (23.7k dofs), same steps and Gamma_0")
    ax.set_ylim(0, 1.35 * max(r["wall_seconds"] for r in rows))
    ax.legend(fontsize=8, ncol=2, loc="upper right")
    fig.savefig(OUT / "ranks.png", dpi=110)


if __name__ == "__main__":
    OUT.mkdir(parents=True, exist_ok=True)
    time_steps()
    ranks()
    print(f"wrote {OUT}/time_steps.png and ranks.png")
