"""Correct workbooks (each judged on its own inputs)."""
from . import common as CM
from . import part_fieldlog as FL
from . import part_fm as FM
from . import part_numerical as PN
from . import part_simplified as SP
from . import part_web as WB
from .book import Book, BOLD, GREY, RED, TITLE, BLUE, ref, cidx, qsheet
from .files import register, FileSpec, parts, fm_from, standard_book, comparison_sheet


def fm_links(n_refs, sheet):
    q = qsheet(sheet)
    pairs = dict(mo="launch", mp="prop", I="impulse", tb="burn", d="diam", rho="rho", cd="cd", g="g")
    out = {}
    for k, v in pairs.items():
        if v in n_refs:
            r = n_refs[v]
            out[k] = f"={q}!{r}" if r.startswith("$") else f"={r}"
    return out


@register
def team02():
    """Inputs on their own sheet; a burn table and a coast table one under the other."""
    bk = Book("Simplified")
    s = SP.build(bk, bk.wb["Simplified"], style="compact", mph="2.237",
                 programmer="Team 2 - R. Nakamura / D. Okafor / S. Lindqvist")
    inp = bk.sheet("Inputs")
    bk.put(inp, "A", 1, "INPUTS (blue) - used by the Numerical and FM sheets", font=TITLE)
    P = PN.NumInputs()
    refs, end = PN.write_inputs(bk, inp, 3, "A", P, weights=False)
    ws = bk.sheet("Numerical")
    bk.put(ws, "A", 1, "Numerical method - Quest Big Dog, Estes D12-5", font=TITLE)
    n = CM.numerical_sheet(bk, ws, P, layout="stacked", keys=["t", "thrust", "drag", "net", "a", "v", "h"],
                           thrust="rows", inputs_ws=inp, inputs_refs=(refs, end), table_at=("A", 5),
                           summary_at=("J", 5), first_zero="formula")
    f = FM.build(bk, bk.sheet("FM"), links=fm_links(refs, "Inputs"), **fm_from(P))
    w = WB.build(bk, bk.sheet("Web Calc"), table_left="E", table_top=3, summary_at=("P", 3))
    l = FL.build(bk, bk.sheet("Launch Log"), flags="dropped", sd_func="_xlfn.STDEV.S",
                 stats=("n", "mean", "sd"))
    exp, giv = parts(s, n, f, w, l)
    return FileSpec("Rocket Project - Team 2.xlsx", bk, expected=exp, gives=giv,
                    shapes=["inputs on a separate Inputs sheet", "burn table and coast table stacked",
                            "thrust constant in the burn table, 0 in the coast table",
                            "no mass column (launch mass in burn rows, burnout mass in coast rows)",
                            "mph x2.237", "field log letters dropped", "STDEV.S"],
                    notes="The split between the tables is at t = 1.65 s (the burn table holds t = 0 .. 1.65), "
                          "i.e. thrust while t <= Bt.")


@register
def team03():
    """Burn and coast tables side by side; the field burn time 2.16 s; Table 1 as printed."""
    bk = Book("Simple")
    s = SP.build(bk, bk.wb["Simple"], burn_time=2.16, mph="2.23694", style="paper",
                 programmer="PROGRAMMER NAME: Team 3")
    ws = bk.sheet("Numerical 2.16s")
    P = PN.NumInputs(burn_time=2.16)
    n = CM.numerical_sheet(bk, ws, P, layout="side", keys=["t", "thrust", "drag", "mass", "net", "a", "v", "h"],
                           thrust="rows", table_at=("E", 5), summary_at=("A", 26),
                           title="Big Dog, D12-5, field burn time 2.16 s (Table 1 mean)")
    f = FM.build(bk, bk.sheet("Fehskens-Malewicki"), **fm_from(P))
    w = WB.build(bk, bk.sheet("Web numerical"), order=["t", "rho", "fd", "ft", "m", "f", "a", "v", "y"],
                 mph=False, row0="first", table_left="E", table_top=3, summary_at=("A", 25))
    l = FL.build(bk, bk.sheet("Table 1"), layout="paper", flags="dropped",
                 stats=("n", "mean", "sd", "min", "max"))
    exp, giv = parts(s, n, f, w, l)
    return FileSpec("team3_rocket_apogee_2.16s.xlsx", bk, expected=exp, gives=giv,
                    shapes=["burn and coast tables side by side", "burn time 2.16 s (own choice)",
                            "field log laid out like Table 1 (three blocks of nine)",
                            "web table: first row written separately, no initial row",
                            "field log letters dropped"],
                    notes="Bt = 2.16 s is not a multiple of dt: the burn table holds t = 0 .. 2.15.")


