"""Figure 23's inputs as a team types them, and its flight computed in plain Python (thrust
while t <= Bt, drag from the speed before, V(n) = V(n-1) + a(n) dt, H(n) = H(n-1) + V(n) dt),
for the grading tests that write their own numerical tables. REFERENCE.md, method 2: 114.283 m
and 46.785 m/s."""

from __future__ import annotations

import math

INPUTS = [("dt (s)", 0.05), ("Cd", 0.95), ("rho (kg/m3)", 1.22), ("g (m/s2)", 9.81),
          ("d (m)", 0.051), ("m rocket (kg)", 0.235), ("m payload (kg)", 0.011),
          ("propellant (kg)", 0.021), ("impulse (Ns)", 17.0), ("burn (s)", 1.65)]
BURN_ROWS, COAST_ROWS = 34, 110          # t = 0 .. 1.65 s under thrust, then coasting


def flight(rows: int = BURN_ROWS + COAST_ROWS, divide_by_burnout: bool = False):
    """(heights, speeds) of ``rows`` rows; ``divide_by_burnout``: the mistake of dividing the
    net force by the burnout mass in every row."""
    dt, cd, rho, g, d, rest, pay, mp, imp, bt = (v for _, v in INPUTS)
    area, m0 = math.pi * (d / 2) ** 2, rest + pay
    v = h = 0.0
    heights = [0.0]
    speeds = [0.0]
    for n in range(1, rows):
        burning = n < BURN_ROWS
        m = m0 if burning else m0 - mp
        drag = -0.5 * cd * rho * area * v * v
        a = ((imp / bt if burning else 0.0) - m * g + drag) / (m0 - mp if divide_by_burnout
                                                                else m)
        v = v + a * dt
        h = h + v * dt
        speeds.append(v)
        heights.append(h)
    return heights, speeds


def write_inputs(ws, first_row: int = 3) -> tuple:
    """The inputs down columns A (label) and B (value) from ``first_row``; their absolute
    references in INPUTS' order (dt, Cd, rho, g, d, rest, payload, propellant, impulse, Bt)."""
    for i, (label, value) in enumerate(INPUTS, start=first_row):
        ws.cell(i, 1, label)
        ws.cell(i, 2, value)
    return tuple(f"$B${r}" for r in range(first_row, first_row + len(INPUTS)))
