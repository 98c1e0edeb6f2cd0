"""Independent SciPy reference of the horizontal eye plant (docs/model.md).

Written from the specification only (sections 2, 4.1, 4.2, 5), not from the
Rust implementation, so that the FMU can be checked against it.

State ``z = [theta, theta_dot, s1, s1_dot, s2, s2_dot, F_t1, F_t2, a1, a2]``
(deg, deg/s, deg-eq, deg-eq/s, deg-eq, deg-eq/s, g, g, g, g); inputs N1, N2 (g).

Main entry points
-----------------
``DEFAULT_PARAMS``            parameter table 4.1 (FMU names, time constants in s)
``rhs(t, z, N1, N2, p)``      state equations S1..S10
``equilibrium(p)``            primary-position equilibrium of section 2
``pulse_step(A, onset)``      seed pulse-step controller (4.2) as a segment table
``simulate_reference(...)``   stiff, tight-tolerance integration, restarted at
                              every input discontinuity
``static_position(...)``      static end position for constant drives
``saccade_metrics(...)``      peak velocity, duration (5 % threshold), final angle

The metrics are independent of the package's (oculomotor_fmu.metrics), which the tests check
against them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Iterable, Mapping, Sequence

import numpy as np

# --------------------------------------------------------------------------
# Parameters (model.md table 4.1; time constants in seconds)
# --------------------------------------------------------------------------

DEFAULT_PARAMS: dict[str, float] = {
    "J": 4.3e-5,        # g s^2/deg   globe inertia
    "B": 0.06,          # g s/deg     globe viscosity
    "K": 0.5,           # g/deg       globe elasticity
    "Kt": 2.5,          # g/deg       tendon (series) elasticity
    "M": 1.0e-5,        # g s^2/deg   muscle mass lumped at the node
    "Bm": 0.02,         # g s/deg     muscle viscosity
    "pe_a": 1.23,       # g/deg       F_pe(l) = a l + sqrt(b l^2 + c)
    "pe_b": 9.0e-4,     # g^2/deg^2
    "pe_c": 1.0,        # g^2
    "fl_k": 0.0,        # 1/deg       F_l(l) = 1 + k l
    "hill_A": 1.25,     # -           concentric Hill hyperbola
    "hill_b": 1000.0,   # deg/s
    "ecc_k": 3.0e-3,    # s/deg       eccentric branch
    "N0": 20.6,         # g           primary-position drive
    "s0": 5.6,          # deg-eq      primary node displacement
    "tau1_act": 9.7e-3,
    "tau1_deact": 2.0e-3,
    "tau2_act": 1.9e-3,
    "tau2_deact": 2.4e-3,
    "theta_max": 90.0,  # deg (FMU failure limit; not used by the ODE)
    "rk4_substep": 1e-5,  # s (FMU only; not used here)
}

STATE_NAMES = ("theta", "theta_dot", "s1", "s1_dot", "s2", "s2_dot",
               "F_t1", "F_t2", "a1", "a2")
IDX = {n: i for i, n in enumerate(STATE_NAMES)}


def make_params(overrides: Mapping[str, float] | None = None) -> dict[str, float]:
    p = dict(DEFAULT_PARAMS)
    if overrides:
        unknown = set(overrides) - set(p)
        if unknown:
            raise KeyError(f"unknown parameter(s): {sorted(unknown)}")
        p.update({k: float(v) for k, v in overrides.items()})
    return p


def mirrored_params(p: Mapping[str, float]) -> dict[str, float]:
    """Muscle roles swapped: tau1_* <-> tau2_* (model.md section 5)."""
    q = dict(p)
    q["tau1_act"], q["tau2_act"] = p["tau2_act"], p["tau1_act"]
    q["tau1_deact"], q["tau2_deact"] = p["tau2_deact"], p["tau1_deact"]
    return q


# --------------------------------------------------------------------------
# Constitutive laws (section 2)
# --------------------------------------------------------------------------

def F_pe(l: float, p: Mapping[str, float]) -> float:
    return p["pe_a"] * l + math.sqrt(p["pe_b"] * l * l + p["pe_c"])


def F_l(l: float, p: Mapping[str, float]) -> float:
    return 1.0 + p["fl_k"] * l


def F_v(v: float, p: Mapping[str, float]) -> float:
    """Force-velocity factor, v = shortening velocity (deg/s)."""
    if v >= 0.0:
        return max(0.0, 1.0 - p["hill_A"] * v / (p["hill_b"] + v))
    return 1.0 + p["ecc_k"] * (-v)


def T0_of(p: Mapping[str, float]) -> float:
    """Fixation tendon tension T0 = N0 F_l(-s0) + F_pe(-s0)."""
    return p["N0"] * F_l(-p["s0"], p) + F_pe(-p["s0"], p)


def equilibrium(p: Mapping[str, float] | None = None) -> np.ndarray:
    p = DEFAULT_PARAMS if p is None else p
    s0, N0, T0 = p["s0"], p["N0"], T0_of(p)
    return np.array([0.0, 0.0, s0, 0.0, -s0, 0.0, T0, T0, N0, N0])


# --------------------------------------------------------------------------
# State equations S1..S10
# --------------------------------------------------------------------------

def rhs(t: float, z: Sequence[float], N1: float, N2: float,
        p: Mapping[str, float]) -> np.ndarray:
    z1, z2, z3, z4, z5, z6, z7, z8, z9, z10 = (float(v) for v in z)
    N1p = N1 if N1 > 0.0 else 0.0
    N2p = N2 if N2 > 0.0 else 0.0

    # muscle 1: lengthening -z3, shortening velocity +z4
    f_m1 = z9 * F_l(-z3, p) * F_v(z4, p) + F_pe(-z3, p) - p["Bm"] * z4
    # muscle 2: lengthening +z5, shortening velocity -z6
    f_m2 = z10 * F_l(z5, p) * F_v(-z6, p) + F_pe(z5, p) + p["Bm"] * z6

    tau1 = p["tau1_act"] if N1p > z9 else p["tau1_deact"]
    tau2 = p["tau2_act"] if N2p > z10 else p["tau2_deact"]
    Kt, M = p["Kt"], p["M"]
    return np.array([
        z2,
        (z7 - z8 - p["B"] * z2 - p["K"] * z1) / p["J"],
        z4,
        (f_m1 - z7) / M,
        z6,
        (z8 - f_m2) / M,
        Kt * (z4 - z2),
        Kt * (z2 - z6),
        (N1p - z9) / tau1,
        (N2p - z10) / tau2,
    ])


def _dF_v(v: float, p: Mapping[str, float]) -> float:
    if v >= 0.0:
        A, b = p["hill_A"], p["hill_b"]
        if 1.0 - A * v / (b + v) <= 0.0:
            return 0.0
        return -A * b / (b + v) ** 2
    return -p["ecc_k"]


def _dF_pe(l: float, p: Mapping[str, float]) -> float:
    return p["pe_a"] + p["pe_b"] * l / math.sqrt(p["pe_b"] * l * l + p["pe_c"])


def jac(t: float, z: Sequence[float], N1: float, N2: float,
        p: Mapping[str, float]) -> np.ndarray:
    """Analytic Jacobian of rhs (one-sided at the kinks; speeds up Radau)."""
    z1, z2, z3, z4, z5, z6, z7, z8, z9, z10 = (float(v) for v in z)
    N1p = N1 if N1 > 0.0 else 0.0
    N2p = N2 if N2 > 0.0 else 0.0
    kl, Bm, M, Kt, J = p["fl_k"], p["Bm"], p["M"], p["Kt"], p["J"]
    Jm = np.zeros((10, 10))
    Jm[0, 1] = 1.0
    Jm[1, 0] = -p["K"] / J
    Jm[1, 1] = -p["B"] / J
    Jm[1, 6] = 1.0 / J
    Jm[1, 7] = -1.0 / J
    # f_m1(z3, z4, z9)
    fl1, fv1 = F_l(-z3, p), F_v(z4, p)
    df1_dz3 = z9 * (-kl) * fv1 - _dF_pe(-z3, p)
    df1_dz4 = z9 * fl1 * _dF_v(z4, p) - Bm
    df1_dz9 = fl1 * fv1
    Jm[2, 3] = 1.0
    Jm[3, 2] = df1_dz3 / M
    Jm[3, 3] = df1_dz4 / M
    Jm[3, 8] = df1_dz9 / M
    Jm[3, 6] = -1.0 / M
    # f_m2(z5, z6, z10)
    fl2, fv2 = F_l(z5, p), F_v(-z6, p)
    df2_dz5 = z10 * kl * fv2 + _dF_pe(z5, p)
    df2_dz6 = z10 * fl2 * (-_dF_v(-z6, p)) + Bm
    df2_dz10 = fl2 * fv2
    Jm[4, 5] = 1.0
    Jm[5, 7] = 1.0 / M
    Jm[5, 4] = -df2_dz5 / M
    Jm[5, 5] = -df2_dz6 / M
    Jm[5, 9] = -df2_dz10 / M
    Jm[6, 3] = Kt
    Jm[6, 1] = -Kt
    Jm[7, 1] = Kt
    Jm[7, 5] = -Kt
    tau1 = p["tau1_act"] if N1p > z9 else p["tau1_deact"]
    tau2 = p["tau2_act"] if N2p > z10 else p["tau2_deact"]
    Jm[8, 8] = -1.0 / tau1
    Jm[9, 9] = -1.0 / tau2
    return Jm


# --------------------------------------------------------------------------
# Inputs: piecewise-constant segment tables
# --------------------------------------------------------------------------

@dataclass(frozen=True)
class Segments:
    """Piecewise-constant (right-continuous) drive: on [t[i], t[i+1]) the
    drive is (N1[i], N2[i]); the last value holds forever."""
    t: np.ndarray
    N1: np.ndarray
    N2: np.ndarray

    def at(self, time: float) -> tuple[float, float]:
        i = int(np.searchsorted(self.t, time, side="right")) - 1
        i = max(i, 0)
        return float(self.N1[i]), float(self.N2[i])

    def sample(self, times: Iterable[float]) -> tuple[np.ndarray, np.ndarray]:
        times = np.asarray(list(times), dtype=float)
        i = np.clip(np.searchsorted(self.t, times, side="right") - 1, 0, None)
        return self.N1[i], self.N2[i]


def pulse_step(A: float, onset: float = 0.05, N0: float = 20.6) -> Segments:
    """Seed pulse-step controller (model.md 4.2) for amplitude A (deg).

    For A >= 0 muscle 1 is the agonist.  For A < 0 the muscles' roles are
    swapped (use ``mirrored_params`` for the time constants as well).
    Agonist pulse and antagonist pause both start at ``onset``.
    """
    a = abs(float(A))
    ag_p = 55.0 + 11.0 * a
    ag_s = N0 + 2.35 * a
    an_p = 0.5
    an_s = N0 - 0.74 * a
    T1 = (10.0 + a) * 1e-3
    T2 = T1 + 6e-3
    # rounded to 1e-12 s so that switch times land exactly on a ms grid
    # (0.05 + 0.026 would otherwise be 0.07600000000000001)
    t = np.array([0.0, round(onset, 12), round(onset + T1, 12), round(onset + T2, 12)])
    ag = np.array([N0, ag_p, ag_s, ag_s])
    an = np.array([N0, an_p, an_p, an_s])
    if A >= 0:
        return Segments(t, ag, an)
    return Segments(t, an, ag)


def pulse_step_taus(A: float) -> dict[str, float]:
    """Time constants recommended by model.md 5 for a saccade of amplitude A
    (agonist rise 11.7 - 0.2|A| ms); muscles swapped for A < 0."""
    p = {"tau1_act": (11.7 - 0.2 * abs(A)) * 1e-3, "tau1_deact": 2.0e-3,
         "tau2_act": 1.9e-3, "tau2_deact": 2.4e-3}
    return mirrored_params(p) if A < 0 else p


def segments_from_table(time: Sequence[float], N1: Sequence[float],
                        N2: Sequence[float]) -> Segments:
    """Build a segment table from an fmpy-style input table in which each
    switch is two rows with the same time (old value, then new value).

    Raises if the table is not piecewise constant (fmpy would interpolate
    linearly between rows with different values and different times)."""
    time = np.asarray(time, float)
    N1 = np.asarray(N1, float)
    N2 = np.asarray(N2, float)
    if np.any(np.diff(time) < 0):
        raise ValueError("input time not monotonic")
    for k in range(len(time) - 1):
        if time[k + 1] > time[k] and (N1[k + 1] != N1[k] or N2[k + 1] != N2[k]):
            raise ValueError(f"input ramps between t={time[k]} and t={time[k+1]}:"
                             " not piecewise constant")
    ts, v1, v2 = [], [], []
    for k in range(len(time)):
        if k + 1 < len(time) and time[k + 1] == time[k]:
            continue  # the last row of a group of equal times is the new value
        if ts and (v1[-1] == N1[k] and v2[-1] == N2[k]):
            continue
        ts.append(time[k] if ts else min(time[0], 0.0))
        v1.append(N1[k])
        v2.append(N2[k])
    return Segments(np.array(ts), np.array(v1), np.array(v2))


# --------------------------------------------------------------------------
# Reference integration
# --------------------------------------------------------------------------

def simulate_reference(times: Sequence[float],
                       N1_of_t: Segments | Callable[[float], float] | float,
                       N2_of_t: Callable[[float], float] | float | None = None,
                       params: Mapping[str, float] | None = None,
                       z0: Sequence[float] | None = None,
                       breakpoints: Sequence[float] = (),
                       method: str = "Radau",
                       rtol: float = 1e-11, atol: float = 1e-12) -> np.ndarray:
    """Integrate the plant and return the states at ``times`` (shape (n, 10)).

    Inputs: either a ``Segments`` table as second argument (N2_of_t ignored),
    or two callables / constants.  Callables are treated as piecewise
    constant between ``breakpoints`` (their value at the segment start is
    held, like a zero-order hold; pass every discontinuity).

    The integrator is restarted at every input discontinuity and stopped
    exactly at every requested output time (no dense-output interpolation),
    so the result is as accurate as the step itself.
    """
    from scipy.integrate import solve_ivp

    p = make_params(params) if (params is None or set(params) <= set(DEFAULT_PARAMS)) else dict(params)
    times = np.asarray(times, dtype=float)
    if np.any(np.diff(times) < 0):
        raise ValueError("times must be increasing")
    t0 = float(times[0])
    z = equilibrium(p) if z0 is None else np.asarray(z0, float).copy()

    if isinstance(N1_of_t, Segments):
        seg = N1_of_t
        bps = [float(b) for b in seg.t]
        drive_at = seg.at
    else:
        f1 = N1_of_t if callable(N1_of_t) else (lambda t, c=float(N1_of_t): c)
        f2 = N2_of_t if callable(N2_of_t) else (lambda t, c=float(N2_of_t): c)
        bps = [float(b) for b in breakpoints]
        drive_at = lambda t: (float(f1(t)), float(f2(t)))  # noqa: E731

    # A breakpoint within 1e-12 s of an output time is snapped onto it (this is
    # also what fmpy does: it compares times with math.isclose, rel_tol 1e-9).
    def snap(b):
        j = int(np.argmin(np.abs(times - b)))
        return float(times[j]) if abs(times[j] - b) <= 1e-12 * max(1.0, abs(b)) else b
    raw = bps
    bps = [snap(b) for b in bps]

    def drive(a):
        # value on the segment starting at (snapped) breakpoint a
        if a in bps:
            return drive_at(raw[len(bps) - 1 - bps[::-1].index(a)])
        return drive_at(a)

    # all points where the integrator must stop: breakpoints and output times
    stops = sorted(set([b for b in bps if times[0] < b < times[-1]] + list(times)))
    out = np.empty((len(times), 10))
    k = 0
    t = t0
    while k < len(times) and times[k] <= t0:
        out[k] = z
        k += 1
    bpset = set(bps)
    # integrate over each input segment with one solver run, stopping at the
    # output times by t_eval-free restarts of the *same* segment would be
    # slow; instead integrate segment by segment and, inside each segment,
    # from output point to output point with step-size continuation.
    seg_edges = [t0] + [b for b in sorted(bpset) if t0 < b < times[-1]] + [float(times[-1])]
    first_step = None
    for a, b in zip(seg_edges[:-1], seg_edges[1:]):
        N1, N2 = drive(a)
        fun = lambda tt, zz: rhs(tt, zz, N1, N2, p)  # noqa: E731
        jfun = lambda tt, zz: jac(tt, zz, N1, N2, p)  # noqa: E731
        pts = [s for s in stops if a < s <= b]
        if not pts or pts[-1] != b:
            pts.append(b)
        ta = a
        for tb in pts:
            kw = {"jac": jfun} if method in ("Radau", "BDF", "LSODA") else {}
            if first_step is not None:
                kw["first_step"] = min(first_step, tb - ta)
            sol = solve_ivp(fun, (ta, tb), z, method=method, rtol=rtol, atol=atol, **kw)
            if not sol.success:
                raise RuntimeError(f"reference integration failed on [{ta}, {tb}]: {sol.message}")
            z = sol.y[:, -1].copy()
            if sol.t.size >= 3:
                first_step = float(sol.t[-2] - sol.t[-3])
            ta = tb
            while k < len(times) and math.isclose(times[k], tb, rel_tol=0, abs_tol=1e-15):
                out[k] = z
                k += 1
    if k != len(times):
        raise RuntimeError("internal error: not all output times reached")
    return out


# --------------------------------------------------------------------------
# Statics
# --------------------------------------------------------------------------

def static_position(N1: float, N2: float, p: Mapping[str, float] | None = None,
                    guess: float = 0.0) -> dict[str, float]:
    """Static equilibrium for constant drives N1, N2 (a = N+, velocities 0),
    with the tendon invariants of section 2 fixed by the initial equilibrium."""
    from scipy.optimize import fsolve

    p = make_params(p) if (p is None or set(p) <= set(DEFAULT_PARAMS)) else dict(p)
    a1, a2 = max(N1, 0.0), max(N2, 0.0)
    C = T0_of(p) - p["Kt"] * p["s0"]     # z7 - Kt(z3 - z1) = z8 - Kt(z1 - z5)
    Kt = p["Kt"]

    def res(x):
        th, s1, s2 = x
        T1 = C + Kt * (s1 - th)
        T2 = C + Kt * (th - s2)
        return [T1 - T2 - p["K"] * th,
                a1 * F_l(-s1, p) + F_pe(-s1, p) - T1,
                a2 * F_l(s2, p) + F_pe(s2, p) - T2]

    x, info, ier, msg = fsolve(res, [guess, p["s0"] + guess, -p["s0"] + guess],
                               full_output=True, xtol=1e-14)
    if ier != 1 and np.max(np.abs(res(x))) > 1e-9:   # ier 5: xtol unreachable, fine
        raise RuntimeError(msg)
    th, s1, s2 = x
    return {"theta": th, "s1": s1, "s2": s2,
            "F_t1": C + Kt * (s1 - th), "F_t2": C + Kt * (th - s2)}


# --------------------------------------------------------------------------
# Saccade metrics (the reference for oculomotor_fmu.metrics)
# --------------------------------------------------------------------------

def _crossing(t0, t1, v0, v1, level):
    if v1 == v0:
        return t0
    return t0 + (level - v0) * (t1 - t0) / (v1 - v0)


def saccade_metrics(time: Sequence[float], theta: Sequence[float],
                    theta_dot: Sequence[float], threshold: float = 0.05) -> dict:
    """Peak velocity, duration by ``threshold`` x peak velocity, final angle.

    Works for both directions (uses the sign of the largest velocity).
    Threshold crossings are linearly interpolated between samples.
    Returns a dict with keys peak_velocity (signed, deg/s), t_peak (s),
    t_start, t_end, duration (s), final_angle (deg), overshoot (deg,
    max excursion beyond the final angle in the saccade direction, >= 0),
    n_velocity_peaks (local maxima of |v| above 10 % of the peak).
    """
    t = np.asarray(time, float)
    th = np.asarray(theta, float)
    v = np.asarray(theta_dot, float)
    ipk = int(np.argmax(np.abs(v)))
    sgn = 1.0 if v[ipk] >= 0 else -1.0
    w = sgn * v
    vpk = w[ipk]
    lev = threshold * vpk
    i = ipk
    while i > 0 and w[i - 1] >= lev:
        i -= 1
    t_start = _crossing(t[i - 1], t[i], w[i - 1], w[i], lev) if i > 0 else t[0]
    j = ipk
    while j < len(w) - 1 and w[j + 1] >= lev:
        j += 1
    t_end = _crossing(t[j], t[j + 1], w[j], w[j + 1], lev) if j < len(w) - 1 else t[-1]
    final = float(th[-1])
    overshoot = max(0.0, float(np.max(sgn * (th - final))))
    # count significant local maxima of |v|
    big = w > 0.1 * vpk
    peaks = 0
    for k in range(1, len(w) - 1):
        if big[k] and w[k] >= w[k - 1] and w[k] > w[k + 1]:
            peaks += 1
    return {"peak_velocity": float(sgn * vpk), "t_peak": float(t[ipk]),
            "t_start": float(t_start), "t_end": float(t_end),
            "duration": float(t_end - t_start), "final_angle": final,
            "overshoot": overshoot, "n_velocity_peaks": peaks}


if __name__ == "__main__":  # quick self-check / numbers for the report
    import time as _time
    p = make_params()
    z0 = equilibrium(p)
    print("T0 =", T0_of(p))
    print("max |dz| at equilibrium =", np.max(np.abs(rhs(0.0, z0, p["N0"], p["N0"], p))))
    seg = pulse_step(10.0, 0.05)
    tt = np.round(np.arange(0, 501) * 1e-3, 12)
    c = _time.perf_counter()
    Z = simulate_reference(tt, seg, params=p)
    print(f"reference 10 deg, 0..0.5 s: {_time.perf_counter() - c:.2f} s wall")
    m = saccade_metrics(tt, Z[:, 0], Z[:, 1])
    print(m)
    print("static end:", static_position(seg.N1[-1], seg.N2[-1], p, guess=10.0))
    print("min tendon force:", Z[:, 6:8].min(), " F_t1 rise:", Z[:, 6].max() - Z[0, 6])
