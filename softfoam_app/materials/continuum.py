"""The homogenised continuum of a structured strip: the structure's own cell energy about
its free uniaxial path, tabulated and interpolated. Written once for numpy and UFL.

With C = F2^T F2 the in-plane right Cauchy-Green tensor of the plane-strain F = diag(F2, 1),
in the lattice's axes (y the loading direction, x along the crack line):

    W(C) = w(s) + P(r; s) + g/2 q,
    s = sqrt(C22),  t = sqrt(C11),  r = ln(t / l(s)),  q = C12^2 / (C11 C22),

where, measured on the structure's mirror cell in plane-strain tension along y
(measure.effective, measure.homogenise):

- w(s) is W_eff on the free uniaxial path (zero lateral force), its slope w'(s) the
  nominal stress, and l(s) the lateral stretch there;
- P(r; s) = sum_{j=2..m} a_j(s) r^j is the cell's energy with its lateral stretch held off
  the free one, t = l(s) exp(r) (P has no linear term: the path is balanced; 2 a_2 = k l^2
  with k the lateral stiffness d2W_eff/dlx2);
- g is a shear modulus (q is the square of the cosine of the angle between the deformed
  material axes, q = gamma^2 for a small shear gamma).

On the path (r = 0, q = 0) the energy, nominal stress and lateral stretch are the cell's;
off it, the cell's own biaxial energy as fitted. The law is frame-indifferent (a function
of C) and keeps the lattice's mirror symmetries (x -> -x flips C12 only).

w and l are piecewise cubic Hermite functions of s on the fit's knots (C1): w with the
measured stress as its slopes, l with monotone (Fritsch-Carlson) slopes, which keep it
between its neighbouring knot values (positive); the a_j likewise. Below the first knot and
above the last, w continues as its quadratic Taylor polynomial there and l, a_j as their
tangent lines. Outside the offsets measured, [r_lo, r_hi], P continues as its quadratic
Taylor polynomial at the nearer end, with a curvature of at least that at r = 0, so the
law stays convex in r. All of it C1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

LAW = (
    "W = w(s) + sum_j a_j(s) r^j + g/2 q, s = sqrt(C22), t = sqrt(C11), r = ln(t/l(s)), "
    "q = C12^2/(C11 C22) (plane strain; w, l, a_j cubic Hermite in s)"
)


def hermite_pieces(x, y, m, extend_quadratic: bool) -> list[np.ndarray]:
    """Power-form pieces (coefficients of 1, d, d^2, d^3) of the cubic Hermite interpolant
    of (x, y, slopes m): one below x[0] (d = s - x[0]), one per interval (d = s - x[i]),
    one above x[-1] (d = s - x[-1]), the outer two the quadratic Taylor polynomial at the
    end (extend_quadratic) or its tangent line."""
    x, y, m = (np.asarray(v, dtype=float) for v in (x, y, m))
    pieces = []
    for i in range(len(x) - 1):
        h = x[i + 1] - x[i]
        chord = (y[i + 1] - y[i]) / h
        a2 = (3 * chord - 2 * m[i] - m[i + 1]) / h
        a3 = (m[i] + m[i + 1] - 2 * chord) / h**2
        pieces.append(np.array([y[i], m[i], a2, a3]))
    first, last = pieces[0], pieces[-1]
    h = x[-1] - x[-2]
    low = first[2] if extend_quadratic else 0.0
    high = (last[2] + 3 * last[3] * h) if extend_quadratic else 0.0
    return [
        np.array([y[0], m[0], low, 0.0]),
        *pieces,
        np.array([y[-1], m[-1], high, 0.0]),
    ]


def _poly(c, d):
    return c[0] + d * (c[1] + d * (c[2] + d * c[3]))


@dataclass(frozen=True)
class CellLaw:
    """The fitted law: its knots in s and, at each, the cell's W_eff, nominal stress,
    lateral stretch (with its slopes) and the coefficients a_2..a_m of P (with slopes)."""

    knots: tuple[float, ...]
    energy: tuple[float, ...]
    stress: tuple[float, ...]
    lateral: tuple[float, ...]
    lateral_slope: tuple[float, ...]
    offsets: tuple[tuple[float, ...], ...]  # per knot: a_2 .. a_m
    offset_slopes: tuple[tuple[float, ...], ...]
    offset_range: tuple[float, float]
    shear_modulus: float

    def __post_init__(self):
        n = len(self.knots)
        if n < 2:
            raise ValueError(f"a cell law needs at least 2 knots, got {n}")
        names = ("energy", "stress", "lateral", "lateral_slope", "offsets", "offset_slopes")
        if any(len(getattr(self, name)) != n for name in names):
            raise ValueError("a cell law's knot data differ in length")
        if np.any(np.diff(self.knots) <= 0):
            raise ValueError("a cell law's knots must increase")
        lo, hi = self.offset_range
        if not lo < 0 < hi:
            raise ValueError(f"a cell law's offset range must contain 0, got {lo}, {hi}")

    @property
    def degree(self) -> int:
        return len(self.offsets[0]) + 1

    def pieces(self) -> dict[str, list[np.ndarray]]:
        """The Hermite pieces of w, l and each a_j (hermite_pieces)."""
        a, da = np.asarray(self.offsets), np.asarray(self.offset_slopes)
        out = {
            "w": hermite_pieces(self.knots, self.energy, self.stress, True),
            "l": hermite_pieces(self.knots, self.lateral, self.lateral_slope, False),
        }
        for j in range(a.shape[1]):
            out[f"a{j + 2}"] = hermite_pieces(self.knots, a[:, j], da[:, j], False)
        return out

    def _origins(self) -> np.ndarray:
        return np.array([self.knots[0], *self.knots])

    # ------------------------------------------------------------------ numpy
    def functions(self, s, order: int = 0) -> dict[str, np.ndarray]:
        """w, l and the a_j (or their order-th derivatives in s, order <= 2) at s."""
        s = np.asarray(s, dtype=float)
        index = np.searchsorted(np.asarray(self.knots), s, side="right")
        d = s - self._origins()[index]
        out = {}
        for name, pieces in self.pieces().items():
            c0, c1, c2, c3 = np.moveaxis(np.asarray(pieces)[index], -1, 0)
            if order == 0:
                out[name] = c0 + d * (c1 + d * (c2 + d * c3))
            elif order == 1:
                out[name] = c1 + d * (2 * c2 + 3 * d * c3)
            elif order == 2:
                out[name] = 2 * c2 + 6 * d * c3
            else:
                raise ValueError(f"order must be 0, 1 or 2, got {order}")
        return out

    def _offset_energy(self, r, a, ops):
        """P(r) from the coefficients a = [a_2, ...] (numpy or UFL through ops)."""
        lo, hi = self.offset_range

        def P(x, k):  # k-th derivative of the polynomial at x
            total = 0
            for j, aj in enumerate(a, start=2):
                if j >= k:
                    factor = float(np.prod(range(j - k + 1, j + 1)))
                    total = total + factor * aj * x ** (j - k)
            return total

        if len(a) == 1:  # quadratic: convex in r everywhere, no ends needed
            return a[0] * r**2
        floor = 2 * a[0]  # the curvature at r = 0
        ends = []
        for end in (lo, hi):
            curvature = ops["max"](P(end, 2), floor)
            ends.append(P(end, 0) + P(end, 1) * (r - end) + curvature / 2 * (r - end) ** 2)
        inside = P(r, 0)
        return ops["where"](r < lo, ends[0], ops["where"](r > hi, ends[1], inside))

    def energy_at(self, t, s) -> np.ndarray:
        """W at F = diag(t, s) (numpy)."""
        f = self.functions(s)
        r = np.log(np.asarray(t, dtype=float) / f["l"])
        a = [f[f"a{j}"] for j in range(2, self.degree + 1)]
        ops = {"max": np.maximum, "where": np.where}
        return f["w"] + self._offset_energy(r, a, ops)

    def path(self, stretches) -> dict[str, np.ndarray]:
        """The law's own free uniaxial path: lateral stretch, W and nominal stress."""
        s = np.asarray(stretches, dtype=float)
        f, df = self.functions(s), self.functions(s, 1)
        return {"stretch": s, "lateral_stretch": f["l"], "W": f["w"], "nominal_stress": df["w"]}

    def small_strain_moduli(self) -> dict[str, float]:
        """The orthotropic moduli C11, C12, C22 of the law about the first knot."""
        s0 = self.knots[0]
        f, df, d2f = self.functions(s0), self.functions(s0, 1), self.functions(s0, 2)
        lateral = float(f["l"])
        C11 = float(2 * f["a2"]) / lateral**2
        C12 = float(-df["l"]) * C11
        return {"C11": C11, "C12": C12, "C22": float(d2f["w"]) + C12**2 / C11}

    # ------------------------------------------------------------------ UFL
    def density(self, F2, lateral=1.0):
        """W of a UFL in-plane deformation gradient F2 (plane strain, F33 = 1); lateral
        (a number or a UFL field) weights the off-path term P(r)."""
        import ufl

        C = F2.T * F2
        s, t = ufl.sqrt(C[1, 1]), ufl.sqrt(C[0, 0])
        q = C[0, 1] ** 2 / (C[0, 0] * C[1, 1])
        pieces = self.pieces()
        origins = self._origins()
        ops = {"max": ufl.max_value, "where": ufl.conditional}

        def piece(index):
            d = s - float(origins[index])
            value = {name: _poly(p[index], d) for name, p in pieces.items()}
            r = ufl.ln(t / value["l"])
            a = [value[f"a{j}"] for j in range(2, self.degree + 1)]
            return value["w"] + lateral * self._offset_energy(r, a, ops)

        expression = piece(len(origins) - 1)
        for index in range(len(origins) - 2, -1, -1):
            expression = ufl.conditional(
                ufl.lt(s, float(origins[index + 1])), piece(index), expression
            )
        import os
        if os.environ.get("BARRIER"):
            return expression + self.shear_modulus / 2 * q / (1 - q)
        return expression + self.shear_modulus / 2 * q

    def summary(self) -> dict:
        return {
            "law": LAW,
            "knots": list(self.knots),
            "W_eff": list(self.energy),
            "nominal_stress": list(self.stress),
            "lateral_stretch": list(self.lateral),
            "offset_coefficients": [list(a) for a in self.offsets],
            "offset_range": list(self.offset_range),
            "shear_modulus": self.shear_modulus,
            "small_strain_moduli": self.small_strain_moduli(),
        }
