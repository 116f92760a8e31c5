"""Wrong workbooks: exactly one mistake each, in one part; the other parts are right."""
import math

from . import common as CM
from . import part_numerical as PN
from . import part_web as WB
from . import physics
from .book import RED, ref
from .evaluate import evaluate_deep
from .files import register, standard_book, wrong, col_cells, parts, comparison_sheet

# house styles, rotated over the wrong files so that layout says nothing about correctness
STYLES = [
    dict(sheets=("Simplified", "Numerical", "FM", "Web", "Field Log"),
         simplified=dict(style="paper", mph="2.23694"),
         numerical=dict(table_at=("E", 26), summary_at=("H", 5)),
         web=dict(table_left="A"), fieldlog=dict(flags="note")),
    dict(sheets=("Method1", "Method2", "Method3", "Method4", "FieldData"),
         simplified=dict(style="compact", mph="2.237"),
         numerical=dict(table_at=("A", 24), summary_at=("F", 4), time="ndt",
                        keys=["step", "t", "thrust", "drag", "mass", "net", "a", "v", "h", "h_ft"]),
         web=dict(table_left="E", table_top=3, summary_at=("A", 26), order=["t", "rho", "fd", "ft", "m", "f", "a", "v", "y"], mph=False),
         fieldlog=dict(flags="dropped", sd_func="_xlfn.STDEV.S")),
    dict(sheets=("Simple", "Numerical Method", "Fehskens-Malewicki", "Web Based", "Launch Data"),
         simplified=dict(style="right", mph="/0.447"),
         numerical=dict(table_at=("F", 25), summary_at=("K", 4), drag_style="half",
                        keys=["t", "thrust", "drag", "mass", "net", "a", "v", "h"]),
         web=dict(table_left="A", row0="first", mass_style="if"),
         fieldlog=dict(flags="text_helper", stats=("n", "mean", "sd"))),
    dict(sheets=("Part 1", "Part 2", "Part 3", "Part 4", "Part 5"),
         simplified=dict(style="paper", mph="2.237"),
         numerical=dict(table_at=("E", 26), summary_at=("H", 5), first_zero="formula", ft="/0.3048",
                        drag_style="paren"),
         web=dict(table_left="A", drag_abs=False, time="ndt"),
         fieldlog=dict(flags="note", sd_func="STDEV", stats=("n", "mean", "sd", "min", "max"))),
]


STYLE_SHAPES = [
    ["one sheet per part", "single numerical table", "time = previous + dt", "mph x2.23694",
     "field log flags in a note column"],
    ["sheets Method1..4 and FieldData", "step column and t = n*dt", "table under the inputs",
     "web table with density first and its first row written separately", "mph x2.237",
     "field log letters dropped", "STDEV.S"],
    ["sheet names with spaces", "simplified results beside the inputs", "mph /0.447",
     "drag written (1/2)*rho*V^2*Cd*A", "web mass by IF(t<Bt, ...)",
     "field log flags as printed text + numeric helper column"],
    ["sheets Part 1..5", "=0 formulas in the first row", "feet by /0.3048", "web drag with v^2",
     "web time = n*dt typed into each formula", "mph x2.237"],
]


def style(i, **over):
    base = STYLES[i % len(STYLES)]
    out = {k: (dict(v) if isinstance(v, dict) else v) for k, v in base.items()}
    for k, v in over.items():
        if isinstance(v, dict) and k in out:
            out[k].update(v)
        else:
            out[k] = v
    return out


def num_wrong(name, i, mistake, what, keywords, key_cells, P=None, notes="", numerical=None):
    kw = style(i, numerical=numerical or {})
    num = kw.pop("numerical")
    num["mistake"] = mistake
    spec = standard_book(name, P=P, numerical=num, **kw)
    spec.shapes = list(STYLE_SHAPES[i % len(STYLE_SHAPES)])
    n = spec.parts["n"]
    cells = key_cells(n) if callable(key_cells) else key_cells
    return wrong(spec, "numerical", cells, what, keywords, notes)


@register
def w_drag_sign():
    s = num_wrong("team24_rocket.xlsx", 2, "drag_sign_burn",
                  "The burn table's drag has the wrong sign (+1/2 rho V^2 Cd A): during the burn drag pushes the "
                  "rocket up and adds to the thrust (the coast table has it right).",
                  ["drag", "sign"], lambda n: col_cells(n, "drag").split(", ")[0],
                  numerical=dict(layout="stacked", thrust="rows", table_at=("F", 25),
                                 keys=["t", "thrust", "drag", "mass", "net", "a", "v", "h"]))
    s.shapes += ["burn table and coast table stacked", "drag written (1/2)*rho*V^2*Cd*A"]
    s.notes = ("With the sign wrong in every row the coast phase diverges (drag > weight at 47 m/s) and the "
               "table overflows; here only the burn table has it, as one team did.")
    return s


