"""Independent reference implementations of the five parts of the assignment.

Written from the paper (Figures 22-26, 31, Table 1, the appendix) and REFERENCE.md only.
Units: SI unless a caller passes consistent imperial values (the schemes are unit-free
apart from the density scale height, which the caller passes in its own length unit).

Time comparisons follow what Excel and LibreOffice do: two numbers that agree to about
15 significant digits compare equal, so t = 1.6500000000000008 counts as t <= 1.65.
"""
import math


def approx_le(a, b):
    """a <= b, with the 15-significant-digit equality of Excel/LibreOffice."""
    return a <= b or approx_eq(a, b)


def approx_lt(a, b):
    return a < b and not approx_eq(a, b)


def approx_eq(a, b):
    if a == b:
        return True
    scale = max(abs(a), abs(b))
    return abs(a - b) <= scale * 1e-14


# ---------------------------------------------------------------- method 1 (Figure 22)
def simplified(impulse, burn_time, prop_mass, g, d, liftoff_mass, mph_factor=2.23694):
    """Eq 1-10 of Figure 22. Returns every line."""
    mb = liftoff_mass - prop_mass / 2            # Eq 1
    w = mb * g                                   # Eq 2
    thrust = impulse / burn_time                 # Eq 3
    vmax = (thrust / w - 1) * g * burn_time      # Eq 4
    vmph = vmax * mph_factor if mph_factor else None   # Eq 5
    vav = vmax / 2                               # Eq 6
    sb = vav * burn_time                         # Eq 7
    sc = vmax ** 2 / (2 * g)                     # Eq 8
    st = sb + sc                                 # Eq 9
    s = st * d                                   # Eq 10
    return dict(mb=mb, w=w, thrust=thrust, vmax=vmax, vmax_mph=vmph, vav=vav,
                sb=sb, sc=sc, st=st, s=s)


# ---------------------------------------------------------------- method 2 (Figures 23-26)
def numerical(launch_mass, burnout_mass, thrust, burn_time, dt, g, k, t_end,
              cutoff="le", times=None, linear_mass=False, prop_mass=None,
              scheme="paper", drag_power=2, drag_sign=-1, weight_in_burn=True,
              mass_after=None, dt_coast=None, k_of_n=None, drag_sign_burn=None):
    """The paper's time-stepped table.

    scheme="paper": row 0 is t = 0 (V = H = 0, the acceleration shown); row n uses the
    drag of V(n-1), V(n) = V(n-1) + a(n) dt, H(n) = H(n-1) + V(n) dt.
    scheme="euler": explicit Euler, every force of row n from V(n); V(n+1) = V(n) + a(n) dt,
    H(n+1) = H(n) + V(n) dt.
    k = 1/2 rho Cd A. cutoff "le": thrust while t <= Bt, "lt": while t < Bt.
    times: the time column if it is not n*dt (typed or accumulated values).
    The other switches reproduce the wrong files' mistakes.
    """
    n_rows = int(round(t_end / dt)) + 1
    if times is None:
        times = [n * dt for n in range(n_rows)]
    on = {"le": approx_le, "lt": approx_lt, "le_strict": lambda a, b: a <= b,
          "lt_strict": lambda a, b: a < b}[cutoff]
    rows = []
    v_prev = 0.0
    h_prev = 0.0
    for n, t in enumerate(times):
        burning = on(t, burn_time)
        f = thrust if burning else 0.0
        if burning:
            m = launch_mass - prop_mass * t / burn_time if linear_mass else launch_mass
        else:
            m = burnout_mass
        if mass_after is not None and not burning:
            m = mass_after
        if scheme == "paper":
            v_drag = v_prev if n > 0 else 0.0
        else:
            v_drag = v_prev
        kk = k if k_of_n is None else k_of_n(n)
        sign = drag_sign_burn if (drag_sign_burn is not None and burning) else drag_sign
        drag = sign * kk * (v_drag ** 2 if drag_power == 2 else v_drag)
        weight = m * g if (weight_in_burn or not burning) else 0.0
        net = f - weight + drag
        a = net / m
        step = dt if (dt_coast is None or burning) else dt_coast
        if scheme == "paper":
            if n == 0:
                v, h = 0.0, 0.0
            else:
                v = v_prev + a * step
                h = h_prev + v * step
            rows.append(dict(t=t, thrust=f, drag=drag, m=m, net=net, a=a, v=v, h=h))
            v_prev, h_prev = v, h
        else:
            v, h = v_prev, h_prev
            rows.append(dict(t=t, thrust=f, drag=drag, m=m, net=net, a=a, v=v, h=h))
            v_prev = v + a * step
            h_prev = h + v * step
    return summarize(rows)


