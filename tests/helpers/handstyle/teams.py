"""One team's workbook from a dict of layout choices: the shared builder of generate.py and
holdout.py. Every choice is a key of ``DEFAULT``; a case names only what differs."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import physics
from sheetkit import (Book, Item, Table, a1, place, rng, share_formulas, write_comparison,
                      write_fieldlog, write_fm, write_table, write_web)

# ---------------------------------------------------------------------------------- mistakes
# id -> (one-line description, regexes a correct diagnosis in words must match, any of them)
MISTAKES = {
    "feet_as_m": ("apogee cell labelled metres holds the height in feet",
                  [r"\bfeet\b|\bft\b|\bfoot\b"]),
    "feet_column": ("height column multiplied by 3.28084 but headed (m)",
                    [r"\bfeet\b|\bft\b|\bfoot\b"]),
    "drag_sign": ("drag computed positive and added: it pushes the rocket up",
                  [r"sign.{0,40}drag|drag.{0,40}sign"]),
    "grams_as_kg": ("propellant typed as 21 in a kg cell (grams entered as kilograms)",
                    [r"\bgrams?\b|\bg\b.{0,30}\bkg\b|kilogram"]),
    "grams_as_kg_simplified": ("Simplified propellant mass typed as 25 in a kg cell",
                               [r"\bgrams?\b|\bg\b.{0,30}\bkg\b|kilogram"]),
    "grams_formula": ("propellant given in (g) but the burnout mass subtracts it without /1000",
                      [r"\bgrams?\b|\bg\b.{0,30}\bkg\b|kilogram"]),
    "no_drag": ("no drag column; the net force is thrust minus weight",
                [r"(no|without|missing|omit\w*|ignor\w*|left out|neglect\w*)\b.{0,40}\bdrag"
                 r"|\bdrag\b.{0,60}(missing|left out|omitted|ignored|absent|not (included|found|"
                 r"applied|counted)|zero)"]),
    "diameter_as_radius": ("area = PI()*D^2: the diameter used as the radius",
                           [r"radius"]),
    "mass_not_reduced": ("the mass stays the launch mass after burnout",
                         [r"mass.{0,80}(not|never|constant|unchanged|reduc|same)"
                          r"|(not|never)\b.{0,40}reduc|burnout mass"]),
    "fig22_eq1": ("Simplified Eq 1 as mo - mp instead of mo - mp/2",
                  [r"mp\s*/\s*2|mo\s*[-\u2212]\s*mp|half|Eq\.?\s*1\b"]),
    "num_fig22_mass": ("numerical sheet's burnout mass as mo - mp/2 (Figure 22's Eq 1)",
                       [r"mp\s*/\s*2|half|Figure 22|Eq\.?\s*1\b"]),
    "hardcoded": ("one cell of the speed column typed as a number over the formula",
                  [r"hard.?cod|typed|not a formula|no formula|constant|number instead|value instead"]),
    "hardcoded_simplified": ("Simplified Eq 3 thrust typed as 10.3 instead of =I/Bt",
                             [r"hard.?cod|typed|not a formula|no formula|constant|number instead"
                              r"|value instead"]),
    "broken_formula": ("one height cell =V*dt instead of =H(prev)+V*dt",
                       [r"formula.{0,60}differ|differ.{0,60}(row|formula|neighbo)"
                        r"|rows? (above|below)|inconsistent|breaks? the pattern"]),
    "time_typed_step": ("time steps by a typed 0.05 while the time-step cell says 0.1",
                        [r"time.{0,80}(step|\u0394t|\bdt\b|delta|constant|typed)"
                         r"|(step|\u0394t|\bdt\b|delta).{0,80}time"]),
    "g_sign_twice": ("g typed as -9.81 and the weight still subtracted: weight points up",
                     [r"sign.{0,60}(\bg\b|gravity|weight)|(\bg\b|gravity|weight).{0,60}sign|twice"]),
    "diameter_cm": ("diameter 5.1 (cm) typed in a metre cell",
                    [r"\bcm\b|centim"]),
    "table_short": ("table ends at about 3 s, before apogee",
                    [r"short|ends? before|too few|before (the )?apogee|not reach|does not reach"
                     r"|never (turns|becomes|goes) negative|extend|more rows"]),
    "mph_as_ms": ("max-speed cell labelled m/s holds mph",
                  [r"\bmph\b|miles"]),
}

DEBATABLE = {
    "thrust_before": "thrust while t < Bt (the paper's own sheet), not t <= Bt",
    "euler_height": "height from the previous row's speed (explicit Euler), H += V(n-1)*dt",
    "mph_225": "Simplified Eq 5 with the paper's rounded 2.25 mph per m/s",
}

# --------------------------------------------------------------------------------- labels
NUM_LABELS = {
    "paper": dict(m_rest="Mass at rest (m)", payload="Altimeter + wires", mo="Launch Mass",
                  mp="Propellant", mp_g="Propellant", mb="Mass after Burnout", D="Diameter",
                  D_cm="Diameter", r="Radius", A="Area", rho="rho (air density)",
                  g="Gravity Acceleration", Cd="C (drag coefficient)", W0="weight -(m*g)",
                  Wb="Weight after burnout", dt="Deltat", dt_ms="Deltat", I="Engine impulse",
                  Bt="Burn time", T="Thrust Force", k="k"),
    "own": dict(m_rest="Rocket mass m", payload="Payload", mo="Lift-off mass (mo)",
                mp="Propellant mass", mp_g="Propellant mass", mb="Burnout mass",
                D="Body diameter", D_cm="Body diameter", r="Body radius", A="Cross-section area",
                rho="Air density rho", g="Gravity", Cd="Coefficient of drag",
                W0="Weight at launch", Wb="Weight after burnout", dt="Time step",
                dt_ms="Time step", I="Total impulse", Bt="Burn time", T="Average thrust",
                k="Drag constant k = 0.5*rho*Cd*A"),
    "own2": dict(m_rest="Initial mass", payload="Altimeter", mo="Initial mass incl. payload",
                 mp="Fuel mass", mp_g="Fuel mass", mb="Empty mass", D="Tube diameter",
                 D_cm="Tube diameter", r="Tube radius", A="Frontal area", rho="Density of air",
                 g="Acceleration of gravity", Cd="Cd drag coeff.", W0="Launch weight",
                 Wb="Coast weight", dt="Increment", dt_ms="Increment", I="Impulse",
                 Bt="Thrust time", T="Thrust", k="k"),
    "es": dict(m_rest="Masa del cohete", payload="Carga útil (altímetro)", mo="Masa inicial",
               mp="Masa del propelente", mp_g="Masa del propelente", mb="Masa tras el apagado",
               D="Diámetro", D_cm="Diámetro", r="Radio", A="Área transversal",
               rho="Densidad del aire", g="Gravedad", Cd="Coeficiente de arrastre",
               W0="Peso inicial", Wb="Peso tras el apagado", dt="Paso de tiempo",
               dt_ms="Paso de tiempo", I="Impulso total", Bt="Tiempo de combustión",
               T="Empuje", k="Constante de arrastre k"),
    "sym": dict(m_rest="m", payload="m_pl", mo="m0", mp="mp", mp_g="mp", mb="mb", D="d",
                D_cm="d", r="r", A="A", rho="ρ", g="g", Cd="Cd", W0="W0", Wb="Wb", dt="Δt",
                dt_ms="Δt", I="I", Bt="Bt", T="T", k="k"),
}

HEADERS = {
    "paper": dict(n="n", t="Time (sec)", T="Engine Thrust (N)", D="Drag Force (N)",
                  F="Net Force (N)", a="Acceleration (m/sec^2)", V="Speed (m/s)",
                  H="Apogee (meters)", Hft="Apogee(Feet)", m="Mass (kg)", W="Weight (N)",
                  mach="Mach", ke="Kinetic energy (J)"),
    "own": dict(n="Step", t="t (s)", T="Thrust (N)", D="Drag (N)", F="Net force (N)",
                a="Accel (m/s²)", V="Velocity (m/s)", H="Altitude (m)", Hft="Altitude (ft)",
                m="Mass (kg)", W="Weight (N)", mach="Mach number", ke="Kinetic Energy (J)"),
    "own2": dict(n="#", t="Time", T="Thrust", D="Air resistance", F="Sum of forces",
                 a="Acceleration", V="Velocity", H="Height", Hft="Height (feet)", m="Mass",
                 W="Gravity force", mach="Mach", ke="KE"),
    "es": dict(n="Paso", t="Tiempo (s)", T="Empuje (N)", D="Arrastre (N)",
               F="Fuerza neta (N)", a="Aceleración (m/s²)", V="Velocidad (m/s)",
               H="Altura (m)", Hft="Altura (pies)", m="Masa (kg)", W="Peso (N)", mach="Mach",
               ke="Energía cinética (J)"),
    "sym": dict(n="n", t="t", T="T", D="D", F="ΣF", a="a", V="V", H="h", Hft="h_ft", m="m",
                W="W", mach="M", ke="KE"),
}

SUMMARY = {
    "paper": dict(apogee="Apogee:", apogee_ft="Apogee (Feet)", vmax="Max Speed",
                  amax="Max acceleration", t_apo="Time of apogee", gs="Max acceleration (G)"),
    "own": dict(apogee="Peak height (m)", apogee_ft="Peak height (ft)",
                vmax="Max velocity (m/s)", amax="Max accel (m/s^2)", t_apo="Time to apogee (s)",
                gs="Max G's"),
    "own2": dict(apogee="Max height reached (m)", apogee_ft="Max height reached (ft)",
                 vmax="Top speed (m/s)", amax="Top acceleration (m/s^2)",
                 t_apo="Time at max height (s)", gs="G force"),
    "es": dict(apogee="Apogeo (m)", apogee_ft="Apogeo (pies)", vmax="Velocidad máxima (m/s)",
               amax="Aceleración máxima (m/s²)", t_apo="Tiempo al apogeo (s)",
               gs="Aceleración máxima (G)"),
    "sym": dict(apogee="h max (m)", apogee_ft="h max (ft)", vmax="V max (m/s)",
                amax="a max (m/s²)", t_apo="t apogee (s)", gs="G"),
}

SIMP_LABELS = {
    "paper": dict(I="Total Impulse", Bt="Thrust Duration", delay="Delay Time",
                  me="Engine Mass", mp="Propellant Mass", mp_g="Propellant Mass",
                  g="g value in metric", d='Drag effect factor "d"',
                  m_model="Model + Engine + Plugs + Igniter + Paper", payload="Wires + Payload",
                  mo="Lift-off mass of model (mo)",
                  mb="Burnout mass of model (mb) = mo - (mp/2)", W="Burnout mass as weight = mass x g",
                  T="Thrust (T)", vmax="Vmax - Max Velocity at Burn out",
                  mph="Vmax in more familiar MPH units",
                  vav="V-average - on the way from ground to the burnout point",
                  sb="Sb = where the burnout occurs", sc="Sc = Coasting distance above the burn-out point",
                  st="St =", s="S ="),
    "own": dict(I="Total impulse I", Bt="Burn time Bt", delay="Delay", me="Engine mass",
                mp="Propellant mass mp", mp_g="Propellant mass mp", g="Gravity g",
                d="Drag factor d", m_model="Rocket with engine", payload="Payload",
                mo="Lift-off mass (mo)", mb="Burnout mass mb = mo - mp/2",
                W="Weight at burnout", T="Thrust T = I/Bt", vmax="Vmax at burnout",
                mph="Vmax (mph)", vav="Average velocity Vav", sb="Burnout altitude Sb",
                sc="Coast distance Sc", st="Total height without drag St",
                s="Expected apogee S = St*d"),
    "es": dict(I="Impulso total", Bt="Duración del empuje", delay="Retardo",
               me="Masa del motor", mp="Masa del propelente", mp_g="Masa del propelente",
               g="Gravedad", d="Factor de arrastre d", m_model="Cohete con motor",
               payload="Carga útil", mo="Masa al despegue (mo)",
               mb="Masa al apagado mb = mo - mp/2", W="Peso al apagado", T="Empuje T",
               vmax="Velocidad máxima al apagado", mph="Velocidad máxima (mph)",
               vav="Velocidad media", sb="Altura de apagado Sb", sc="Distancia de planeo Sc",
               st="Altura total sin arrastre St", s="Apogeo esperado S = St*d"),
    "sym": dict(I="I", Bt="Bt", delay="delay", me="m_engine", mp="mp", mp_g="mp", g="g",
                d="d", m_model="m_model", payload="m_payload", mo="mo", mb="mb", W="Wb",
                T="T", vmax="Vmax", mph="Vmax mph", vav="Vav", sb="Sb", sc="Sc", st="St",
                s="S"),
}

FM_LABELS = {
    "en": dict(title="Method 3: Fehskens-Malewicki equations", F="Average thrust F",
               m="Average thrusting mass m", mb="Burnout mass mb", k="k = 1/2 rho Cd A",
               q="sqrt(k(F-mg))", vb="Burnout velocity vb", yb="Burnout altitude yb",
               yc="Coast altitude yc", tc="Coast time tc", apogee="Apogee yb + yc"),
    "es": dict(title="Método 3: ecuaciones de Fehskens-Malewicki", F="Empuje medio F",
               m="Masa media en empuje m", mb="Masa al apagado mb", k="k = 1/2 ρ Cd A",
               q="raíz(k(F-mg))", vb="Velocidad al apagado vb", yb="Altura al apagado yb",
               yc="Altura de planeo yc", tc="Tiempo de planeo tc", apogee="Apogeo yb + yc"),
}

UNITS = dict(m_rest="kg", payload="kg", mo="kg", mp="kg", mp_g="g", mb="kg", D="m",
             D_cm="cm", r="m", A="m^2", rho="kg/m^3", g="m/s^2", Cd="", W0="N", Wb="N", dt="s",
             dt_ms="ms", I="N-s", Bt="s", T="N", k="kg/m")

# --------------------------------------------------------------------------------- defaults
DEFAULT = dict(
    # sheets: numerical and simplified sheet titles; the same title puts both on one sheet
    num_sheet="Numerical", simp_sheet="Simplified", simp_first=True,
    extra_sheets=(),           # ("fieldlog", "fm", "web", "comparison") for complete books
    fl_sheet="Field Log", fm_sheet="Fehskens-Malewicki", web_sheet="Web Numerical",
    cmp_sheet="Comparison", fl_transposed=False,
    lang="paper", fm_lang="en",
    # numbers the team uses
    I=17.0, Bt=1.65, m_rest=0.235, payload=0.011, mo=None, mp=0.021, D=0.051, rho=1.22,
    g=9.81, Cd=0.95, dt=0.05,
    simp_mp=0.025, simp_d=0.5, simp_share=False,   # share: simplified reads the numerical inputs
    # numerical input block
    mass_form="breakdown",     # breakdown | direct
    mp_unit="kg",              # kg | g (with a kg conversion cell)
    area_form="D",             # D | D_cm | r | A (typed area)
    dt_unit="s",               # s | ms (with an s conversion cell)
    thrust_cell=False, weight_cells=False, k_cell=False,
    in_row=1, in_col=1, in_orient="right", in_units="cell", in_title=None, in_order=None,
    # table
    tb_row=20, tb_col=6, cols=("t", "T", "D", "F", "a", "V", "H", "Hft"),
    time_mode="prev", drag_mode="neg", g_negative=False, cond_form="le", mass_test="t",
    row0="full", units_row=False, ft_expr="*3.28084", extra_s=1.5,
    # summary
    sum_row=None, sum_col=None, sum_items=("amax", "vmax", "apogee"), sum_orient="right",
    # simplified block
    s_row=1, s_col=1, s_orient="right", s_units="cell", s_eq_col=True, s_breakdown=True,
    s_mp_unit="kg", s_mph="*2.23694", s_results_below=True,
    # files
    names=None,                # {key: defined name}
    shared=False,              # shared formulas in the numerical table
    lo_resave=False,           # re-saved by LibreOffice (shipped in tests/data/handstyle)
    mistake=None, mistake_row=40,
)


@dataclass
class Case:
    """One corpus file and what a grader should say about it."""
    id: str
    verdict: str                       # pass | fail | debatable
    layout: str                        # one line, for the README table
    mistake: str | None = None
    parts: tuple = ("simplified", "numerical")
    options: dict = field(default_factory=dict)
    keywords: list = field(default_factory=list)
    cell: str | None = None            # the first wrong cell, where a mistake has one
    expected_apogee_m: float | None = None   # what the team's own inputs give (reference)
    expected_simplified_m: float | None = None
    cells: dict = field(default_factory=dict)   # where the generator put key results

    @property
    def file(self) -> str:
        return f"{self.id}.xlsx"

    def meta(self) -> dict:
        return dict(id=self.id, file=self.file, verdict=self.verdict, mistake=self.mistake,
                    keywords=self.keywords, parts=list(self.parts), layout=self.layout,
                    cell=self.cell, lo_resave=bool(self.options.get("lo_resave")),
                    shared_formulas=bool(self.options.get("shared")),
                    expected_apogee_m=self.expected_apogee_m,
                    expected_simplified_m=self.expected_simplified_m, cells=self.cells)


def numbers(o: dict) -> dict:
    """The SI inputs the workbook computes with (as a correct sheet would use them)."""
    mo = o["mo"] if o["mo"] is not None else o["m_rest"] + o["payload"]
    area = math.pi * (o["D"] / 2) ** 2 if o["area_form"] != "A" else o.get("A_typed", 0.0020428)
    return dict(I=o["I"], Bt=o["Bt"], mo=mo, mp=o["mp"], A=area, rho=o["rho"], Cd=o["Cd"],
                g=abs(o["g"]), dt=o["dt"])


def flight_for(o: dict, t_end: float = 12.0, mistake: str | None = None) -> physics.Flight:
    n = numbers(o)
    times = None
    steps = int(round(t_end / n["dt"]))
    if o["time_mode"] == "prev":
        times = [0.0]
        for _ in range(steps):
            times.append(times[-1] + n["dt"])
    elif o["time_mode"].startswith("ms"):
        times = [k * round(n["dt"] * 1000) / 1000 for k in range(steps + 1)]
    return physics.numerical(n["I"], n["Bt"], n["mo"], n["mp"], n["A"], n["rho"], n["Cd"],
                             n["g"], n["dt"], t_end, times=times,
                             cutoff="before" if mistake == "thrust_before" else "through",
                             euler_height=mistake == "euler_height")


def _num_items(o: dict, lab: dict) -> list[Item]:
    m = o["mistake"]
    items: list[Item] = []
    U = UNITS
    if o["mass_form"] == "breakdown":
        items += [Item("m_rest", lab["m_rest"], o["m_rest"], U["m_rest"]),
                  Item("payload", lab["payload"], o["payload"], U["payload"]),
                  Item("mo", lab["mo"], "={m_rest}+{payload}", "kg")]
    else:
        mo = o["mo"] if o["mo"] is not None else round(o["m_rest"] + o["payload"], 6)
        items.append(Item("mo", lab["mo"], mo, "kg"))
    if o["mp_unit"] == "g":
        items += [Item("mp_g", lab["mp_g"], round(o["mp"] * 1000, 6), "g"),
                  Item("mp", lab["mp"], "={mp_g}" if m == "grams_formula" else "={mp_g}/1000", "kg")]
    else:
        items.append(Item("mp", lab["mp"], 21 if m == "grams_as_kg" else o["mp"], "kg"))
    mb = "={mo}-{mp}/2" if m == "num_fig22_mass" else "={mo}-{mp}"
    items.append(Item("mb", lab["mb"], mb, "kg"))
    area = "=PI()*{D}^2" if m == "diameter_as_radius" else "=PI()*({D}/2)^2"
    if o["area_form"] == "D":
        items += [Item("D", lab["D"], 5.1 if m == "diameter_cm" else o["D"], "m"),
                  Item("A", lab["A"], area, "m^2")]
    elif o["area_form"] == "D_cm":
        items += [Item("D_cm", lab["D_cm"], round(o["D"] * 100, 6), "cm"),
                  Item("D", lab["D"], "={D_cm}/100", "m"),
                  Item("A", lab["A"], area, "m^2")]
    elif o["area_form"] == "r":
        items += [Item("r", lab["r"], o["D"] / 2, "m"), Item("A", lab["A"], "=PI()*{r}^2", "m^2")]
    else:
        items.append(Item("A", lab["A"], o.get("A_typed", 0.0020428), "m^2"))
    items += [Item("rho", lab["rho"], o["rho"], "kg/m^3"),
              Item("g", lab["g"], -9.81 if m == "g_sign_twice" else o["g"], "m/s^2"),
              Item("Cd", lab["Cd"], o["Cd"], "")]
    if o["weight_cells"]:
        sign = "" if o["g_negative"] else "-"
        items += [Item("W0", lab["W0"], f"={sign}{{mo}}*{{g}}", "N"),
                  Item("Wb", lab["Wb"], f"={sign}{{mb}}*{{g}}", "N")]
    if o["dt_unit"] == "ms":
        items += [Item("dt_ms", lab["dt_ms"], int(round(o["dt"] * 1000)), "ms"),
                  Item("dt", lab["dt"], "={dt_ms}/1000", "s")]
    else:
        items.append(Item("dt", lab["dt"], 0.1 if m == "time_typed_step" else o["dt"], "s"))
    items += [Item("I", lab["I"], o["I"], "N-s"), Item("Bt", lab["Bt"], o["Bt"], "s")]
    if o["thrust_cell"]:
        items.append(Item("T", lab["T"], "={I}/{Bt}", "N"))
    if o["k_cell"]:
        items.append(Item("k", lab["k"], "=0.5*{rho}*{Cd}*{A}", "kg/m"))
    if o["in_order"]:
        order = o["in_order"]
        items.sort(key=lambda it: order.index(it.key) if it.key in order else len(order))
    return items


def _simp_items(o: dict, lab: dict) -> tuple[list[Item], list[Item]]:
    m = o["mistake"]
    ins = [Item("s_name", "Engine Name" if o["lang"] == "paper" else
                ("Motor" if o["lang"] == "es" else "Engine"), "D12-5", ""),
           Item("s_I", lab["I"], o["I"], "N-sec"), Item("s_Bt", lab["Bt"], o["Bt"], "s"),
           Item("s_delay", lab["delay"], 5, "s"), Item("s_me", lab["me"], 0.0471, "kg")]
    if o["s_mp_unit"] == "g":
        ins += [Item("s_mp_g", lab["mp_g"], round(o["simp_mp"] * 1000, 6), "g"),
                Item("s_mp", lab["mp"], "={s_mp_g}/1000", "kg")]
    else:
        ins.append(Item("s_mp", lab["mp"], 25 if m == "grams_as_kg_simplified" else o["simp_mp"],
                        "kg"))
    ins += [Item("s_g", lab["g"], 9.81, "m/s^2"), Item("s_d", lab["d"], o["simp_d"], "")]
    if o["s_breakdown"]:
        ins += [Item("s_model", lab["m_model"], 0.235, "kg"),
                Item("s_payload", lab["payload"], 0.011, "kg"),
                Item("s_mo", lab["mo"], "={s_model}+{s_payload}", "kg")]
    else:
        mo = numbers(o)["mo"] if o["simp_share"] else 0.246
        ins.append(Item("s_mo", lab["mo"], round(mo, 6), "kg"))
    eq1 = "={s_mo}-{s_mp}" if m == "fig22_eq1" else "={s_mo}-{s_mp}/2"
    eq3 = 10.3 if m == "hardcoded_simplified" else "={s_I}/{s_Bt}"
    mph = "*2.25" if m == "mph_225" else o["s_mph"]
    res = [Item("s_mb", lab["mb"], eq1, "kg"), Item("s_W", lab["W"], "={s_mb}*{s_g}", "N"),
           Item("s_T", lab["T"], eq3, "N"),
           Item("s_vmax", lab["vmax"], "=(({s_T}/{s_W})-1)*{s_g}*{s_Bt}", "m/sec"),
           Item("s_mph", lab["mph"], "={s_vmax}" + mph, "MPH"),
           Item("s_vav", lab["vav"], "={s_vmax}/2", "m/sec"),
           Item("s_sb", lab["sb"], "={s_vav}*{s_Bt}", "m"),
           Item("s_sc", lab["sc"], "={s_vmax}^2/(2*{s_g})", "m"),
           Item("s_st", lab["st"], "={s_sb}+{s_sc}", "m"),
           Item("s_s", lab["s"], "={s_st}*{s_d}", "m")]
    return ins, res


def write_simplified(book: Book, o: dict):
    lab = SIMP_LABELS[o["lang"] if o["lang"] in SIMP_LABELS else "own"]
    ins, res = _simp_items(o, lab)
    sheet = o["simp_sheet"]
    ws = book.sheet(sheet)
    r, c = o["s_row"], o["s_col"]
    head = {"es": "Predicción de altitud - método simplificado",
            "sym": "Method 1"}.get(o["lang"], "Altitude Prediction Program")
    ws.cell(r, c, head)
    if o["simp_share"]:
        # the simplified method reads the numerical block's engine and mass cells
        shared = {"s_I": "I", "s_Bt": "Bt", "s_mp": "mp", "s_mo": "mo"}
        ins = [it for it in ins if it.key not in ("s_mp", "s_mp_g", "s_mo", "s_I", "s_Bt",
                                                  "s_model", "s_payload")]
        for sk, nk in shared.items():
            book.where[sk] = book.where[nk]
            if nk in book.names:
                book.names[sk] = book.names[nk]
    end = place(book, sheet, ins, r + 2, c, orient=o["s_orient"], units=o["s_units"])
    if o["s_eq_col"]:
        # label | Eq n | value | unit, as in Figure 22
        rr = end + 1
        for i, it in enumerate(res):
            ws.cell(rr + i, c, it.label)
            ws.cell(rr + i, c + 1, f"Eq {i + 1}")
            book.where[it.key] = (sheet, rr + i, c + 2)
        for i, it in enumerate(res):
            v = it.value
            if isinstance(v, str):
                from sheetkit import fill
                v = fill(book, sheet, v)
            ws.cell(rr + i, c + 2, v)
            ws.cell(rr + i, c + 3, it.unit)
    elif o["s_results_below"]:
        place(book, sheet, res, end + 1, c, units=o["s_units"])
    else:
        place(book, sheet, res, r + 2, c + 4, units=o["s_units"])


def build(o_in: dict, path: Path) -> dict:
    """Write one team's workbook to ``path``; return facts the Case needs."""
    o = dict(DEFAULT)
    o.update(o_in)
    m = o["mistake"]
    book = Book()
    lab = NUM_LABELS[o["lang"]]
    facts = {}
    # sheet order: as the team made them
    order = [o["simp_sheet"], o["num_sheet"]] if o["simp_first"] else [o["num_sheet"], o["simp_sheet"]]
    for s in order:
        book.sheet(s)
    # numerical inputs first (the simplified block may read them)
    place(book, o["num_sheet"], _num_items(o, lab), o["in_row"], o["in_col"],
          orient=o["in_orient"], units=o["in_units"], title=o["in_title"])
    for key, nm in (o["names"] or {}).items():
        book.name(key, nm)
    if "simplified" in o.get("_parts", ("simplified",)):
        write_simplified(book, o)
    # the table
    f_ok = flight_for(o, mistake=m if m in ("thrust_before", "euler_height") else None)
    t_end = f_ok.apogee_t_s + o["extra_s"]
    if m == "table_short":
        t_end = 3.0
    n_rows = int(math.floor(t_end / o["dt"] + 1e-9)) + 1
    if m == "time_typed_step":
        n_rows = int(math.floor((f_ok.apogee_t_s + o["extra_s"]) / 0.05)) + 1
    cols = list(o["cols"])
    if o["time_mode"] in ("ndt", "ms_ndt") and "n" not in cols:
        cols.insert(0, "n")
    if m == "no_drag":
        cols = [k for k in cols if k != "D"]
    hardcode = 0.0
    if m == "hardcoded":
        hardcode = round(f_ok.v[o["mistake_row"]], 2)
    headers = dict(HEADERS[o["lang"]])
    if o["time_mode"].startswith("ms"):
        headers["t"] = headers["t"].replace("(sec)", "(ms)").replace("(s)", "(ms)")
        if "(ms)" not in headers["t"]:
            headers["t"] += " (ms)"
    tb = Table(sheet=o["num_sheet"], header_row=o["tb_row"], first_col=o["tb_col"], cols=cols,
               headers=headers, n_rows=n_rows, time_mode=o["time_mode"],
               drag_mode=o["drag_mode"], g_negative=o["g_negative"], cond_form=o["cond_form"],
               thrust_ref="T" if o["thrust_cell"] else "IBt", mass_test=o["mass_test"],
               weight_from="W0" if o["weight_cells"] else "m", drag_k=o["k_cell"],
               row0=o["row0"], units_row=o["units_row"], ft_expr=o["ft_expr"], mistake=m,
               mistake_row=o["mistake_row"], hardcode_value=hardcode)
    spans = write_table(book, tb)
    first = spans["t"][0]
    facts["first_data_row"] = first
    if m in ("broken_formula", "hardcoded"):
        key = "H" if m == "broken_formula" else "V"
        facts["cell"] = f"{a1(first + o['mistake_row'], spans[key][2])}"
    # summary cells
    ws = book.sheet(o["num_sheet"])
    sl = SUMMARY[o["lang"]]
    sr = o["sum_row"] if o["sum_row"] is not None else o["tb_row"] - 6
    sc = o["sum_col"] if o["sum_col"] is not None else o["tb_col"] + len(cols) + 1
    sheet = o["num_sheet"]
    formulas = {
        "apogee": f"=MAX({rng(book, sheet, spans['H'])})",
        "apogee_ft": (f"=MAX({rng(book, sheet, spans['Hft'])})" if "Hft" in spans
                      else f"=MAX({rng(book, sheet, spans['H'])})*3.28084"),
        "vmax": f"=MAX({rng(book, sheet, spans['V'])})",
        "amax": f"=MAX({rng(book, sheet, spans['a'])})",
        "gs": f"=MAX({rng(book, sheet, spans['a'])})/{book.ref('g', sheet)}",
        "t_apo": (f"=INDEX({rng(book, sheet, spans['t'])},MATCH(MAX({rng(book, sheet, spans['H'])}),"
                  f"{rng(book, sheet, spans['H'])},0))"),
    }
    if o["g_negative"]:
        formulas["gs"] = f"=MAX({rng(book, sheet, spans['a'])})/ABS({book.ref('g', sheet)})"
    if m == "feet_as_m":
        formulas["apogee"] = (f"=MAX({rng(book, sheet, spans['Hft'])})" if "Hft" in spans
                              else f"=MAX({rng(book, sheet, spans['H'])})*3.28084")
    if m == "mph_as_ms":
        formulas["vmax"] = f"=MAX({rng(book, sheet, spans['V'])})*2.23694"
    for i, key in enumerate(o["sum_items"]):
        if o["sum_orient"] == "right":
            rr, cc, vr, vc = sr + i, sc, sr + i, sc + 1
        else:   # label above value, across
            rr, cc, vr, vc = sr, sc + i, sr + 1, sc + i
        label = sl[key]
        if key == "t_apo" and o["time_mode"].startswith("ms"):
            label = label.replace("(s)", "(ms)")
        ws.cell(rr, cc, label)
        ws.cell(vr, vc, formulas[key])
        book.where["sum_" + key] = (sheet, vr, vc)
        if key == "apogee" and o["lang"] == "paper" and o["sum_orient"] == "right":
            ws.cell(vr, vc + 1, "meters")
    # the other parts of a complete workbook
    extras = o["extra_sheets"]
    if "fieldlog" in extras:
        stats = write_fieldlog(book, o["fl_sheet"], transposed=o["fl_transposed"])
        book.where["fl_apogee_mean"] = stats[("Apogee (m)", "Mean")]
    if "fm" in extras:
        write_fm(book, o["fm_sheet"], 1, 1, FM_LABELS[o["fm_lang"]])
    if "web" in extras:
        write_web(book, o["web_sheet"], dict(title="Method 4: web-based numerical tool (Figure 31)",
                                             apogee="Apogee (m)", time="Time of apogee (s)"))
    if "comparison" in extras:
        rows = [("Simple Analytical", "s_s", 105), ("Numerical Analytical", "sum_apogee", 110),
                ("Web Based Calculator (Fehskens-Malewicki)", "fm_apogee" if "fm" in extras else None, 122),
                ("Web Based Numerical", "web_apogee" if "web" in extras else None, 100),
                ("RockSim Simulator", None, 126)]
        if "fieldlog" in extras:
            rows.append(("Physical experiment (field mean)", "fl_apogee_mean", 98))
        write_comparison(book, o["cmp_sheet"], rows)
    facts["cells"] = {k: [book.where[w][0], a1(*book.where[w][1:])]
                      for k, w in (("apogee", "sum_apogee"), ("vmax", "sum_vmax"),
                                   ("simplified_S", "s_s"), ("fm_apogee", "fm_apogee"),
                                   ("web_apogee", "web_apogee"),
                                   ("fieldlog_apogee_mean", "fl_apogee_mean"))
                      if book.where.get(w)}
    book.save(path)
    if o["shared"]:
        idx = book.wb.sheetnames.index(o["num_sheet"]) + 1
        share_formulas(path, idx, [s for k, s in spans.items() if k != "n" or True])
    facts["numbers"] = numbers(o)
    s_mp = facts["numbers"]["mp"] if o["simp_share"] else o["simp_mp"]
    s_mo = facts["numbers"]["mo"] if o["simp_share"] else 0.246
    facts["simplified"] = physics.simplified(o["I"], o["Bt"],
                                             s_mp, s_mo, 9.81, o["simp_d"])
    facts["flight"] = f_ok
    facts["n_rows"] = n_rows
    return facts