@register
def team04():
    """Every column of the numerical table on its own sheet."""
    bk = Book("Simplified")
    s = SP.build(bk, bk.wb["Simplified"], style="paper", mph="2.23694")
    inp = bk.sheet("Inputs")
    bk.put(inp, "A", 1, "Numerical method inputs", font=TITLE)
    P = PN.NumInputs()
    refs, end = PN.write_inputs(bk, inp, 3, "A", P)
    keys = ["t", "thrust", "drag", "mass", "net", "a", "v", "h"]
    names = dict(t="Time", thrust="Thrust", drag="Drag", mass="Mass", net="Net Force",
                 a="Acceleration", v="Velocity", h="Height")
    for k in keys:
        bk.sheet(names[k])
    res = bk.sheet("Results")
    bk.put(res, "A", 1, "Numerical method - results", font=TITLE)
    n = CM.numerical_sheet(bk, bk.wb["Time"], P, layout="per_sheet", keys=keys, inputs_ws=inp,
                           inputs_refs=(refs, end), per_sheet_names=names, summary_at=(res, "A", 3))
    f = FM.build(bk, bk.sheet("FM"), links=fm_links(refs, "Inputs"), **fm_from(P))
    w = WB.build(bk, bk.sheet("Web"), table_left="A")
    l = FL.build(bk, bk.sheet("Field log"), flags="note")
    exp, giv = parts(s, n, f, w, l)
    return FileSpec("Team04.xlsx", bk, expected=exp, gives=giv,
                    shapes=["every column of the numerical table on its own sheet",
                            "inputs on a separate sheet", "summary on a Results sheet",
                            "time = previous + dt"])


@register
def team06():
    """A Constants sheet with sheet-scoped defined names used by the other sheets."""
    bk = Book("Constants")
    cs = bk.wb["Constants"]
    bk.put(cs, "A", 1, "Constants and inputs (names are local to this sheet: use Constants!name)", font=TITLE)
    P = PN.NumInputs()
    rows = [("m_rest", "Mass at rest incl. engine", P.rest_mass, "kg"),
            ("m_payload", "Altimeter + wires", P.payload, "kg"),
            ("mp", "Propellant mass", P.prop_mass, "kg"),
            ("diam", "Body diameter", P.diameter, "m"),
            ("rho", "Air density", P.rho, "kg/m^3"),
            ("g", "Gravity", P.g, "m/s^2"),
            ("Cd", "Drag coefficient", P.cd, ""),
            ("dt", "Time step", P.dt, "s"),
            ("impulse", "Total impulse", P.impulse, "N s"),
            ("t_burn", "Burn time", P.burn_time, "s")]
    r = 3
    names = {}
    for nm, lab, val, unit in rows:
        bk.put(cs, "A", r, lab)
        bk.inp(cs, "B", r, "numerical." + {"m_rest": "rest_mass", "m_payload": "payload", "mp": "propellant_mass",
                                            "diam": "diameter", "rho": "rho", "g": "g", "Cd": "cd", "dt": "dt",
                                            "impulse": "impulse", "t_burn": "burn_time"}[nm], val, unit)
        bk.put(cs, "C", r, unit)
        bk.put(cs, "D", r, nm, font=GREY)
        bk.name(nm, cs, "B", r, scope=cs)
        names[nm] = r
        r += 1
    derived = [("m_launch", "Launch mass", "=m_rest+m_payload", "kg"),
               ("m_burnout", "Burnout mass", "=m_launch-mp", "kg"),
               ("area", "Frontal area", "=PI()*diam^2/4", "m^2"),
               ("thrust", "Average thrust", "=impulse/t_burn", "N")]
    for nm, lab, fml, unit in derived:
        bk.put(cs, "A", r, lab)
        bk.put(cs, "B", r, fml)
        bk.put(cs, "C", r, unit)
        bk.put(cs, "D", r, nm, font=GREY)
        bk.name(nm, cs, "B", r, scope=cs)
        r += 1
    I = {k: "Constants!" + v for k, v in dict(launch="m_launch", after="m_burnout", prop="mp", area="area",
                                                rho="rho", g="g", cd="Cd", dt="dt", burn="t_burn",
                                                thrust="thrust", impulse="impulse", diam="diam").items()}
    s = SP.build(bk, bk.sheet("Simplified"), style="compact", mph="/0.447")
    ws = bk.sheet("Numerical")
    n = CM.numerical_sheet(bk, ws, P, keys=["t", "thrust", "drag", "mass", "net", "a", "v", "h"],
                           inputs_refs=(I, 0), table_at=("A", 8), summary_at=("K", 8),
                           title="Numerical method (all inputs from the Constants sheet)")
    f = FM.build(bk, bk.sheet("FM"), links={k: "=" + v for k, v in dict(
        mo=I["launch"], mp=I["prop"], I=I["impulse"], tb=I["burn"], d=I["diam"], rho=I["rho"],
        cd=I["cd"], g=I["g"]).items()}, **fm_from(P))
    w = WB.build(bk, bk.sheet("Web"), table_left="A", drag_abs=False)
    l = FL.build(bk, bk.sheet("Field Log"), flags="text_helper", helper_hidden=True,
                 sd_func="_xlfn.STDEV.S")
    comparison_sheet(bk, "Summary")
    exp, giv = parts(s, n, f, w, l)
    return FileSpec("team06 rocket.xlsx", bk, expected=exp, gives=giv,
                    shapes=["Constants sheet with sheet-scoped defined names (localSheetId)",
                            "formulas use Constants!name from other sheets", "mph /0.447",
                            "field log flags kept as printed text with a hidden numeric helper column",
                            "web drag with v^2 instead of v*|v|"],
                    notes="Web drag is written 0.5*Cd*rho*A*v^2; it differs from v*|v| only after apogee.")


