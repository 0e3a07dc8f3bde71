"""Fixtures of the tune tests: fuzzylite's interpreter, as the fuzzylite interop tests find it."""

from tests.fuzzy.test_fuzzylite_interop import fuzzylite_python

__all__ = ["fuzzylite_python"]
