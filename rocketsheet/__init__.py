"""rocketsheet: build, solve and grade the model-rocket apogee spreadsheets of the paper."""

__version__ = "0.1.0"