@register
def gruppe07():
    """German labels, saved by LibreOffice as .ods."""
    bk = Book("Vereinfacht")
    s = SP.build(bk, bk.wb["Vereinfacht"], lang="de", style="compact", mph="2.23694",
                 programmer="Gruppe 7: L. Bauer, F. Yilmaz, J. Schmidt")
    ws = bk.sheet("Numerisch")
    P = PN.NumInputs()
    n = CM.numerical_sheet(bk, ws, P, lang="de", keys=["step", "t", "thrust", "drag", "mass", "net", "a", "v", "h"],
                           time="ndt", table_at=("E", 26), summary_at=("F", 5),
                           title="Numerische Methode - Quest Big Dog mit Estes D12-5")
    f = FM.build(bk, bk.sheet("Fehskens-Malewicki"), lang="de", **fm_from(P))
    w = WB.build(bk, bk.sheet("Web-Modell"), lang="de", table_left="A")
    l = FL.build(bk, bk.sheet("Flugdaten"), lang="de", flags="note", sd_func="STDEV")
    exp, giv = parts(s, n, f, w, l)
    return FileSpec("Gruppe_07_Rakete_Gipfelhöhe.ods", bk, finish="ods", expected=exp, gives=giv,
                    options=["--convert-ods"],
                    shapes=["German labels (Schub, Luftwiderstand, Masse, Zeit, Geschwindigkeit, Höhe, Gipfelhöhe)",
                            "German sheet names", ".ods saved by LibreOffice", "non-ASCII file name",
                            "step column n and t = n*dt"])


