"""team05: an Excel 365 workbook (SEQUENCE spills, E2# references, IFS, LET, XLOOKUP, SORT).

build(legacy=True) writes the same cells with formulas LibreOffice 7.4 can compute
(n*dt for SEQUENCE, one IFS per cell, INDEX/MATCH for XLOOKUP, LARGE for SORT, the LET
bodies expanded): the "shadow" workbook used to check our own cached values cell by cell.
"""
from openpyxl.worksheet.formula import ArrayFormula

from . import common as CM
from . import part_fieldlog as FL
from . import part_fm as FM
from . import part_numerical as PN
from . import part_simplified as SP
from . import part_web as WB
from . import physics
from . import table1 as T1
from .book import Book, BOLD, BLUE, GREY, TITLE, RED, ref, col

N_NUM = 161        # rows of the Numerical table (t = 0 .. 8 s)
N_WEB = 141        # rows of the Web table (t = 0 .. 7 s)


def spill(bk, ws, anchor, ref_range, formula365, legacy_cells, legacy):
    """A dynamic-array formula at anchor spilling over ref_range, or its per-cell shadow."""
    if legacy:
        for (c, r), f in legacy_cells.items():
            bk.put(ws, c, r, f)
    else:
        ws[anchor] = ArrayFormula(ref_range, formula365)


