"""The homogenised continuum of a structured strip: the structure's own cell energy about
its free uniaxial path, tabulated and interpolated. Written once for numpy and UFL.

With C = F2^T F2 the in-plane right Cauchy-Green tensor of the plane-strain F = diag(F2, 1),
in the lattice's axes (y the loading direction, x along the crack line):

    W(C) = w(s) + P(r; s) + g(s)/2 q/(1 - q),
    s = sqrt(C22),  t = sqrt(C11),  r = ln(t / l(s)),  q = C12^2 / (C11 C22),

where, measured on the structure's mirror cell in plane-strain tension along y
(measure.effective, measure.homogenise):

- w(s) is W_eff on the free uniaxial path (zero lateral force), its slope w'(s) the
  nominal stress, and l(s) the lateral stretch there;
- P(r; s) = sum_{j=2..m} a_j(s) r^j is the cell's energy with its lateral stretch held off
  the free one, t = l(s) exp(r) (P has no linear term: the path is balanced; 2 a_2 = k l^2
  with k the lateral stiffness d2W_eff/dlx2);
- g(s) is the cell's shear modulus on the path, g = W_,C12C12 C11 C22, measured by a small
  shear of the balanced cell (measure.effective.shear_response); q is the square of the
  cosine of the angle between the deformed material axes (q = gamma^2 for a small shear
  gamma), and q/(1 - q) = C12^2 / J^2 (J = det F2) a barrier: infinite where the cell
  collapses flat. In UFL it is written C12^2 exp(-2 ln J), not a number for J <= 0, so
  that no state with det F <= 0 has a finite energy (C alone cannot tell J from -J).

On the path (r = 0, q = 0) the energy, nominal stress and lateral stretch are the cell's;
off it, the cell's own biaxial energy as fitted. The law is frame-indifferent (a function
of C) and keeps the lattice's mirror symmetries (x -> -x flips C12 only).

w, l and g are piecewise cubic Hermite functions of s on the fit's knots (C1): w with the
measured stress as its slopes, l and g with monotone (Fritsch-Carlson) slopes, which keep
them between their neighbouring knot values (positive); the a_j likewise. Below the first
knot and above the last, w continues as its quadratic Taylor polynomial there, the a_j as
their tangent lines, and l and g as exponentials, the tangent lines of ln l and ln g (C1,
and positive at every stretch, so r and the law stay finite past the fitted range: a
tangent line of l reached 0 at s = 9.76 on the 9 % zigzag). Outside the offsets measured,
[r_lo, r_hi], P continues as its quadratic Taylor polynomial at the nearer end, with a
curvature of at least that at r = 0, so the law stays convex in r. All of it C1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

LAW = (
    "W = w(s) + sum_j a_j(s) r^j + g(s)/2 q/(1-q), s = sqrt(C22), t = sqrt(C11), "
    "r = ln(t/l(s)), q = C12^2/(C11 C22) (plane strain; w, l, g, a_j cubic Hermite in s)"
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


# The functions of s that stay positive: continued past the knots as exponentials.
POSITIVE = ("l", "g", "v")


def _poly(c, d):
    return c[0] + d * (c[1] + d * (c[2] + d * c[3]))


@dataclass(frozen=True)
class CellLaw:
    """The fitted law: its knots in s and, at each, the cell's W_eff, nominal stress,
    lateral stretch (with its slopes), the coefficients a_2..a_m of P (with slopes) and
    the shear modulus g (with its slopes)."""

    knots: tuple[float, ...]
    energy: tuple[float, ...]
    stress: tuple[float, ...]
    lateral: tuple[float, ...]
    lateral_slope: tuple[float, ...]
    offsets: tuple[tuple[float, ...], ...]  # per knot: a_2 .. a_m
    offset_slopes: tuple[tuple[float, ...], ...]
    offset_range: tuple[float, float]
    shear: tuple[float, ...]  # per knot: g(s), the measured shear modulus (constant: equal)
    shear_slope: tuple[float, ...]
    # per knot: the cell's viscous fraction f(s) (its path dissipation over a solid's);
    # empty: none measured (the model takes the volume fraction)
    viscosity: tuple[float, ...] = ()
    viscosity_slope: tuple[float, ...] = ()

    def __post_init__(self):
        n = len(self.knots)
        if n < 2:
            raise ValueError(f"a cell law needs at least 2 knots, got {n}")
        names = (
            "energy",
            "stress",
            "lateral",
            "lateral_slope",
            "offsets",
            "offset_slopes",
            "shear",
            "shear_slope",
        )
        if self.viscosity:
            names = (*names, "viscosity", "viscosity_slope")
        if any(len(getattr(self, name)) != n for name in names):
            raise ValueError("a cell law's knot data differ in length")
        if np.any(np.diff(self.knots) <= 0):
            raise ValueError("a cell law's knots must increase")
        lo, hi = self.offset_range
        if not lo < 0 < hi:
            raise ValueError(f"a cell law's offset range must contain 0, got {lo}, {hi}")
        if min(self.shear) <= 0 or min(self.lateral) <= 0 or min(self.viscosity, default=1) <= 0:
            raise ValueError(
                "a cell law's shear modulus, lateral stretch and viscosity must be positive"
            )

    @classmethod
    def with_constant_shear(cls, shear_modulus: float, **data) -> CellLaw:
        """A law whose g does not depend on s."""
        n = len(data["knots"])
        return cls(**data, shear=(float(shear_modulus),) * n, shear_slope=(0.0,) * n)

    @property
    def degree(self) -> int:
        return len(self.offsets[0]) + 1

    def pieces(self) -> dict[str, list[np.ndarray]]:
        """The Hermite pieces of w, l, g and each a_j (hermite_pieces); for the positive l
        and g (POSITIVE) the outer two pieces are ln l and ln g's tangent lines instead."""
        a, da = np.asarray(self.offsets), np.asarray(self.offset_slopes)
        out = {
            "w": hermite_pieces(self.knots, self.energy, self.stress, True),
            "l": hermite_pieces(self.knots, self.lateral, self.lateral_slope, False),
            "g": hermite_pieces(self.knots, self.shear, self.shear_slope, False),
        }
        if self.viscosity:
            out["v"] = hermite_pieces(self.knots, self.viscosity, self.viscosity_slope, False)
        for name in (
            name for name in POSITIVE if name in out
        ):  # (value, slope) -> (ln value, slope / value) at both ends
            for end in (0, -1):
                c = out[name][end]
                out[name][end] = np.array([np.log(c[0]), c[1] / c[0], 0.0, 0.0])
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
        if order not in (0, 1, 2):
            raise ValueError(f"order must be 0, 1 or 2, got {order}")
        outside = (index == 0) | (index == len(self.knots))
        out = {}
        for name, pieces in self.pieces().items():
            c0, c1, c2, c3 = np.moveaxis(np.asarray(pieces)[index], -1, 0)
            values = [
                c0 + d * (c1 + d * (c2 + d * c3)),
                c1 + d * (2 * c2 + 3 * d * c3),
                2 * c2 + 6 * d * c3,
            ]
            if name in POSITIVE:  # exp of the linear ln outside: derivatives c1^k exp(...)
                extended = np.exp(c0 + c1 * d) * c1**order
                values[order] = np.where(outside, extended, values[order])
            out[name] = values[order]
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

    def energy_at(self, t, s, q=0.0) -> np.ndarray:
        """W at C11 = t^2, C22 = s^2, C12^2 = q t^2 s^2 (numpy; q = 0: F = diag(t, s))."""
        f = self.functions(s)
        r = np.log(np.asarray(t, dtype=float) / f["l"])
        a = [f[f"a{j}"] for j in range(2, self.degree + 1)]
        ops = {"max": np.maximum, "where": np.where}
        q = np.asarray(q, dtype=float)
        return f["w"] + self._offset_energy(r, a, ops) + f["g"] / 2 * q / (1 - q)

    def shear_modulus(self, s) -> np.ndarray:
        """g(s) (numpy)."""
        return self.functions(s)["g"]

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
        (a number or a UFL field) weights the off-path term P(r).

        The shear term is written g/2 C12^2 exp(-2 ln J), J = det F2, which is
        g/2 q/(1 - q) for J > 0 and not a number for J <= 0: a state with det F <= 0 (which
        C alone cannot tell from J > 0) has no finite energy or residual, so Newton cannot
        step into it unnoticed. (C12^2 / sqrt(J)^4 would do as much, but the kernels'
        -funsafe-math-optimizations fold it to C12^2 / J^2.)"""
        import ufl

        C = F2.T * F2
        s, t = ufl.sqrt(C[1, 1]), ufl.sqrt(C[0, 0])
        shear_ratio = C[0, 1] ** 2 * ufl.exp(-2 * ufl.ln(ufl.det(F2)))  # q / (1 - q)
        value = {name: self._ufl_function(s, name) for name in self.pieces() if name != "v"}
        r = ufl.ln(t / value["l"])
        a = [value[f"a{j}"] for j in range(2, self.degree + 1)]
        ops = {"max": ufl.max_value, "where": ufl.conditional}
        return value["w"] + lateral * self._offset_energy(r, a, ops) + value["g"] / 2 * shear_ratio

    def _ufl_function(self, s, name: str):
        """One of the law's functions of s (w, l, g, v or an a_j) in UFL: its piece's
        coefficients and origin picked by s (a chain of conditionals over constants, whose
        derivatives vanish), then one polynomial in d = s - origin, or the exponential of
        its linear part below the first knot and above the last for the positive ones.
        One expression however many knots, where a chain of whole pieces would make the
        kernels evaluate, and differentiate, every piece at every point."""
        import ufl

        origins = self._origins()
        coefficients = np.asarray(self.pieces()[name])

        def pick(values):
            expression = ufl.as_ufl(float(values[-1]))
            for index in range(len(values) - 2, -1, -1):
                expression = ufl.conditional(
                    ufl.lt(s, float(origins[index + 1])), float(values[index]), expression
                )
            return expression

        d = s - pick(origins)
        c = [pick(coefficients[:, k]) for k in range(4)]
        inner = _poly(c, d)
        if name not in POSITIVE:
            return inner
        outside = ufl.Or(ufl.lt(s, float(origins[1])), ufl.ge(s, float(origins[-1])))
        return ufl.conditional(outside, ufl.exp(c[0] + c[1] * d), inner)

    def viscosity_fraction(self, F2):
        """f(s) of a UFL in-plane deformation gradient F2 (s = sqrt(C22)): the continuum's
        viscosity as a fraction of the solid's, or None where the law has none."""
        if not self.viscosity:
            return None
        import ufl

        return self._ufl_function(ufl.sqrt((F2.T * F2)[1, 1]), "v")

    def summary(self) -> dict:
        return {
            "law": LAW,
            "knots": list(self.knots),
            "W_eff": list(self.energy),
            "nominal_stress": list(self.stress),
            "lateral_stretch": list(self.lateral),
            "offset_coefficients": [list(a) for a in self.offsets],
            "offset_range": list(self.offset_range),
            "shear_modulus": list(self.shear),
            "viscous_fraction": list(self.viscosity),
            "small_strain_moduli": self.small_strain_moduli(),
        }
