"""The paper's methods in plain Python, written from the paper and REFERENCE.md only.

Independent of rocketsheet: the corpus generator and its self-check use these to know what a
correct workbook must show. Units are SI (kg, m, s, N) unless a name says otherwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

MPH_PER_MPS = 1 / 0.44704  # exact: 1 mph = 0.44704 m/s
FT_PER_M = 1 / 0.3048      # exact: 1 ft = 0.3048 m


def lo_le(a: float, b: float) -> bool:
    """a <= b the way LibreOffice and Excel compare: equal when within ~2**-48 relative."""
    if a <= b:
        return True
    return abs(a - b) <= 2.0 ** -48 * max(abs(a), abs(b))


def lo_lt(a: float, b: float) -> bool:
    return a < b and not abs(a - b) <= 2.0 ** -48 * max(abs(a), abs(b))


@dataclass(frozen=True)
class Simplified:
    """Figure 22 results, Eq 1-10."""
    mb_kg: float
    weight_N: float
    thrust_N: float
    vmax_mps: float
    vmax_mph: float
    vav_mps: float
    sb_m: float
    sc_m: float
    st_m: float
    s_m: float


def simplified(impulse_Ns: float, burn_s: float, mp_kg: float, mo_kg: float,
               g_mps2: float = 9.81, d: float = 0.5) -> Simplified:
    """Figure 22: Eq 1 mb = mo - mp/2, ..., Eq 10 S = St*d."""
    mb = mo_kg - mp_kg / 2
    w = mb * g_mps2
    t = impulse_Ns / burn_s
    vmax = (t / w - 1) * g_mps2 * burn_s
    vav = vmax / 2
    sb = vav * burn_s
    sc = vmax ** 2 / (2 * g_mps2)
    st = sb + sc
    return Simplified(mb, w, t, vmax, vmax * MPH_PER_MPS, vav, sb, sc, st, st * d)


@dataclass(frozen=True)
class Flight:
    t: list
    thrust: list
    drag: list
    net: list
    acc: list
    v: list
    h: list
    apogee_m: float
    apogee_t_s: float
    vmax_mps: float
    amax_mps2: float


def numerical(impulse_Ns: float, burn_s: float, mo_kg: float, mp_kg: float, area_m2: float,
              rho: float = 1.22, cd: float = 0.95, g_mps2: float = 9.81, dt_s: float = 0.05,
              t_end_s: float = 8.0, cutoff: str = "through", times: list | None = None,
              euler_height: bool = False) -> Flight:
    """Figures 23-26 as REFERENCE.md states the scheme.

    Row n: thrust I/Bt while t(n) <= Bt ('through') or t(n) < Bt ('before'), else 0;
    drag(n) = -1/2 Cd rho A V(n-1)^2; net = thrust - m g + drag with m = mo burning, mo - mp
    after; a = net/m; V(n) = V(n-1) + a dt; H(n) = H(n-1) + V(n) dt; V(0) = H(0) = 0.
    ``times`` gives the time column exactly as a sheet computes it (floats), else n*dt.
    """
    thrust_N = impulse_Ns / burn_s
    mb = mo_kg - mp_kg
    n_rows = int(round(t_end_s / dt_s)) + 1
    if times is None:
        times = [n * dt_s for n in range(n_rows)]
    T, D, F, A, V, H = [], [], [], [], [], []
    for n, t in enumerate(times):
        burning = lo_le(t, burn_s) if cutoff == "through" else lo_lt(t, burn_s)
        thr = thrust_N if burning else 0.0
        m = mo_kg if burning else mb
        vprev = V[-1] if V else 0.0
        drag = -0.5 * cd * rho * area_m2 * vprev ** 2
        net = thr - m * g_mps2 + drag
        a = net / m
        if n == 0:
            v, h = 0.0, 0.0
        else:
            v = vprev + a * dt_s
            h = H[-1] + (vprev if euler_height else v) * dt_s
        T.append(thr); D.append(drag); F.append(net); A.append(a); V.append(v); H.append(h)
    # apogee: the last height before the speed first turns negative
    k = next((i for i in range(1, len(V)) if V[i] < 0), None)
    if k is None:
        raise ValueError("the table ends before apogee")
    # the largest height up to there (the same row for this scheme; one row later for Euler)
    apo_i = max(range(k + 1), key=lambda i: H[i])
    return Flight(list(times), T, D, F, A, V, H, H[apo_i], times[apo_i], max(V[:k]), max(A))


@dataclass(frozen=True)
class FM:
    vb_mps: float
    yb_m: float
    yc_m: float
    tc_s: float
    apogee_m: float


def fehskens_malewicki(impulse_Ns: float, burn_s: float, mo_kg: float, mp_kg: float,
                       area_m2: float, rho: float = 1.22, cd: float = 0.95,
                       g_mps2: float = 9.81) -> FM:
    """Appendix equations; m = mo - mp/2 while burning, mb = mo - mp coasting, k = rho Cd A / 2."""
    F = impulse_Ns / burn_s
    m = mo_kg - mp_kg / 2
    mb = mo_kg - mp_kg
    k = 0.5 * rho * cd * area_m2
    q = math.sqrt(k * (F - m * g_mps2))
    vb = math.sqrt((F - m * g_mps2) / k) * math.tanh(burn_s / m * q)
    yb = m / k * math.log(math.cosh(burn_s / m * q))
    yc = mb / (2 * k) * math.log(k * vb ** 2 / (mb * g_mps2) + 1)
    tc = math.sqrt(mb / (g_mps2 * k)) * math.atan(vb * math.sqrt(k / (g_mps2 * mb)))
    return FM(vb, yb, yc, tc, yb + yc)


def web_numerical(dry_kg: float = 0.245, casing_kg: float = 0.0241, mp_kg: float = 0.0211,
                  thrust_N: float = 10.21, impulse_Ns: float = 17.0, diameter_m: float = 0.051,
                  rho0: float = 1.22, cd: float = 0.95, g_mps2: float = 9.8, dt_s: float = 0.05,
                  t_end_s: float = 7.0):
    """Figure 31's scheme (REFERENCE.md). Returns (apogee_m, t_apogee_s, rows)."""
    m0 = dry_kg + casing_kg + mp_kg
    burn = impulse_Ns / thrust_N
    dec = mp_kg / burn
    area = math.pi * (diameter_m / 2) ** 2
    v = y = 0.0
    rows = []
    for n in range(int(round(t_end_s / dt_s)) + 1):
        t = n * dt_s
        m = max(m0 - dec * t, m0 - mp_kg)
        thr = thrust_N if lo_lt(t, burn) else 0.0
        rho = rho0 * math.exp(-y / 9500)
        fd = 0.5 * cd * rho * area * v ** 2
        f = thr - m * g_mps2 - fd
        a = f / m
        v = v + a * dt_s
        y = y + v * dt_s + 0.5 * a * dt_s ** 2
        rows.append((t, fd, thr, f, m, a, v, y, rho))
    k = next(i for i, r in enumerate(rows) if r[6] < 0)
    return rows[k - 1][7], rows[k - 1][0], rows