@register
def team08():
    """Thrust and mass by VLOOKUP from a small phase table; a burn/coast phase column."""
    bk = Book("Method 1")
    s = SP.build(bk, bk.wb["Method 1"], style="paper", mph="2.23694")
    ws = bk.sheet("Method 2")
    P = PN.NumInputs()
    n = CM.numerical_sheet(bk, ws, P, keys=["t", "phase", "thrust", "drag", "mass", "net", "a", "v", "h", "h_ft"],
                           thrust="vlookup", phase_table_at=("P", 5), table_at=("E", 26), summary_at=("H", 5),
                           ft="/0.3048")
    f = FM.build(bk, bk.sheet("Method 3"), style="long", **fm_from(P))
    w = WB.build(bk, bk.sheet("Method 4"), table_left="A", mass_style="if")
    l = FL.build(bk, bk.sheet("Method 7 field data"), flags="note", stats=("n", "mean", "sd", "min", "max", "range"))
    exp, giv = parts(s, n, f, w, l)
    return FileSpec("ENGN110_team8_methods.xlsx", bk, expected=exp, gives=giv,
                    shapes=["thrust and mass by VLOOKUP from a phase table", "burn/coast phase text column",
                            "feet by /0.3048", "FM results each in one long formula",
                            "web mass by IF(t<Bt, ...) instead of MAX", "sheets named Method 1..4, 7"])


@register
def team09():
    """A typed time column (as Excel's fill series makes it); everything else live."""
    bk = Book("Simplified")
    s = SP.build(bk, bk.wb["Simplified"], style="paper", mph="2.237")
    ws = bk.sheet("Numerical")
    P = PN.NumInputs()
    n = CM.numerical_sheet(bk, ws, P, time="typed", keys=["t", "thrust", "drag", "mass", "net", "a", "v", "h", "h_ft"],
                           table_at=("A", 24), summary_at=("F", 4))
    f = FM.build(bk, bk.sheet("FM"), **fm_from(P))
    w = WB.build(bk, bk.sheet("Web"), time="typed", table_left="A")
    l = FL.build(bk, bk.sheet("Data"), flags="note", sd_func="_xlfn.STDEV.S")
    comparison_sheet(bk, "Table 2")
    exp, giv = parts(s, n, f, w, l)
    return FileSpec("team09.xlsx", bk, expected=exp, gives=giv,
                    shapes=["time column typed as numbers (fill series)", "web time column typed",
                            "table below the inputs"],
                    notes="Typed times are the decimal values 0, 0.05, ..., 1.65 (LibreOffice stores 15 digits).")


@register
def team10():
    """Stated variant: the mass falls linearly during the burn (Numerical)."""
    P = PN.NumInputs()
    note = ("Our choice: the mass burns off linearly, m(t) = mo - mp*t/Bt while t <= Bt, "
            "then the burnout mass.")
    spec = standard_book(
        "team10_rocket_v2.xlsx", sheets=("Simplified", "Numerical", "FM", "Web", "Launches"), P=P,
        simplified=dict(style="compact", mph="2.23694"),
        numerical=dict(variant="linear_mass", note=note, table_at=("F", 24), summary_at=("F", 4),
                       keys=["t", "thrust", "mass", "drag", "net", "a", "v", "h"]),
        web=dict(table_left="A"), fieldlog=dict(flags="dropped"),
        variant="linear mass burn (Numerical)",
        shapes=["stated variant: mass falling linearly during the burn", "mass column"],
        notes=note)
    return spec


@register
def team11():
    """Stated variant: explicit Euler, drag from the same row's speed."""
    P = PN.NumInputs()
    note = ("Explicit Euler: every force of a row uses that row's speed; V(next) = V + a*dt, "
            "H(next) = H + V*dt. Thrust on the steps that start before burnout (t < Bt), "
            "so the engine delivers I = T*Bt.")
    spec = standard_book(
        "Team11_Apogee_FINAL.xlsx", P=P, simplified=dict(style="paper", mph="2.23694"),
        numerical=dict(variant="euler", cutoff="lt", note=note, table_at=("E", 26), summary_at=("H", 5)),
        web=dict(table_left="A"), fieldlog=dict(flags="note"),
        variant="explicit Euler, drag from the same row's speed, thrust while t < Bt",
        shapes=["stated variant: explicit Euler (same-row drag)", "t < Bt cut-off (33 thrust steps)"],
        notes=note)
    return spec


@register
def team12():
    """Stated variant: the Web sheet with a constant air density."""
    note = "We keep rho constant (1.22 kg/m^3): the density change over 100 m is under 1 %."
    spec = standard_book(
        "team12.xlsx", simplified=dict(style="compact", mph="2.23694"),
        numerical=dict(table_at=("E", 26), summary_at=("H", 5)),
        web=dict(variant="constant_density", table_left="A", H_cell=False),
        fieldlog=dict(flags="note"),
        variant="constant air density (Web)",
        shapes=["stated variant: web scheme with constant density"], notes=note)
    ws = spec.bk.wb["Web"]
    spec.bk.put(ws, "E", 3, note, font=RED)
    return spec


