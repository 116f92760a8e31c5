"""Part 3: the Fehskens-Malewicki closed form (appendix)."""
import math

from . import physics
from .book import BLUE, BOLD, TITLE, GREY, ref, cidx, qsheet

SHOWN = dict(vb="vb = sqrt((F - m g)/k) * tanh(tb/m * sqrt(k (F - m g)))",
             yb="yb = m/k * ln(cosh(tb/m * sqrt(k (F - m g))))",
             yc="yc = mb/(2k) * ln(k vb^2/(mb g) + 1)",
             tc="tc = sqrt(mb/(g k)) * atan(vb * sqrt(k/(g mb)))")

LAB = {
    "en": dict(title="Fehskens-Malewicki equations (method 3)", mo="Launch mass mo",
               mp="Propellant mass mp", I="Total impulse I", tb="Burn time tb", d="Diameter",
               rho="Air density rho", cd="Drag coefficient Cd", g="g", m="Average thrusting mass m = mo - mp/2",
               mb="Burnout mass mb = mo - mp", A="Frontal area A", k="k = 1/2 rho Cd A",
               F="Average thrust F = I/tb", q="q = sqrt(k(F - m g))", vb="Burnout velocity vb",
               yb="Burnout altitude yb", yc="Coast altitude yc", tc="Coast time tc",
               ap="Apogee = yb + yc", tap="Time to apogee = tb + tc"),
    "de": dict(title="Fehskens-Malewicki-Gleichungen (Methode 3)", mo="Startmasse mo",
               mp="Treibstoffmasse mp", I="Gesamtimpuls I", tb="Brenndauer tb", d="Durchmesser",
               rho="Luftdichte rho", cd="Widerstandsbeiwert Cd", g="Erdbeschleunigung g",
               m="Mittlere Masse beim Brennen m = mo - mp/2", mb="Brennschlussmasse mb = mo - mp",
               A="Stirnfläche A", k="k = 1/2 rho Cd A", F="Mittlerer Schub F = I/tb",
               q="q = Wurzel(k(F - m g))", vb="Brennschlussgeschwindigkeit vb",
               yb="Brennschlusshöhe yb", yc="Freiflughöhe yc", tc="Freiflugzeit tc",
               ap="Gipfelhöhe = yb + yc", tap="Zeit bis Gipfel = tb + tc"),
}