@register
def w_drag_linear():
    s = num_wrong("Apogee_TeamB.xlsx", 1, "drag_linear",
                  "Drag uses the speed instead of the speed squared (V, not V^2).",
                  ["drag", "squared", "speed"], lambda n: col_cells(n, "drag"))
    s.shapes += ["step column and t = n*dt", "table under the inputs"]
    return s


@register
def w_no_drag():
    s = num_wrong("team26 rocket sheet.xlsx", 0, "no_drag",
                  "Drag is left out: the table has no drag column and the net force is thrust minus weight only.",
                  ["drag", "missing"], lambda n: col_cells(n, "net", skip_first=False),
                  numerical=dict(keys=["t", "thrust", "mass", "net", "a", "v", "h", "h_ft"]))
    s.shapes += ["single table without a drag column"]
    return s


@register
def w_no_mass_drop():
    s = num_wrong("Team27_final.xlsx", 3, "no_mass_drop",
                  "The mass never drops at burnout: every row of the mass column is the launch mass.",
                  ["mass", "burnout"], lambda n: col_cells(n, "mass", skip_first=False))
    s.shapes += ["mass column", "=0 formulas in the first row"]
    return s


@register
def w_no_gravity_burn():
    s = num_wrong("team28_burn_coast.xlsx", 0, "no_gravity_burn",
                  "Gravity is left out during the burn: the burn table's net force is thrust + drag, with no weight.",
                  ["weight", "gravity", "burn"],
                  lambda n: col_cells(n, "net", skip_first=False).split(", ")[0],
                  numerical=dict(layout="stacked", thrust="rows", keys=["t", "thrust", "drag", "net", "a", "v", "h"],
                                 table_at=("A", 26), summary_at=("F", 5)))
    s.shapes += ["burn table and coast table stacked"]
    return s


@register
def w_rho_typed():
    P = PN.NumInputs(rho=1.225)
    s = num_wrong("team29.xlsx", 1, "rho_typed",
                  "The drag formula has 1.2 typed in for the air density while the rho input cell says 1.225.",
                  ["density", "typed", "1.2"], lambda n: col_cells(n, "drag"), P=P)
    s.shapes += ["own rho 1.225 kg/m^3", "comparison sheet"]
    comparison_sheet(s.bk)
    return s


@register
def w_dt_coast():
    s = num_wrong("team30_tables.xlsx", 2, "dt_coast",
                  "The coast table's speed and height formulas multiply by a typed 0.1 instead of the dt cell (0.05 s).",
                  ["dt", "0.1", "coast"],
                  lambda n: ", ".join([col_cells(n, "v").split(", ")[-1], col_cells(n, "h").split(", ")[-1]]),
                  numerical=dict(layout="stacked", thrust="rows", table_at=("F", 25), t_end=6.0,
                                 keys=["t", "thrust", "drag", "mass", "net", "a", "v", "h"]))
    s.shapes += ["burn table and coast table stacked", "table to t = 6 s"]
    return s


def summary_cell(spec, part, key):
    return spec.bk.results[part][key]


def offset(addr, drow):
    sh, a = addr.rsplit("!", 1)
    letters = a.rstrip("0123456789")
    return f"{sh}!{letters}{int(a[len(letters):]) + drow}"


def part_cell(spec, which, key):
    """A Simplified/FM cell from the builder's relative reference."""
    sheet = {"s": spec.bk.results["simplified"]["S_m"], "f": spec.bk.results["fm"]["apogee_m"]}[which].split("!")[0]
    return f"{sheet}!{spec.parts[which]['cells'][key]}"


@register
def w_apogee_last():
    s = num_wrong("team31.xlsx", 3, "apogee_last",
                  "The apogee is taken from the last row of the table (t = 8 s, the rocket already falling) "
                  "instead of the maximum height.", ["apogee", "last row", "maximum"], "")
    s.mistake["cells"] = summary_cell(s, "numerical", "apogee_m")
    n = s.parts["n"]
    s.gives["numerical"]["apogee_m"] = n["correct"]["last_h"]
    s.gives["numerical"]["apogee_time_s"] = n["correct"]["rows"][-1]["t"]
    return s


