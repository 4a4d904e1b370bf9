"""MARCER for Python: command a tabletop robot by voice or text, with trigger-action rules."""

__version__ = "0.1.0"
