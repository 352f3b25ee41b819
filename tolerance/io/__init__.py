"""Input and output files: reading points (``_readers.py``, with the decimal text format in
``_text.py``) and writing output files safely (``_outputs.py``).

Reading (also in the :mod:`tolerance` namespace)
    read_points, load_example, example_names, LoadedPoints, PlaneProjection
Writing (docs/cli.md, "Output files")
    Outputs, write_file, UsageError
"""

import importlib

__all__ = ["read_points", "load_example", "example_names", "LoadedPoints", "PlaneProjection",
           "Outputs", "UsageError", "write_file"]

# imported on first use (PEP 562): the CLI's parser needs UsageError only when it is raised
_FROM = {name: "._readers" for name in __all__[:5]}
_FROM.update({name: "._outputs" for name in __all__[5:]})


def __getattr__(name):
    module = _FROM.get(name)
    if module is None:
        raise AttributeError(f"module 'tolerance.io' has no attribute {name!r}")
    value = getattr(importlib.import_module(module, __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
