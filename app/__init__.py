"""SCARA Lab's application layer: panel values (pure data) → viser GUI, JSON API, CLI.

``app`` does no algebra: it asks :mod:`models` for expressions and numbers.
"""
