"""A slow, obvious NumPy twin of MODEL.md sections 4-8, written from MODEL.md (not from the kernels).

Everything is recomputed from scratch from explicit histories: lists of per-step states, oldest
first, the last one being the current instant. A state is a dict with keys

    t            time [s]
    X, Y, psi    ground position of the CoG [m] and yaw [rad]
    vx, vy, om   body-frame velocity [m/s] and yaw rate [rad/s]
    vt1, vt2     track speeds relative to the hull, right and left [m/s]

Discretisation (MODEL.md section 5, Decision 5, chosen to be the same as the kernels' so the two
can be compared to rounding):

* the running integrals of a history (S_j = integral of Vt_j, A = integral of Vx, B = integral
  of Vy, and the material model's C_j, D_j) are cumulative trapezoid sums over the samples, and
  are evaluated at the window start tau0 by linear interpolation between the two samples around
  it (i.e. the running integral is sampled, then interpolated; not a partial trapezoid);
* the integral of omega over a window is psi(t) - psi(tau0) (psi is the integral of omega);
* tau0 itself is where the linearly interpolated S_j crosses the window threshold;
* before t = 0 the vehicle has been in its initial state for ever (Decision 3): the pre-history
  is a list of explicit steady states, one per time step, back to -T_h;
* with ``history="knots"`` (the default, the kernels' discretisation) the window is searched
  only over the samples that the knot rule keeps (``naive_knots``: a knot each delta_j of travel
  or dt_max of time), all of them (nothing is trimmed), and the horizon cap interpolates in time
  between the knots around t - T_h (``naive_knot_window_start``); ``history="steps"`` searches
  every step's sample, as the kernels did before the knots.

The material model is computed with MODEL.md's literal formula with C_j and D_j
(``material_formula="literal"``) or, as a cross-check, as the ground displacement of the
material point P(t) - P(tau0) (``"telescoped"``); the two are equal in exact arithmetic since
d/dtau (S_j e(psi)) = Vt_j e(psi) + S_j omega n(psi), but the trapezoid sums of C_j and D_j only
satisfy that identity to O(dt) when psi is integrated by semi-implicit Euler.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from trackforce.physics.params import HISTORY_SPAN_KNOTS, HISTORY_TIME_KNOTS


# ----------------------------------------------------------------------------------------------
# Section 8: normal loads
# ----------------------------------------------------------------------------------------------
def naive_tensions(tp, f):
    """(T_1j, T_nj) of MODEL.md section 8 (Eqs. 28-39), the three branches as written."""
    if tp - f / 2 <= 0:
        return 0.0, f
    elif tp + f / 2 <= 0:
        return -f, 0.0
    else:
        return tp - f / 2, tp + f / 2


def naive_loads(vehicle, ax, ay, F1, F2, L_G=0.0):
    """Shoe loads of MODEL.md section 8, with the 3x3 system solved by np.linalg.solve.

    Returns a namespace: P (list of two arrays, right then left, after lift-off), raw (Eq. 18),
    PS, alpha, beta, delta (lists of arrays), T = (T_11, T_n1, T_12, T_n2), pulls = (t_11, t_n1,
    t_12, t_n2), lifts = (count right, count left), gamma = (gamma, gamma_1, gamma_2).
    """
    m, g, H = vehicle.mass, vehicle.gravity, vehicle.cog_height
    Tp = vehicle.pretension
    right, left = vehicle.right, vehicle.left
    L1, L2 = -right.y, left.y
    B = L1 + L2
    tracks = [right, left]
    n = [tr.n for tr in tracks]
    xw = [np.array(tr.wheel_x, dtype=float) for tr in tracks]

    # Eq. 19
    PS = [np.full(n[0], m * g * L2 / (B * n[0])), np.full(n[1], m * g * L1 / (B * n[1]))]
    # Eq. 23
    alpha = [np.full(n[0], +m * ay * H / (n[0] * B)), np.full(n[1], -m * ay * H / (n[1] * B))]
    # Eqs. 24-27
    beta = []
    for j in range(2):
        xo = np.mean(xw[j])
        bprime = -m * ax * H / (2 * np.sum((xw[j] - xo) ** 2))
        beta.append(bprime * (xw[j] - xo))
    # Eqs. 28-43
    T11, Tn1 = naive_tensions(Tp, F1)
    T12, Tn2 = naive_tensions(Tp, F2)
    t11 = T11 * math.sin(math.radians(right.approach_deg))
    tn1 = Tn1 * math.sin(math.radians(right.departure_deg))
    t12 = T12 * math.sin(math.radians(left.approach_deg))
    tn2 = Tn2 * math.sin(math.radians(left.departure_deg))
    # Eqs. 44-54, built from the three equations as MODEL.md writes them
    L = [L_G - xw[0], L_G - xw[1]]
    M = np.array([
        [np.sum(L[0]), n[0], 0.0],
        [np.sum(L[1]), 0.0, n[1]],
        [np.sum(L[0] ** 2) + np.sum(L[1] ** 2), np.sum(L[0]), np.sum(L[1])],
    ])
    rhs = np.array([
        m * g * L2 / B - np.sum(PS[0]) + t11 + tn1,
        m * g * L1 / B - np.sum(PS[1]) + t12 + tn2,
        m * g * L_G - np.sum(PS[0] * L[0]) - np.sum(PS[1] * L[1])
        + t11 * L[0][0] + tn1 * L[0][-1] + t12 * L[1][0] + tn2 * L[1][-1],
    ])
    gamma, gamma1, gamma2 = np.linalg.solve(M, rhs)
    Delta = [gamma * L[0] + gamma1, gamma * L[1] + gamma2]
    delta = [Delta[0].copy(), Delta[1].copy()]
    delta[0][0] -= t11
    delta[0][-1] -= tn1
    delta[1][0] -= t12
    delta[1][-1] -= tn2
    raw = [PS[j] + alpha[j] + beta[j] + delta[j] for j in range(2)]
    P, lifts = naive_liftoff(raw, xw)
    return SimpleNamespace(P=P, raw=raw, PS=PS, alpha=alpha, beta=beta, delta=delta,
                           T=(T11, Tn1, T12, Tn2), pulls=(t11, tn1, t12, tn2), lifts=lifts,
                           gamma=(gamma, gamma1, gamma2))


def naive_liftoff(raw, xw):
    """MODEL.md section 8, Decision 2, as written: per track, an active set of wheels down,
    changed one wheel at a time; the lifted wheels' load goes to the wheels down keeping the
    track's total and pitch moment; a track whose total is <= 0 hands it to the other track.
    Returns (P, lifts) with P a list of two arrays (right, left)."""
    raw = [np.array(r, dtype=float) for r in raw]
    totals = [r.sum() for r in raw]
    rolled = [False, False]
    for j, k in ((0, 1), (1, 0)):
        if totals[j] <= 0:
            raw[k] = raw[k] + totals[j] / len(raw[k])
            raw[j] = np.zeros_like(raw[j])
            rolled[j] = True
    P, lifts = [], []
    for j in range(2):
        if rolled[j]:
            P.append(np.zeros_like(raw[j]))
            lifts.append(len(raw[j]))
            continue
        p, x = raw[j], xw[j]
        n = len(p)

        def fit(A):
            out = ~A
            D, Dx = p[out].sum(), (p[out] * x[out]).sum()
            if A.sum() == 1:
                return np.where(A, p.sum(), 0.0)
            xbar = x[A].mean()
            c0 = D / A.sum()
            c1 = (Dx - D * xbar) / ((x[A] - xbar) ** 2).sum()
            return p + c0 + c1 * (x - xbar)

        A = np.ones(n, bool)
        for _ in range(2 * n):
            q = fit(A)
            if A.sum() == 1:
                break
            neg = np.where(A & (q < 0))[0]
            back = np.where(~A & (q > 0))[0]
            if len(neg):
                A[neg[np.argmin(q[neg])]] = False
            elif len(back):
                A[back[np.argmax(q[back])]] = True
            else:
                break
        P.append(np.where(A, fit(A), 0.0))
        lifts.append(int(n - A.sum()))
    return P, tuple(lifts)


# ----------------------------------------------------------------------------------------------
# Section 3: cells
# ----------------------------------------------------------------------------------------------
def naive_cells(vehicle):
    """List of cells (dicts: track j, shoe i, global shoe index, xc, yc), ordered by track, shoe
    front to rear, then k = 1..kx, then m = 1..ky (MODEL.md section 3)."""
    kx, ky = vehicle.cells
    pl, pw = vehicle.shoe_length, vehicle.shoe_width
    cells = []
    g = 0
    for j, tr in enumerate(vehicle.tracks):
        for i, xw in enumerate(tr.wheel_x):
            for k in range(1, kx + 1):
                for mm in range(1, ky + 1):
                    xp = -pl / 2 + (k - 0.5) * pl / kx
                    yp = -pw / 2 + (mm - 0.5) * pw / ky
                    cells.append(dict(j=j, i=i, shoe=g, xc=xw + xp, yc=tr.y + yp))
            g += 1
    return cells


# ----------------------------------------------------------------------------------------------
# Section 5: contact window
# ----------------------------------------------------------------------------------------------
def naive_window_start(S_hist, t_hist, S_now, a, b, T_h):
    """Start tau0 of the contact window by plain backward scanning (MODEL.md section 5).

    S_hist, t_hist: track travel and time of every sample, oldest first; the last sample is the
    current instant t = t_hist[-1] (S_now, the travel now, is normally S_hist[-1]).
    a = x_lead - xc, b = xc - x_trail. T_h: the horizon (only samples with t - t_k <= T_h count).

    Returns (tau0, k, f, capped): the window starts between samples k and k+1 at fraction f
    (tau0 = t_k + f (t_{k+1} - t_k)); capped is True when no exit lies within the horizon, and
    then tau0 = t - T_h, k the oldest sample within the horizon and f = 0.
    """
    t = t_hist[-1]
    tol = 1e-9 * max(T_h, 1.0)
    k = len(S_hist) - 2
    oldest = len(S_hist) - 1
    while k >= 0:
        if t - t_hist[k] > T_h + tol:
            break
        oldest = k
        s = S_hist[k]
        if s < S_now - a:                  # S(t) - S(tau) > a: the material was ahead of x_lead
            thr = S_now - a
        elif s > S_now + b:                # S(t) - S(tau) < -b: it was behind x_trail
            thr = S_now + b
        else:
            k -= 1
            continue
        f = (thr - s) / (S_hist[k + 1] - s)
        return t_hist[k] + f * (t_hist[k + 1] - t_hist[k]), k, f, False
    return t - T_h, oldest, 0.0, True


def _interp(sig, k, f, k1=None):
    """sig between samples k and k1 (default k + 1) at fraction f."""
    k1 = k + 1 if k1 is None else k1
    return sig[k] + f * (sig[k1] - sig[k])


def _interp_ground(X, Y, psi, k, f, k1):
    """Ground position between knots k and k1 at fraction f on the arc of a hull at constant
    body-frame velocity (history.py: the chord turned by -(1 - f) dpsi/2, to second order)."""
    dx, dy, dp = X[k1] - X[k], Y[k1] - Y[k], psi[k1] - psi[k]
    c = -0.5 * f * (1.0 - f) * dp
    return X[k] + f * dx - c * dy, Y[k] + f * dy + c * dx


KNOT_TOL = 1e-6
"""Times within KNOT_TOL dt count as equal (as in the kernels)."""


def naive_knots(t, S, v0, delta, dt_max, N, dt):
    """Indices of the samples the knot history keeps for one track, oldest first (the last
    sample, the current instant, is the head and never a knot).

    t, S: time and travel of every sample, steady pre-history (t < 0, N samples, one per step,
    at the track speed v0) first. The pre-history's knots are where the knot rule puts them at its constant speed, every
    ``steps`` steps back from t = 0 (the first at -steps dt), plus one at -N dt; after t = 0 a
    sample is a knot when |S - S_last knot| >= delta or t - t_last knot >= dt_max (MODEL.md
    section 5, Decision 5; history.py's module docstring)."""
    n0 = N                                           # index of t = 0
    steps = max(1, math.ceil(dt_max / dt - KNOT_TOL))
    if abs(v0) * dt * steps > delta:
        steps = max(1, math.ceil(delta / (abs(v0) * dt)))
    ages = list(range(steps, N, steps)) + [N]
    idx = sorted(n0 - a for a in ages)
    for i in range(n0, len(S) - 1):
        last = idx[-1]
        if abs(S[i] - S[last]) >= delta or t[i] - t[last] >= dt_max - KNOT_TOL * dt:
            idx.append(i)
    return idx


def naive_knot_window_start(S, t, idx, S_now, a, b, H, dt):
    """Start of the contact window by a plain backward scan over the knots ``idx`` (indices into
    S, t; the last sample of S, t is the head, the current instant).

    The latest knot with S below S_now - a or above S_now + b, the crossing of the threshold by
    S linear between it and the next knot (or the head); no crossing after t - H: the window
    starts at t - H, interpolated in time between the knots around it (or at the latest knot at
    or before it). Returns (tau0, i0, i1, f, capped): tau0 is f of the way from sample i0 to i1.
    """
    now = len(S) - 1
    pts = list(idx) + [now]
    t_now = t[now]
    for q in range(len(idx) - 1, -1, -1):
        s = S[pts[q]]
        if s < S_now - a:
            thr = S_now - a
        elif s > S_now + b:
            thr = S_now + b
        else:
            continue
        f = (thr - s) / (S[pts[q + 1]] - s)
        tau = t[pts[q]] + f * (t[pts[q + 1]] - t[pts[q]])
        if tau >= t_now - H:
            return tau, pts[q], pts[q + 1], f, False
        break
    q = max(q for q in range(len(idx)) if t[pts[q]] <= t_now - H + KNOT_TOL * dt)
    f = 0.0
    if t[pts[q]] < t_now - H:
        f = (t_now - H - t[pts[q]]) / (t[pts[q + 1]] - t[pts[q]])
    return t[pts[q]] + f * (t[pts[q + 1]] - t[pts[q]]), pts[q], pts[q + 1], f, True


def _cumtrapz(t, v):
    """Running trapezoid integral of samples v at times t, 0 at the first sample."""
    out = np.zeros(len(v), dtype=np.result_type(float, np.asarray(v).dtype))
    for k in range(1, len(v)):
        out[k] = out[k - 1] + 0.5 * (t[k] - t[k - 1]) * (v[k - 1] + v[k])
    return out


# ----------------------------------------------------------------------------------------------
# Sections 4-7: slip, shear, forces, wrench
# ----------------------------------------------------------------------------------------------
def naive_forces(vehicle, terrain, options, states, T_h, ax=0.0, ay=0.0, F=(0.0, 0.0),
                 v_eps=None, material_formula="literal", history="knots"):
    """Cell forces, shoe sums and the wrench at the current instant (the last of ``states``).

    ``states``: the explicit history (see the module docstring), pre-history included (T_h/dt
    samples before t = 0). history: "knots" or "steps" (the module docstring).
    (ax, ay, F): the loads' inputs (MODEL.md section 8, Decision 1). v_eps: None takes
    ``options.slip_speed_eps``. Returns a namespace (arrays in MODEL.md order: shoes right front
    to rear then left; cells in ``naive_cells`` order).
    """
    if v_eps is None:
        v_eps = options.slip_speed_eps
    mu, K, fr = terrain.friction, terrain.shear_modulus, terrain.motion_resistance
    kx, ky = vehicle.cells
    pl, pw = vehicle.shoe_length, vehicle.shoe_width
    dxdy = (pl / kx) * (pw / ky)
    A_tp = pl * pw

    t = np.array([s["t"] for s in states])
    X = np.array([s["X"] for s in states])
    Y = np.array([s["Y"] for s in states])
    psi = np.array([s["psi"] for s in states])
    vx = np.array([s["vx"] for s in states])
    vy = np.array([s["vy"] for s in states])
    om = np.array([s["om"] for s in states])
    vt = [np.array([s["vt1"] for s in states]), np.array([s["vt2"] for s in states])]
    e = np.stack([np.cos(psi), np.sin(psi)], axis=1)
    nrm = np.stack([-np.sin(psi), np.cos(psi)], axis=1)

    # Running signals, anchored at t = 0 (differences are all that matter).
    k0 = int(np.argmin(np.abs(t)))

    def anchored(v):
        c = _cumtrapz(t, v)
        return c - c[k0]

    S = [anchored(vt[0]), anchored(vt[1])]
    if history == "knots":
        N = int(np.sum(t < 0.0))
        dt = T_h / N
        dt_max = T_h / HISTORY_TIME_KNOTS
        knots = []
        for j, tr in enumerate(vehicle.tracks):
            lead, trail = vehicle.contact_span(j)
            knots.append(naive_knots(t, S[j], vt[j][0], (lead - trail) / HISTORY_SPAN_KNOTS, dt_max, N, dt))
    elif history != "steps":
        raise ValueError(history)
    A, Bsig = anchored(vx), anchored(vy)
    C = [np.stack([anchored(vt[j] * e[:, 0]), anchored(vt[j] * e[:, 1])], axis=1) for j in range(2)]
    D = [np.stack([anchored(S[j] * om * nrm[:, 0]), anchored(S[j] * om * nrm[:, 1])], axis=1) for j in range(2)]

    now = states[-1]
    lds = naive_loads(vehicle, ax, ay, F[0], F[1])
    P = np.concatenate(lds.P)
    n1 = vehicle.right.n
    ntot = len(P)

    cells = naive_cells(vehicle)
    nc = len(cells)
    cj = np.zeros(nc)
    cvs = np.zeros((nc, 2))
    cf = np.zeros((nc, 2))
    ctau0 = np.zeros(nc)
    Qx, Qy, Mz, slip = np.zeros(ntot), np.zeros(ntot), np.zeros(ntot), np.zeros(ntot)
    for c, cell in enumerate(cells):
        j, xc, yc = cell["j"], cell["xc"], cell["yc"]
        tr = vehicle.tracks[j]
        x_lead = tr.wheel_x[0] + pl / 2
        x_trail = tr.wheel_x[-1] - pl / 2
        vtj = now[f"vt{j + 1}"]
        # Section 4 (Eqs. 10-11)
        vsx = now["vx"] - yc * now["om"] - vtj
        vsy = now["vy"] + xc * now["om"]
        # Section 5: window
        if history == "knots":
            tau0, k, k1, f, capped = naive_knot_window_start(S[j], t, knots[j], S[j][-1], x_lead - xc,
                                                             xc - x_trail, T_h, dt)
        else:
            tau0, k, f, capped = naive_window_start(S[j], t, S[j][-1], x_lead - xc, xc - x_trail, T_h)
            k1 = k + 1
        ctau0[c] = tau0
        if options.slip == "paper":
            jx = ((A[-1] - _interp(A, k, f, k1)) - yc * (psi[-1] - _interp(psi, k, f, k1))
                  - (S[j][-1] - _interp(S[j], k, f, k1)))
            jy = (Bsig[-1] - _interp(Bsig, k, f, k1)) + xc * (psi[-1] - _interp(psi, k, f, k1))
            jj = math.hypot(jx, jy)
        else:
            psi0 = _interp(psi, k, f, k1)
            if history == "knots":
                X0, Y0 = _interp_ground(X, Y, psi, k, f, k1)
            else:
                X0, Y0 = _interp(X, k, f), _interp(Y, k, f)
            if material_formula == "literal":
                # J = d(X, Y) - yc d(sin psi, -cos psi) - dC_j + (xc + S_j(t)) d e(psi) - dD_j
                dG = np.array([X[-1] - X0, Y[-1] - Y0])
                dsc = np.array([math.sin(psi[-1]) - math.sin(psi0), -math.cos(psi[-1]) + math.cos(psi0)])
                dC = C[j][-1] - (C[j][k] + f * (C[j][k1] - C[j][k]))
                dD = D[j][-1] - (D[j][k] + f * (D[j][k1] - D[j][k]))
                de = np.array([math.cos(psi[-1]) - math.cos(psi0), math.sin(psi[-1]) - math.sin(psi0)])
                J = dG - yc * dsc - dC + (xc + S[j][-1]) * de - dD
            elif material_formula == "telescoped":
                # ground position of the material point: now at (xc, yc), at tau0 at (xc + dS, yc)
                xe = xc + S[j][-1] - _interp(S[j], k, f, k1)
                Pnow = np.array([X[-1] + math.cos(psi[-1]) * xc - math.sin(psi[-1]) * yc,
                                 Y[-1] + math.sin(psi[-1]) * xc + math.cos(psi[-1]) * yc])
                P0 = np.array([X0 + math.cos(psi0) * xe - math.sin(psi0) * yc,
                               Y0 + math.sin(psi0) * xe + math.cos(psi0) * yc])
                J = Pnow - P0
            else:
                raise ValueError(material_formula)
            jj = math.hypot(J[0], J[1])
        cj[c] = jj
        cvs[c] = (vsx, vsy)
        # Section 6
        p = P[cell["shoe"]] / A_tp
        tau = p * mu * (1.0 - math.exp(-jj / K))
        den = math.sqrt(vsx ** 2 + vsy ** 2 + v_eps ** 2)
        if den == 0.0 or P[cell["shoe"]] <= 0.0:
            fx = fy = 0.0
        else:
            fx = -tau * dxdy * vsx / den
            fy = -tau * dxdy * vsy / den
        cf[c] = (fx, fy)
        s = cell["shoe"]
        Qx[s] += fx
        Qy[s] += fy
        Mz[s] += xc * fy - yc * fx
        slip[s] += jj / (kx * ky)

    # Section 7
    R = []
    for j, tr in enumerate(vehicle.tracks):
        u = now["vx"] - tr.y * now["om"]
        den = math.sqrt(u * u + v_eps ** 2)
        load = np.sum(P[:n1]) if j == 0 else np.sum(P[n1:])
        R.append(0.0 if den == 0.0 else -fr * load * u / den)
    F1, F2 = np.sum(Qx[:n1]), np.sum(Qx[n1:])
    # Section 9 (Eqs. 66-68)
    Fxb = np.sum(Qx) + R[0] + R[1]
    Fyb = np.sum(Qy)
    Mzt = np.sum(Mz) - vehicle.right.y * R[0] - vehicle.left.y * R[1]
    cp, sp = math.cos(now["psi"]), math.sin(now["psi"])
    return SimpleNamespace(P=P, Qx=Qx, Qy=Qy, Mz=Mz, slip=slip, cell_j=cj, cell_vs=cvs, cell_f=cf,
                           cell_tau0=ctau0, F1=F1, F2=F2, R=tuple(R), Fxb=Fxb, Fyb=Fyb, Mz_total=Mzt,
                           FX=cp * Fxb - sp * Fyb, FY=sp * Fxb + cp * Fyb, T=lds.T, lifts=lds.lifts)


# ----------------------------------------------------------------------------------------------
# Pre-history (Decision 3) and a naive simulation
# ----------------------------------------------------------------------------------------------
def steady_state_at(initial, tau, vt1, vt2):
    """The steady pre-history state at time tau <= 0: body-frame velocity and yaw rate held,
    psi = psi0 + om tau, the CoG on the circle (or line) that this motion traces."""
    x0, y0, p0 = initial.get("x", 0.0), initial.get("y", 0.0), initial.get("psi", 0.0)
    vx, vy, om = initial.get("vx", 0.0), initial.get("vy", 0.0), initial.get("om", 0.0)
    p = p0 + om * tau
    if om == 0.0:
        ix_c, ix_s = tau * math.cos(p0), tau * math.sin(p0)      # integral of cos psi, sin psi
    else:
        ix_c = (math.sin(p) - math.sin(p0)) / om
        ix_s = (-math.cos(p) + math.cos(p0)) / om
    # dX/dtau = vx cos psi - vy sin psi, dY/dtau = vx sin psi + vy cos psi (Eqs. 8-9)
    X = x0 + vx * ix_c - vy * ix_s
    Y = y0 + vx * ix_s + vy * ix_c
    return dict(t=tau, X=X, Y=Y, psi=p, vx=vx, vy=vy, om=om, vt1=vt1, vt2=vt2)


def pre_history(initial, dt, T_h, vt1, vt2):
    """Steady states at -c dt, ..., -dt, 0 (c = round(T_h/dt)), oldest first; the last is t = 0."""
    c = max(2, int(round(T_h / dt)))
    return [steady_state_at(initial, -a * dt, vt1, vt2) for a in range(c, -1, -1)]


def simulate(vehicle, terrain, options, dt, T, vt_fn, initial, material_formula="literal", v_eps=None,
             history="knots"):
    """Integrate the hull with semi-implicit Euler (MuJoCo's Euler: velocity first, then the
    pose with the new velocity), recomputing every force from the full stored history each step.

    vt_fn(t) -> (vt1, vt2). initial: dict with x, y, psi, vx, vy, om (body-frame velocities).
    The loads use the previous step's body-frame acceleration F_body/m and tractive forces (zero
    at the first step). The horizon is c dt with c = round(options.history / dt).
    Returns a list of per-step records (namespaces from ``naive_forces`` with the state added).
    """
    c = max(2, int(round(options.history / dt)))
    T_h = c * dt
    m, Iz = vehicle.mass, vehicle.yaw_inertia
    v1, v2 = vt_fn(0.0)
    states = pre_history(initial, dt, T_h, v1, v2)[:-1]
    X, Y, psi = initial.get("x", 0.0), initial.get("y", 0.0), initial.get("psi", 0.0)
    vxb, vyb, om = initial.get("vx", 0.0), initial.get("vy", 0.0), initial.get("om", 0.0)
    vxw = math.cos(psi) * vxb - math.sin(psi) * vyb
    vyw = math.sin(psi) * vxb + math.cos(psi) * vyb
    ax = ay = 0.0
    Fp = (0.0, 0.0)
    out = []
    nsteps = int(round(T / dt))
    for n in range(nsteps):
        t = n * dt
        vt1, vt2 = vt_fn(t)
        cp, sp = math.cos(psi), math.sin(psi)
        vx = cp * vxw + sp * vyw
        vy = -sp * vxw + cp * vyw
        states.append(dict(t=t, X=X, Y=Y, psi=psi, vx=vx, vy=vy, om=om, vt1=vt1, vt2=vt2))
        r = naive_forces(vehicle, terrain, options, states, T_h, ax, ay, Fp, v_eps=v_eps,
                         material_formula=material_formula, history=history)
        r.state = dict(states[-1])
        out.append(r)
        # semi-implicit Euler
        vxw += dt * r.FX / m
        vyw += dt * r.FY / m
        om += dt * r.Mz_total / Iz
        X += dt * vxw
        Y += dt * vyw
        psi += dt * om
        ax, ay = r.Fxb / m, r.Fyb / m
        Fp = (r.F1, r.F2)
    return out
