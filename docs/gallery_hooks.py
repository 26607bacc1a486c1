"""sphinx-gallery hooks of the docs build (named in ``conf.py`` by their dotted path)."""

import builtins
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def example_file(gallery_conf, fname, when):
    """Give the running example the ``__file__`` that ``python examples/NN_topic.py`` gives it.

    sphinx-gallery runs examples without ``__file__``, and examples 08 and 12 find their data
    files from it. A name missing from a module's globals is looked up in builtins, so it is set
    there for the run and removed after.
    """
    if when == "before":
        builtins.__file__ = str(EXAMPLES / fname)
    elif hasattr(builtins, "__file__"):
        del builtins.__file__
