"""gazesim: a multi-agent imitation simulator with attention analytics."""

__version__ = "0.1.0"