def summarize(rows, key_h="h"):
    hmax = max(r[key_h] for r in rows)
    i = [r[key_h] for r in rows].index(hmax)
    return dict(rows=rows, apogee=hmax, apogee_time=rows[i]["t"],
                max_speed=max(r["v"] for r in rows), max_accel=max(r["a"] for r in rows),
                last_h=rows[-1][key_h], min_v=min(r["v"] for r in rows))


# ---------------------------------------------------------------- method 3 (appendix)
def fehskens_malewicki(launch_mass, prop_mass, impulse, burn_time, rho, cd, area, g,
                       burn_mass=None, coast_mass=None, log=math.log):
    """Appendix equations; m = mo - mp/2 while burning, mb = mo - mp coasting."""
    m = launch_mass - prop_mass / 2 if burn_mass is None else burn_mass
    mb = launch_mass - prop_mass if coast_mass is None else coast_mass
    k = 0.5 * rho * cd * area
    f = impulse / burn_time
    q = math.sqrt(k * (f - m * g))
    vb = math.sqrt((f - m * g) / k) * math.tanh(burn_time / m * q)
    yb = m / k * log(math.cosh(burn_time / m * q))
    yc = mb / (2 * k) * log(k * vb ** 2 / (mb * g) + 1)
    tc = math.sqrt(mb / (g * k)) * math.atan(vb * math.sqrt(k / (g * mb)))
    return dict(m=m, mb=mb, k=k, thrust=f, q=q, vb=vb, yb=yb, yc=yc, tc=tc,
                apogee=yb + yc, apogee_time=burn_time + tc)


# ---------------------------------------------------------------- method 4 (Figure 31)
def web(m0, prop_mass, thrust, impulse, diameter, rho0, cd, g, dt, t_end,
        scale_height=9500.0, constant_density=False, floor_mass=True, half_term=True,
        area=None):
    """The web tool's scheme (REFERENCE.md, Figure 31)."""
    burn_time = impulse / thrust
    dec = prop_mass / burn_time
    if area is None:
        area = math.pi * (diameter / 2) ** 2
    n_rows = int(round(t_end / dt)) + 1
    rows = []
    v_prev = y_prev = 0.0
    for n in range(n_rows):
        t = n * dt
        rho = rho0 if constant_density else rho0 * math.exp(-y_prev / scale_height)
        fd = 0.5 * cd * rho * area * v_prev * abs(v_prev)
        ft = thrust if approx_lt(t, burn_time) else 0.0
        m = m0 - dec * t
        if floor_mass:
            m = max(m, m0 - prop_mass)
        f = ft - m * g - fd
        a = f / m
        v = v_prev + a * dt
        y = y_prev + v * dt + (0.5 * a * dt ** 2 if half_term else 0.0)
        rows.append(dict(t=t, rho=rho, fd=fd, ft=ft, m=m, f=f, a=a, v=v, y=y))
        v_prev, y_prev = v, y
    out = summarize(rows, key_h="y")
    out.update(burn_time=burn_time, decrement=dec, area=area)
    return out


# ---------------------------------------------------------------- Table 1 statistics
def mean(xs):
    return sum(xs) / len(xs)


def sample_sd(xs):
    mu = mean(xs)
    return math.sqrt(sum((x - mu) ** 2 for x in xs) / (len(xs) - 1))


def population_sd(xs):
    mu = mean(xs)
    return math.sqrt(sum((x - mu) ** 2 for x in xs) / len(xs))


def fieldlog_stats(apogees, thrust_times):
    return dict(apogee_mean=mean(apogees), apogee_sd=sample_sd(apogees),
                burn_mean=mean(thrust_times), burn_sd=sample_sd(thrust_times),
                n_apogee=len(apogees), n_burn=len(thrust_times))


def area_of(diameter):
    return math.pi * (diameter / 2) ** 2