@register
def w_feet_as_m():
    s = num_wrong("Team 32 apogee.xlsx", 0, "feet_as_m",
                  "The height column labelled metres holds feet (H x 3.28084) and the headers are swapped; "
                  "the apogee reported in metres is in feet.", ["feet", "metres", "units"], "")
    n = s.parts["n"]
    s.mistake["cells"] = summary_cell(s, "numerical", "apogee_m") + ", " + col_cells(n, "h_ft", skip_first=False)
    s.gives["numerical"]["apogee_m"] = n["correct"]["apogee"] * 3.28084
    return s


@register
def w_diam_radius():
    s = num_wrong("team33_v2.xlsx", 1, "diam_as_radius",
                  "The frontal area uses the diameter as the radius (A = pi*D^2, four times too large).",
                  ["area", "diameter", "radius"], "", numerical=dict(t_end=6.0))
    s.mistake["cells"] = s.bk.inputs["numerical.diameter"]["cell"].replace(
        s.bk.inputs["numerical.diameter"]["cell"].split("!")[1],
        "B" + str(int(s.bk.inputs["numerical.diameter"]["cell"].split("!")[1][1:]) + 1))
    return s


@register
def w_mb_half():
    s = num_wrong("team43.xlsx", 3, "mb_half",
                  "The Numerical sheet's mass after burnout is mo - mp/2 (the simplified Eq 1) instead of mo - mp.",
                  ["burnout mass", "mp/2", "propellant"], "")
    cell = s.bk.inputs["numerical.propellant_mass"]["cell"]
    sh, a = cell.split("!")
    s.mistake["cells"] = f"{sh}!B{int(a[1:]) + 1}"
    return s


@register
def w_relative_rho():
    kw = style(0)
    num = kw.pop("numerical")
    num["mistake"] = "relative_rho"
    spec = standard_book("team41 FINAL.xlsx", numerical=num, **kw)
    spec.shapes = list(STYLE_SHAPES[0])
    n = spec.parts["n"]
    # what the drifting reference reads: the cells under the rho input, evaluated here
    vals, _ = evaluate_deep(spec.bk.wb)
    rho_ref = n["refs"]["rho"]
    rc, rr = rho_ref.split("$")[1], int(rho_ref.split("$")[2])
    sheet = n["layout"].ws.title
    from openpyxl.utils import column_index_from_string
    cc = column_index_from_string(rc)

    def k_of_n(i):
        v = vals.get((sheet, rr + i - 1, cc)) if i >= 1 else None
        v = 0.0 if not isinstance(v, (int, float)) else float(v)
        P = PN.NumInputs()
        return 0.5 * P.cd * v * P.area
    P = PN.NumInputs()
    g = physics.numerical(P.launch_mass, P.launch_mass - P.prop_mass, P.impulse / P.burn_time, P.burn_time,
                          P.dt, P.g, P.k, (n["spec"].n_rows - 1) * P.dt, times=n["times"], k_of_n=k_of_n)
    spec.gives["numerical"] = CM.num_expected(g)
    drift = [vals.get((sheet, rr + j, cc)) for j in range(0, 12)]
    return wrong(spec, "numerical", col_cells(n, "drag"),
                 f"The drag formula refers to rho with a relative reference ({rc}{rr}); filled down the column it "
                 f"reads the cells under the rho input instead (g, Cd, the weights, dt, ..., then empty cells).",
                 ["absolute", "reference", "density"],
                 notes="Cells read by the drifting reference, from the rho row down: " + repr(drift))


# ---------------------------------------------------------------- other parts
def part_wrong(name, i, part, kwargs, what, keywords, cells_fn, comparison=False, **over):
    kw = style(i, **over)
    kw[{"simplified": "simplified", "fm": "fm", "web": "web", "fieldlog": "fieldlog"}[part]] = dict(
        kw.get(part) or {}, **kwargs)
    spec = standard_book(name, **kw)
    spec.shapes = list(STYLE_SHAPES[i % len(STYLE_SHAPES)])
    if comparison:
        comparison_sheet(spec.bk)
    return wrong(spec, part, cells_fn(spec), what, keywords)


@register
def w_population_sd():
    return part_wrong("team34.xlsx", 1, "fieldlog", dict(mistake="population_sd"),
                      "The field log uses the population standard deviation (STDEV.P) where the sample SD is asked.",
                      ["standard deviation", "population", "sample"],
                      lambda s: ", ".join([s.bk.results["fieldlog"]["apogee_sd_m"], s.bk.results["fieldlog"]["burn_sd_s"]]))


