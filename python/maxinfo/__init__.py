"""maxinfo: exploration by information-gain maximisation (MaxInfoRL), from Python.

A thin module over the C++ core: maxinfo.gp (Gaussian processes), maxinfo.bandits (every
registered policy, step by step or whole experiments), maxinfo.tabular (MDPs from numpy, soft
Bellman solvers, the Theorem 3.1 checks) and maxinfo.deep (train a run folder, read it back;
libtorch is loaded only when maxinfo.deep is imported). Bad input raises ValueError with the
CLI's message. See docs/python.md.
"""
import sys as _sys

from . import _maxinfo
from ._maxinfo import bandits, gp, tabular

__all__ = ["gp", "bandits", "tabular", "deep", "load_yaml"]
__version__ = "0.1.0"

load_yaml = _maxinfo.load_yaml

# `import maxinfo.gp` and `from maxinfo.bandits import make_policy` work like real submodules.
for _name in ("gp", "bandits", "tabular"):
    _sys.modules[__name__ + "." + _name] = getattr(_maxinfo, _name)


def __getattr__(name):
    if name == "deep":  # imported on first use: it loads libtorch
        import importlib

        return importlib.import_module(__name__ + ".deep")
    raise AttributeError(f"module 'maxinfo' has no attribute {name!r}")