@register
def team13():
    """Stated variant: thrust while t < Bt (the paper's own sheet)."""
    note = "Thrust while t < burn time, as in the paper's Figure 23 sheet (the last thrust row is t = 1.60 s)."
    spec = standard_book(
        "team13.xlsx", simplified=dict(style="paper", mph="2.23694"),
        numerical=dict(cutoff="lt", note=note, table_at=("E", 26), summary_at=("H", 5)),
        web=dict(table_left="A"), fieldlog=dict(flags="note"),
        variant="thrust while t < Bt (Numerical)",
        shapes=["stated variant: t < Bt thrust cut-off"], notes=note)
    return spec


@register
def team14():
    """Own measured inputs (0.241 kg, Cd 0.93, rho 1.225, dt 0.01); no mph line."""
    P = PN.NumInputs(rest_mass=0.230, payload=0.011, cd=0.93, rho=1.225, dt=0.01)
    spec = standard_book(
        "Team14 apogee (our rocket).xlsx", P=P,
        simplified=dict(style="compact", mph=None, model_mass=0.230, payload=0.011, prop_mass=0.021),
        numerical=dict(t_end=7.0, table_at=("E", 26), summary_at=("H", 5),
                       keys=["t", "thrust", "drag", "mass", "net", "a", "v", "h"]),
        web=dict(table_left="A"), fieldlog=dict(flags="note"),
        shapes=["own measured inputs (launch mass 0.241 kg, Cd 0.93, rho 1.225, dt 0.01)",
                "mph line missing", "701-row table"],
        notes="Judged on its own inputs.")
    comparison_sheet(spec.bk)
    return spec


@register
def team15():
    """Inputs typed in grams and centimetres, converted to kg and m by formulas."""
    bk = Book("Simplified")
    s = SP.build(bk, bk.wb["Simplified"], grams=True, style="paper", mph="2.23694")
    ws = bk.sheet("Numerical")
    P = PN.NumInputs()
    n = CM.numerical_sheet(bk, ws, P, grams=True, table_at=("E", 26), summary_at=("H", 5))
    f = FM.build(bk, bk.sheet("FM"), links=fm_links(n["refs"], "Numerical"), **fm_from(P))
    w = WB.build(bk, bk.sheet("Web"), table_left="A")
    l = FL.build(bk, bk.sheet("Field Log"), flags="note")
    exp, giv = parts(s, n, f, w, l)
    return FileSpec("team15_project.xlsx", bk, expected=exp, gives=giv,
                    shapes=["inputs in grams and centimetres converted by formulas",
                            "FM inputs linked to the Numerical sheet"])


@register
def team18():
    """An English .ods: workbook names, a hidden step column, dt = 0.01 s."""
    P = PN.NumInputs(dt=0.01)
    names = dict(launch="LaunchMass", after="BurnoutMass", prop="PropMass", area="Area", rho="Rho",
                 g="Gravity", cd="Cd", dt="Deltat", burn="BurnTime", thrust="Thrust", impulse="Impulse",
                 diam="Diameter")
    spec = standard_book(
        "team18.ods", P=P, finish="ods", options=["--convert-ods"],
        simplified=dict(style="compact", mph="2.23694"),
        numerical=dict(names=names, keys=["step", "t", "thrust", "drag", "mass", "net", "a", "v", "h"],
                       time="ndt", hidden=("E",), t_end=7.0, table_at=("E", 26), summary_at=("H", 5)),
        web=dict(table_left="A"), fieldlog=dict(flags="note"),
        shapes=["LibreOffice-native .ods", "workbook-level named ranges in formulas",
                "hidden helper column (step n)", "dt = 0.01 s (701 rows)"])
    return spec


