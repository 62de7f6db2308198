"""Provenance: the versions and the design file behind a result, so that a figure can be re-made.

A report's ``results.json`` (its ``"provenance"`` object), the report's last lines and
``lssa --version`` give lssa's version, Python's, those of the packages in :data:`DEPENDENCIES`
(``"not installed"`` for an optional one that is missing) and the SHA-256 of the design file's
bytes: for a shipped design such as ``paper``, of the TOML file shipped with lssa.

Versions are read from the installed distributions' metadata (:func:`importlib.metadata.version`),
never by importing the packages, so that ``lssa --version`` stays as quick as ``lssa --help``.

>>> p = provenance("paper")
>>> p.design_sha256 == file_sha256(shipped_design_file("paper"))
True
>>> list(p.versions)[:3]
['lssa', 'python', 'numpy']
"""

from __future__ import annotations

import hashlib
import os
import platform
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from importlib import metadata, resources
from importlib.resources.abc import Traversable
from pathlib import Path
from types import MappingProxyType
from typing import Any

from . import __version__
from .errors import InputError
from .units import PARSER as UNIT_PARSER

__all__ = [
    "DEPENDENCIES",
    "NOT_INSTALLED",
    "NO_DESIGN_FILE",
    "Provenance",
    "package_versions",
    "file_sha256",
    "shipped_design_file",
    "provenance",
]

#: The packages whose versions a result records, in the order shown (felupe and matplotlib are
#: optional extras: ``fem`` and ``report``).
DEPENDENCIES: tuple[str, ...] = ("numpy", "scipy", "pandas", UNIT_PARSER, "felupe", "matplotlib")
#: The version recorded for a package that is not installed.
NOT_INSTALLED = "not installed"
#: ``design`` and ``design_sha256`` of a result whose design was not given as a file (an
#: :class:`~lssa.model.actuator.Actuator` made in Python): a string, never JSON's null.
NO_DESIGN_FILE = "none (design not read from a file)"


def package_versions(names: Sequence[str] = DEPENDENCIES) -> dict[str, str]:
    """Installed version of each package, from its distribution's metadata (nothing is imported).

    Parameters
    ----------
    names : sequence of str
        Distribution names (default :data:`DEPENDENCIES`).

    Returns
    -------
    dict
        Name -> version string, in the order of `names`; :data:`NOT_INSTALLED` for a package
        that is not installed.
    """
    versions = {}
    for name in names:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = NOT_INSTALLED
    return versions


def file_sha256(path: str | os.PathLike | Traversable) -> str:
    """SHA-256 of a file's bytes, as 64 hexadecimal digits.

    Parameters
    ----------
    path : str, path-like or importlib.resources.abc.Traversable
        The file (a file shipped with lssa may be given as ``importlib.resources.files(...) / name``).

    Raises
    ------
    InputError
        When the file cannot be read (naming it).
    """
    file = Path(path) if isinstance(path, (str, os.PathLike)) else path
    try:
        data = file.read_bytes()
    except OSError as exc:
        raise InputError(f"cannot read the file to hash it ({exc})", where=str(path)) from None
    return hashlib.sha256(data).hexdigest()


def shipped_design_file(name: str) -> Traversable | None:
    """The TOML file of the shipped design `name` (``"paper"``), or None where there is none.

    Parameters
    ----------
    name : str
        The name :func:`lssa.load_actuator` takes for a shipped design.
    """
    wanted = f"{name}.toml"
    return next(
        (file for file in resources.files("lssa.data").iterdir() if file.name == wanted and file.is_file()),
        None,
    )


@dataclass(frozen=True)
class Provenance:
    """What produced a result: the versions, and the design file with its SHA-256.

    Attributes
    ----------
    versions : mapping
        ``lssa``, ``python`` and then each of :data:`DEPENDENCIES` -> version string
        (:data:`NOT_INSTALLED` for a missing package).
    design : str
        The design file as it was named (a path), ``"NAME (shipped: lssa/data/NAME.toml)"`` for a
        shipped design, or :data:`NO_DESIGN_FILE`.
    design_sha256 : str
        SHA-256 of the design file's bytes (64 hex digits), or :data:`NO_DESIGN_FILE`.
    """

    versions: Mapping[str, str]
    design: str = NO_DESIGN_FILE
    design_sha256: str = NO_DESIGN_FILE

    def __post_init__(self) -> None:
        object.__setattr__(self, "versions", MappingProxyType(dict(self.versions)))

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON data: ``{"versions": {...}, "design": ..., "design_sha256": ...}`` (strings only)."""
        return {"versions": dict(self.versions), "design": self.design, "design_sha256": self.design_sha256}

    def lines(self) -> list[str]:
        """One ``name version`` line a package (what ``lssa --version`` prints)."""
        return [f"{name} {version}" for name, version in self.versions.items()]


def provenance(design: str | os.PathLike | None = None) -> Provenance:
    """The provenance of a result made now from `design`.

    Parameters
    ----------
    design : str, path-like or None
        What :func:`lssa.load_actuator` was given: a design file's path (hashed as it is on disk)
        or the name of a shipped design (its shipped TOML file is hashed); None where the design
        was not read from a file.

    Raises
    ------
    InputError
        When `design` names neither a readable file nor a shipped design.
    """
    versions = {"lssa": __version__, "python": platform.python_version(), **package_versions()}
    if design is None:
        return Provenance(versions)
    path = Path(os.fspath(design))
    if path.is_file():  # a file first, as lssa.load_actuator reads it
        return Provenance(versions, str(design), file_sha256(path))
    shipped = shipped_design_file(str(design))
    if shipped is None:
        raise InputError("no such design file, and no shipped design of that name", where=str(design))
    return Provenance(versions, f"{design} (shipped: lssa/data/{design}.toml)", file_sha256(shipped))
