"""A Fehskens-Malewicki sheet laid out by hand (inputs in B2:B9, the appendix's steps in
E2:E11, each under its own label), and its values worked out in plain Python from the
appendix's closed form (REFERENCE.md, method 3: 120.97 m and 3.72 s at 1.65 s)."""

from __future__ import annotations

import math

from openpyxl import Workbook

#: Figure 23's inputs: mo, mp, impulse, tb, d, rho, Cd, g
FM_INPUTS = MO, MP, IMPULSE, TB, D, RHO, CD, G = 0.246, 0.021, 17.0, 1.65, 0.051, 1.22, 0.95, 9.81


def fm_values():
    """vb, yb, yc and tc of the appendix's closed form on FM_INPUTS."""
    k = 0.5 * RHO * CD * math.pi * D * D / 4
    m, mb, f = MO - MP / 2, MO - MP, IMPULSE / TB
    q = math.sqrt(k * (f - m * G))
    vb = math.sqrt((f - m * G) / k) * math.tanh(TB / m * q)
    yb = m / k * math.log(math.cosh(TB / m * q))
    yc = mb / (2 * k) * math.log(k * vb * vb / (mb * G) + 1)
    tc = math.sqrt(mb / (G * k)) * math.atan(vb * math.sqrt(k / (G * mb)))
    return {"vb": vb, "yb": yb, "yc": yc, "tc": tc}


def fm_book(path, **over):
    """An FM sheet laid out by hand: inputs in B2:B9, the appendix's steps in E2:E11;
    ``over`` writes formulas over the step cells (by their labels' keys)."""
    wb = Workbook()
    ws = wb.active
    ws.title = "FM method"
    for i, (label, v) in enumerate((("mo kg", MO), ("mp kg", MP), ("I N s", IMPULSE),
                                    ("tb s", TB), ("diameter m", D), ("rho", RHO),
                                    ("Cd", CD), ("g", G)), 2):
        ws.cell(i, 1, label)
        ws.cell(i, 2, v)
    steps = {
        "m": ("m = mo - mp/2", "=B2-B3/2"), "mb": ("mb = mo - mp", "=B2-B3"),
        "k": ("k = 1/2 rho Cd A", "=0.5*B7*B8*PI()*B6^2/4"), "f": ("F = I / tb", "=B4/B5"),
        "q": ("q", "=SQRT(E4*(E5-E2*B9))"),
        "vb": ("burnout velocity vb", "=SQRT((E5-E2*B9)/E4)*TANH(B5/E2*E6)"),
        "yb": ("burnout altitude yb", "=E2/E4*LN(COSH(B5/E2*E6))"),
        "yc": ("coast altitude yc", "=E3/(2*E4)*LN(E4*E7^2/(E3*B9)+1)"),
        "tc": ("coast time tc", "=SQRT(E3/(B9*E4))*ATAN(E7*SQRT(E4/(B9*E3)))"),
        "apogee": ("apogee = yb + yc", "=E8+E9"),
    }
    for i, (key, (label, f)) in enumerate(steps.items(), 2):
        ws.cell(i, 4, label)
        ws.cell(i, 5, over.get(key, f))
    wb.save(path)
    return path