@register
def team19():
    """The numerical table transposed: time across a row."""
    P = PN.NumInputs()
    spec = standard_book(
        "team19.xlsx", simplified=dict(style="paper", mph="2.23694"),
        numerical=dict(layout="transposed", keys=["t", "thrust", "drag", "mass", "net", "a", "v", "h"],
                       table_at=("A", 24), summary_at=("E", 4)),
        web=dict(table_left="A"), fieldlog=dict(flags="note"),
        shapes=["numerical table transposed (time across a row, 161 columns)"])
    return spec


@register
def team20():
    """One table whose formulas switch at the burnout row (no IF); a weight column."""
    P = PN.NumInputs()
    spec = standard_book(
        "team20.xlsx", P=P, simplified=dict(style="right", mph="/0.44704"),
        numerical=dict(thrust="rows", keys=["t", "thrust", "drag", "weight", "net", "a", "v", "h", "h_ft"],
                       table_at=("E", 26), summary_at=("H", 5), drag_style="paren"),
        web=dict(table_left="A"), fieldlog=dict(flags="text_helper"),
        shapes=["single table whose formulas change at the burnout row (engine stop)",
                "weight column", "mph /0.44704 (exact)", "simplified results beside the inputs",
                "field log flags as printed text + numeric helper column"],
        notes="The first coast row carries the note 'm, w change / engine stop' (as in Figure 24).")
    n = spec.parts["n"]
    ws, c, r = n["layout"].loc("t", n["nb"] + 1)
    spec.bk.put(ws, c - 1, r, "m, w change / engine stop", font=RED)
    return spec


@register
def team21():
    """Named inputs, a hidden TRUE/FALSE burning column, a k cell for the drag."""
    P = PN.NumInputs()
    names = dict(launch="m_launch", after="m_burnout", prop="m_prop", area="A_ref", rho="rho_air",
                 g="g_acc", cd="C_d", dt="delta_t", burn="t_burn", thrust="F_thrust", impulse="I_total",
                 diam="d_body", k="k_drag")
    spec = standard_book(
        "team21 final v3.xlsx", P=P, simplified=dict(style="compact", mph="2.23694"),
        numerical=dict(names=names, drag_style="k", keys=["t", "on", "thrust", "drag", "mass", "net", "a", "v", "h"],
                       hidden=("F",), table_at=("E", 26), summary_at=("H", 5), first_zero="formula"),
        web=dict(table_left="A"), fieldlog=dict(flags="note", sd_func="_xlfn.STDEV.S"),
        shapes=["workbook-level names with underscores", "hidden TRUE/FALSE 'burning?' helper column",
                "drag from a k = 1/2 rho Cd A cell", "=0 formulas in the first row"])
    return spec


@register
def team23():
    """dt = 0.01 s in both the Numerical and the Web sheets; burn time 2.16 s."""
    P = PN.NumInputs(dt=0.01, burn_time=2.16)
    spec = standard_book(
        "team23.xlsx", P=P, simplified=dict(style="paper", burn_time=2.16, mph="2.23694"),
        numerical=dict(t_end=7.0, table_at=("E", 26), summary_at=("H", 5)),
        web=dict(table_left="A", n_rows=701, P=WB.WebInputs(dt=0.01)),
        fieldlog=dict(flags="note"),
        shapes=["dt = 0.01 s in Numerical and Web", "burn time 2.16 s"])
    return spec


