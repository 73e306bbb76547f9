"""The case file of the magnet_chain scene (scenes/magnet_chain.py)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from softfoam_app.case.fields import SceneOutput, Section


class Chain(Section):
    """The chain of unit cells and the cell law."""

    cells: int = Field(20, ge=1, le=5000)
    """Number of unit cells N in series."""
    alpha: float = Field(0.57, gt=0, lt=128.0 / 3.0)
    """Matrix elasticity over magnetic attraction, 2 pi mu A_p L^4 / (3 mu0 m^2) (Eq. 4.5);
    0.57 for 26 % PDMS. Below 128/3 the cell law softens after contact (a trough exists)."""
    strength_scatter: float = Field(0.0, ge=0, lt=1)
    """Half-width of the uniform scatter of the link strengths c_i in [1 - w, 1 + w]
    (0: identical magnets, the source's idealisation)."""
    seed: int = 0
    """Seed of the link-strength scatter (numpy default_rng)."""
    stress_scale_kpa: float = Field(5.4, gt=0)
    """3 mu0 m^2 / (2 pi A L^4) in kPa (5.4 in the source): converts the dimensionless
    stresses and energies into kPa and kJ/m^3 in the summary."""


class Loading(Section):
    """Quasi-static imposed overall stretch: 1 -> max_stretch, then back to 1 if unload."""

    max_stretch: float = Field(30.0, gt=1)
    """Largest overall stretch Lambda. All links are open beyond the stretch at which one
    open cell reaches the contact attraction again (28.07 for alpha = 0.57)."""
    steps: int = Field(600, ge=10, le=200000)
    """Evenly spaced Lambda values per leg (events are added to them exactly)."""
    unload: bool = True
    """Unload back to Lambda = 1 after loading (the hysteresis loop)."""


class CASE(Section):
    """A magnet-chain case file."""

    scene: Literal["magnet_chain"] = "magnet_chain"
    name: str = "magnet_chain"
    chain: Chain = Chain()
    loading: Loading = Loading()
    output: SceneOutput = SceneOutput()
