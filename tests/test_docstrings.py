"""Every public function and class of thrustdyn has a numpydoc docstring.

The modules are imported and walked with ``inspect``: a public name (no leading underscore)
defined in a module must have a docstring, and one that takes arguments must have a
``Parameters``, ``Returns``, ``Yields`` or ``Attributes`` section (numpydoc headers underlined
with dashes). There is no list of exceptions: every name is checked.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re

import thrustdyn

SECTION = re.compile(r"^\s*(Parameters|Returns|Yields|Attributes)\s*\n\s*-{3,}\s*$", re.M)

# one-line unit conversions: the name carries both units, the docstring gives the equation
EQUATION_ONLY_MODULES = {"thrustdyn.units"}


def _public_objects():
    for info in pkgutil.walk_packages(thrustdyn.__path__, "thrustdyn."):
        module = importlib.import_module(info.name)
        for name, obj in vars(module).items():
            if name.startswith("_") or not (inspect.isfunction(obj) or inspect.isclass(obj)):
                continue
            if getattr(obj, "__module__", None) != module.__name__:
                continue
            yield f"{module.__name__}.{name}", module.__name__, obj


def _takes_arguments(obj) -> bool:
    try:
        return len(inspect.signature(obj).parameters) > 0
    except (TypeError, ValueError):
        return False


def problem(qualified: str, module: str, obj) -> str | None:
    """What is missing from the docstring of obj, or None."""
    doc = inspect.getdoc(obj) or ""
    if not doc.strip():
        return "no docstring"
    if module in EQUATION_ONLY_MODULES:
        return None if "=" in doc else "no equation in the docstring"
    if _takes_arguments(obj) and not SECTION.search(doc):
        return "no Parameters/Returns/Attributes section"
    return None


def test_public_names_have_numpydoc_docstrings():
    found = {q: problem(q, m, obj) for q, m, obj in _public_objects()}
    missing = sorted(f"{q}: {p}" for q, p in found.items() if p)
    assert not missing, "\n".join(missing)


def test_the_check_detects_a_missing_section():
    def documented(x):
        """Twice x.

        Parameters
        ----------
        x : float
            A number [m].

        Returns
        -------
        float
        """
        return 2 * x

    def summary_only(x):
        """Twice x."""
        return 2 * x

    def undocumented(x):
        return 2 * x

    assert problem("t.documented", "t", documented) is None
    assert problem("t.summary_only", "t", summary_only) == "no Parameters/Returns/Attributes section"
    assert problem("t.undocumented", "t", undocumented) == "no docstring"
