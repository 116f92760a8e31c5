"""Part 1: the simplified analytical method (Figure 22, Eq 1-10)."""
from . import physics
from .book import BLUE, BOLD, TITLE, GREY, RED, col, cidx, ref

LABELS = {
    "en": dict(
        title="Altitude Prediction Program", engine_data="ENGINE DATA", model_data="MODEL DATA",
        name="Engine Name", impulse="Total Impulse", burn="Thrust Duration", delay="Delay Time",
        engine="Engine Mass", prop="Propellant Mass", g="g value in metric",
        d='Drag effect factor "d"', model_name="Model Name",
        model="Model + Engine + Plugs + Igniter + Paper", payload="Wires + Payload",
        mo="Lift-off mass of model (mo)", mb="Burnout mass of model (mb) = mo - (mp/2)",
        w="Burnout mass as weight = mass x g", T="Thrust (T)",
        vmax="Vmax - Max Velocity at Burn out", mph="Vmax in more familiar MPH units",
        vav="V-average - on the way from ground to the burnout point",
        sb="Sb = where the burnout occurs", sc="Sc = Coasting distance above the burn-out point",
        st="St = (total ascend, no air)", s="S = expected apogee",
        grams="(typed in grams, converted below)", kg="in kg"),
    "de": dict(
        title="Gipfelhöhe - vereinfachte Methode", engine_data="MOTORDATEN", model_data="MODELLDATEN",
        name="Motor", impulse="Gesamtimpuls", burn="Brenndauer", delay="Verzögerung",
        engine="Motormasse", prop="Treibstoffmasse", g="Erdbeschleunigung g",
        d="Luftwiderstandsfaktor d", model_name="Modell",
        model="Modell + Motor + Zünder + Papier", payload="Nutzlast (Höhenmesser + Draht)",
        mo="Startmasse mo", mb="Brennschlussmasse mb = mo - mp/2",
        w="Gewichtskraft bei Brennschluss mb*g", T="Schub T = I/Bt",
        vmax="Vmax bei Brennschluss", mph="Vmax in mph",
        vav="Durchschnittsgeschwindigkeit beim Brennen", sb="Sb Höhe bei Brennschluss",
        sc="Sc Steighöhe im Freiflug", st="St Gipfelhöhe ohne Luftwiderstand",
        s="S erwartete Gipfelhöhe", grams="(in Gramm, unten umgerechnet)", kg="in kg"),
}

UNITS = {"en": dict(Ns="N-sec", s="Seconds", kg="kg", g="g", acc="m/sec^2", N="N", ms="m/sec",
                    mph="MPH", m="m"),
         "de": dict(Ns="Ns", s="s", kg="kg", g="g", acc="m/s²", N="N", ms="m/s", mph="mph",
                    m="m")}


