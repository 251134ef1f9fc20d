"""Hides optional Python packages, so a test sees a machine without them.

With this directory on PYTHONPATH, Python imports this file at start-up
(site.py imports `sitecustomize` if it can find one). Each top-level module
named in STRAPSIM_HIDE_MODULES (comma-separated, e.g. "pandas,numpy") and its
submodules then raise ModuleNotFoundError on import, as on a machine where the
package is not installed, even when it is. Child interpreters inherit the
variables, so the hiding reaches the subprocesses of a test too.
"""
import os
import sys

_HIDDEN = {m.strip() for m in os.environ.get("STRAPSIM_HIDE_MODULES", "").split(",")
           if m.strip()}


class _HideFinder:
    """A meta-path finder, first in sys.meta_path, that refuses the hidden names."""

    @staticmethod
    def find_spec(name, path=None, target=None):
        if name.split(".", 1)[0] in _HIDDEN:
            raise ModuleNotFoundError("No module named %r (hidden by STRAPSIM_HIDE_MODULES)"
                                      % name, name=name)
        return None


if _HIDDEN:
    sys.meta_path.insert(0, _HideFinder)
