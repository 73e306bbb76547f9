"""The case section of a steady-state scene: a crack running steadily, in its own frame.

A leaf module (it imports only the schema building blocks), so that config can hold it.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from softfoam_app.case.fields import Fraction, Positive, Section


class Steady(Section):
    """Solve the travelling wave of the pre-cracked strip in the frame of its tip.

    With this section the case's loading levels are not run: each speed (or G) is one
    steady state, solved by continuation from the fastest to the slowest."""

    speeds: Annotated[list[Positive], Field(min_length=1)] | None = None
    """Crack speeds v (in r m Wc); G (the stretch) is solved for. Run fastest first."""
    hold_G: Annotated[list[Positive], Field(min_length=1)] | None = None
    """Instead of speeds: G = W_eff H levels (r Wc); the speed is solved for. Run highest
    first. A G below the arrest threshold has no steady state and stops with a message."""
    tip_position: Positive | None = None
    """x (undeformed) of the crack-line node where the tip is pinned; null = half the
    strip's length. Material streams from x = L (intact, phi = 1) towards x = 0."""
    tip_level: Fraction = 0.5
    """phi at the pinned tip node (the tip is this level set of phi on the crack line)."""
    streamwise: Literal["galerkin", "supg"] = "supg"
    """Discretisation of the streamwise (advective) phase-kinetics term v/m dphi/dx.
    supg (default): streamline-upwind Petrov-Galerkin, which gives time stepping's G(v)
    on the same mesh within 0.3 % at h = 0.125 r (0.4-1.5 % at h = 0.5 r); galerkin:
    plain Galerkin (stable while the cell Peclet number v h / (2 m kappa), reported, is
    below 1), 1-4 % below time stepping at h = 0.5 r (docs/steady_state.md)."""
    irreversibility: bool = False
    """true: phi never grows along a streamline (dphi/dx >= 0 here), each node's phase
    equation (1/m) dphi/dt + <dPi/dphi>_+ = 0 with <.>_+ smoothed (see
    irreversibility_smoothing). Converges at fast speeds only (the frozen regions are
    pure advection, which this Galerkin/SUPG discretisation does not hold); it moved G by
    0.05 % at v = 5.1 (docs/steady_state.md). false (default): the smooth equation
    without <.>_+; where the wake heals is measured (healing_fraction)."""
    irreversibility_smoothing: Positive = 1.0e-5
    """e of the smoothed <x>_+ = (x + sqrt(x^2 + e^2))/2 applied to each node's assembled
    dPi/dphi (units Wc r^2, typical values 0.01-1 in the process zone)."""
    broken_line_behind: Positive | None = None
    """Hold phi = 0 on the crack line from this distance behind the tip to the outflow:
    the irreversibility of the broken line (time stepping keeps phi there at the 0 it
    reached). null: the line is free (it may heal a little: phi_min in summary.json)."""
    broken_stiffness: Annotated[float, Field(ge=0, le=1e-2)] = 1.0e-6
    """A linear stiffness epsilon mu (1 - g(phi)) Grad u : Grad w in the mechanics only
    (not in the energy the phase field sees): fully broken cells (phi = 0 at all nodes)
    have no stiffness, which time stepping's viscous term eta/(2 dt) supplies; a steady
    state has none (docs/steady_state.md gives its share of G, below 1e-5)."""
    initial_G: Positive | None = None
    """G (r Wc) of the first solve's starting guess; null = 1.25 Gamma_bulk (1 + 0.2 v)."""
    rtol: Positive = 1.0e-8
    """Newton: stop when the residual norm is below rtol times its first value, ..."""
    atol: Positive = 1.0e-10
    """... or below atol."""
    max_iterations: Annotated[int, Field(ge=2, le=200)] = 30
    """Newton iterations allowed for one steady solve (a pseudo-time step of the start
    gets at most 10: one that needs more is retried with a shorter step)."""
    pseudo_time_initial: Positive = 0.1
    """First pseudo-time step of the moving-frame transient that starts the first speed
    (and any speed whose direct Newton solve failed); it grows until the steady state."""
    pseudo_time_growth: Annotated[float, Field(gt=1, le=10)] = 8.0
    """Growth factor of the pseudo-time step after a converged step."""
    pseudo_time_steps: Annotated[int, Field(ge=1, le=1000)] = 60
    """Pseudo-time steps allowed before a speed counts as failed."""
    wake_window: tuple[float, float] = (0.15, 0.35)
    """Fractions of the length between which the wake's column energy is averaged."""
    ahead_window: tuple[float, float] = (0.75, 0.95)
    """Fractions of the length between which the far-ahead column energy is averaged."""

    @model_validator(mode="after")
    def _one_mode(self) -> Steady:
        if (self.speeds is None) == (self.hold_G is None):
            raise ValueError("give either speeds or hold_G (one of them)")
        values = self.speeds if self.speeds is not None else self.hold_G
        if len(set(values)) != len(values):
            raise ValueError(f"{values} repeats a value")
        for name in ("wake_window", "ahead_window"):
            lo, hi = getattr(self, name)
            if not 0 <= lo < hi <= 1:
                raise ValueError(f"{name} {[lo, hi]} must satisfy 0 <= a < b <= 1")
        return self

    @property
    def mode(self) -> str:
        return "speed" if self.speeds is not None else "G"


def check_case(case) -> None:
    """What a steady-state case needs of the rest of the case (raises ValueError).

    Called by Case's validator, before any mesh is made."""
    geometry, material = case.geometry, case.material
    if geometry.kind != "bulk_strip":
        raise ValueError(
            f"a {geometry.kind} strip has no steady state in the tip's frame (its "
            f"structure is not uniform along the crack, which advances ligament by "
            f"ligament); steady states need geometry.kind bulk_strip, time stepping (no "
            f"steady section) runs this geometry"
        )
    if material.kind != "foam":
        raise ValueError(
            f"material kind {material.kind} is not supported by the steady section (foam only)"
        )
    if material.scatter.relative_std != 0:
        raise ValueError(
            f"material.scatter.relative_std must be 0 with a steady section (got "
            f"{material.scatter.relative_std}): scattered properties are carried with the "
            f"material through the tip's frame, so no state is steady"
        )
    tip = case.steady.tip_position
    if tip is not None and not 0 < tip < geometry.length:
        raise ValueError(
            f"steady.tip_position ({tip}) must lie inside the strip (0, {geometry.length})"
        )
