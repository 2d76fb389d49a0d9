"""Vertical track irregularity: German PSD and trigonometric series (Eqs. 34-36 of [1]).

Conventions
-----------
* Irregularity ``z(x)`` in m, positive **downward** (a dip of the rail top), like every vertical
  displacement in ttb. ``x`` is the position along the line (m); the train travels towards +x.
* Angular wave number ``n`` in rad/m (wavelength ``2 pi / n``); PSD ``S_v(n)`` in
  m^2 / (rad/m).

Amplitude convention (Eq. 34 restored)
--------------------------------------
The extraction of Eq. (34) reads ``2 k = 1 N2 S v ( n k ) d n k cos(...)``: the leading factor
is ``sqrt(2)`` and the square root over ``S_v(n_k) dn`` was lost (a plain ``2 S dn`` would not
even have the unit of length). With the German spectrum read as a **one-sided** PSD
(defined for ``n > 0``, variance ``sigma^2 = int_0^inf S_v dn``) the series

.. math::
    z(x) = \\sum_{k=1}^{N} \\sqrt{2 S_v(n_k) \\Delta n}\\, \\cos(n_k x + \\theta_k)

has variance ``sum a_k^2 / 2 = sum S_v(n_k) dn ~ int_{n_min}^{n_max} S_v dn``: the ``sqrt(2)``
compensates the mean square ``1/2`` of a cosine. The ``"two-sided"`` option reads Eq. (36) as
a two-sided PSD (``S_one = 2 S_v``) and uses ``a_k = 2 sqrt(S_v dn)``, variance ``2 int S_v dn``.

Harmonics sit at the mid-points ``n_k = n_min + (k - 1/2) dn``, ``k = 1..N``,
``N = round((n_max - n_min)/dn)`` (790 for Table 3), so that ``sum S_v(n_k) dn`` is the midpoint
rule for the band integral. Phases ``theta_k ~ U(0, 2 pi)`` from
``numpy.random.default_rng(seed)``.

Every wheelset rides the same profile (Eq. 35): wheelset ``j`` at ``x_front(t) - offset_j``.
Before a wheelset reaches the modelled rail (and after it leaves) it rides the irregularity on
rigid ground; the coupled solvers implement that.

References
----------
.. [1] Wu, Z.; Zhang, N.; Yao, J.; Poliakov, V. Appl. Sci. 2022, 12, 5929.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.integrate
import scipy.signal

from ttb.params import IrregularityParams

__all__ = [
    "german_psd",
    "psd_variance",
    "IrregularityProfile",
    "generate_irregularity",
    "irregularity_many",
    "wheel_irregularity",
    "wheel_irregularity_kinematics",
    "WheelSeries",
    "wheel_series",
    "estimate_psd",
    "VarianceCheck",
    "variance_check",
]

# cap on the number of elements of one (chunk of positions) x (harmonics) block
_CHUNK_ELEMENTS = 2_000_000


def german_psd(n: np.ndarray | float, p: IrregularityParams) -> np.ndarray:
    """German vertical track irregularity PSD, Eq. (36) of [1].

    Parameters
    ----------
    n : array_like
        Angular wave number (rad/m), > 0.
    p : IrregularityParams
        ``A_v`` (m rad), ``n_r``, ``n_c`` (rad/m) of Table 3.

    Returns
    -------
    ndarray
        ``S_v(n) = A_v n_c^2 / ((n^2 + n_r^2)(n^2 + n_c^2))`` in m^2/(rad/m), same shape as
        ``n``.
    """
    n = np.asarray(n, dtype=float)
    # Eq. (36)
    return p.A_v * p.n_c**2 / ((n**2 + p.n_r**2) * (n**2 + p.n_c**2))


def psd_variance(p: IrregularityParams, n_lo: float | None = None,
                 n_hi: float | None = None) -> float:
    """``int S_v dn`` over ``[n_lo, n_hi]`` (default the generated band) by adaptive quadrature.

    This is the variance of the profile (m^2) under the one-sided convention (twice it for
    ``"two-sided"``, see :func:`generate_irregularity`); computed independently of the series.
    """
    lo = p.n_min if n_lo is None else n_lo
    hi = p.n_max if n_hi is None else n_hi
    val, _ = scipy.integrate.quad(lambda n: float(german_psd(n, p)), lo, hi,
                                  epsabs=0.0, epsrel=1e-12, limit=200)
    return val


def _uniform_step(x: np.ndarray) -> float | None:
    """Step of a 1-D uniformly spaced array (relative tolerance 1e-9), else None."""
    if x.ndim != 1 or x.size < 64:
        return None
    d = np.diff(x)
    h = (x[-1] - x[0]) / (x.size - 1)
    if h == 0 or np.max(np.abs(d - h)) > 1e-9 * abs(h):
        return None
    return float(h)


@dataclass(frozen=True)
class IrregularityProfile:
    """A trigonometric-series irregularity profile ``z(x) = sum a_k cos(n_k x + theta_k)``.

    Attributes
    ----------
    n_k : ndarray (N,)
        Angular wave numbers (rad/m).
    amplitude : ndarray (N,)
        Amplitudes ``a_k`` (m).
    phase : ndarray (N,)
        Phases ``theta_k`` (rad).

    Notes
    -----
    Positive ``z`` is downward (a dip). The methods accept positions of any shape and return
    the same shape. Evaluation is exact (no interpolation): on 1-D uniformly spaced positions
    with uniformly spaced ``n_k`` the series is summed by a chirp-z transform
    (O((N + n_x) log)), otherwise by cosines of the outer product in bounded-memory chunks.
    """

    n_k: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray

    def __post_init__(self) -> None:
        arrs = [np.asarray(getattr(self, f), dtype=float).ravel()
                for f in ("n_k", "amplitude", "phase")]
        if not (arrs[0].shape == arrs[1].shape == arrs[2].shape):
            raise ValueError(
                f"n_k, amplitude, phase must have the same length, got "
                f"{arrs[0].size}, {arrs[1].size}, {arrs[2].size}"
            )
        for name, a in zip(("n_k", "amplitude", "phase"), arrs, strict=True):
            if not np.all(np.isfinite(a)):
                raise ValueError(f"IrregularityProfile.{name} must be finite")
            a.setflags(write=False)
            object.__setattr__(self, name, a)

    @property
    def variance(self) -> float:
        """Mean square of the profile over a common period, ``sum a_k^2 / 2`` (m^2)."""
        return float(0.5 * np.sum(self.amplitude**2))

    @property
    def rms(self) -> float:
        """Root mean square (m)."""
        return math.sqrt(self.variance)

    def _coefficients(self, order: int) -> np.ndarray:
        """Complex coefficients c_k of d^order z/dx^order = Re sum c_k exp(i n_k x)."""
        return self.amplitude * np.exp(1j * self.phase) * (1j * self.n_k) ** order

    def _series(self, x: np.ndarray, orders: tuple[int, ...]) -> list[np.ndarray]:
        x = np.asarray(x, dtype=float)
        shape = x.shape
        flat = x.ravel()
        coef = np.stack([self._coefficients(o) for o in orders])  # (n_orders, N)
        out = _sum_series(self.n_k, coef, flat)
        return [o.reshape(shape) for o in out]

    def z(self, x: np.ndarray) -> np.ndarray:
        """Irregularity ``z(x)`` (m, downward positive) at positions ``x`` (m), Eq. (34)."""
        return self._series(x, (0,))[0]

    def dz_dx(self, x: np.ndarray) -> np.ndarray:
        """Slope ``dz/dx`` (m/m) at positions ``x`` (m)."""
        return self._series(x, (1,))[0]

    def d2z_dx2(self, x: np.ndarray) -> np.ndarray:
        """Curvature ``d^2z/dx^2`` (1/m) at positions ``x`` (m)."""
        return self._series(x, (2,))[0]

    def derivatives(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(z, dz/dx, d^2z/dx^2)`` at ``x`` in one pass."""
        z, z1, z2 = self._series(x, (0, 1, 2))
        return z, z1, z2