@register
def team16():
    """Consistent imperial units (lb with g = 32.174 ft/s^2, ft, lbf); apogee in feet."""
    bk = Book("Simplified")
    s = SP.build(bk, bk.wb["Simplified"], unit_system="imperial", impulse=3.82, engine_mass=0.104,
                 prop_mass=0.0551, g=32.174, model_mass=0.518, payload=0.0243, mph="x",
                 programmer="US customary units throughout (lb, ft, s); g = 32.174 ft/s^2")
    ws = bk.sheet("Numerical")
    P = PN.ImperialInputs()
    n = CM.numerical_sheet(bk, ws, P, units="imperial", keys=["t", "thrust", "drag", "mass", "net", "a", "v", "h", "h_ft"],
                           ft="*0.3048", table_at=("E", 24), summary_at=("H", 4),
                           title="Numerical method in feet, pounds and slugs")
    f = FM.build(bk, bk.sheet("FM"), units="imperial", links=fm_links(n["refs"], "Numerical"),
                 launch_mass=P.launch_mass, prop_mass=P.prop_mass, impulse=P.impulse, burn_time=P.burn_time,
                 diameter=P.diameter, rho=P.rho, cd=P.cd, g=P.g)
    wp = WB.WebInputs(dry=0.540, casing=0.0531, prop=0.0465, thrust=2.295, impulse=3.82, diameter=0.1673,
                      rho0=0.002367, cd=0.95, chute=0.984, dt=0.05, g=32.174, eject=5.0, scale_height=31168.0)
    w = WB.build(bk, bk.sheet("Web"), units="imperial", P=wp, table_left="A")
    l = FL.build(bk, bk.sheet("Field Log"), flags="note")
    exp, giv = parts(s, n, f, w, l, units="imperial")
    exp["fieldlog"] = giv["fieldlog"] = CM.fl_expected(l["expected"])
    return FileSpec("team16_apogee_ft.xlsx", bk, expected=exp, gives=giv, units="imperial",
                    shapes=["consistent imperial units: lb, slug = lb/g, ft, lbf, g = 32.174 ft/s^2",
                            "apogee reported in feet", "a metres column beside the feet column",
                            "field log kept in metres as the altimeter recorded it"],
                    notes="Result cells hold feet (apogee_ft, S_ft) and ft/s; expected values are in SI "
                          "(x 0.3048). Density scale height for the web sheet: 31168 ft (9500 m).")


@register
def team05():
    """Excel 365: SEQUENCE spill, E2# references, IFS, LET, XLOOKUP, SORT (cached by us)."""
    from . import excel365
    bk, exp = excel365.build()
    return FileSpec("Team 5 - Apogee (Excel).xlsx", bk, finish="excel365", expected=exp, gives=exp,
                    shapes=["Excel 365 dynamic arrays: =SEQUENCE(...) time column spilling E2:E162",
                            "spilled thrust =IFS(E2#<=BurnTime,Thrust,TRUE,0) and mass =IF(F2#>0,...)",
                            "a spilled range formula =L2:L162/0.3048", "XLOOKUP over E2#", "LET in the FM sheet",
                            "_xlfn._xlws.SORT spill in the field log", "workbook-level names for every input",
                            "cached values written by us (LibreOffice 7.4 lacks these functions)"],
                    notes="Stored as Excel stores them: _xlfn.SEQUENCE, _xlfn.IFS, _xlfn.LET with _xlpm. names, "
                          "_xlfn.XLOOKUP, _xlfn._xlws.SORT, E2# as _xlfn.ANCHORARRAY(E2); each dynamic-array "
                          "anchor is <f t=\"array\" ref=...> with cm=\"1\" and xl/metadata.xml (XLDAPR). "
                          "SEQUENCE gives t = i*dt, so t(33) = 1.6500000000000001; Excel's 15-digit "
                          "comparison counts it as <= 1.65.")


@register
def team17():
    """A Google Sheets download: ARRAYFORMULA and REGEXEXTRACT as __xludf.DUMMYFUNCTION."""
    from . import gsheets
    bk, exp = gsheets.build()
    return FileSpec(gsheets.NAME, bk, finish="google", expected=exp, gives=exp,
                    shapes=["Google Sheets export: Google-only formulas as IFERROR(__xludf.DUMMYFUNCTION(...),value)",
                            "time column from one ARRAYFORMULA (other cells \"\"\"COMPUTED_VALUE\"\"\")",
                            "mph column from an ARRAYFORMULA", "REGEXEXTRACT helper column for the flags",
                            "numbers written as Java doubles (17.0, 0.05), no docProps part",
                            "cached values written by us"],
                    notes="The time column is frozen at Google's last values (0, 0.05, ..., 8.0, rounded to 2 "
                          "decimals); everything downstream is live.")