def build(legacy=False):
    bk = Book("Inputs")
    inp = bk.wb["Inputs"]
    bk.put(inp, "A", 1, "Inputs (named ranges) - Team 5", font=TITLE)
    P = PN.NumInputs()
    rows = [("LaunchMass", "Launch mass (model + engine + altimeter)", 0.246, "kg", "numerical.launch_mass"),
            ("PropMass", "Propellant mass", 0.021, "kg", "numerical.propellant_mass"),
            ("Diameter", "Body diameter", 0.051, "m", "numerical.diameter"),
            ("Rho", "Air density", 1.22, "kg/m^3", "numerical.rho"),
            ("Gravity", "g", 9.81, "m/s^2", "numerical.g"),
            ("Cd", "Drag coefficient", 0.95, "", "numerical.cd"),
            ("Deltat", "Time step", 0.05, "s", "numerical.dt"),
            ("Impulse", "Total impulse", 17, "N s", "numerical.impulse"),
            ("BurnTime", "Burn time", 1.65, "s", "numerical.burn_time")]
    r = 3
    for nm, lab, val, unit, role in rows:
        bk.put(inp, "A", r, lab)
        bk.inp(inp, "B", r, role, val, unit)
        bk.put(inp, "C", r, unit)
        bk.name(nm, inp, "B", r)
        r += 1
    for nm, lab, f, unit in [("BurnoutMass", "Burnout mass", "=LaunchMass-PropMass", "kg"),
                             ("Area", "Frontal area", "=PI()*(Diameter/2)^2", "m^2"),
                             ("Thrust", "Average thrust", "=Impulse/BurnTime", "N")]:
        bk.put(inp, "A", r, lab)
        bk.put(inp, "B", r, f)
        bk.put(inp, "C", r, unit)
        bk.name(nm, inp, "B", r)
        r += 1

    s = SP.build(bk, bk.sheet("Simplified"), style="compact", mph="2.23694")

    # ---- Numerical: E = time (SEQUENCE), F = thrust (IFS over E2#), G = mass, H..L per row, M = feet
    ws = bk.sheet("Numerical")
    heads = ["Time (s)", "Thrust (N)", "Mass (kg)", "Drag (N)", "Net force (N)", "a (m/s^2)",
             "V (m/s)", "Height (m)", "Height (ft)"]
    for i, h in enumerate(heads):
        bk.put(ws, 5 + i, 1, h, font=BOLD)
    last = 1 + N_NUM
    spill(bk, ws, "E2", f"E2:E{last}", f"=_xlfn.SEQUENCE({N_NUM},1,0,Deltat)",
          {("E", 2 + i): f"={i}*Deltat" for i in range(N_NUM)}, legacy)
    spill(bk, ws, "F2", f"F2:F{last}", "=_xlfn.IFS(_xlfn.ANCHORARRAY(E2)<=BurnTime,Thrust,TRUE,0)",
          {("F", 2 + i): f"=_xlfn.IFS(E{2 + i}<=BurnTime,Thrust,TRUE,0)" for i in range(N_NUM)}, legacy)
    spill(bk, ws, "G2", f"G2:G{last}", "=IF(_xlfn.ANCHORARRAY(F2)>0,LaunchMass,BurnoutMass)",
          {("G", 2 + i): f"=IF(F{2 + i}>0,LaunchMass,BurnoutMass)" for i in range(N_NUM)}, legacy)
    for i in range(N_NUM):
        rr = 2 + i
        bk.put(ws, "H", rr, 0 if i == 0 else f"=-0.5*Cd*Rho*Area*K{rr - 1}^2", fmt="0.000")
        bk.put(ws, "I", rr, f"=F{rr}-G{rr}*Gravity+H{rr}", fmt="0.000")
        bk.put(ws, "J", rr, f"=I{rr}/G{rr}", fmt="0.000")
        bk.put(ws, "K", rr, 0 if i == 0 else f"=K{rr - 1}+J{rr}*Deltat", fmt="0.000")
        bk.put(ws, "L", rr, 0 if i == 0 else f"=L{rr - 1}+K{rr}*Deltat", fmt="0.000")
    spill(bk, ws, "M2", f"M2:M{last}", f"=L2:L{last}/0.3048",
          {("M", 2 + i): f"=L{2 + i}/0.3048" for i in range(N_NUM)}, legacy)
    bk.put(ws, "A", 1, "Numerical method", font=TITLE)
    summary = [("Max acceleration", f"=MAX(J2:J{last})", "m/s^2", "max_accel_mps2"),
               ("Max speed", f"=MAX(K2:K{last})", "m/s", "max_speed_mps"),
               ("Apogee", f"=MAX(L2:L{last})", "m", "apogee_m"),
               ("Time of apogee",
                f"=INDEX(E2:E{last},MATCH(B5,L2:L{last},0))" if legacy else
                f"=_xlfn.XLOOKUP(B5,L2:L{last},_xlfn.ANCHORARRAY(E2))", "s", "apogee_time_s"),
               ("Rows", f"=ROWS(E2:E{last})" if legacy else "=ROWS(_xlfn.ANCHORARRAY(E2))", "", None)]
    for i, (lab, f, unit, key) in enumerate(summary):
        bk.put(ws, "A", 3 + i, lab, font=BOLD)
        bk.put(ws, "B", 3 + i, f, fmt="0.000")
        bk.put(ws, "C", 3 + i, unit)
        if key:
            bk.result("numerical", key, ws, "B", 3 + i)
    bk.put(ws, "A", 9, "Time column: =SEQUENCE(161,1,0,Deltat); thrust =IFS(E2#<=BurnTime,Thrust,TRUE,0)", font=GREY)
    n_sol = physics.numerical(P.launch_mass, P.launch_mass - P.prop_mass, P.impulse / P.burn_time, P.burn_time,
                              P.dt, P.g, P.k, (N_NUM - 1) * P.dt, times=[i * P.dt for i in range(N_NUM)])

    # ---- FM with LET
    f = FM.build(bk, bk.sheet("FM"), style="long" if legacy else "let",
                 links=dict(mo="=LaunchMass", mp="=PropMass", I="=Impulse", tb="=BurnTime", d="=Diameter",
                            rho="=Rho", cd="=Cd", g="=Gravity"), **dict(
                     launch_mass=P.launch_mass, prop_mass=P.prop_mass, impulse=P.impulse,
                     burn_time=P.burn_time, diameter=P.diameter, rho=P.rho, cd=P.cd, g=P.g))

    # ---- Web: A = time (SEQUENCE), C = thrust and E = mass spilled, the rest per row
    wsw = bk.sheet("Web")
    W = WB.WebInputs()
    bk.put(wsw, "L", 1, "Web-based numerical tool inputs (Figure 31)", font=TITLE)
    wrows = [("W_dry", "Rocket mass (dry)", W.dry, "kg", "web.dry_mass"),
             ("W_casing", "Engine casing", W.casing, "kg", "web.casing_mass"),
             ("W_prop", "Propellant", W.prop, "kg", "web.propellant_mass"),
             ("W_thrust", "Thrust", W.thrust, "N", "web.thrust"),
             ("W_impulse", "Impulse", W.impulse, "N s", "web.impulse"),
             ("W_diam", "Diameter", W.diameter, "m", "web.diameter"),
             ("W_rho0", "Air density at the pad", W.rho0, "kg/m^3", "web.rho0"),
             ("W_cd", "Drag coefficient", W.cd, "", "web.cd"),
             ("W_g", "g", W.g, "m/s^2", "web.g"),
             ("W_dt", "Time increment", W.dt, "s", "web.dt"),
             ("W_H", "Density scale height", W.scale_height, "m", "web.density_scale_height")]
    r = 3
    for nm, lab, val, unit, role in wrows:
        bk.put(wsw, "L", r, lab)
        bk.inp(wsw, "M", r, role, val, unit)
        bk.put(wsw, "N", r, unit)
        bk.name(nm, wsw, "M", r)
        r += 1
    for nm, lab, fml, unit in [("W_m0", "Starting mass", "=W_dry+W_casing+W_prop", "kg"),
                               ("W_mb", "Mass after burnout", "=W_m0-W_prop", "kg"),
                               ("W_burn", "Burn time", "=W_impulse/W_thrust", "s"),
                               ("W_dec", "Mass decrement", "=W_prop/W_burn", "kg/s"),
                               ("W_area", "Area", "=PI()*(W_diam/2)^2", "m^2")]:
        bk.put(wsw, "L", r, lab)
        bk.put(wsw, "M", r, fml)
        bk.put(wsw, "N", r, unit)
        bk.name(nm, wsw, "M", r)
        r += 1
    wh = ["t", "rho", "Ft", "Fd", "M", "F", "Acc", "V", "Y"]
    for i, h in enumerate(wh):
        bk.put(wsw, 1 + i, 1, h, font=BOLD)
    wl = 1 + N_WEB
    spill(bk, wsw, "A2", f"A2:A{wl}", f"=_xlfn.SEQUENCE({N_WEB},1,0,W_dt)",
          {("A", 2 + i): f"={i}*W_dt" for i in range(N_WEB)}, legacy)
    spill(bk, wsw, "C2", f"C2:C{wl}", "=IF(_xlfn.ANCHORARRAY(A2)<W_burn,W_thrust,0)",
          {("C", 2 + i): f"=IF(A{2 + i}<W_burn,W_thrust,0)" for i in range(N_WEB)}, legacy)
    spill(bk, wsw, "E2", f"E2:E{wl}", "=IF(W_m0-W_dec*_xlfn.ANCHORARRAY(A2)>W_mb,W_m0-W_dec*_xlfn.ANCHORARRAY(A2),W_mb)",
          {("E", 2 + i): f"=IF(W_m0-W_dec*A{2 + i}>W_mb,W_m0-W_dec*A{2 + i},W_mb)" for i in range(N_WEB)}, legacy)
    for i in range(N_WEB):
        rr = 2 + i
        if i == 0:
            bk.put(wsw, "B", rr, "=W_rho0")
            bk.put(wsw, "D", rr, 0)
        else:
            bk.put(wsw, "B", rr, f"=W_rho0*EXP(-I{rr - 1}/W_H)")
            bk.put(wsw, "D", rr, f"=0.5*W_cd*B{rr}*W_area*H{rr - 1}*ABS(H{rr - 1})")
        bk.put(wsw, "F", rr, f"=C{rr}-E{rr}*W_g-D{rr}")
        bk.put(wsw, "G", rr, f"=F{rr}/E{rr}")
        bk.put(wsw, "H", rr, f"=G{rr}*W_dt" if i == 0 else f"=H{rr - 1}+G{rr}*W_dt")
        bk.put(wsw, "I", rr, f"=H{rr}*W_dt+0.5*G{rr}*W_dt^2" if i == 0 else
               f"=I{rr - 1}+H{rr}*W_dt+0.5*G{rr}*W_dt^2")
    for i, (lab, fml, key) in enumerate([
            ("Apogee (m)", f"=MAX(I2:I{wl})", "apogee_m"),
            ("Time of apogee (s)", f"=INDEX(A2:A{wl},MATCH(M25,I2:I{wl},0))" if legacy else
             f"=_xlfn.XLOOKUP(M25,I2:I{wl},_xlfn.ANCHORARRAY(A2))", "apogee_time_s"),
            ("Max velocity (m/s)", f"=MAX(H2:H{wl})", "max_speed_mps")]):
        bk.put(wsw, "L", 25 + i, lab, font=BOLD)
        bk.put(wsw, "M", 25 + i, fml)
        bk.result("web", key, wsw, "M", 25 + i)
    w_sol = physics.web(W.m0, W.prop, W.thrust, W.impulse, W.diameter, W.rho0, W.cd, W.g, W.dt,
                        (N_WEB - 1) * W.dt)

    # ---- Field log: Table 1, STDEV.S, a spilled SORT of the apogees and an XLOOKUP
    wsl = bk.sheet("Field Log")
    l = FL.build(bk, wsl, flags="note", sd_func="_xlfn.STDEV.S", stat_keys=["apogee", "thrust_time", "max_speed"])
    ap = l["ranges"]["apogee"]
    bk.put(wsl, "Q", 3, "Apogees, highest first", font=BOLD)
    if legacy:
        for i in range(27):
            bk.put(wsl, "Q", 4 + i, f"=LARGE({ap},{i + 1})")
    else:
        wsl["Q4"] = ArrayFormula("Q4:Q30", f"=_xlfn._xlws.SORT({ap},1,-1)")
    bk.put(wsl, "S", 3, "Rocket with the highest apogee", font=BOLD)
    ids = ap.replace("$D$", "$B$")
    bk.put(wsl, "S", 4, f"=INDEX({ids},MATCH(MAX({ap}),{ap},0))" if legacy else
           f"=_xlfn.XLOOKUP(MAX({ap}),{ap},{ids})")
    exp = dict(simplified=CM.simp_expected(s["expected"]), numerical=CM.num_expected(n_sol),
               fm=CM.fm_expected(f["expected"]), web=CM.web_expected(w_sol),
               fieldlog=CM.fl_expected(l["expected"]))
    return bk, exp
