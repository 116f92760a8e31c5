"""Part 5: the field log (Table 1) and its statistics."""
from . import physics
from . import table1 as T1
from .book import BLUE, BOLD, TITLE, GREY, RED, ref, cidx, col

STATS_LAB = {
    "en": dict(n="Count", mean="Mean", sd="Std. deviation (sample)", min="Min", max="Max",
               range="Range"),
    "de": dict(n="Anzahl", mean="Mittelwert", sd="Standardabweichung (Stichprobe)", min="Minimum",
               max="Maximum", range="Spannweite"),
}


def build(bk, ws, top=1, left=1, lang="en", layout="rows", flags="note", keys=None,
          stats=("n", "mean", "sd", "min", "max"), sd_func="STDEV", mistake=None,
          stat_keys=None, typed=None, id_col=True, title=None, helper_hidden=False,
          imperial_ft=False, filter365=False, typo=None):
    """layout: rows (a launch per row) | paper (three blocks of nine, as printed).
    flags: note (number + note column) | text_helper (text as printed + numeric helper column)
           | dropped (letters dropped) | text_raw (text as printed, used directly: a mistake)."""
    keys = keys or [k for k, _, _ in T1.COLUMNS]
    stat_keys = stat_keys or keys
    lab = T1.GERMAN if lang == "de" else T1.LABEL
    S = STATS_LAB[lang]
    c0 = cidx(left)
    r = top
    bk.put(ws, c0, r, title or ("Table 1. Fall 2015 Launch Data" if lang == "en" else
                                "Tabelle 1. Flugdaten Herbst 2015"), font=TITLE)
    r += 2
    data_ranges = {}      # key -> list of range strings used by the statistics
    if layout == "rows":
        heads = ["Launch" if lang == "en" else "Start Nr."]
        if id_col:
            heads.append("Rocket ID" if lang == "en" else "Raketen-ID")
        colmap = {}
        c = c0 + len(heads)
        for k in keys:
            colmap[k] = c
            heads.append(lab[k])
            c += 1
        note_col = c if flags in ("note",) else None
        if note_col:
            heads.append("Notes" if lang == "en" else "Bemerkungen")
            c += 1
        helper = {}
        if flags == "text_helper":
            for k in keys:
                if any(isinstance(v, str) and T1.number(v) is not None for v in T1.COL[k]):
                    helper[k] = c
                    heads.append(lab[k] + (" numeric" if lang == "en" else " (Zahl)"))
                    c += 1
        for i, h in enumerate(heads):
            bk.put(ws, c0 + i, r, h, font=BOLD)
        hr = r
        r += 1
        r1 = r
        for i in range(27):
            bk.put(ws, c0, r, i + 1)
            if id_col:
                bk.put(ws, c0 + 1, r, T1.IDS[i])
            notes = []
            for k in keys:
                v = T1.COL[k][i]
                if typo and typo[0] == k and typo[1] == i:
                    v = typo[2]
                if isinstance(v, str):
                    x, flag = T1.split_flag(v)
                    if flags == "note":
                        if x is None:
                            bk.put(ws, colmap[k], r, v)          # "?" or "n/a" stays as text
                        else:
                            bk.put(ws, colmap[k], r, x)
                            notes.append(f"{lab[k].split(' (')[0]}: {flag}")
                    elif flags == "dropped":
                        bk.put(ws, colmap[k], r, x if x is not None else v)
                    else:  # text_helper, text_raw: as printed
                        bk.put(ws, colmap[k], r, v)
                else:
                    bk.put(ws, colmap[k], r, v)
                if k in helper:
                    src = ref(colmap[k], r, absolute=False)
                    bk.put(ws, helper[k], r,
                           f'=IF(ISNUMBER({src}),{src},IFERROR(VALUE(LEFT({src},FIND(" ",{src})-1)),""))')
            if note_col and notes:
                bk.put(ws, note_col, r, "; ".join(notes))
            if T1.IDS[i] == "W?" and note_col:
                prev = ws.cell(row=r, column=note_col).value
                bk.put(ws, note_col, r, (prev + "; " if prev else "") + "rocket ID unclear")
            r += 1
        r2 = r - 1
        if helper_hidden:
            for k, c in helper.items():
                ws.column_dimensions[col(c)].hidden = True
        for k in keys:
            c = helper.get(k, colmap[k])
            last = r2 - 1 if (mistake == "range_short" and k in ("apogee", "thrust_time")) else r2
            data_ranges[k] = f"{ref(c, r1)}:{ref(c, last)}"
        # statistics under the table
        r += 1
        stat_row = {}
        bk.put(ws, c0, r - 0, "Statistics" if lang == "en" else "Statistik", font=BOLD)
        r += 1
        for s in stats:
            bk.put(ws, c0, r, S[s], font=BOLD)
            stat_row[s] = r
            r += 1
        for k in stat_keys:
            c = colmap[k]
            for s in stats:
                rr = stat_row[s]
                f = stat_formula(s, data_ranges[k], sd_func, mistake, k)
                if typed and (k, s) in typed:
                    f = typed[(k, s)]
                bk.put(ws, c, rr, f, fmt="0.000")
                record(bk, ws, k, s, c, rr)
        end_row = r
    else:  # the paper's layout: three blocks of nine launches, quantities as rows
        rows_per_block = 2 + len(keys)
        blocks = []
        for b in range(3):
            br = r + b * (rows_per_block + 1)
            bk.put(ws, c0, br, "Model Rocket ID" if lang == "en" else "Raketen-ID", font=BOLD)
            bk.put(ws, c0, br + 1, "Launch Sequence" if lang == "en" else "Start Nr.", font=BOLD)
            for j in range(9):
                i = b * 9 + j
                bk.put(ws, c0 + 1 + j, br, T1.IDS[i], font=BOLD)
                bk.put(ws, c0 + 1 + j, br + 1, i + 1)
            rowmap = {}
            for q, k in enumerate(keys):
                rr = br + 2 + q
                rowmap[k] = rr
                bk.put(ws, c0, rr, lab[k])
                for j in range(9):
                    v = T1.COL[k][b * 9 + j]
                    if isinstance(v, str) and flags == "dropped":
                        x, _ = T1.split_flag(v)
                        v = x if x is not None else v
                    bk.put(ws, c0 + 1 + j, rr, v)
            blocks.append(rowmap)
        end_row = r + 3 * (rows_per_block + 1)
        # statistics to the right of the first block, one row per quantity
        sc = c0 + 11
        hdr = r
        bk.put(ws, sc, hdr, "Quantity" if lang == "en" else "Größe", font=BOLD)
        for i, s in enumerate(stats):
            bk.put(ws, sc + 1 + i, hdr, S[s], font=BOLD)
        for q, k in enumerate(stat_keys):
            rr = hdr + 1 + q
            bk.put(ws, sc, rr, lab[k])
            parts = []
            for b, rowmap in enumerate(blocks):
                last = 9
                if mistake == "range_short" and b == 2 and k in ("apogee", "thrust_time"):
                    last = 8
                parts.append(f"{ref(c0 + 1, rowmap[k])}:{ref(c0 + last, rowmap[k])}")
            rng = ",".join(parts)
            data_ranges[k] = rng
            for i, s in enumerate(stats):
                f = stat_formula(s, rng, sd_func, mistake, k)
                bk.put(ws, sc + 1 + i, rr, f, fmt="0.000")
                record(bk, ws, k, s, sc + 1 + i, rr)
    # expected and what the file gives
    exp = physics.fieldlog_stats(T1.numbers("apogee"), T1.numbers("thrust_time"))
    gives = dict(exp)
    ap = T1.numbers("apogee")
    bt = T1.numbers("thrust_time")
    if mistake == "population_sd":
        gives.update(apogee_sd=physics.population_sd(ap), burn_sd=physics.population_sd(bt))
    elif mistake == "range_short":
        gives.update(physics.fieldlog_stats(ap[:-1], bt[:-1]))
    elif mistake == "typo":
        ap2 = list(ap)
        vals = [T1.number(v) for v in T1.COL[typo[0]]]
        col_nums = [x for x in vals if x is not None]
        vals[typo[1]] = typo[2]
        new = [x for x in vals if x is not None]
        if typo[0] == "apogee":
            gives.update(apogee_mean=physics.mean(new), apogee_sd=physics.sample_sd(new))
        else:
            gives.update(burn_mean=physics.mean(new), burn_sd=physics.sample_sd(new))
    elif mistake == "text_raw":
        apn = [v for v in T1.COL["apogee"] if not isinstance(v, str)]
        gives.update(apogee_mean=physics.mean(apn), apogee_sd=physics.sample_sd(apn), n_apogee=len(apn))
    return dict(expected=exp, gives=gives, ranges=data_ranges, end_row=end_row)


def stat_formula(s, rng, sd_func, mistake, key):
    if s == "n":
        return f"=COUNT({rng})"
    if s == "mean":
        return f"=AVERAGE({rng})"
    if s == "sd":
        fn = sd_func
        if mistake == "population_sd":
            fn = "_xlfn.STDEV.P" if sd_func.startswith("_xlfn") else "STDEVP"
        return f"={fn}({rng})"
    if s == "min":
        return f"=MIN({rng})"
    if s == "max":
        return f"=MAX({rng})"
    if s == "range":
        return f"=MAX({rng})-MIN({rng})"
    raise ValueError(s)


def record(bk, ws, key, stat, c, r):
    names = {("apogee", "mean"): "apogee_mean_m", ("apogee", "sd"): "apogee_sd_m",
             ("thrust_time", "mean"): "burn_mean_s", ("thrust_time", "sd"): "burn_sd_s"}
    if (key, stat) in names:
        bk.result("fieldlog", names[(key, stat)], ws, c, r)
