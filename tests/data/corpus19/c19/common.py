"""Helpers shared by the file specs: a whole Numerical sheet, the manifest's numbers."""
from . import part_numerical as PN
from . import physics
from .book import BOLD, GREY, RED, TITLE, cidx, col, ref, qsheet


def numerical_sheet(bk, ws, P, lang="en", layout="vertical", keys=None, time="prev",
                    thrust="if", cutoff="le", variant=None, mistake=None, t_end=8.0,
                    inputs_ws=None, inputs_at=("A", 4), table_at=("E", 26), names=None,
                    drag_style="paper", summary_at=None, weights=True, k_cell=False,
                    grams=False, hidden=(), note=None, first_zero="typed", step_typed=True,
                    ft="*3.28084", apogee_override=None, typed_summary=None, title=None,
                    phase_table_at=None, gap=3, units="SI", area_style="diam",
                    per_sheet_names=None, with_time=True, label_font=None, inputs_refs=None,
                    summary_label_col=None):
    """Inputs + table + summary, the way most teams lay the Numerical part out."""
    keys = keys or ["t", "thrust", "drag", "mass", "net", "a", "v", "h", "h_ft"]
    if title is not None:
        bk.put(ws, "A", 1, title, font=TITLE)
    iws = inputs_ws or ws
    if inputs_refs is None:
        refs, end_in = PN.write_inputs(
            bk, iws, inputs_at[1], inputs_at[0], P, lang=lang, names=names, units=units,
            grams=grams, weights=weights, k_cell=k_cell or drag_style == "k",
            diam_as_radius=(mistake == "diam_as_radius"), mb_half=(mistake == "mb_half"),
            area_style=area_style, label_font=label_font)
    else:
        refs, end_in = inputs_refs
    n_rows = int(round(t_end / P.dt)) + 1
    spec = PN.Spec(keys=keys, n_rows=n_rows, time=time, thrust=thrust, cutoff=cutoff,
                   variant=variant, mistake=mistake, drag_style=drag_style, ft=ft,
                   first_zero=first_zero, step_typed=step_typed, lang=lang, units=units)
    times = PN.time_values(spec, P.dt)
    nb = PN.burn_rows(spec, times, P.burn_time)
    tc, tr = cidx(table_at[0]), table_at[1]
    if layout == "vertical":
        lay = PN.Vertical(ws, tr, tc, keys)
    elif layout == "stacked":
        lay = PN.Stacked(ws, tr, tc, keys, nb, gap=gap)
    elif layout == "side":
        lay = PN.SideBySide(ws, tr, tc, keys, nb)
    elif layout == "transposed":
        lay = PN.Transposed(ws, tr, tc, keys)
    elif layout == "per_sheet":
        sheets = {k: bk.sheet(per_sheet_names[k]) for k in keys}
        lay = PN.PerSheet(sheets, keys)
    else:
        raise ValueError(layout)
    if layout == "per_sheet":
        I = {}
        for k, v in refs.items():
            I[k] = v if not v.startswith("$") else f"{qsheet(iws.title)}!{v}"
    else:
        I = PN.prefixed(refs, iws, ws)
    if thrust == "vlookup":
        pc, pr = phase_table_at
        pc = cidx(pc)
        bk.put(ws, pc, pr, "Phase table" if lang == "en" else "Phasentabelle", font=BOLD)
        bk.put(ws, pc, pr + 1, "phase"); bk.put(ws, pc + 1, pr + 1, "thrust (N)"); bk.put(ws, pc + 2, pr + 1, "mass (kg)")
        bk.put(ws, pc, pr + 2, "burn"); bk.put(ws, pc + 1, pr + 2, f"={I['thrust']}"); bk.put(ws, pc + 2, pr + 2, f"={I['launch']}")
        bk.put(ws, pc, pr + 3, "coast"); bk.put(ws, pc + 1, pr + 3, 0); bk.put(ws, pc + 2, pr + 3, f"={I['after']}")
        spec.phase_table = f"{ref(pc, pr + 2)}:{ref(pc + 2, pr + 3)}"
    if mistake == "relative_rho":
        rho_ref = refs["rho"]
        rc = rho_ref.split("$")[1]
        rr = int(rho_ref.split("$")[2])
        spec.rho_shift_base = lambda n, rc=rc, rr=rr: f"{rc}{rr + n - 1}"
    PN.fill_table(bk, lay, spec, I, times, nb)
    if isinstance(lay, PN.Stacked):
        words = {"burn": ("BURN PHASE (engine on)" if lang == "en" else "BRENNPHASE (Motor an)"),
                 "coast": ("COAST PHASE (engine off)" if lang == "en" else "FREIFLUG (Motor aus)")}
        for w, c, r, which in lay.block_titles():
            bk.put(w, c, r, words[which], font=BOLD)
    if layout == "per_sheet":
        for k in keys:
            w = lay.sheets[k]
            if k != "t":
                bk.put(w, 1, 1, "Time (s)", font=BOLD)
                for n in range(n_rows):
                    _, tc_, tr_ = lay.loc("t", n)
                    bk.put(w, 1, 2 + n, f"={qsheet(lay.sheets['t'].title)}!B{tr_}", fmt="0.00")
    for h in hidden:
        ws.column_dimensions[h].hidden = True
    sws, sc, sr = summary_at if summary_at and len(summary_at) == 3 else (ws, *(summary_at or ("H", 6)))
    cells, _ = PN.write_summary(bk, sws, sc, sr, lay, spec, I if sws is ws else PN.prefixed(refs, iws, sws) if layout != "per_sheet" else I,
                                lang=lang, apogee_override=apogee_override, with_time=with_time,
                                units=units, typed=typed_summary, label_col=summary_label_col)
    if note:
        bk.put(ws, cidx(sc) if sws is ws else "A", (sr + 6) if sws is ws else 3, note, font=RED)
    correct, gives = PN.solve(P, spec, times, nb)
    fp_note = fp_sensitivity(P, spec, times, correct, units)
    if fp_note:
        bk.notes.append("Numerical: " + fp_note)
    return dict(correct=correct, gives=gives, spec=spec, layout=lay, refs=refs, I=I, nb=nb,
                times=times, summary=cells, fp_note=fp_note)


