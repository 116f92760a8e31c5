"""Inline SVG charts drawn by a small writer (no plotting dependency): a line chart of
series against time, and a bar chart of counts.
"""

from __future__ import annotations

import math

from .page import esc, is_num

#: Most ticks an axis gets, whatever its values.
MAX_TICKS = 12


def nice_ticks(lo: float, hi: float, n: int = 5) -> list[float]:
    """About ``n`` round tick values covering [lo, hi] (any two numbers, even non-finite,
    equal, huge or tiny, give a few ticks)."""
    if not (is_num(lo) and is_num(hi)):
        lo, hi = 0.0, 1.0
    if hi < lo:
        lo, hi = hi, lo
    span = hi - lo
    floor = max(abs(lo), abs(hi)) * 1e-9
    if not span > max(floor, 1e-300) or not math.isfinite(span):
        mid = lo if math.isfinite(span) else 0.0
        half = max(abs(mid) * 0.5, 1.0) if math.isfinite(span) else 1.0
        lo, hi = mid - half, mid + half
        span = hi - lo
    raw = span / max(n, 1)
    mag = 10.0 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw)
    first = math.floor(lo / step) * step
    ticks = [first + k * step for k in range(MAX_TICKS + 1) if first + (k - 1) * step < hi]
    return [round(t, 10) if abs(t) >= 1e-9 else (0.0 if abs(t) < step * 1e-6 else t)
            for t in ticks]


def _tick(t: float) -> str:
    return f"{t:g}"


def svg_line_chart(title: str, x_label: str, y_label: str, series: list[dict],
                   width: int = 420, height: int = 280, y_range=None, x_range=None) -> str:
    """An inline SVG line chart. ``series``: dicts with name, xs, ys, color, dash (bool).

    A None in ys breaks the line. ``y_range``/``x_range`` (lo, hi): the plausible values;
    a point beyond them is drawn at the edge, marked with a ring, and the chart says how
    many were clipped. Returns "" when no series has two points."""
    def clip(v, rng):
        if rng is None or not is_num(v):
            return v, False
        lo, hi = rng
        return (min(max(v, lo), hi), not lo <= v <= hi)
    clipped = infinite = 0
    drawn = []
    for s in series:
        pts = []
        for x, y in zip(s["xs"], s["ys"]):
            if not (is_num(x) and is_num(y)):
                pts.append(None)
                infinite += any(isinstance(v, float) and not math.isfinite(v) for v in (x, y))
                continue
            (x, cx), (y, cy) = clip(x, x_range), clip(y, y_range)
            clipped += cx or cy
            pts.append((x, y, cx or cy))
        drawn.append(pts)
    pts_all = [p for pts in drawn for p in pts if p is not None]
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
                   f'font-size="14">{_tick(t)}</text>')
    for t in xt:
        out.append(f'<line x1="{X(t):.1f}" x2="{X(t):.1f}" y1="{top}" y2="{top + ph}" '
                   'stroke="#eee"/>')
        out.append(f'<text x="{X(t):.1f}" y="{top + ph + 16}" text-anchor="middle" '
                   f'font-size="14">{_tick(t)}</text>')
    out.append(f'<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="none" '
               'stroke="#444"/>')
    out.append(f'<text x="{left + pw / 2:.0f}" y="{height - 8}" text-anchor="middle" '
               f'font-size="14">{esc(x_label)}</text>')
    out.append(f'<text transform="translate(16,{top + ph / 2:.0f}) rotate(-90)" '
               f'text-anchor="middle" font-size="14">{esc(y_label)}</text>')
    marks = []
    for k, (s, pts) in enumerate(zip(series, drawn)):
        runs, cur = [], []
        for p in pts:
            if p is not None:
                cur.append(f"{X(p[0]):.1f},{Y(max(min(p[1], yt[-1]), yt[0])):.1f}")
                if p[2]:
                    marks.append((X(p[0]), Y(max(min(p[1], yt[-1]), yt[0])), s["color"]))
            elif cur:
                runs.append(cur)
                cur = []
        if cur:
            runs.append(cur)
        dash = ' stroke-dasharray="6 4"' if s.get("dash") else ""
        for run in runs:
            out.append(f'<polyline fill="none" stroke="{s["color"]}" stroke-width="2"{dash} '
                       f'points="{" ".join(run)}"/>')
        lx = left + 8 + 150 * k       # the legend, in a row between the title and the plot
        out.append(f'<line x1="{lx}" x2="{lx + 24}" y1="{top - 12}" y2="{top - 12}" '
                   f'stroke="{s["color"]}" stroke-width="2"{dash}/>')
        out.append(f'<text x="{lx + 30}" y="{top - 7}" font-size="14">'
                   f'{esc(s["name"])}</text>')
    for mx, my, color in marks[:50]:          # a ring where a value was clipped
        out.append(f'<circle cx="{mx:.1f}" cy="{my:.1f}" r="4" fill="none" stroke="{color}" '
                   'stroke-width="1.5"/>')
    said = [f"{clipped} off the scale, ringed at its edge"] if clipped else []
    if infinite:
        said.append(f"{infinite} not finite, left out")
    for k, words in enumerate(said):
        out.append(f'<text x="{left + pw - 4}" y="{top + 16 + 16 * k}" text-anchor="end" '
                   f'font-size="14" fill="#7a1f00">{words}</text>')
    out.append("</svg>")
    return "\n".join(out)


def svg_bar_chart(title: str, labels: list[str], values: list[int], x_label: str,
                  y_label: str, width: int = 420, height: int = 260) -> str:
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
                   f'font-size="14">{_tick(t)}</text>')
    for i, (lab, v) in enumerate(zip(labels, values)):
        h = v / top_v * ph
        x = left + i * bw
        out.append(f'<rect x="{x + 3:.1f}" y="{top + ph - h:.1f}" width="{bw - 6:.1f}" '
                   f'height="{h:.1f}" fill="#4a7ebb"><title>{esc(lab)}: {v}</title></rect>')
        out.append(f'<text x="{x + bw / 2:.1f}" y="{top + ph + 14}" text-anchor="middle" '
                   f'font-size="13">{esc(lab)}</text>')
    out.append(f'<text x="{left + pw / 2:.0f}" y="{height - 10}" text-anchor="middle" '
               f'font-size="14">{esc(x_label)}</text>')
    out.append(f'<text transform="translate(14,{top + ph / 2:.0f}) rotate(-90)" '
               f'text-anchor="middle" font-size="14">{esc(y_label)}</text></svg>')
    return "\n".join(out)
