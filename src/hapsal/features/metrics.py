r"""Wrench metrics of a dyad at every time step (Section 2.3, Table 2.2; Section 2.4.1).

Inputs per partner ``a``, ``b`` (``E``/``S`` in pHHI, ``H``/``R`` in pHRI): the force
``F_k`` (n, 3) and total torque ``tau_k = tau_c_k + tau_m_k`` (n, 3, eq. 2.1), both in the
object frame.

Space-based decomposition (3-D, eqs. 2.2-2.8 and Table 2.2; torques likewise on tau_SUM)::

    F_SUM = F_a + F_b,   alpha = F_a.F_SUM / |F_SUM|^2,   beta = F_b.F_SUM / |F_SUM|^2
    F_a* = alpha F_SUM,  F_b* = beta F_SUM              (alpha + beta = 1)
    M_Ek = |F_k*| / |F_k|          M_TE = |F_SUM| / (|F_a| + |F_b|)
    M_NE = |F_SUM| / (|F_a*| + |F_b*|)
    M_S  = 1 - | (|F_a*| - |F_b*|) / |F_SUM| |

Plane-based decomposition (Section 2.4.1), plane A in {xy, xz, yz}: the forces are
projected onto A (the normal component dropped), ``F_SUM_A = F_a_A + F_b_A`` and the
effective forces are the 2-D projections on ``F_SUM_A``. Individual and team efficiencies
divide by the partners' *3-D* force norms (Section 2.5.3: "with respect to total
forces/torques applied by the partners in 3D"); negotiation and similarity use in-plane
quantities only. The plane-based torque of partner k is the torque about the axis normal to
A (z for xy, y for xz, x for yz): the measured torque about that axis plus the torque of the
in-plane force about it. That equals the component ``tau_k[axis]`` of the total torque
``tau_k = r_k x F_k + tau_m_k`` (see :func:`in_plane_torque`: the out-of-plane force
component ``F_n n`` produces ``r x n``, which is perpendicular to ``n``). The effective torque
is ``tau_k_A`` itself (it lies along the axis, like ``tau_SUM_A``), so::

    M_Ek^tau(axis) = |tau_k_A| / |tau_k|             M_TE^tau = |tau_SUM_A| / (|tau_a| + |tau_b|)
    M_NE^tau(axis) = |tau_SUM_A| / (|tau_a_A| + |tau_b_A|)
    M_S^tau(axis)  = 1 - | (|tau_a_A| - |tau_b_A|) / tau_SUM_A |

Closed forms used for the vector decompositions (exact algebra for ``F_SUM != 0``; they
avoid the round-off of subtracting two large norms when ``F_SUM`` is small). With
``delta = 1/2 - alpha`` (eq. 2.4), ``alpha - beta = -2 delta``::

    M_NE = 1 / (|alpha| + |beta|) = 1 / max(1, |alpha - beta|)   (= 1 iff 0 <= alpha <= 1)
    M_S  = 1 - ||alpha| - |beta||  = 2 max(0, min(alpha, beta))  (= 0 iff |delta| > 1/2)

so the collaborative mode |delta| <= 1/2 gives ``M_NE = 1`` exactly, as stated below eq. 2.7.

Zero denominators (a norm below ``eps``; ``eps`` is absolute, N or N*m, default 1e-9).
One rule, no NaN or infinity ever leaves these functions — *a metric whose denominator
vanishes takes the value 0*, justified case by case:

* ``|F_k| < eps`` (partner k applies no force): ``M_Ek = 0`` — a passive partner contributes
  nothing to the net force (its effective force ``|F_k*| <= |F_k|`` is 0; the ratio itself
  has no limit, it is ``|cos|`` of the angle to ``F_SUM``).
* ``|F_SUM| < eps`` while the partners push (pure cancellation): there is no task direction;
  the projection on the zero vector is the zero vector, so ``F_k* = 0`` and ``M_Ek = 0``
  (all effort is wasted), and ``M_NE = M_S = 0``, which are their continuous
  non-collaborative limits (``|alpha| -> inf`` gives ``M_NE -> 0``; ``|delta| > 1/2`` gives
  ``M_S = 0``). ``M_TE = |F_SUM| / (...)`` tends to 0 continuously and is computed as is.
* ``|F_a| + |F_b| < eps`` (both idle): every metric of that wrench is 0 — the documented
  constant; no limit exists (it depends on the direction of approach), and 0 marks "no
  effort reaches the object". Real sensor noise makes this case rare; simulated planar
  motion can produce it exactly (e.g. forces with no component in a plane).
* Plane-based torques: ``|tau_k| < eps`` -> ``M_Ek^tau = 0``; ``|tau_a_A| + |tau_b_A| < eps``
  -> ``M_NE^tau = 0``; ``|tau_SUM_A| < eps`` -> ``M_S^tau = 0`` (opposing torques give
  ``M_S = 0`` for every nonzero net, so 0 is the continuous limit of cancellation).

Ratios that are <= 1 by the triangle/Cauchy-Schwarz inequality are clipped to [0, 1] to
remove round-off excursions of order 1e-16 (the plane-based torque ratios cannot exceed 1
even in floating point and need no clip). Every metric lies in [0, 1].

Implementation: one blocked kernel (:func:`_wrench_kernel`) computes every shared quantity
once per block of samples, with in-place ufuncs on preallocated rows and the component
columns handled as 1-D arrays; each value follows the floating-point operations of the
literal formulas above in the same order, so the results are bit-identical to them
(tested against a literal implementation).

Non-finite inputs raise ``ValueError`` (a NaN sample cannot yield a finite metric).

Column order of the 40 metrics: see :mod:`hapsal.features.sets`.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable

import numpy as np
import pandas as pd

from hapsal.features.sets import (
    DEFAULT_PARTNERS,
    PLANES,
    TORQUE_AXES,
    all_feature_names,
    check_partners,
    plane_based_names,
    space_based_names,
)

_AXIS_INDEX = {"x": 0, "y": 1, "z": 2}
# In-plane components kept for each plane (the normal component is dropped).
_PLANE_COMPONENTS = {"xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}
_NORMAL_OF_PLANE = {"xy": 2, "xz": 1, "yz": 0}
_TORQUE_AXIS_INDEX = tuple(_AXIS_INDEX[a] for a in TORQUE_AXES)
_PLANE_INDEX = tuple(_PLANE_COMPONENTS[p] for p in PLANES)


def _as_vectors(name: str, x: np.ndarray, check_finite: bool = True) -> np.ndarray:
    """Validate one (n, 3) (or (3,)) array of object-frame vectors; return float (n, 3).

    ``check_finite=False`` skips the finiteness scan: the metric kernel detects non-finite
    samples from the norms it computes anyway and only then runs the full check.
    """
    arr = np.asarray(x, dtype=float)
    if arr.ndim == 1:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ValueError(
            f"{name}: expected shape (n, 3) (x, y, z in the object frame), got "
            f"{np.shape(x)}; pass one row per sample."
        )
    if check_finite and not np.all(np.isfinite(arr)):
        bad = int(np.flatnonzero(~np.all(np.isfinite(arr), axis=1))[0])
        raise ValueError(
            f"{name}: non-finite value at sample {bad}; remove or interpolate NaN/inf "
            "samples before computing the wrench metrics."
        )
    return arr


_INPUT_NAMES = ("F_a", "tau_a", "F_b", "tau_b")


def _check_inputs(F_a, tau_a, F_b, tau_b, check_finite: bool = True) -> tuple[np.ndarray, ...]:
    arrs = tuple(
        _as_vectors(name, x, check_finite)
        for name, x in zip(_INPUT_NAMES, (F_a, tau_a, F_b, tau_b), strict=True)
    )
    n = {a.shape[0] for a in arrs}
    if len(n) != 1:
        raise ValueError(
            f"F_a, tau_a, F_b, tau_b: sample counts differ ({[a.shape[0] for a in arrs]}); "
            "all four must hold the same time steps."
        )
    return arrs


# ------------------------------------------------------------------ vectorised kernel
#: Target samples per block of :func:`_wrench_kernel` (blocks are balanced to about this
#: size). Each block makes ~250 ufunc passes over ~30 work rows of this length; long blocks
#: keep numpy's per-call overhead (~0.5 us) small, while the rows (~4 MB) stay in cache
#: (on the benchmark machine 4096..16384 measured alike, 16384 slightly fastest).
_BLOCK = 16384

# Work rows of the kernel (indices into one (n_rows, block) buffer).
(_NFA, _NFB, _NFS, _NTA, _NTB, _NTS,  # partner norms |F_k|, |tau_k| and their sums
 _S0, _S1, _S2, _PA0, _PA1, _PA2, _PB0, _PB1, _PB2,  # v_SUM, v_a*v_SUM, v_b*v_SUM
 _A, _B, _C, _D, _E, _G,  # |v_SUM|^2, v_a.v_SUM, v_b.v_SUM of two decompositions
 _SN, _T2,  # |v_SUM|, scratch
 _ONE, _ZERO) = range(25)
_N_ROWS = 25


def _safe_den(den: np.ndarray, bad: np.ndarray, eps: float) -> None:
    """In place: ``den`` where ``den >= eps``, else +inf (the module's zero rule).

    ``num / inf = 0`` for every finite ``num``, so one plain division then gives the ratio
    or 0, without a masked division or a ``np.where`` per ratio.
    """
    np.less(den, eps, out=bad)
    np.copyto(den, np.inf, where=bad)


def _decompose_into(
    rows: np.ndarray, s2: np.ndarray, dot_a: np.ndarray, dot_b: np.ndarray,
    n_a: np.ndarray, n_b: np.ndarray, n_ab: np.ndarray, w: list[np.ndarray],
    bad: np.ndarray, eps: float,
) -> None:
    """Five metrics (M_Ea, M_Eb, M_TE, M_NE, M_S) of one decomposition, into ``rows``.

    Eqs. 2.2-2.8 with the closed forms of the module doc: ``alpha = dot_a / |v_SUM|^2``,
    ``beta = dot_b / |v_SUM|^2``, ``|v_k*| = |alpha| |v_SUM|``. ``n_a, n_b, n_ab`` are the
    partners' 3-D norms and their sum, already made safe by :func:`_safe_den`. ``s2``,
    ``dot_a`` and ``dot_b`` are overwritten (by +inf where |v_SUM| < eps, alpha, beta).
    Where ``|v_SUM| < eps``: alpha = beta = 0, hence M_Ek = M_S = 0, and M_NE = 0 through
    an infinite denominator.
    """
    s, one, zero = w[_SN], w[_ONE], w[_ZERO]
    np.sqrt(s2, out=s)
    np.less(s, eps, out=bad)  # no task direction: projection on the zero vector
    np.copyto(s2, np.inf, where=bad)
    # beta from v_b directly (not 1 - alpha) keeps the metrics exactly partner-symmetric.
    # (in place: an in-place pass moves less memory than one into a third array)
    alpha = np.divide(dot_a, s2, out=dot_a)
    beta = np.divide(dot_b, s2, out=dot_b)
    # ratios of non-negative numbers: only the upper bound 1 can be exceeded (round-off)
    for r, coef, n_k in ((rows[0], alpha, n_a), (rows[1], beta, n_b)):
        np.abs(coef, out=r)
        np.multiply(r, s, out=r)  # |v_k*| = |alpha_k| |v_SUM|
        np.divide(r, n_k, out=r)
        np.minimum(r, one, out=r)
    np.divide(s, n_ab, out=rows[2])
    np.minimum(rows[2], one, out=rows[2])
    r = rows[3]  # M_NE = 1 / max(1, |alpha - beta|), 0 where |v_SUM| < eps
    np.subtract(alpha, beta, out=r)
    np.abs(r, out=r)
    np.maximum(r, one, out=r)
    np.copyto(r, np.inf, where=bad)
    np.divide(one, r, out=r)
    r = rows[4]  # M_S = 2 max(0, min(alpha, beta)), clipped to 1 (x + x = 2x exactly)
    np.minimum(alpha, beta, out=r)
    np.add(r, r, out=r)
    np.maximum(r, zero, out=r)
    np.minimum(r, one, out=r)


def _wrench_kernel(
    cols: tuple[np.ndarray, ...], out_space: np.ndarray | None, out_plane: np.ndarray | None,
    eps: float, check: Callable[[], None],
) -> None:
    """All metrics of the module doc, block by block, into preallocated output rows.

    ``cols``: 12 float 1-D arrays ``F_a x,y,z, tau_a x,y,z, F_b x,y,z, tau_b x,y,z``.
    ``out_space`` (10, n) and ``out_plane`` (30, n) receive the space- and plane-based
    metrics in the order of :mod:`hapsal.features.sets` (either may be None: not computed).
    Every shared quantity (sums, products, squared norms, dot products) is computed once
    per block and reused by the 3-D and the three in-plane decompositions; the operation
    order of each value is that of the literal formulas, so results are bit-identical to
    them. ``check`` is called when a block holds a non-finite norm: it must raise the
    ValueError naming the field and sample (or return if the inputs are finite).
    """
    n = cols[0].shape[0]
    n_blocks = max(1, -(-n // _BLOCK))
    block = max(1, -(-n // n_blocks))  # balanced: no short tail block paying full overhead
    buf = np.empty((_N_ROWS, block))
    buf[_ONE] = 1.0
    buf[_ZERO] = 0.0
    bad_full = np.empty((_NTS + 1, block), dtype=bool)
    checked = False
    m = -1
    for i0 in range(0, n, block):
        i1 = min(i0 + block, n)
        if i1 - i0 != m:  # views of the work rows, rebuilt only for a shorter last block
            m = i1 - i0
            w = [row[:m] for row in buf]
            bad = bad_full[0, :m]
            norms, bad_norms = buf[_NFA:_NTS + 1, :m], bad_full[:, :m]
        c = [col[i0:i1] for col in cols]
        fa, ta, fb, tb = c[0:3], c[3:6], c[6:9], c[9:12]
        t2 = w[_T2]
        # partner norms first: a NaN/inf input shows up in them before any other arithmetic
        for v, dst in ((fa, _NFA), (fb, _NFB), (ta, _NTA), (tb, _NTB)):
            nrm = w[dst]  # sqrt((x^2 + y^2) + z^2), the order of a row sum
            np.multiply(v[0], v[0], out=nrm)
            np.multiply(v[1], v[1], out=t2)
            np.add(nrm, t2, out=nrm)
            np.multiply(v[2], v[2], out=t2)
            np.add(nrm, t2, out=nrm)
            np.sqrt(nrm, out=nrm)
        np.add(w[_NFA], w[_NFB], out=w[_NFS])
        np.add(w[_NTA], w[_NTB], out=w[_NTS])
        if not checked and not (
            math.isfinite(np.add.reduce(w[_NFS])) and math.isfinite(np.add.reduce(w[_NTS]))
        ):
            check()  # raises on a non-finite input; returns on mere overflow of the norms
            checked = True
        _safe_den(norms, bad_norms, eps)  # the six norm rows are adjacent: one call
        nfa, nfb, nfs, nta, ntb, nts = (w[k] for k in (_NFA, _NFB, _NFS, _NTA, _NTB, _NTS))
        S = w[_S0:_S0 + 3]
        PA = w[_PA0:_PA0 + 3]
        PB = w[_PB0:_PB0 + 3]
        A, B, C, D, E, G = (w[k] for k in (_A, _B, _C, _D, _E, _G))

        # ---- forces: F_SUM, products F_k * F_SUM, squares F_SUM^2 (in place of F_SUM)
        for j in range(3):
            np.add(fa[j], fb[j], out=S[j])
            np.multiply(fa[j], S[j], out=PA[j])
            np.multiply(fb[j], S[j], out=PB[j])
            np.multiply(S[j], S[j], out=S[j])
        # xy sums first; the 3-D sums extend them as ((x + y) + z), the order of a row sum
        np.add(S[0], S[1], out=A)
        np.add(PA[0], PA[1], out=B)
        np.add(PB[0], PB[1], out=C)
        if out_space is not None:
            np.add(A, S[2], out=D)
            np.add(B, PA[2], out=E)
            np.add(C, PB[2], out=G)
            _decompose_into(out_space[0:5, i0:i1], D, E, G, nfa, nfb, nfs, w, bad, eps)
        if out_plane is not None:
            # in-plane decompositions (Section 2.4.1), efficiencies over the 3-D norms
            _decompose_into(out_plane[0:5, i0:i1], A, B, C, nfa, nfb, nfs, w, bad, eps)
            for p, i in ((1, 0), (2, 1)):  # xz, yz: x or y component + z, in place
                for v in (S, PA, PB):
                    np.add(v[i], v[2], out=v[i])
                rows = out_plane[5 * p:5 * p + 5, i0:i1]
                _decompose_into(rows, S[i], PA[i], PB[i], nfa, nfb, nfs, w, bad, eps)

        # ---- torques: tau_SUM (kept for the plane-based torques), products, squares
        Q = (D, E, G)
        for j in range(3):
            np.add(ta[j], tb[j], out=S[j])
            if out_space is not None:
                np.multiply(ta[j], S[j], out=PA[j])
                np.multiply(tb[j], S[j], out=PB[j])
                np.multiply(S[j], S[j], out=Q[j])
        if out_space is not None:
            for v in (Q, PA, PB):  # ((x + y) + z), in place
                np.add(v[0], v[1], out=v[0])
                np.add(v[0], v[2], out=v[0])
            _decompose_into(out_space[5:10, i0:i1], Q[0], PA[0], PB[0], nta, ntb, nts, w, bad,
                            eps)
        if out_plane is not None:
            # tau_k_A = tau_k[axis]; effective torque tau_k_A itself (module doc)
            abs_a, abs_b, den = A, B, C
            for p, ax in enumerate(_TORQUE_AXIS_INDEX):
                rows = out_plane[15 + 5 * p:20 + 5 * p, i0:i1]
                np.abs(ta[ax], out=abs_a)
                np.abs(tb[ax], out=abs_b)
                s_ax = np.abs(S[ax], out=S[ax])  # tau_SUM is not needed any more
                np.divide(abs_a, nta, out=rows[0])
                np.divide(abs_b, ntb, out=rows[1])
                np.divide(s_ax, nts, out=rows[2])
                np.add(abs_a, abs_b, out=den)
                _safe_den(den, bad, eps)
                np.divide(s_ax, den, out=rows[3])
                # 1 - ||a| - |b|| / |s|, written as a ratio so the zero rule applies uniformly
                r = rows[4]
                np.subtract(abs_a, abs_b, out=r)
                np.abs(r, out=r)
                np.subtract(s_ax, r, out=r)
                _safe_den(s_ax, bad, eps)
                np.divide(r, s_ax, out=r)
                # No clipping needed: with round-to-nearest each of these five ratios is
                # <= 1 exactly (|tau_k[axis]| <= |tau_k| as sqrt(fl(x*x)) = |x|; fl(|a + b|)
                # <= fl(|a| + |b|) <= fl(|tau_a| + |tau_b|) by monotone rounding; and
                # fl(s - t) <= s for t >= 0), and >= 0 (||a| - |b|| <= |a + b| exactly).


def _compute(
    arrs: tuple[np.ndarray, ...], space: bool, plane: bool, eps: float
) -> tuple[np.ndarray | None, np.ndarray | None]:
    """Run the kernel on four validated (n, 3) arrays; return (10, n) and (30, n) arrays."""
    n = arrs[0].shape[0]
    # one copy to (3, n) per array: contiguous component rows for the kernel
    cols = tuple(row for a in arrs for row in np.ascontiguousarray(a.T))
    out = np.empty(((10 if space else 0) + (30 if plane else 0), n))
    out_space = out[:10] if space else None
    out_plane = out[10:] if space and plane else (out if plane else None)
    _wrench_kernel(cols, out_space, out_plane, eps, lambda: _check_inputs(*arrs))
    return out_space, out_plane


def space_based_metrics(
    F_a: np.ndarray,
    tau_a: np.ndarray,
    F_b: np.ndarray,
    tau_b: np.ndarray,
    partners: tuple[str, str] = DEFAULT_PARTNERS,
    eps: float = 1e-9,
) -> dict[str, np.ndarray]:
    """The 10 space-based metrics (Table 2.2, 3-D decomposition; Section 2.4.1 item 1).

    Forces are decomposed on ``F_SUM = F_a + F_b`` and torques on ``tau_SUM``
    (eqs. 2.2-2.8). Zero denominators give 0 (module doc). Returns
    ``{name: (n,) array}`` in the order of :func:`hapsal.features.sets.space_based_names`,
    e.g. ``M_EE_F, M_ES_F, M_TE_F, M_NE_F, M_S_F, M_EE_tau, ...`` (the arrays are rows of
    one (10, n) array).
    """
    arrs = _check_inputs(F_a, tau_a, F_b, tau_b, check_finite=False)
    values, _ = _compute(arrs, space=True, plane=False, eps=eps)
    return dict(zip(space_based_names(partners), values, strict=True))


def plane_based_metrics(
    F_a: np.ndarray,
    tau_a: np.ndarray,
    F_b: np.ndarray,
    tau_b: np.ndarray,
    partners: tuple[str, str] = DEFAULT_PARTNERS,
    eps: float = 1e-9,
) -> dict[str, np.ndarray]:
    """The 30 plane-based metrics (Section 2.4.1 item 2; Table 2.4 names).

    Forces: for each plane A in (xy, xz, yz), project on A, decompose on ``F_SUM_A`` in 2-D;
    ``M_Ek^F(A) = |F_k_A*| / |F_k|`` and ``M_TE^F(A) = |F_SUM_A| / (|F_a| + |F_b|)`` use the
    3-D norms. Torques: for each axis (x, y, z) normal to a plane, ``tau_k_A = tau_k[axis]``
    (see :func:`in_plane_torque`), effective torque ``tau_k_A``;
    ``M_Ek^tau = |tau_k_A| / |tau_k|``, ``M_TE^tau = |tau_SUM_A| / (|tau_a| + |tau_b|)``,
    ``M_NE^tau = |tau_SUM_A| / (|tau_a_A| + |tau_b_A|)``,
    ``M_S^tau = 1 - ||tau_a_A| - |tau_b_A|| / |tau_SUM_A|``. Zero denominators give 0.
    Returns ``{name: (n,) array}`` in the order of
    :func:`hapsal.features.sets.plane_based_names` (rows of one (30, n) array).
    """
    arrs = _check_inputs(F_a, tau_a, F_b, tau_b, check_finite=False)
    _, values = _compute(arrs, space=False, plane=True, eps=eps)
    return dict(zip(plane_based_names(partners), values, strict=True))


def in_plane_torque(
    r: np.ndarray, F: np.ndarray, tau_m: np.ndarray, plane: str
) -> np.ndarray:
    """Plane-based torque of one partner (Section 2.4.1), computed literally.

    ``tau_A = tau_m[normal] + (r x F_A)[normal]``: the measured torque about the axis normal
    to ``plane`` plus the torque of the in-plane force ``F_A`` (normal component dropped)
    about that axis. It equals ``(r x F + tau_m)[normal]``, the component of the total
    torque of eq. 2.1, because the dropped force ``F_n n`` contributes ``F_n (r x n)``, which
    is perpendicular to ``n``. Arrays are (n, 3) in the object frame; returns (n,).
    """
    if plane not in _PLANE_COMPONENTS:
        raise ValueError(f"plane={plane!r}: use one of {', '.join(PLANES)}.")
    r = _as_vectors("r", r)
    F = _as_vectors("F", F)
    tau_m = _as_vectors("tau_m", tau_m)
    normal = _NORMAL_OF_PLANE[plane]
    F_A = F.copy()
    F_A[:, normal] = 0.0
    return tau_m[:, normal] + np.cross(r, F_A)[:, normal]


def metrics_from_torque_table(
    df: pd.DataFrame, partners: tuple[str, str] = DEFAULT_PARTNERS, eps: float = 1e-9
) -> pd.DataFrame:
    """All 40 metrics from a torque table (docs/data_formats.md, "Torque table").

    Reads ``F_{K}_x/y/z`` and ``tau_{K}_x/y/z`` (object frame, ``tau_K = tau_c_K + tau_m_K``)
    for the two partners K. Returns a DataFrame with the same index and the 40 columns in
    the fixed order of :func:`hapsal.features.sets.all_feature_names`: 10 space-based
    (force, torque), 15 plane-based force (xy, xz, yz), 15 plane-based torque (x, y, z).
    """
    a, b = check_partners(partners)
    groups = [[f"{q}_{k}_{c}" for c in "xyz"] for k in (a, b) for q in ("F", "tau")]
    missing = [c for group in groups for c in group if c not in df.columns]
    if missing:
        raise ValueError(
            f"torque table: missing columns {missing}; expected F_K_x/y/z and tau_K_x/y/z "
            f"for partners {a!r}, {b!r} (docs/data_formats.md, Torque table)."
        )
    # each column on its own (a view of the table's storage when it is float64 already)
    cols = tuple(df[c].to_numpy(dtype=float) for group in groups for c in group)

    def check() -> None:  # only on a non-finite block: the full check names field and sample
        _check_inputs(*(np.column_stack(cols[i:i + 3]) for i in range(0, 12, 3)))

    # one (40, n) result; its transpose is the DataFrame's single block (no copy)
    out = np.empty((40, len(df)))
    try:
        _wrench_kernel(cols, out[:10], out[10:], eps, check)
    except ValueError as err:
        raise ValueError(f"torque table: {err}") from err
    return pd.DataFrame(out.T, index=df.index, columns=_feature_index(a, b), copy=False)


@functools.lru_cache(maxsize=8)
def _feature_index(a: str, b: str) -> pd.Index:
    """The 40 column names as an Index, built once per partner pair (an Index is immutable)."""
    return pd.Index(all_feature_names((a, b)))


def _ratio1(num: float, den: float, eps: float) -> float:
    if den < eps:
        return 0.0
    x = num / den
    return 0.0 if x < 0.0 else (1.0 if x > 1.0 else x)


def online_plane_features(
    F_a, tau_a, F_b, tau_b, partners: tuple[str, str] = DEFAULT_PARTNERS, eps: float = 1e-9
) -> np.ndarray:
    """The 30 WPB features of ONE sample, for the 125 Hz control loop (Section 3.2.1.3).

    Same formulas, zero rule and order as :func:`plane_based_metrics` (tested equal to
    1e-12), written with Python floats for speed (~20 us). Inputs are length-3 sequences in
    the object frame; ``partners`` only names the features and is not needed here (kept for
    API symmetry). Raises ``ValueError`` on non-finite input.
    """
    del partners  # the order is fixed; names are given by sets.plane_based_names(partners)
    fa = F_a.tolist() if hasattr(F_a, "tolist") else list(F_a)
    fb = F_b.tolist() if hasattr(F_b, "tolist") else list(F_b)
    ta = tau_a.tolist() if hasattr(tau_a, "tolist") else list(tau_a)
    tb = tau_b.tolist() if hasattr(tau_b, "tolist") else list(tau_b)
    if len(fa) != 3 or len(fb) != 3 or len(ta) != 3 or len(tb) != 3:
        raise ValueError("online_plane_features: F_a, tau_a, F_b, tau_b must have 3 values.")
    # per value: a sum of huge finite values (1e308 + 1e308) overflows to inf
    if not all(map(math.isfinite, fa + fb + ta + tb)):
        raise ValueError(
            "online_plane_features: non-finite wrench sample; skip or hold the last sample."
        )
    sqrt = math.sqrt
    nFa = sqrt(fa[0] * fa[0] + fa[1] * fa[1] + fa[2] * fa[2])
    nFb = sqrt(fb[0] * fb[0] + fb[1] * fb[1] + fb[2] * fb[2])
    nta = sqrt(ta[0] * ta[0] + ta[1] * ta[1] + ta[2] * ta[2])
    ntb = sqrt(tb[0] * tb[0] + tb[1] * tb[1] + tb[2] * tb[2])
    nF = nFa + nFb
    nt = nta + ntb
    out: list[float] = []
    for i, j in _PLANE_INDEX:
        a1, a2, b1, b2 = fa[i], fa[j], fb[i], fb[j]
        s1 = a1 + b1
        s2 = a2 + b2
        ss = s1 * s1 + s2 * s2
        s = sqrt(ss)
        if s >= eps:
            alpha = (a1 * s1 + a2 * s2) / ss
            beta = (b1 * s1 + b2 * s2) / ss
            ea = abs(alpha) * s
            eb = abs(beta) * s
            d = abs(alpha - beta)
            ne = 1.0 / (d if d > 1.0 else 1.0)
            m = alpha if alpha < beta else beta
            sim = 2.0 * m if m > 0.0 else 0.0
            if sim > 1.0:
                sim = 1.0
        else:
            ea = eb = ne = sim = 0.0
        out += [_ratio1(ea, nFa, eps), _ratio1(eb, nFb, eps), _ratio1(s, nF, eps), ne, sim]
    for ax in _TORQUE_AXIS_INDEX:
        a = ta[ax]
        b = tb[ax]
        s = abs(a + b)
        abs_a = abs(a)
        abs_b = abs(b)
        out += [
            _ratio1(abs_a, nta, eps),
            _ratio1(abs_b, ntb, eps),
            _ratio1(s, nt, eps),
            _ratio1(s, abs_a + abs_b, eps),
            _ratio1(s - abs(abs_a - abs_b), s, eps),
        ]
    return np.array(out)