def build(bk, ws, top=1, lang="en", style="paper", impulse=17.0, burn_time=1.65, delay=5.0,
          engine_mass=0.0471, prop_mass=0.025, g=9.81, d=0.5, model_mass=0.235, payload=0.011,
          liftoff_direct=None, mph="2.23694", grams=False, names=False, mistake=None,
          typed=None, engine_name="D12-5", model_name="Skytrax", programmer=None,
          unit_system="SI", left=1):
    """Write the sheet; return the expected results (and what the file gives if wrong)."""
    L, U = LABELS[lang], UNITS[lang]
    cL = left                   # label column
    cV = left + 1               # input value column
    cU = left + 2               # unit column
    if style == "paper":
        cEq, cR, cRU = left + 1, left + 2, left + 3
    elif style == "compact":
        cEq, cR, cRU = None, left + 1, left + 2
    else:  # "right": results beside the inputs
        cEq, cR, cRU = None, left + 6, left + 7
    r = top
    bk.put(ws, cL, r, L["title"], font=TITLE)
    if programmer:
        bk.put(ws, cL, r + 1, programmer)
    r += 3
    bk.put(ws, cL, r, L["engine_data"], font=BOLD)
    r += 1
    bk.put(ws, cL, r, L["name"]); bk.put(ws, cV, r, engine_name, font=BLUE)
    r += 1
    refs = {}

    def named(key, row, column=cV):
        if names:
            nm = names[key]
            bk.name(nm, ws, column, row)
            return nm
        return ref(column, row)

    mass_unit = U["g"] if grams else U["kg"]
    kg = 1000.0 if grams else 1.0
    imp_unit = "lbf-s" if unit_system == "imperial" else U["Ns"]
    acc_unit = "ft/s^2" if unit_system == "imperial" else U["acc"]

    rows_in = [("impulse", L["impulse"], impulse, imp_unit),
               ("burn", L["burn"], burn_time, U["s"]),
               ("delay", L["delay"], delay, U["s"]),
               ("engine", L["engine"], engine_mass * kg if grams else engine_mass,
                "lb" if unit_system == "imperial" else mass_unit),
               ("prop", L["prop"], prop_mass * kg if grams else prop_mass,
                "lb" if unit_system == "imperial" else mass_unit),
               ("g", L["g"] if unit_system == "SI" else "g (ft/s^2)", g, acc_unit),
               ("d", L["d"], d, "")]
    role = {"impulse": "impulse", "burn": "burn_time", "delay": "delay", "engine": "engine_mass",
            "prop": "propellant_mass", "g": "g", "d": "drag_factor"}
    for key, lab, val, unit in rows_in:
        bk.put(ws, cL, r, lab)
        typed_val = round(val, 10) if isinstance(val, float) else val
        bk.inp(ws, cV, r, "simplified." + role[key], typed_val, unit)
        bk.put(ws, cU, r, unit)
        refs[key] = named(key, r)
        r += 1
    bk.put(ws, cL, r, L["model_data"], font=BOLD)
    r += 1
    bk.put(ws, cL, r, L["model_name"]); bk.put(ws, cV, r, model_name, font=BLUE)
    r += 1
    if liftoff_direct is None:
        bk.put(ws, cL, r, L["model"])
        bk.inp(ws, cV, r, "simplified.model_mass", round(model_mass * kg, 10), mass_unit if unit_system == "SI" else "lb")
        bk.put(ws, cU, r, mass_unit if unit_system == "SI" else "lb")
        rm = r
        r += 1
        bk.put(ws, cL, r, L["payload"])
        bk.inp(ws, cV, r, "simplified.payload", round(payload * kg, 10), mass_unit if unit_system == "SI" else "lb")
        bk.put(ws, cU, r, mass_unit if unit_system == "SI" else "lb")
        rp = r
        r += 1
        bk.put(ws, cL, r, L["mo"])
        bk.put(ws, cV, r, f"={ref(cV, rm, False)}+{ref(cV, rp, False)}")
        bk.put(ws, cU, r, mass_unit if unit_system == "SI" else "lb")
        mo = model_mass + payload
        refs["mo"] = named("mo", r)
        r += 1
    else:
        bk.put(ws, cL, r, L["mo"])
        bk.inp(ws, cV, r, "simplified.liftoff_mass", round(liftoff_direct * kg, 10), mass_unit)
        bk.put(ws, cU, r, mass_unit)
        mo = liftoff_direct
        refs["mo"] = named("mo", r)
        r += 1
    if grams:
        # kg copies of the gram inputs, the way a team converts before using them
        bk.put(ws, cL, r, L["kg"], font=GREY)
        r += 1
        for key, lab in (("prop", L["prop"]), ("mo", L["mo"])):
            bk.put(ws, cL, r, lab + " (kg)")
            src = refs[key]
            bk.put(ws, cV, r, f"={src}/1000")
            bk.put(ws, cU, r, "kg")
            refs[key] = ref(cV, r)
            r += 1
    if unit_system == "imperial":
        # weights in lb: the mass in slugs is the weight divided by g
        bk.put(ws, cL, r, "Propellant mass (slug) = lb / g")
        bk.put(ws, cV, r, f"={refs['prop']}/{refs['g']}")
        refs["prop"] = ref(cV, r)
        r += 1
        bk.put(ws, cL, r, "Lift-off mass (slug) = lb / g")
        bk.put(ws, cV, r, f"={refs['mo']}/{refs['g']}")
        refs["mo"] = ref(cV, r)
        r += 1
    r += 1 if style != "right" else 0
    out_top = r if style != "right" else top + 4

    I, Bt, mp, G, D, MO = (refs[k] for k in ("impulse", "burn", "prop", "g", "d", "mo"))
    if unit_system == "imperial":
        mp_si_factor = 1.0
    lines = []
    mb_formula = f"={MO}-{mp}" if mistake == "mb_full" else f"={MO}-({mp}/2)"
    lines.append(("mb", L["mb"], "Eq 1", mb_formula, "slug" if unit_system == "imperial" else U["kg"]))
    lines.append(("w", L["w"], "Eq 2", "={mb}*" + G, "lbf" if unit_system == "imperial" else U["N"]))
    lines.append(("T", L["T"], "Eq 3", f"={I}/{Bt}", "lbf" if unit_system == "imperial" else U["N"]))
    lines.append(("vmax", L["vmax"], "Eq 4", "=(({T}/{w})-1)*" + G + "*" + Bt,
                  "ft/s" if unit_system == "imperial" else U["ms"]))
    if mph:
        if mph.startswith("/"):
            f_mph = "={vmax}" + mph
        else:
            f_mph = "={vmax}*" + mph
        if unit_system == "imperial":
            f_mph = "={vmax}*3600/5280"
        lines.append(("mph", L["mph"], "Eq 5", f_mph, U["mph"]))
    lines.append(("vav", L["vav"], "Eq 6", "={vmax}/2", "ft/s" if unit_system == "imperial" else U["ms"]))
    lines.append(("sb", L["sb"], "Eq 7", "={vav}*" + Bt, "ft" if unit_system == "imperial" else U["m"]))
    sc_formula = "={vmax}^2/2*" + G if mistake == "sc_prec" else "=({vmax}^2)/(2*" + G + ")"
    lines.append(("sc", L["sc"], "Eq 8", sc_formula, "ft" if unit_system == "imperial" else U["m"]))
    lines.append(("st", L["st"], "Eq 9", "={sb}+{sc}", "ft" if unit_system == "imperial" else U["m"]))
    lines.append(("s", L["s"], "Eq 10", "={st}*" + D, "ft" if unit_system == "imperial" else U["m"]))

    # values for the "typed results" cheat and for the record
    mo_eff = mo if unit_system == "SI" else mo  # imperial: caller passes lb; solver gets slugs
    if unit_system == "imperial":
        sol = physics.simplified(impulse, burn_time, prop_mass / g, g, d, mo / g)
        gives = physics.simplified(impulse, burn_time, prop_mass / g, g, d, mo / g)
    else:
        sol = physics.simplified(impulse, burn_time, prop_mass, g, d, mo)
        gives = dict(sol)
        if mistake == "mb_full":
            gives = physics.simplified(impulse, burn_time, 2 * prop_mass, g, d, mo)
            gives["mb"] = mo - prop_mass
        elif mistake == "sc_prec":
            gives = dict(sol)
            gives["sc"] = sol["vmax"] ** 2 / 2 * g
            gives["st"] = gives["sb"] + gives["sc"]
            gives["s"] = gives["st"] * d
    if mph and unit_system == "SI":
        fac = 1 / float(mph[1:]) if mph.startswith("/") else float(mph)
        sol["vmax_mph"] = sol["vmax"] * fac

    cells = {}
    r = out_top
    for key, lab, eq, formula, unit in lines:
        bk.put(ws, cL if style != "right" else cR - 2, r, lab)
        if cEq is not None:
            bk.put(ws, cEq, r, eq)
        elif style == "right":
            bk.put(ws, cR - 1, r, eq, font=GREY)
        text = formula.format(**cells)
        if typed and key in typed:
            bk.put(ws, cR, r, typed[key], fmt="0.00")
        else:
            bk.put(ws, cR, r, text, fmt="0.000" if key in ("mb", "w", "T") else "0.00")
        bk.put(ws, cRU, r, unit)
        cells[key] = ref(cR, r, absolute=False)
        imp = unit_system == "imperial"
        if key == "s":
            bk.result("simplified", "S_ft" if imp else "S_m", ws, cR, r)
        if key == "vmax":
            bk.result("simplified", "vmax_fps" if imp else "vmax_mps", ws, cR, r)
        r += 1
        if key in ("sb", "sc") and style == "paper":
            if unit_system == "SI":
                bk.put(ws, cL, r, "(in feet)" if lang == "en" else "(in Fuß)")
                bk.put(ws, cR, r, f"={cells[key]}*3.28084")
                bk.put(ws, cRU, r, "ft")
            else:
                bk.put(ws, cL, r, "(in metres)")
                bk.put(ws, cR, r, f"={cells[key]}*0.3048")
                bk.put(ws, cRU, r, "m")
            r += 1
    if not mph and lang == "en":
        pass
    return dict(expected=sol, gives=gives, refs=refs, cells=cells)
