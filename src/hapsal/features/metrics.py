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
remove round-off excursions of order 1e-16. Every metric lies in [0, 1].

Non-finite inputs raise ``ValueError`` (a NaN sample cannot yield a finite metric).

Column order of the 40 metrics: see :mod:`hapsal.features.sets`.
"""

from __future__ import annotations

import math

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


def _as_vectors(name: str, x: np.ndarray) -> np.ndarray:
    """Validate one (n, 3) (or (3,)) array of object-frame vectors; return float (n, 3)."""
    arr = np.asarray(x, dtype=float)
    if arr.ndim == 1:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ValueError(
            f"{name}: expected shape (n, 3) (x, y, z in the object frame), got "
            f"{np.shape(x)}; pass one row per sample."
        )
    if not np.all(np.isfinite(arr)):
        bad = int(np.flatnonzero(~np.all(np.isfinite(arr), axis=1))[0])
        raise ValueError(
            f"{name}: non-finite value at sample {bad}; remove or interpolate NaN/inf "
            "samples before computing the wrench metrics."
        )
    return arr


def _check_inputs(F_a, tau_a, F_b, tau_b) -> tuple[np.ndarray, ...]:
    arrs = (
        _as_vectors("F_a", F_a),
        _as_vectors("tau_a", tau_a),
        _as_vectors("F_b", F_b),
        _as_vectors("tau_b", tau_b),
    )
    n = {a.shape[0] for a in arrs}
    if len(n) != 1:
        raise ValueError(
            f"F_a, tau_a, F_b, tau_b: sample counts differ ({[a.shape[0] for a in arrs]}); "
            "all four must hold the same time steps."
        )
    return arrs


def _norm(v: np.ndarray) -> np.ndarray:
    return np.sqrt((v * v).sum(axis=1))


def _ratio(num: np.ndarray, den: np.ndarray, eps: float) -> np.ndarray:
    """``num / den`` clipped to [0, 1]; 0 where ``den < eps`` (the module's zero rule)."""
    out = np.zeros(np.shape(num), dtype=float)
    np.divide(num, den, out=out, where=den >= eps)
    return np.clip(out, 0.0, 1.0)


def _decompose(
    v_a: np.ndarray, v_b: np.ndarray, eps: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Project two (n, d) vectors on their sum (eqs. 2.2-2.3).

    Returns ``|v_a*|, |v_b*|, |v_SUM|, M_NE, M_S`` with the closed forms of the module
    doc; where ``|v_SUM| < eps`` the effective vectors and M_NE, M_S are 0.
    """
    v_sum = v_a + v_b
    s2 = (v_sum * v_sum).sum(axis=1)
    s = np.sqrt(s2)
    ok = s >= eps
    alpha = np.zeros_like(s)
    beta = np.zeros_like(s)
    # beta from F_b directly (not 1 - alpha) keeps the metrics exactly partner-symmetric.
    np.divide((v_a * v_sum).sum(axis=1), s2, out=alpha, where=ok)
    np.divide((v_b * v_sum).sum(axis=1), s2, out=beta, where=ok)
    eff_a = np.abs(alpha) * s
    eff_b = np.abs(beta) * s
    m_ne = np.where(ok, 1.0 / np.maximum(1.0, np.abs(alpha - beta)), 0.0)
    m_s = np.where(ok, 2.0 * np.maximum(0.0, np.minimum(alpha, beta)), 0.0)
    return eff_a, eff_b, s, np.clip(m_ne, 0.0, 1.0), np.clip(m_s, 0.0, 1.0)


def _vector_metrics(
    v_a: np.ndarray, v_b: np.ndarray, n_a: np.ndarray, n_b: np.ndarray, eps: float
) -> list[np.ndarray]:
    """Five metrics (M_Ea, M_Eb, M_TE, M_NE, M_S) of a vector decomposition.

    ``v_a, v_b`` are the decomposed vectors (3-D, or in-plane 2-D); ``n_a, n_b`` the
    partners' 3-D norms used by the individual and team efficiencies.
    """
    eff_a, eff_b, s, m_ne, m_s = _decompose(v_a, v_b, eps)
    return [
        _ratio(eff_a, n_a, eps),
        _ratio(eff_b, n_b, eps),
        _ratio(s, n_a + n_b, eps),
        m_ne,
        m_s,
    ]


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
    e.g. ``M_EE_F, M_ES_F, M_TE_F, M_NE_F, M_S_F, M_EE_tau, ...``.
    """
    F_a, tau_a, F_b, tau_b = _check_inputs(F_a, tau_a, F_b, tau_b)
    values = _vector_metrics(F_a, F_b, _norm(F_a), _norm(F_b), eps)
    values += _vector_metrics(tau_a, tau_b, _norm(tau_a), _norm(tau_b), eps)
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
    :func:`hapsal.features.sets.plane_based_names`.
    """
    F_a, tau_a, F_b, tau_b = _check_inputs(F_a, tau_a, F_b, tau_b)
    nF_a, nF_b = _norm(F_a), _norm(F_b)
    nt_a, nt_b = _norm(tau_a), _norm(tau_b)
    values: list[np.ndarray] = []
    for comps in _PLANE_INDEX:
        idx = list(comps)
        values += _vector_metrics(F_a[:, idx], F_b[:, idx], nF_a, nF_b, eps)
    for ax in _TORQUE_AXIS_INDEX:
        a = tau_a[:, ax]
        b = tau_b[:, ax]
        s = np.abs(a + b)
        abs_a, abs_b = np.abs(a), np.abs(b)
        values += [
            _ratio(abs_a, nt_a, eps),
            _ratio(abs_b, nt_b, eps),
            _ratio(s, nt_a + nt_b, eps),
            _ratio(s, abs_a + abs_b, eps),
            # 1 - ||a| - |b|| / |s|, written as a ratio so the zero rule applies uniformly.
            _ratio(s - np.abs(abs_a - abs_b), s, eps),
        ]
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
    cols = {
        f"{q}_{k}": [f"{q}_{k}_{c}" for c in "xyz"] for k in (a, b) for q in ("F", "tau")
    }
    missing = [c for group in cols.values() for c in group if c not in df.columns]
    if missing:
        raise ValueError(
            f"torque table: missing columns {missing}; expected F_K_x/y/z and tau_K_x/y/z "
            f"for partners {a!r}, {b!r} (docs/data_formats.md, Torque table)."
        )
    arrs = {key: df[group].to_numpy(dtype=float) for key, group in cols.items()}
    args = (arrs[f"F_{a}"], arrs[f"tau_{a}"], arrs[f"F_{b}"], arrs[f"tau_{b}"])
    try:
        out = space_based_metrics(*args, partners=(a, b), eps=eps)
        out.update(plane_based_metrics(*args, partners=(a, b), eps=eps))
    except ValueError as err:
        raise ValueError(f"torque table: {err}") from err
    return pd.DataFrame(out, index=df.index, columns=all_feature_names((a, b)))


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
    if not math.isfinite(sum(fa) + sum(fb) + sum(ta) + sum(tb)):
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
