"""The Excel functions of the fast engine: one module per category (math, statistics, logic,
lookup, text, information; criteria for SUMIF's and COUNTIF's), each registering its functions
in :mod:`.registry` with the kinds of their arguments (:mod:`rocketsheet.engine.args`);
:mod:`.library` loads them all and finds a function by name."""
