"""The words teams label cells with, as data: English, Spanish, German and French.

Labels are hints: they break ties between inputs their behaviour cannot tell apart (Cd, rho
and the area enter the drag only as their product), name a cell in the report, and find an
input no formula reads. Each pattern is a regular expression over a label's normalised words
(:func:`rocketsheet.grading.locate.normalise`: lower case, accents and Greek letters spelled
out, units in brackets removed), anchored at both ends.
"""

from __future__ import annotations

import re

ROLE_WORDS = {
    "dt": r"delta ?t|dt|time step|time increment|timestep|step( size)?|increment|"
          r"paso( de tiempo)?|incremento( de tiempo)?|intervalo|zeitschritt|schrittweite|"
          r"pas de temps|deltat",
    "burn_time": r"(engine |motor )?(burn|burning|thrust|combustion|burnout)( time| duration)"
                 r"( bt| tb)?|bt|tb|t b|t burn|tiempo de (combustion|quemado)|duracion"
                 r"( del empuje)?|brenn ?(zeit|dauer)|schubdauer|temps de combustion",
    "impulse": r"(total |engine |motor )?impulse( i| it| total)?|i|it|impulso( total)?|"
               r"(gesamt)?impuls|impulsion",
    "thrust": r"(average |avg |mean )?(engine )?thrust( force)?( t| f| ft)?.*|empuje.*|"
              r"(mittlerer )?schub(kraft)?.*|poussee.*",
    "m0": r"(launch|lift ?off|liftoff|initial|starting|start|total|gross|takeoff)( rocket)?"
          r" mass( of model)?( m0| mo| m| mi)?.*|m0|mo|mi|masa (inicial|total)|"
          r"(start|abflug|gesamt)masse.*|masse (initiale|au decollage)",
    "rest": r"mass at rest.*|rest mass|model( mass)?|model \+ engine.*|rocket mass incl.*|"
            r"rocket incl.*|dry mass.*|rocket mass( dry)?|masa (del cohete|en reposo)|"
            r"(leer|ruhe|raketen)masse.*|masse a vide",
    "payload": r"payload( mass)?|altimeter.*|wires \+ payload|carga( util)?|nutzlast.*|"
               r"hohenmesser.*|charge utile",
    "casing": r"(mass of )?engine casing|casing( mass)?|(motor|engine) case|carcasa|"
              r"(motor)?gehause",
    "mp": r"propellant( mass)?( mp)?|mp|fuel( mass)?|masa (del )?propelente|propelente|"
          r"treibstoff(masse)?|treibsatz.*|masse (du )?propergol",
    "mb": r"(burn ?out|final|empty|after burnout|post burn)( rocket)? mass( mb)?|mass after"
          r" burn ?out|mb|masa final|brennschluss ?masse|masse (nach brennschluss|finale)",
    "diameter": r"(body |rocket |tube |body tube )?diameter( d)?|d|dia|diametro|durchmesser|"
                r"diametre",
    "radius": r"radius|r|radio|rayon",
    "area": r"(frontal |cross section(al)? |reference )?area( a)?( of rocket)?|a|area|"
            r"(quer|stirn)?flache|surface",
    "rho": r"(air )?density( rho)?( of air)?|rho|air density rho|rho( of)? air( density)?|air rho|"
           r"densidad( del aire)?|"
           r"(luft)?dichte|masse volumique|rho0",
    "cd": r"(drag )?coefficient( of drag)?( cd| c)?|cd|c|c d|coeficiente de arrastre|"
          r"drag coeff.*|c ?w|cw( wert)?|widerstandsbeiwert|luftwiderstandsbeiwert|"
          r"coefficient de trainee",
    "k": r"k|drag constant|k drag|k = .*|k 1 2 rho cd a",
    "g": r"g|gravity( acceleration)?|gravitational (acceleration|constant)|acceleration"
         r" (of|due to) gravity|gravedad|g value.*|erdbeschleunigung|fallbeschleunigung|"
         r"gravite|schwerebeschleunigung",
}

_COMPILED = {k: re.compile(rf"^(?:{v})$") for k, v in ROLE_WORDS.items()}


def roles_of(words: str) -> list:
    """The roles a label's normalised words name, most specific first."""
    if not words:
        return []
    out = [k for k, rx in _COMPILED.items() if rx.match(words)]
    # a label naming several roles ("c" is Cd or ...): the longer patterns are more specific
    return out


def names(role: str, words: str) -> bool:
    rx = _COMPILED.get(role)
    return bool(rx and words and rx.match(words))