def _sum_series(n_k: np.ndarray, coef: np.ndarray, x: np.ndarray,
                fast: bool = True) -> list[np.ndarray]:
    """``Re sum_k coef[o, k] exp(i n_k x)`` for each row ``o`` of ``coef``; x 1-D.

    ``fast`` allows the chirp-z path on uniform grids (tests compare both paths).
    """
    n_orders, n_h = coef.shape
    out = np.empty((n_orders, x.size))
    if x.size == 0 or n_h == 0:
        out[:] = 0.0
        return list(out)
    hx = _uniform_step(x)
    dn = _uniform_step(n_k) if n_h >= 64 else None
    if fast and hx is not None and dn is not None:
        # chirp-z: sum_k c_k e^{i (n_0 + k dn)(x_0 + j h)}
        #        = e^{i n_0 x_j} sum_k [c_k e^{i k dn x_0}] W^{jk},  W = e^{i dn h}
        n0, x0 = n_k[0], x[0]
        k = np.arange(n_h)
        pre = coef * np.exp(1j * dn * x0 * k)
        w = np.exp(1j * dn * hx)  # scipy's czt: X_j = sum_k x_k a^{-k} w^{jk}
        xz = scipy.signal.czt(pre, m=x.size, w=w, a=1.0, axis=-1)
        out[:] = (xz * np.exp(1j * n0 * x)).real
        return list(out)
    chunk = max(1, _CHUNK_ELEMENTS // n_h)
    for s in range(0, x.size, chunk):
        arg = np.multiply.outer(x[s:s + chunk], n_k)
        c, si = np.cos(arg), np.sin(arg)
        # Re[(cr + i ci)(cos + i sin)] = cr cos - ci sin
        out[:, s:s + chunk] = (c @ coef.real.T - si @ coef.imag.T).T
    return list(out)


def generate_irregularity(p: IrregularityParams, seed: int | None = 0) -> IrregularityProfile:
    """Random-phase trigonometric-series profile of the German PSD (Eqs. 34 and 36 of [1]).

    Parameters
    ----------
    p : IrregularityParams
        Band ``[n_min, n_max]``, step ``dn`` and sidedness ``convention``.
    seed : int or None
        Seed of ``numpy.random.default_rng``; phases ``theta_k ~ U(0, 2 pi)``.

    Returns
    -------
    IrregularityProfile
        ``N = round((n_max - n_min) / dn)`` harmonics at the mid-points
        ``n_k = n_min + (k - 1/2) dn_eff`` with ``dn_eff = (n_max - n_min) / N`` (equal to
        ``dn`` whenever it divides the band), amplitudes ``sqrt(2 S_v(n_k) dn_eff)``
        (one-sided) or ``2 sqrt(S_v(n_k) dn_eff)`` (two-sided).

    Notes
    -----
    See the module docstring for why the restored Eq. (34) carries ``sqrt(2 S dn)``. The
    variance of the profile is ``sum a_k^2/2``, the midpoint rule of ``int S_v dn`` over the
    band (times 2 for two-sided).

    Examples
    --------
    >>> from ttb import paper_parameters
    >>> prof = generate_irregularity(paper_parameters().irregularity, seed=0)
    >>> prof.n_k.size
    790
    """
    n_h = max(1, int(round((p.n_max - p.n_min) / p.dn)))
    dn = (p.n_max - p.n_min) / n_h
    n_k = p.n_min + (np.arange(n_h) + 0.5) * dn
    s = german_psd(n_k, p)
    if p.convention == "one-sided":
        a = np.sqrt(2.0 * s * dn)
    else:  # "two-sided" (validated by IrregularityParams)
        a = 2.0 * np.sqrt(s * dn)
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, numbers.Integral)
                             or seed < 0):
        raise ValueError(f"seed={seed!r} must be None or an integer >= 0")
    rng = np.random.default_rng(seed)
    theta = rng.uniform(0.0, 2.0 * np.pi, size=n_h)
    return IrregularityProfile(n_k=n_k, amplitude=a, phase=theta)


