"""Lazy re-exports of a package's public names (PEP 562), so that importing a package stays light.

A package's ``__init__`` names each public name and the submodule that defines it; the
submodule is imported when the name is first asked for, and the value is then kept in the
package's namespace. The command line starts without numpy, scipy or xarray this way
(``tests/cli/test_startup.py``).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any


def lazy_exports(package: str, exports: Mapping[str, str],
                 namespace: dict) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """The ``__getattr__`` and ``__dir__`` of a package that re-exports names lazily.

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    exports : Mapping[str, str]
        Public name -> the submodule (relative to the package) that defines it.
    namespace : dict
        The package's ``globals()``: a name, once imported, is stored there.

    Returns
    -------
    __getattr__ : callable
        name -> value, importing the submodule on first use; AttributeError for a name not in
        ``exports``.
    __dir__ : callable
        The package's names, the exported ones included.
    """

    def __getattr__(name: str) -> Any:
        try:
            module = exports[name]
        except KeyError:
            raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        value = getattr(importlib.import_module(f"{package}.{module}"), name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted({*namespace, *exports})

    return __getattr__, __dir__
