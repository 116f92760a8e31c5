"""The student template programmed the way a student would (the cells of the template are
rocketsheet's layout; the formulas are typed here, in a student's own style)."""

from __future__ import annotations

from openpyxl import load_workbook

from rocketsheet.sheets import layout


def fill_template(path):
    """Program the student template the way a student would: own formula style, cell refs,
    the time column as 'previous + dt', thrust IF(t <= Bt) with no tolerance, weight cells."""
    wb = load_workbook(path)
    s = wb["Simplified"]
    s["B2"] = "Team 7"
    s["B17"] = "=B15+B16"
    s["C19"] = "=B17-(B10/2)"
    s["C20"] = "=C19*B11"
    s["C21"] = "=B6/B7"
    s["C22"] = "=((C21/C20)-1)*B11*B7"
    s["C23"] = "=C22*2.23693629"
    s["C24"] = "=C22/2"
    s["C26"] = "=C24*B7"
    s["C27"] = "=C26*3.2808399"
    s["C29"] = "=(C22^2)/(2*B11)"
    s["C30"] = "=C29*3.2808399"
    s["C32"] = "=C26+C29"
    s["C35"] = "=C32*B12"
    n = wb["Numerical"]
    n["B2"] = "Team 7"
    n["B8"], n["B10"] = "=B6+B7", "=B8-B9"
    n["B12"] = "=3.14159265358979*(B11/2)^2"
    n["B16"], n["B17"], n["B21"] = "=-(B8*B14)", "=-(B10*B14)", "=B19/B20"
    t = layout.NUMERICAL_TABLE
    first = t.first_row
    last = first + 125
    for r in range(first, last + 1):
        p = r - 1
        n[f"A{r}"] = r - first
        n[f"B{r}"] = 0 if r == first else f"=B{p}+$B$18"
        n[f"C{r}"] = f"=IF(B{r}<=$B$20,$B$21,0)"
        n[f"D{r}"] = 0 if r == first else f"=-0.5*$B$15*$B$13*$B$12*(H{p}*H{p})"
        n[f"E{r}"] = f"=IF(C{r}>0,$B$8,$B$10)"
        n[f"F{r}"] = f"=C{r}+IF(C{r}>0,$B$16,$B$17)+D{r}"
        n[f"G{r}"] = f"=F{r}/E{r}"
        n[f"H{r}"] = 0 if r == first else f"=H{p}+G{r}*$B$18"
        n[f"I{r}"] = 0 if r == first else f"=I{p}+H{r}*$B$18"
        n[f"J{r}"] = f"=I{r}*3.28084"
    rng = lambda c: f"{c}{first}:{c}{last}"  # noqa: E731
    n["I6"], n["I7"] = f"=MAX({rng('G')})", "=I6/B14"
    n["I8"], n["I9"] = f"=MAX({rng('H')})", f"=MAX({rng('I')})"
    n["I10"] = "=I9*3.28084"
    n["I11"] = f"=INDEX({rng('B')},MATCH(I9,{rng('I')},0))"
    n["I12"] = f'=IF(MIN({rng("H")})<0,"OK","extend")'
    f = wb["Fehskens-Malewicki"]
    f["B15"], f["B16"], f["B17"] = "=B5+B6", "=B15-B7/2", "=B15-B7"
    f["B18"], f["B19"], f["B20"] = "=PI()*B10^2/4", "=B11*B12*B18/2", "=B8/B9"
    f["B21"] = "=(B19*(B20-B16*B13))^0.5"
    f["B22"] = "=((B20-B16*B13)/B19)^0.5*TANH(B9*B21/B16)"
    f["B23"] = "=(B16/B19)*LN(COSH(B9*B21/B16))"
    f["B24"] = "=(B17/(2*B19))*LN(1+B19*B22^2/(B17*B13))"
    f["B25"] = "=SQRT(B17/(B13*B19))*ATAN(B22*SQRT(B19/(B13*B17)))"
    f["B26"], f["B27"] = "=B23+B24", "=B9+B25"
    w = wb["Web Numerical"]
    w["B7"], w["B9"], w["B12"], w["B13"] = "=B5+B6", "=B7-B8", "=B10/B11", "=B8/B11"
    w["B15"] = "=PI()*(B14/2)^2"
    tw = layout.WEB_TABLE
    wf, wl = tw.first_row, tw.first_row + 120
    for r in range(wf, wl + 1):
        p = r - 1
        first_row = r == wf
        w[f"A{r}"] = r - wf
        w[f"B{r}"] = 0 if first_row else f"=B{p}+$B$20"
        w[f"C{r}"] = "=$B$16" if first_row else f"=$B$16*EXP(-J{p}/$B$17)"
        w[f"D{r}"] = 0 if first_row else f"=0.5*$B$18*C{r}*$B$15*I{p}*ABS(I{p})"
        w[f"E{r}"] = f"=IF(B{r}<$B$11,$B$12,0)"
        w[f"F{r}"] = f"=MAX($B$7-$B$13*B{r},$B$9)"
        w[f"G{r}"] = f"=E{r}-F{r}*$B$19-D{r}"
        w[f"H{r}"] = f"=G{r}/F{r}"
        w[f"I{r}"] = f"=H{r}*$B$20" if first_row else f"=I{p}+H{r}*$B$20"
        w[f"J{r}"] = (f"=I{r}*$B$20+0.5*H{r}*$B$20^2" if first_row
                      else f"=J{p}+I{r}*$B$20+0.5*H{r}*$B$20^2")
    w["I6"] = f"=MAX(J{wf}:J{wl})"
    w["I7"] = f"=INDEX(B{wf}:B{wl},MATCH(I6,J{wf}:J{wl},0))"
    w["I8"] = f"=MAX(I{wf}:I{wl})"
    w["I9"] = f'=IF(MIN(I{wf}:I{wl})<0,"OK","no")'
    fl = wb["Field Log"]
    hr = layout.FIELD_LOG_HEADER_ROW
    for j in range(11):
        col = chr(ord("D") + 2 * j)
        for k, fn in enumerate(("COUNT", "AVERAGE", "STDEV", "MIN", "MAX")):
            fl[f"{col}{hr + 29 + k}"] = f"={fn}({col}{hr + 1}:{col}{hr + 27})"
    wb.save(path)
    return path


#: (template path, mtime, size) -> the bytes fill_template makes of it: the same for every
#: team that starts from that template, so each process fills a template once.
_FILLED: dict[tuple, bytes] = {}


def filled_and_edited(template, folder, edit):
    """A copy of the student template in ``folder``, programmed by fill_template, then
    changed by ``edit(workbook)`` (a team's own way of writing some cells)."""
    import shutil
    from pathlib import Path
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "s.xlsx"
    st = Path(template).stat()
    key = (str(Path(template).resolve()), st.st_mtime_ns, st.st_size)
    if key not in _FILLED:
        _FILLED[key] = fill_template(Path(shutil.copy2(template, path))).read_bytes()
    path.write_bytes(_FILLED[key])
    wb = load_workbook(path)
    edit(wb)
    wb.save(path)
    return path
