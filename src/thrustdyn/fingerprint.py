"""Fingerprint of thrustdyn's source code, part of every stored result's key: editing the code
a result depends on invalidates it."""

from __future__ import annotations

import functools
import hashlib
from pathlib import Path

import thrustdyn


@functools.lru_cache(maxsize=None)
def code_fingerprint(sources: tuple[str, ...] | None = None) -> str:
    """Hash of the package version and of the source files of some parts of thrustdyn.

    Parameters
    ----------
    sources : tuple of str, optional
        Top-level packages or modules of thrustdyn (``"bearing"``, ``"units"`` ...) whose
        ``.py`` files are hashed; None: every source file except the command line (``cli``).

    Returns
    -------
    str
        16 hex digits of SHA-256 over the version, then each file's path relative to the
        package and its bytes, in sorted path order.
    """
    root = Path(thrustdyn.__file__).parent
    if sources is None:
        files = [p for p in root.rglob("*.py") if p.relative_to(root).parts[0] != "cli"]
    else:
        files = []
        for name in sources:
            module = root / f"{name}.py"
            files += [module] if module.is_file() else list((root / name).rglob("*.py"))
    digest = hashlib.sha256(thrustdyn.__version__.encode())
    for path in sorted(set(files)):
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]
