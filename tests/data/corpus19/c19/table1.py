"""Table 1 of the paper (fall 2015, 27 launches), typed from the OCR text.

Each value is kept as printed: a number, or a string when the paper prints a flag
("82 C", "91 S", "11.9 P", "?", "n/a", "W?").
"""

IDS = ["M4", "W8", "W10", "W6", "M1", "W5", "M9", "M13", "M2",
       "M10", "W13", "M12", "M15", "M3", "M5", "W3", "M14", "W9",
       "M7", "W12", "M8", "W10", "W10-R", "W4", "W1", "W2", "W?"]

COLUMNS = [
    # key, English label, printed values
    ("launch_mass", "Launch Mass (kg)",
     ["?", 0.236, 0.246, 0.236, 0.241, 0.241, 0.241, 0.241, 0.231,
      0.236, 0.236, 0.246, 0.236, 0.251, 0.246, 0.236, 0.236, 0.241,
      0.226, 0.241, 0.251, 0.246, 0.245, 0.237, 0.239, 0.236, 0.235]),
    ("apogee", "Apogee (m)",
     [103, 99, 94, 98, 101, 98, "82 C", 93, 98,
      111, 110, 87, 87, 80, "91 S", 113, 93, 91,
      104, 94, 100, 94, 99, 108, 96, 112, 101]),
    ("ejection", "Parachute Ejection (m)",
     [102, 94, 85, 79, 98, 56, 62, 89, 75,
      109, 110, 78, 77, 70, 81, 109, 68, 76,
      103, 87, 93, 85, 96, 106, 89, 108, 77]),
    ("max_speed", "Maximum Speed (m/sec)",
     [39, 37, 38, 38, 38, 38, 38, 37, 39,
      41, 40, 25, 36, 35, 35, 40, 37, 38,
      39, 35, 36, 36, 38, 39, 37, 40, 40]),
    ("descent_speed", "Descent Speed (m/sec)",
     [5, 5, 5, 8, 5, 3, 4, 5, 7,
      5, 4, 13, 6, 5, 6, 5, 4, 6,
      4, 5, 6, 5, 4, 5, 5, 9, 8]),
    ("thrust_time", "Thrust Time (sec)",
     [2.70, 2.25, 2.16, 1.94, 2.10, 2.20, 2.50, 2.50, 1.90,
      2.18, 2.21, 1.79, 1.92, 2.16, 2.13, 2.17, 1.92, 1.88,
      2.21, 2.15, 2.20, 2.16, 2.15, 2.33, 2.18, 2.19, 1.96]),
    ("coast_time", "Coast Time (sec)",
     [3.30, 3.20, 3.10, 3.20, 3.30, 3.10, 2.70, 2.80, 3.10,
      3.40, 3.90, 2.80, 2.90, 2.70, 3.00, 3.30, 3.10, 3.00,
      3.30, 3.10, 3.10, 3.10, 3.00, 3.10, 3.10, 3.40, "?"]),
    ("apogee_to_eject", "Apogee to Eject Time (sec)",
     [0.60, 1.10, 1.50, 2.20, 1.00, "n/a", 2.50, 1.20, 2.50,
      0.70, "n/a", 1.70, 1.70, 1.60, 1.60, 1.10, 2.60, 2.00,
      0.40, 1.30, 1.40, 1.50, 1.10, 0.90, 1.30, 1.00, 2.40]),
    ("total_flight", "Total Flight Time (sec)",
     [24.30, 23.50, 22.20, 16.70, 25.40, 23.20, 20.40, 24.20, 18.30,
      27.50, 29.00, "11.9 P", 19.10, 19.20, 20.00, 27.40, 22.40, 19.80,
      27.60, 24.00, 21.50, 22.20, 26.60, 25.70, 24.70, 18.60, 17.00]),
    ("peak_acc", "Peak Acceleration (G)",
     [6.0, 6.0, 6.3, 6.3, 6.1, 8.4, 6.5, 6.3, 6.8,
      7.0, 6.8, 3.6, 6.5, 5.7, 5.6, 6.8, 6.7, 5.4,
      6.6, 5, 5.6, 6.3, 6.5, 6.1, 6, 6.8, 7]),
    ("avg_acc", "Average Acceleration (G)",
     [2.0, 1.7, 1.8, 2.0, 1.8, 1.7, 1.9, 1.7, 2.0,
      1.9, 1.8, 1.5, 1.9, 1.6, 1.7, 1.9, 2.0, 2.1,
      1.8, 1.7, 1.7, 1.8, 1.8, 1.8, 1.7, 1.9, 2.1]),
]

GERMAN = {
    "launch_mass": "Startmasse (kg)", "apogee": "Gipfelhöhe (m)",
    "ejection": "Fallschirmauswurf (m)", "max_speed": "Höchstgeschwindigkeit (m/s)",
    "descent_speed": "Sinkgeschwindigkeit (m/s)", "thrust_time": "Brenndauer (s)",
    "coast_time": "Freiflugzeit (s)", "apogee_to_eject": "Gipfel bis Auswurf (s)",
    "total_flight": "Gesamtflugzeit (s)", "peak_acc": "Spitzenbeschleunigung (G)",
    "avg_acc": "Mittlere Beschleunigung (G)",
}

COL = {key: vals for key, _, vals in COLUMNS}
LABEL = {key: lab for key, lab, _ in COLUMNS}


def number(v):
    """The numeric part of a printed cell, or None for '?' and 'n/a'."""
    if isinstance(v, (int, float)):
        return float(v)
    head = v.split()[0]
    try:
        return float(head)
    except ValueError:
        return None


def split_flag(v):
    """(number or None, flag text or None) as a team with a note column types it."""
    if isinstance(v, (int, float)):
        return v, None
    parts = v.split()
    try:
        x = float(parts[0])
        x = int(x) if x == int(x) and "." not in parts[0] else x
        return x, " ".join(parts[1:])
    except ValueError:
        return None, v


def numbers(key):
    return [x for x in (number(v) for v in COL[key]) if x is not None]
