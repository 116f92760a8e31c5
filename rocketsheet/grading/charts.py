"""Inline SVG charts drawn by a small writer (no plotting dependency): a line chart of
series against time, and a bar chart of counts.
"""

from __future__ import annotations

import math

from .page import esc, is_num

def nice_ticks(lo: float, hi: float, n: int = 5) -> list[float]:
    """About ``n`` round tick values covering [lo, hi]."""
    if not (is_num(lo) and is_num(hi)) or hi <= lo:
        hi = lo + 1 if is_num(lo) else 1.0
        lo = lo if is_num(lo) else 0.0
    raw = (hi - lo) / max(n, 1)
    mag = 10 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw)
    first = math.floor(lo / step) * step
    ticks, t = [], first
    while t <= hi + step * 1e-9:
        ticks.append(round(t, 10))
        t += step
    if ticks[-1] < hi:
        ticks.append(round(t, 10))
    return ticks


def svg_line_chart(title: str, x_label: str, y_label: str, series: list[dict],
                   width: int = 600, height: int = 300) -> str:
    """An inline SVG line chart. ``series``: dicts with name, xs, ys, color, dash (bool).

    A None in ys breaks the line. Returns "" when no series has two points.
    """
    pts_all = [(x, y) for s in series for x, y in zip(s["xs"], s["ys"])
               if is_num(x) and is_num(y)]
    if len(pts_all) < 2:
        return ""
    xs = [p[0] for p in pts_all]
    ys = [p[1] for p in pts_all]
    xt = nice_ticks(min(xs), max(xs))
    yt = nice_ticks(min(0.0, min(ys)), max(ys))
    left, right, top, bottom = 64, 16, 52, 48
    pw, ph = width - left - right, height - top - bottom

    def X(x):
        return left + (x - xt[0]) / (xt[-1] - xt[0]) * pw

    def Y(y):
        return top + ph - (y - yt[0]) / (yt[-1] - yt[0]) * ph
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" class="chart" width="{width}" '
           f'height="{height}" viewBox="0 0 {width} {height}" role="img" '
           f'aria-label="{esc(title)}">',
           f'<title>{esc(title)}</title>',
           f'<text x="{width / 2:.0f}" y="20" text-anchor="middle" font-weight="bold" '
           f'font-size="14">{esc(title)}</text>']
    for t in yt:
        out.append(f'<line x1="{left}" x2="{left + pw}" y1="{Y(t):.1f}" y2="{Y(t):.1f}" '
                   'stroke="#ddd"/>')
        out.append(f'<text x="{left - 6}" y="{Y(t) + 4:.1f}" text-anchor="end" '
                   f'font-size="11">{t:g}</text>')
    for t in xt:
        out.append(f'<line x1="{X(t):.1f}" x2="{X(t):.1f}" y1="{top}" y2="{top + ph}" '
                   'stroke="#eee"/>')
        out.append(f'<text x="{X(t):.1f}" y="{top + ph + 16}" text-anchor="middle" '
                   f'font-size="11">{t:g}</text>')
    out.append(f'<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="none" '
               'stroke="#444"/>')
    out.append(f'<text x="{left + pw / 2:.0f}" y="{height - 8}" text-anchor="middle" '
               f'font-size="12">{esc(x_label)}</text>')
    out.append(f'<text transform="translate(16,{top + ph / 2:.0f}) rotate(-90)" '
               f'text-anchor="middle" font-size="12">{esc(y_label)}</text>')
    for k, s in enumerate(series):
        runs, cur = [], []
        for x, y in zip(s["xs"], s["ys"]):
            if is_num(x) and is_num(y):
                cur.append(f"{X(x):.1f},{Y(max(min(y, yt[-1]), yt[0])):.1f}")
            elif cur:
                runs.append(cur)
                cur = []
        if cur:
            runs.append(cur)
        dash = ' stroke-dasharray="6 4"' if s.get("dash") else ""
        for run in runs:
            out.append(f'<polyline fill="none" stroke="{s["color"]}" stroke-width="2"{dash} '
                       f'points="{" ".join(run)}"/>')
        lx = left + 8 + 140 * k       # the legend, in a row between the title and the plot
        out.append(f'<line x1="{lx}" x2="{lx + 24}" y1="{top - 12}" y2="{top - 12}" '
                   f'stroke="{s["color"]}" stroke-width="2"{dash}/>')
        out.append(f'<text x="{lx + 30}" y="{top - 8}" font-size="12">'
                   f'{esc(s["name"])}</text>')
    out.append("</svg>")
    return "\n".join(out)


def svg_bar_chart(title: str, labels: list[str], values: list[int], x_label: str,
                  y_label: str, width: int = 600, height: int = 260) -> str:
    left, right, top, bottom = 48, 16, 36, 56
    pw, ph = width - left - right, height - top - bottom
    yt = nice_ticks(0, max(max(values, default=0), 1))
    yt = [t for t in yt if float(t).is_integer()] or [0, 1]
    bw = pw / max(len(values), 1)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" class="chart" width="{width}" '
           f'height="{height}" viewBox="0 0 {width} {height}" role="img" '
           f'aria-label="{esc(title)}"><title>{esc(title)}</title>',
           f'<text x="{width / 2:.0f}" y="20" text-anchor="middle" font-weight="bold" '
           f'font-size="14">{esc(title)}</text>']
    top_v = yt[-1]
    for t in yt:
        y = top + ph - t / top_v * ph
        out.append(f'<line x1="{left}" x2="{left + pw}" y1="{y:.1f}" y2="{y:.1f}" '
                   f'stroke="#ddd"/><text x="{left - 6}" y="{y + 4:.1f}" text-anchor="end" '
                   f'font-size="11">{t:g}</text>')
    for i, (lab, v) in enumerate(zip(labels, values)):
        h = v / top_v * ph
        x = left + i * bw
        out.append(f'<rect x="{x + 3:.1f}" y="{top + ph - h:.1f}" width="{bw - 6:.1f}" '
                   f'height="{h:.1f}" fill="#4a7ebb"><title>{esc(lab)}: {v}</title></rect>')
        out.append(f'<text x="{x + bw / 2:.1f}" y="{top + ph + 14}" text-anchor="middle" '
                   f'font-size="10">{esc(lab)}</text>')
    out.append(f'<text x="{left + pw / 2:.0f}" y="{height - 10}" text-anchor="middle" '
               f'font-size="12">{esc(x_label)}</text>')
    out.append(f'<text transform="translate(14,{top + ph / 2:.0f}) rotate(-90)" '
               f'text-anchor="middle" font-size="12">{esc(y_label)}</text></svg>')
    return "\n".join(out)