def wheel_irregularity(profile: IrregularityProfile, x_front: np.ndarray,
                       offsets: np.ndarray) -> np.ndarray:
    """Irregularity under every wheelset (Eq. 35): wheel j at ``x_front - offsets[j]``.

    Parameters
    ----------
    profile : IrregularityProfile
    x_front : array (nt,)
        Position (m) of the first wheelset.
    offsets : array (n_wheels,)
        Distance (m) of each wheelset behind the first (``VehicleParams.wheel_offsets``).

    Returns
    -------
    ndarray (n_wheels, nt)
        ``z`` (m, downward positive).
    """
    x_front = np.atleast_1d(np.asarray(x_front, dtype=float))
    offsets = np.atleast_1d(np.asarray(offsets, dtype=float))
    return _wheel_series(profile, x_front, offsets, (0,))[0]


def _wheel_series(profile: IrregularityProfile, x_front: np.ndarray, offsets: np.ndarray,
                  orders: tuple[int, ...]) -> list[np.ndarray]:
    """Series derivatives under each wheel, sharing the front-wheel exponentials."""
    # e^{i n_k (x_f - s_j)} = e^{-i n_k s_j} e^{i n_k x_f}: fold the shift into the coefficients
    shift = np.exp(-1j * np.multiply.outer(offsets, profile.n_k))  # (n_w, N)
    coef = np.concatenate(
        [profile._coefficients(o)[None, :] * shift for o in orders]
    )  # (n_orders n_w, N)
    out = np.asarray(_sum_series(profile.n_k, coef, x_front))
    return list(out.reshape(len(orders), offsets.size, x_front.size))


