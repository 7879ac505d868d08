"""pytest's entry to the tests' helper module, tests/support/dspile_checks.py: it puts tests/support on the import
path and hands pytest that module's options (pytest_addoption). Everything else lives there."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), 'support'))
from dspile_checks import pytest_addoption  # noqa: E402,F401  (a hook pytest looks up by name)
