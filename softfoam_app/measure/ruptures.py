"""Ligament ruptures of a lattice strip: when, and where in the undeformed frame.

A ligament counts as ruptured when one of its cross-sections is broken through: every
node of the section, across the whole wall thickness, has phi below the threshold. The
sections are slices of the straight part of the wall (the fillets at its two ends
excluded), one element size wide, perpendicular to its centre-line. Each rank bins its
own nodes; a max-reduction gives every rank the same verdict.
"""

from __future__ import annotations

import numpy as np
from mpi4py import MPI

from softfoam_app.geometry import lattice_layout, serpentine_layout


class RuptureTracker:
    offset = 0.0
    """How far a treadmill (solve/treadmill.py) has moved the material back along x: the
    ligaments are where they are in the mesh, events and the tip in the material's own
    frame (mesh x + offset)."""

    def __init__(self, model, threshold: float, band: float):
        case = model.case
        geo = case.geometry
        segments, section_width = (
            serpentine_layout if geo.kind == "serpentine" else lattice_layout
        ).rupture_segments(geo, case.mesh)
        self.comm = model.mesh.comm
        self.threshold = threshold
        self.precrack = geo.precrack_length
        V_phi, _ = model.W.sub(model.fields["phi"]).collapse()
        coords = V_phi.tabulate_dof_coordinates()[:, :2]
        owned = model.phi_dofs < model.W.dofmap.index_map.size_local * model.W.dofmap.index_map_bs
        self._dofs = model.phi_dofs[owned]
        X = coords[owned]
        self._w = model.w

        self.ligaments = []  # (x, y of the reported position, first section, sections)
        bins = np.full(X.shape[0], -1, dtype=np.int64)
        n_bins = 0
        # the lattice's extent along x: a band that ends short of the strip's end
        # (geometry.resolved_ahead) has no walls beyond it
        end = lattice_layout.band_end(geo)
        for seg in segments:
            xm, ym = seg.position
            if abs(ym) > band or not 0.0 <= xm <= end:
                continue
            p0 = np.asarray(seg.start, float)
            d = np.asarray(seg.end, float) - p0
            length = float(np.hypot(*d))
            d /= length
            s0 = min(seg.end_trim, length / 2 - section_width / 2)
            count = max(1, int((length - 2 * s0) // section_width))
            rel = X - p0
            s = rel @ d
            across = np.abs(rel[:, 0] * d[1] - rel[:, 1] * d[0])
            inside = (s >= s0) & (s <= length - s0) & (across <= seg.thickness / 2 * 1.01)
            index = np.minimum(
                ((s[inside] - s0) / (length - 2 * s0) * count).astype(np.int64), count - 1
            )
            bins[np.nonzero(inside)[0]] = n_bins + index
            self.ligaments.append((xm, ym, n_bins, count))
            n_bins += count
        self._node_bins = bins
        self._n_bins = n_bins
        nodes = np.zeros(n_bins, dtype=np.int64)
        np.add.at(nodes, bins[bins >= 0], 1)
        total = np.zeros_like(nodes)
        self.comm.Allreduce(nodes, total, op=MPI.SUM)
        self._populated = total > 0
        self.ruptured = np.zeros(len(self.ligaments), dtype=bool)
        self.events: list[dict] = []

    def reset(self) -> None:
        self.ruptured[:] = False
        self.events = []
        self.offset = 0.0

    def update(self, t: float) -> list[dict]:
        """Record the ligaments that broke since the last call; returns the new events."""
        section_max = np.full(self._n_bins, -np.inf)
        mask = self._node_bins >= 0
        np.maximum.at(section_max, self._node_bins[mask], self._w.x.array[self._dofs[mask]])
        self.comm.Allreduce(MPI.IN_PLACE, section_max, op=MPI.MAX)
        broken = (section_max < self.threshold) & self._populated
        new = []
        ruptured_now = {}
        for xm, ym, first, count in self.ligaments:
            key = (xm, ym)
            ruptured_now[key] = ruptured_now.get(key, False) or bool(
                broken[first : first + count].any()
            )
        reported = set()
        for k, (xm, ym, _, _) in enumerate(self.ligaments):
            if self.ruptured[k] or not ruptured_now[(xm, ym)]:
                continue
            self.ruptured[k] = True  # every piece of the ligament; one event for it
            if (xm, ym) in reported:
                continue
            reported.add((xm, ym))
            x = xm + self.offset
            event = {
                "t": t,
                "x": x,
                "y": ym,
                "ligament": k,
                "precracked": bool(x < self.precrack and abs(ym) < 1e-9),
            }
            new.append(event)
            self.events.append(event)
        return new

    def last_on_crack_line(self) -> float:
        """x of the farthest watched ligament that the crack line y = 0 crosses."""
        xs = [x for x, y, _, _ in self.ligaments if abs(y) < 1e-9]
        return max(xs) if xs else np.inf

    def unbroken_before(self, x: float) -> bool:
        """True while a watched ligament ahead of the tip, at most at x, is still whole."""
        tip = self.tip()
        return any(
            tip < xm <= x and not r for (xm, _, _, _), r in zip(self.ligaments, self.ruptured)
        )

    def tip(self) -> float:
        """The farthest undeformed x of a ruptured ligament (the pre-crack tip at least), in
        the material's frame."""
        xs = [x + self.offset for (x, _, _, _), r in zip(self.ligaments, self.ruptured) if r]
        return max([self.precrack, *xs])