def height_chart(ws, n, anchor, title="Altitude vs. time"):
    """A scatter chart of the height column against the time column (Figures 27/28 style)."""
    from openpyxl.chart import ScatterChart, Reference, Series
    lay, spec = n["layout"], n["spec"]
    (tws, tc, tr1, _, tr2), = lay.ranges("t", spec.n_rows)
    (hws, hc, hr1, _, hr2), = lay.ranges("h", spec.n_rows)
    ch = ScatterChart()
    ch.title = title
    ch.style = 13
    ch.x_axis.title = "Time (s)"
    ch.y_axis.title = "Height (m)"
    xs = Reference(tws, min_col=tc, min_row=tr1, max_row=tr2)
    ys = Reference(hws, min_col=hc, min_row=hr1, max_row=hr2)
    se = Series(ys, xs, title="Height")
    se.marker.symbol = "none"
    ch.series.append(se)
    ch.width, ch.height = 16, 9
    ws.add_chart(ch, anchor)


@register
def team22():
    """All five parts on one sheet, side by side, with a chart of the flight."""
    bk = Book("Rocket Apogee")
    ws = bk.wb["Rocket Apogee"]
    s = SP.build(bk, ws, style="paper", mph="2.23694", programmer="Team 22 - everything on one page")
    P = PN.NumInputs()
    bk.put(ws, "A", 38, "NUMERICAL METHOD", font=TITLE)
    n = CM.numerical_sheet(bk, ws, P, inputs_at=("A", 40), table_at=("F", 40), summary_at=("P", 40),
                           keys=["t", "thrust", "drag", "mass", "net", "a", "v", "h"])
    f = FM.build(bk, ws, top=1, left="R", **fm_from(P))
    w = WB.build(bk, ws, top=1, left="W", table_left="W", table_top=30, summary_at=("AH", 30))
    l = FL.build(bk, ws, top=1, left="AJ", flags="note", stats=("n", "mean", "sd"))
    height_chart(ws, n, "P47")
    exp, giv = parts(s, n, f, w, l)
    return FileSpec("team22_all_in_one.xlsx", bk, expected=exp, gives=giv,
                    shapes=["all five parts on a single sheet", "blocks side by side",
                            "a scatter chart of height vs time"])


@register
def team25():
    """Statistics on their own sheet; lift-off mass typed directly; a chart; t = 0 row with =0."""
    bk = Book("Simplified")
    s = SP.build(bk, bk.wb["Simplified"], style="compact", liftoff_direct=0.246, mph="2.23694")
    ws = bk.sheet("Numerical")
    P = PN.NumInputs()
    n = CM.numerical_sheet(bk, ws, P, table_at=("E", 26), summary_at=("H", 5), first_zero="formula",
                           keys=["t", "thrust", "drag", "mass", "net", "a", "v", "h", "h_ft"])
    height_chart(ws, n, "O4")
    f = FM.build(bk, bk.sheet("FM"), **fm_from(P))
    w = WB.build(bk, bk.sheet("Web"), table_left="A")
    wsl = bk.sheet("Field Log")
    l = FL.build(bk, wsl, flags="note", stats=("n",))
    st = bk.sheet("Statistics")
    bk.put(st, "A", 1, "Statistics of Table 1 (from the Field Log sheet)", font=TITLE)
    heads = ["Quantity", "n", "Mean", "Sample SD", "Min", "Max"]
    for i, h in enumerate(heads):
        bk.put(st, 1 + i, 3, h, font=BOLD)
    from . import table1 as T1
    bk.results.pop("fieldlog", None)
    for q, key in enumerate(["launch_mass", "apogee", "max_speed", "thrust_time", "coast_time"]):
        rr = 4 + q
        rng = "'Field Log'!" + l["ranges"][key]
        bk.put(st, "A", rr, T1.LABEL[key])
        for i, fn in enumerate(["COUNT", "AVERAGE", "STDEV", "MIN", "MAX"]):
            bk.put(st, 2 + i, rr, f"={fn}({rng})", fmt="0.000")
        if key == "apogee":
            bk.result("fieldlog", "apogee_mean_m", st, "C", rr)
            bk.result("fieldlog", "apogee_sd_m", st, "D", rr)
        if key == "thrust_time":
            bk.result("fieldlog", "burn_mean_s", st, "C", rr)
            bk.result("fieldlog", "burn_sd_s", st, "D", rr)
    exp, giv = parts(s, n, f, w, l)
    return FileSpec("Team25 Rocket Lab.xlsx", bk, expected=exp, gives=giv,
                    shapes=["field-log statistics on a separate sheet", "lift-off mass typed directly",
                            "a scatter chart of height vs time", "=0 formulas in the first row"])
