"""Line figures drawn from plain data, so a results folder can redraw them by itself.

A figure is a dict (stored in summary.json under "figures" by the scenes):

    {"file": "stress_stretch.png", "title": "...", "x_label": "...", "y_label": "...",
     "series": [{"label": "...", "x": [...], "y": [...], "style": "-"}, ...]}

style is a matplotlib format string ("-", "--", "o", "k:", ...), optional.
"""

from __future__ import annotations

import os
from pathlib import Path


def draw(figure: dict, folder: Path) -> Path:
    """Write one figure as a PNG into folder; returns its path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for series in figure["series"]:
        ax.plot(series["x"], series["y"], series.get("style", "-"), label=series.get("label"))
    ax.set_xlabel(figure.get("x_label", ""))
    ax.set_ylabel(figure.get("y_label", ""))
    ax.set_title(figure.get("title", ""))
    if any(s.get("label") for s in figure["series"]):
        ax.legend(fontsize="small")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path = Path(folder) / figure["file"]
    tmp = path.with_name(f"{path.stem}.{os.getpid()}.tmp.png")  # one per process
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    tmp.replace(path)  # never a half-written PNG
    return path
