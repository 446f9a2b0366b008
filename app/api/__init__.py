"""SCARA Lab's JSON API (FastAPI): thin routers over :mod:`app.values.panels`."""