def wheel_irregularity_kinematics(
    profile: IrregularityProfile,
    t: np.ndarray,
    speed: float,
    x0_front: float,
    offsets: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Irregularity displacement, velocity and acceleration under every wheelset.

    Parameters
    ----------
    profile : IrregularityProfile
    t : array (nt,)
        Times (s).
    speed : float
        Constant train speed ``V`` (m/s), > 0.
    x0_front : float
        Position (m) of the first wheelset at ``t = 0``; ``x_front(t) = x0_front + V t``.
    offsets : array (n_wheels,)
        Distances (m) of the wheelsets behind the first.

    Returns
    -------
    z, z_dot, z_ddot : ndarray (n_wheels, nt)
        ``z_j(t) = z(x_front(t) - offsets[j])`` (m), ``z' = V dz/dx`` (m/s),
        ``z'' = V^2 d^2z/dx^2`` (m/s^2) — Eq. (35): every wheel is the first one delayed by
        ``offsets[j] / V``.
    """
    if not (isinstance(speed, (int, float, np.floating)) and math.isfinite(speed) and speed > 0):
        raise ValueError(f"speed={speed!r} m/s must be a finite number > 0")
    t = np.atleast_1d(np.asarray(t, dtype=float))
    if t.ndim != 1:
        raise ValueError(f"t must be 1-D, got shape {t.shape}")
    offsets = np.atleast_1d(np.asarray(offsets, dtype=float))
    x_front = x0_front + speed * t
    z, z1, z2 = _wheel_series(profile, x_front, offsets, (0, 1, 2))
    return z, speed * z1, speed**2 * z2


@dataclass(frozen=True)
class WheelSeries:
    """Combinations of the irregularity under every wheel, for many seeds, on one grid.

    Combination ``c`` of seed ``s`` under wheel ``j`` at time step ``k`` is the stencil sum
    ``sum_i taps[j, i] values[s, c, base[j] + stride k + i]`` (:meth:`at`): ``values`` are
    exact series values on a uniform grid covering every wheel's path, and ``taps`` the
    Lagrange weights of each wheel's (fixed) fractional position between grid nodes.

    Attributes
    ----------
    values : ndarray (S, n_c, n_g)
    base : ndarray (n_w,) int
    taps : ndarray (n_w, p)
    stride : int
        Grid nodes per time step.
    error_bound : float
        Bound on the interpolation error relative to ``sum_k |C_k|`` (the largest value a
        combination can take), from the exact error of every harmonic.
    """

    values: np.ndarray
    base: np.ndarray
    taps: np.ndarray
    stride: int
    error_bound: float

    def at(self, c: int, nt: int) -> np.ndarray:
        """Combination ``c`` under every wheel at steps ``0..nt-1``, (S, n_w, nt)."""
        S = self.values.shape[0]
        out = np.zeros((S, self.base.size, nt))
        k = np.arange(nt) * self.stride
        for j, b in enumerate(self.base):
            for i, w in enumerate(self.taps[j]):
                out[:, j] += w * self.values[:, c, b + i + k]
        return out


def _lagrange(f: np.ndarray, p: int) -> np.ndarray:
    """Lagrange weights (n, p) of the points ``f`` in [0, 1) on the nodes ``-p/2+1 .. p/2``."""
    r = np.arange(-p // 2 + 1, p // 2 + 1, dtype=float)
    w = np.ones((f.size, p))
    for i in range(p):
        for q in range(p):
            if q != i:
                w[:, i] *= (f - r[q]) / (r[i] - r[q])
    return w


def _stencil(n_k: np.ndarray, weight: np.ndarray, span: np.ndarray, h: float, tol: float
             ) -> tuple[int, int, np.ndarray, np.ndarray, float]:
    """Grid refinement ``r``, stencil width, taps, base nodes and error bound (see
    :func:`wheel_series`): the first that meets ``tol``."""
    r0 = max(1, math.ceil(n_k[-1] * h / 0.45))  # n_max h_g <= 0.45: fast convergence in p
    bound = np.inf
    for r in range(r0, r0 + 4):
        hg = h / r
        for width in range(8, 34, 2):
            nu = span / hg + width // 2
            frac = nu - np.floor(nu)
            nodes = np.arange(-width // 2 + 1, width // 2 + 1)
            taps = _lagrange(frac, width)  # (n_w, width)
            err = np.abs(np.exp(1j * np.outer(frac, n_k) * hg)
                         - taps @ np.exp(1j * np.outer(nodes, n_k) * hg))  # (n_w, N)
            bound = float(np.max(err @ weight.T))
            if bound <= tol:
                return r, width, taps, np.floor(nu).astype(np.int64) - width // 2 + 1, bound
    raise ValueError(f"no interpolation stencil reaches tol={tol!r} (bound {bound:.2e})")


def wheel_series(p: IrregularityParams, seeds: Sequence[int], dt: float, nt: int, speed: float,
                 x0_front: float, offsets: np.ndarray, combos: np.ndarray,
                 tol: float = 1e-14) -> WheelSeries:
    """Linear combinations of ``z, z', z''`` under every wheel for many seeds (Eqs. 34-35).

    The wheels of one seed ride one profile, shifted (Eq. 35), and at a constant speed every
    wheel keeps its fractional position between the nodes of a grid of step ``V dt / r``. So
    each combination of each seed is summed exactly once, by one chirp-z transform over a
    grid that covers every wheel's path, and each wheel reads it through a fixed Lagrange
    stencil. The grid step ``r`` and the stencil width are chosen so that the exact
    interpolation error of every harmonic, weighted by the coefficients, stays below ``tol``
    relative to ``sum_k |C_k|``: the result equals the per-wheel series of
    :func:`wheel_irregularity_kinematics` to about 1e-14.

    Parameters
    ----------
    p : IrregularityParams
    seeds : sequence of int
        One realisation (:func:`generate_irregularity`) per seed.
    dt : float
        Time step (s); steps ``k = 0 .. nt-1``.
    nt : int
    speed : float
        ``V`` (m/s), > 0.
    x0_front : float
        Position (m) of the first wheel at ``t = 0``.
    offsets : array (n_w,)
        Distance (m) of each wheel behind the first.
    combos : array (n_c, 3)
        Weights of ``(z, z', z'')`` (time derivatives) of each combination, e.g.
        ``(k_1, c_1, m_w)``.
    tol : float

    Returns
    -------
    WheelSeries
    """
    offsets = np.atleast_1d(np.asarray(offsets, dtype=float))
    combos = np.atleast_2d(np.asarray(combos, dtype=float))
    if combos.shape[1] != 3:
        raise ValueError(f"combos must have shape (n_c, 3), got {combos.shape}")
    if not (math.isfinite(speed) and speed > 0):
        raise ValueError(f"speed={speed!r} m/s must be a finite number > 0")
    profs = [generate_irregularity(p, seed=int(s)) for s in seeds]
    n_k, amp = profs[0].n_k, profs[0].amplitude
    h = speed * dt
    # (i n_k)^o V^o per order; the combination's factor per harmonic, (n_c, N)
    fac = sum(combos[:, o, None] * (1j * n_k[None, :] * speed) ** o for o in range(3))
    weight = np.abs(amp[None, :] * fac)  # |C_ck|, the same for every seed
    weight /= np.maximum(weight.sum(axis=1, keepdims=True), 1e-300)
    r, width, taps, base, bound = _stencil(n_k, weight, offsets.max() - offsets, h, tol)
    hg = h / r
    n_g = (nt - 1) * r + int(base.max()) + width
    xg = x0_front - offsets.max() - (width // 2) * hg + np.arange(n_g) * hg
    S, n_c = len(profs), combos.shape[0]
    values = np.empty((S, n_c, n_g))
    rows = max(1, _CHUNK_ELEMENTS // (n_g + n_k.size))
    per = max(1, rows // n_c)
    for s0 in range(0, S, per):
        ch = profs[s0:s0 + per]
        coef = np.concatenate([(pr.amplitude * np.exp(1j * pr.phase))[None, :] * fac
                               for pr in ch])  # (len(ch) n_c, N)
        out = np.asarray(_sum_series(n_k, coef, xg))
        values[s0:s0 + len(ch)] = out.reshape(len(ch), n_c, n_g)
    return WheelSeries(values=values, base=base, taps=taps, stride=r, error_bound=bound)


def irregularity_many(p: IrregularityParams, seeds: Sequence[int], x: np.ndarray
                      ) -> np.ndarray:
    """``z(x)`` (m) of the realisations of several seeds at the same points ``x`` (Eq. 34),
    (n_seeds, x.size): one product of the seeds' coefficients with ``exp(i n_k x)``.

    Example
    -------
    >>> import numpy as np, ttb
    >>> p = ttb.as_published_parameters().irregularity
    >>> z = irregularity_many(p, [0, 5], np.array([0.0, 1.0]))
    >>> bool(np.allclose(z[1], generate_irregularity(p, 5).z(np.array([0.0, 1.0]))))
    True
    """
    x = np.atleast_1d(np.asarray(x, dtype=float))
    profs = [generate_irregularity(p, seed=int(s)) for s in seeds]
    if not profs:
        return np.zeros((0, x.size))
    C = np.stack([pr.amplitude * np.exp(1j * pr.phase) for pr in profs])  # (S, N)
    arg = np.multiply.outer(profs[0].n_k, x)  # (N, n_x)
    return C.real @ np.cos(arg) - C.imag @ np.sin(arg)


def estimate_psd(profile_or_samples: IrregularityProfile | np.ndarray, dx: float,
                 length: float | None = None, nperseg: int | None = None
                 ) -> tuple[np.ndarray, np.ndarray]:
    """One-sided PSD of a spatial profile by Welch's method, in the units of Eq. (36).

    Parameters
    ----------
    profile_or_samples : IrregularityProfile or array (n_x,)
        A profile (sampled on ``[0, length)`` at ``dx``) or samples ``z(j dx)`` (m).
    dx : float
        Sampling step (m), > 0; must resolve the band: ``pi / dx > n_max``.
    length : float, optional
        Length (m) to sample a profile over (default 20 km); ignored for samples.
    nperseg : int, optional
        Welch segment length (default: the largest power of two <= 1/8 of the record, at
        most ``2**14``).

    Returns
    -------
    n : ndarray
        Angular wave numbers (rad/m), ``2 pi f``.
    S : ndarray
        One-sided PSD (m^2/(rad/m)) such that ``int S dn`` is the variance; Welch's
        cycles-per-metre density divided by ``2 pi``.
    """
    if not (math.isfinite(dx) and dx > 0):
        raise ValueError(f"dx={dx!r} m must be a finite number > 0")
    if isinstance(profile_or_samples, IrregularityProfile):
        L = 20_000.0 if length is None else float(length)
        x = np.arange(int(round(L / dx))) * dx
        z = profile_or_samples.z(x)
    else:
        z = np.asarray(profile_or_samples, dtype=float).ravel()
    if z.size < 16:
        raise ValueError(f"need at least 16 samples, got {z.size}")
    if nperseg is None:
        nperseg = int(min(2**14, 2 ** math.floor(math.log2(max(16, z.size // 8)))))
    f, s_f = scipy.signal.welch(z, fs=1.0 / dx, window="hann", nperseg=nperseg,
                                detrend="constant", scaling="density", return_onesided=True)
    return 2.0 * np.pi * f, s_f / (2.0 * np.pi)


@dataclass(frozen=True)
class VarianceCheck:
    """Mean square of a sampled profile against the PSD integral (see :func:`variance_check`).

    Attributes
    ----------
    length, dx : float
        Record length and sampling step (m).
    mean_square : float
        ``mean(z^2)`` of the samples (m^2).
    series_variance : float
        ``sum a_k^2 / 2`` (m^2), the variance over a common period.
    psd_integral : float
        ``int S_v dn`` over ``[n_min, n_max]`` by adaptive quadrature (m^2), times 2 for the
        two-sided convention.
    sigma : float
        Standard deviation (m^2) of ``mean_square - series_variance`` over the random phases,
        for this record length and sampling.
    """

    length: float
    dx: float
    mean_square: float
    series_variance: float
    psd_integral: float
    sigma: float

    @property
    def relative_error(self) -> float:
        """``mean_square / psd_integral - 1``."""
        return self.mean_square / self.psd_integral - 1.0


def variance_check(profile: IrregularityProfile, p: IrregularityParams,
                   length: float = 20_000.0, dx: float = 0.1) -> VarianceCheck:
    """Compare the spatial mean square of a long sampled profile with ``int S_v dn``.

    Notes
    -----
    ``mean(z^2) - sum a_k^2/2`` is a sum over pairs ``j, k`` of ``a_j a_k`` times the sampled
    mean of ``cos((n_j -+ n_k) x + theta_j -+ theta_k)``, i.e. a Dirichlet kernel
    ``|sin(N w dx/2) / (N sin(w dx/2))|`` times a cosine of a phase combination. With
    independent uniform phases these terms are pairwise uncorrelated with zero mean, so the
    difference has mean zero and the variance ``sigma^2`` returned here. The remaining
    difference, ``sum a^2/2 - int S dn``, is the midpoint-rule error of the harmonic grid.
    """
    if not (math.isfinite(length) and length > 0):
        raise ValueError(f"length={length!r} m must be a finite number > 0")
    if not (math.isfinite(dx) and 0 < dx < length):
        raise ValueError(f"dx={dx!r} m must lie in (0, length)")
    N = int(round(length / dx))
    x = np.arange(N) * dx
    z = profile.z(x)
    a, n = profile.amplitude, profile.n_k

    def dirichlet(w: np.ndarray) -> np.ndarray:
        s = np.sin(w * dx / 2)
        with np.errstate(invalid="ignore", divide="ignore"):
            r = np.abs(np.sin(N * w * dx / 2) / (N * s))
        return np.where(np.abs(s) < 1e-15, 1.0, r)

    aa = np.outer(a, a)
    m_dif = dirichlet(n[:, None] - n[None, :])
    m_sum = dirichlet(n[:, None] + n[None, :])
    # unordered pairs j < k: a_j a_k [m_- cos(.) + m_+ cos(.)]; diagonal: a_k^2/2 m_+ cos(.)
    var = (np.sum(np.triu(aa * m_dif, 1) ** 2) / 2 + np.sum(np.triu(aa * m_sum, 1) ** 2) / 2
           + np.sum((0.5 * a**2 * np.diag(m_sum)) ** 2) / 2)
    factor = 1.0 if p.convention == "one-sided" else 2.0
    return VarianceCheck(
        length=N * dx, dx=dx, mean_square=float(np.mean(z**2)),
        series_variance=profile.variance, psd_integral=factor * psd_variance(p),
        sigma=float(np.sqrt(var)),
    )