@register
def w_range_short():
    return part_wrong("ENGN110 Team35.xlsx", 0, "fieldlog", dict(mistake="range_short"),
                      "The apogee and thrust-time statistics stop one row short: launch 27 is left out of the range.",
                      ["range", "launch 27", "missing"],
                      lambda s: ", ".join(s.bk.results["fieldlog"].values()))


@register
def w_text_flags():
    s = part_wrong("team42_table1.xlsx", 2, "fieldlog", dict(mistake="text_raw", layout="paper", flags="text_raw"),
                   "The apogees '82 C' and '91 S' are typed as text, so AVERAGE and STDEV skip them "
                   "(25 launches instead of 27).", ["text", "flags", "82 C"],
                   lambda s: ", ".join([s.bk.results["fieldlog"]["apogee_mean_m"], s.bk.results["fieldlog"]["apogee_sd_m"]]))
    s.shapes += ["field log typed exactly as printed, in the paper's three blocks"]
    return s


@register
def w_fm_coast_mass():
    return part_wrong("team36.xlsx", 3, "fm", dict(mistake="coast_mass_m"),
                      "The coast altitude yc uses the average thrusting mass m = mo - mp/2 instead of the burnout mass mb = mo - mp.",
                      ["coast", "mass", "burnout"], lambda s: part_cell(s, "f", "yc"))


@register
def w_fm_log10():
    return part_wrong("team39.xlsx", 0, "fm", dict(mistake="log10"),
                      "The FM altitudes use LOG (base 10) instead of LN (the natural logarithm).",
                      ["LN", "LOG", "natural"], lambda s: part_cell(s, "f", "yb") + ", " + part_cell(s, "f", "yc"))


@register
def w_simp_mb_full():
    return part_wrong("team37.xlsx", 1, "simplified", dict(mistake="mb_full"),
                      "Eq 1 subtracts the whole propellant mass: mb = mo - mp instead of mo - mp/2.",
                      ["Eq 1", "mp/2", "burnout mass"], lambda s: part_cell(s, "s", "mb"), comparison=True)


@register
def w_simp_sc_prec():
    return part_wrong("team38_rocket.xlsx", 3, "simplified", dict(mistake="sc_prec"),
                      "Eq 8 is typed Vmax^2/2*g, which is (Vmax^2/2)*g, not Vmax^2/(2g): missing parentheses.",
                      ["parentheses", "Eq 8", "2g"], lambda s: part_cell(s, "s", "sc"))


@register
def w_web_no_floor():
    return part_wrong("team40.xlsx", 2, "web", dict(mistake="no_floor"),
                      "The web table's mass keeps falling after burnout (M = m0 - decrement*t with no floor at m0 - mp).",
                      ["mass", "burnout", "decrement"], lambda s: s.bk.results["web"]["apogee_m"])


@register
def w_web_casing():
    return part_wrong("team44.xlsx", 1, "web", dict(mistake="casing_forgotten"),
                      "The web starting mass leaves out the engine casing: m0 = dry mass + propellant.",
                      ["starting mass", "casing"], lambda s: s.bk.results["web"]["apogee_m"])


@register
def w_fm_burn_mass_german():
    spec = standard_book(
        "Gruppe_12_Rakete.ods", sheets=("Vereinfacht", "Numerisch", "FM", "Web", "Flugdaten"), finish="ods",
        options=["--convert-ods"],
        simplified=dict(lang="de", style="paper", mph="2.23694"),
        numerical=dict(lang="de", table_at=("E", 26), summary_at=("H", 5)),
        fm=dict(lang="de", mistake="burn_mass_mo"), web=dict(lang="de", table_left="A"),
        fieldlog=dict(lang="de", flags="note"),
        shapes=["German labels", ".ods"])
    return wrong(spec, "fm", spec.bk.results["fm"]["apogee_m"],
                 "The FM burn phase uses the launch mass mo instead of the average thrusting mass m = mo - mp/2.",
                 ["mass", "burn", "mo - mp/2"])


@register
def w_typo():
    s = part_wrong("team45.xlsx", 3, "fieldlog", dict(mistake="typo", typo=("apogee", 15, 131)),
                   "A data-entry error in Table 1: launch 16 (rocket W3) has apogee 131 m typed where the paper "
                   "prints 113 m.", ["typo", "launch 16", "113"],
                   lambda s: ", ".join([s.bk.results["fieldlog"]["apogee_mean_m"], s.bk.results["fieldlog"]["apogee_sd_m"]]))
    return s