def fp_sensitivity(P, spec, times, correct, units="SI"):
    """A note when a thrust test t <= Bt (or t < Bt) is decided by the 15-digit equality of
    Excel/LibreOffice, with what a strict IEEE comparison would give instead."""
    if spec.thrust in ("rows",):
        return None
    hits = [t for t in times if t != P.burn_time and physics.approx_eq(t, P.burn_time)]
    if not hits:
        return None
    strict = physics.numerical(
        P.launch_mass, P.launch_mass - P.prop_mass, P.impulse / P.burn_time, P.burn_time, P.dt, P.g, P.k,
        (spec.n_rows - 1) * P.dt, cutoff=spec.cutoff + "_strict", times=times, prop_mass=P.prop_mass,
        linear_mass=spec.variant == "linear_mass", scheme="euler" if spec.variant == "euler" else "paper")
    same = abs(strict["apogee"] - correct["apogee"]) < 1e-9
    if same:
        return None
    u = "ft" if units == "imperial" else "m"
    return (f"Floating point: the time column holds {hits[0]!r} where the burn time is {P.burn_time!r}; "
            f"Excel and LibreOffice compare at 15 digits and treat them as equal, as the expected values "
            f"assume (correct scheme: apogee {correct['apogee']:.3f} {u}); a strict IEEE comparison flips "
            f"that row's thrust test (correct scheme: {strict['apogee']:.3f} {u}).")


def num_expected(sol, units="SI"):
    f = 0.3048 if units == "imperial" else 1.0
    return dict(apogee_m=sol["apogee"] * f, apogee_time_s=sol["apogee_time"],
                max_speed_mps=sol["max_speed"] * f, max_accel_mps2=sol["max_accel"] * f)


def simp_expected(sol, units="SI"):
    f = 0.3048 if units == "imperial" else 1.0
    return dict(S_m=sol["s"] * f, vmax_mps=sol["vmax"] * f)


def fm_expected(sol, units="SI"):
    f = 0.3048 if units == "imperial" else 1.0
    return dict(apogee_m=sol["apogee"] * f, coast_time_s=sol["tc"])


def web_expected(sol, units="SI"):
    f = 0.3048 if units == "imperial" else 1.0
    return dict(apogee_m=sol["apogee"] * f, apogee_time_s=sol["apogee_time"],
                max_speed_mps=sol["max_speed"] * f)


def fl_expected(st):
    return dict(apogee_mean_m=st["apogee_mean"], apogee_sd_m=st["apogee_sd"],
                burn_mean_s=st["burn_mean"], burn_sd_s=st["burn_sd"])
