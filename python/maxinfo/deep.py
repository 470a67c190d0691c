"""maxinfo.deep: train SAC, MaxInfoSAC and eps-MaxInfoSAC runs and read their folders.

train(config, out) runs one seed of a `maxinfo deep train` config in C++ (the networks stay
C++) and returns the run folder; load_run(folder) reads any `maxinfo deep train` folder into
numpy arrays. Importing this module loads libtorch (about a second).
"""
import os as _os

import numpy as _np

from . import _maxinfo

try:
    from . import _deep
except ImportError as _e:  # built with -DMAXINFO_WITH_DEEP=OFF
    _deep = None
    _why = str(_e)

__all__ = ["train", "load_run", "default_config", "list_environments"]


def _need_deep():
    if _deep is None:
        raise RuntimeError("maxinfo.deep is not built (this maxinfo was configured with "
                           "-DMAXINFO_WITH_DEEP=OFF): " + _why)
    return _deep


def train(config=None, out=None, *, force=False, threads=1):
    """Trains one seed of config (a dict or a YAML path) into the folder out; returns its path.

    Raises ValueError (the CLI's message) on bad keys or values, or when out holds files and
    force is False. Ctrl-C stops the run at the next step and raises KeyboardInterrupt.
    """
    if out is None:
        raise ValueError("out: give the run folder to write")
    return _need_deep().train(config, str(out), force=force, threads=threads)


def default_config():
    """Every key of a deep run's config with its default, as a dict."""
    return _need_deep().default_config()


def list_environments():
    """The registered task names."""
    return _need_deep().list_environments()


def _read_csv(path):
    # The CLI's reader: an empty file or a row with a field missing (a truncated line) raises
    # ValueError naming the file and line.
    header, body = _maxinfo.read_csv(path)
    out = {}
    for j, name in enumerate(header):
        column = [r[j] for r in body]
        try:
            out[name] = _np.array([float(v) if v != "" else _np.nan for v in column])
        except ValueError:
            out[name] = _np.array(column)
    return out


def load_run(folder):
    """A run folder as dicts of numpy columns: train, eval, episodes (and states), plus config.

    Works on the folders of maxinfo.deep.train and of `maxinfo deep train`; one file missing
    gives an empty dict; a folder without config.yaml, or a CSV the CLI would refuse (a
    truncated row), raises ValueError.
    """
    folder = _os.fspath(folder)
    config = _os.path.join(folder, "config.yaml")
    if not _os.path.exists(config):
        raise ValueError(f"'{folder}' has no config.yaml: is it a deep run folder?")
    run = {"config": _maxinfo.load_yaml(config)}
    for name in ("train", "eval", "episodes", "states", "coverage"):
        path = _os.path.join(folder, name + ".csv")
        run[name] = _read_csv(path) if _os.path.exists(path) else {}
    return run