def build(bk, ws, top=1, left=1, lang="en", launch_mass=0.246, prop_mass=0.021, impulse=17.0,
          burn_time=1.65, diameter=0.051, rho=1.22, cd=0.95, g=9.81, links=None,
          style="steps", mistake=None, typed=None, units="SI", let=False, show_formulas=True,
          names=None, area_input=None):
    """links: role -> formula text (e.g. "=Numerical!$B$8") for inputs taken from elsewhere."""
    L = LAB[lang]
    cL, cV, cU = cidx(left), cidx(left) + 1, cidx(left) + 2
    r = top
    bk.put(ws, cL, r, L["title"], font=TITLE)
    r += 2
    refs = {}
    links = links or {}
    imp = units == "imperial"
    ulen = "ft" if imp else "m"
    umass = "slug" if imp else "kg"
    inputs = [("mo", L["mo"], launch_mass, umass, "launch_mass"),
              ("mp", L["mp"], prop_mass, umass, "propellant_mass"),
              ("I", L["I"], impulse, "lbf-s" if imp else "N-s", "impulse"),
              ("tb", L["tb"], burn_time, "s", "burn_time"),
              ("d", L["d"], diameter, ulen, "diameter"),
              ("rho", L["rho"], rho, "slug/ft^3" if imp else "kg/m^3", "rho"),
              ("cd", L["cd"], cd, "", "cd"),
              ("g", L["g"], g, "ft/s^2" if imp else "m/s^2", "g")]
    if area_input is not None:
        inputs[4] = ("A", L["A"], area_input, ulen + "^2", "area")
    for key, lab, val, unit, role in inputs:
        bk.put(ws, cL, r, lab)
        if key in links:
            bk.put(ws, cV, r, links[key])
        else:
            bk.inp(ws, cV, r, "fm." + role, val, unit)
        bk.put(ws, cU, r, unit)
        if names and key in names:
            bk.name(names[key], ws, cV, r)
            refs[key] = names[key]
        else:
            refs[key] = ref(cV, r)
        r += 1
    r += 1
    R = refs
    steps = []
    m_f = f"={R['mo']}-{R['mp']}/2"
    if mistake == "burn_mass_mo":
        m_f = f"={R['mo']}"
    steps.append(("m", L["m"], m_f, umass))
    steps.append(("mb", L["mb"], f"={R['mo']}-{R['mp']}", umass))
    if "A" not in R:
        steps.append(("A", L["A"], f"=PI()*{R['d']}^2/4", ulen + "^2"))
    steps.append(("k", L["k"], "=0.5*" + R["rho"] + "*" + R["cd"] + "*{A}", "kg/m" if not imp else "slug/ft"))
    steps.append(("F", L["F"], f"={R['I']}/{R['tb']}", "lbf" if imp else "N"))
    LN = "LOG" if mistake == "log10" else "LN"
    g_, tb = R["g"], R["tb"]
    coast_mass = "{m}" if mistake == "coast_mass_m" else "{mb}"
    if style == "steps":
        steps.append(("q", L["q"], "=SQRT({k}*({F}-{m}*" + g_ + "))", ""))
        steps.append(("vb", L["vb"], "=SQRT(({F}-{m}*" + g_ + ")/{k})*TANH(" + tb + "/{m}*{q})",
                      "ft/s" if imp else "m/s"))
        steps.append(("yb", L["yb"], "={m}/{k}*" + LN + "(COSH(" + tb + "/{m}*{q}))", ulen))
        steps.append(("yc", L["yc"], "=" + coast_mass + "/(2*{k})*" + LN + "({k}*{vb}^2/(" + coast_mass + "*" + g_ + ")+1)", ulen))
        steps.append(("tc", L["tc"], "=SQRT({mb}/(" + g_ + "*{k}))*ATAN({vb}*SQRT({k}/(" + g_ + "*{mb})))", "s"))
    elif style == "let":
        steps.append(("vb", L["vb"], "=_xlfn.LET(_xlpm.net,{F}-{m}*" + g_ + ",SQRT(_xlpm.net/{k})*TANH(" + tb +
                      "/{m}*SQRT({k}*_xlpm.net)))", "m/s"))
        steps.append(("yb", L["yb"], "=_xlfn.LET(_xlpm.q,SQRT({k}*({F}-{m}*" + g_ + ")),{m}/{k}*LN(COSH(" + tb +
                      "/{m}*_xlpm.q)))", "m"))
        steps.append(("yc", L["yc"], "=_xlfn.LET(_xlpm.kk,{k},_xlpm.mm,{mb},_xlpm.mm/(2*_xlpm.kk)*LN(_xlpm.kk*{vb}^2/(_xlpm.mm*" + g_ + ")+1))", "m"))
        steps.append(("tc", L["tc"], "=SQRT({mb}/(" + g_ + "*{k}))*ATAN({vb}*SQRT({k}/(" + g_ + "*{mb})))", "s"))
    else:  # "long": every result in one formula from the inputs
        steps.append(("vb", L["vb"], "=SQRT(({F}-{m}*" + g_ + ")/{k})*TANH(" + tb + "/{m}*SQRT({k}*({F}-{m}*" + g_ + ")))", "m/s"))
        steps.append(("yb", L["yb"], "={m}/{k}*" + LN + "(COSH(" + tb + "/{m}*SQRT({k}*({F}-{m}*" + g_ + "))))", "m"))
        steps.append(("yc", L["yc"], "=" + coast_mass + "/(2*{k})*" + LN + "({k}*{vb}^2/(" + coast_mass + "*" + g_ + ")+1)", "m"))
        steps.append(("tc", L["tc"], "=SQRT({mb}/(" + g_ + "*{k}))*ATAN({vb}*SQRT({k}/(" + g_ + "*{mb})))", "s"))
    steps.append(("ap", L["ap"], "={yb}+{yc}", ulen))
    steps.append(("tap", L["tap"], "=" + tb + "+{tc}", "s"))
    cells = {"A": R.get("A")}
    for key, lab, f, unit in steps:
        bk.put(ws, cL, r, lab, font=BOLD if key == "ap" else None)
        text = f.format(**cells)
        if typed and key in typed:
            bk.put(ws, cV, r, typed[key], fmt="0.00")
        else:
            bk.put(ws, cV, r, text, fmt="0.0000")
        bk.put(ws, cU, r, unit)
        if show_formulas and key in SHOWN:
            bk.put(ws, cU + 1, r, SHOWN[key], font=GREY)
        cells[key] = ref(cV, r, absolute=False)
        if key == "ap":
            bk.result("fm", "apogee_ft" if imp else "apogee_m", ws, cV, r)
        if key == "tc":
            bk.result("fm", "coast_time_s", ws, cV, r)
        r += 1
    area = diameter if area_input is None else None
    A = math.pi * diameter ** 2 / 4 if area_input is None else area_input
    sol = physics.fehskens_malewicki(launch_mass, prop_mass, impulse, burn_time, rho, cd, A, g)
    gives = sol
    if mistake == "burn_mass_mo":
        gives = physics.fehskens_malewicki(launch_mass, prop_mass, impulse, burn_time, rho, cd, A, g,
                                           burn_mass=launch_mass)
    elif mistake == "log10":
        gives = physics.fehskens_malewicki(launch_mass, prop_mass, impulse, burn_time, rho, cd, A, g,
                                           log=math.log10)
    elif mistake == "coast_mass_m":
        m = launch_mass - prop_mass / 2
        s = physics.fehskens_malewicki(launch_mass, prop_mass, impulse, burn_time, rho, cd, A, g)
        k = s["k"]
        yc = m / (2 * k) * math.log(k * s["vb"] ** 2 / (m * g) + 1)
        gives = dict(s, yc=yc, apogee=s["yb"] + yc)
    return dict(expected=sol, gives=gives, cells=cells, refs=refs)
