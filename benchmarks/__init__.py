"""The benchmarks, each a script run as ``python benchmarks/NAME.py`` from a checkout.

They are not collected by pytest (outside its ``testpaths``): speed is measured here, never
asserted in a test.
"""
