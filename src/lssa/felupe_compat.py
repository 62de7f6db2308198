"""felupe across the versions lssa supports: the one place where they differ.

lssa's FE uses felupe's public API only (``felupe.*`` names without a leading underscore, as
its documentation lists them). Two of its differences between 11.3 and 12.x reach lssa:

* felupe 12 gave :func:`felupe.newtonraphson` an absolute tolerance ``atol`` and passes it, with a
  reference norm, to the convergence check; felupe 11 has neither. lssa's check
  (:class:`lssa.fem.plugins.Convergence`) is its own and takes both as ignored keywords; on felupe 12
  ``atol = 0`` spares the estimate of round-off that felupe would otherwise make every iteration
  for a check that does not use it (:func:`newton_options`).
* felupe 12 no longer has ``felupe.Hyperelastic``, and its tensortrax models do not import
  (:func:`tensortrax_models_work`): code exported for felupe names them where both versions
  have them, and falls back to lssa's own material where they do not work.

Everything else lssa calls (regions, fields, :class:`felupe.SolidBodyPressure`, ``Step``, ``Job``,
:class:`felupe.CutbackPlugin` (with the same ``factor``, ``max_cutbacks`` and ``growth``,
default 2: an increment grows back by 2 after each converged one, within its substep), the
dispatch of a plugin's hooks by their names (so lssa's plugins need not subclass
:class:`felupe.Plugin`), ``felupe.tools.fun``/``jac``, ``felupe.solve``, the items'
``assemble``/``results``) is the same in both.
"""

from __future__ import annotations

import functools
import re
from importlib import metadata

from .errors import InputError

__all__ = [
    "SUPPORTED",
    "TENSORTRAX_HYPERELASTIC",
    "TENSORTRAX_MODELS",
    "check_felupe",
    "felupe_problem",
    "felupe_untested",
    "felupe_version",
    "newton_options",
    "tensortrax_models_work",
]

#: The lowest felupe the FE runs on (11.2 and before lack what it uses), and the first major it
#: has not been tested on (12.x is; 13 does not exist yet and may change the Newton solver's
#: interface again, as 12 did): a newer felupe runs, with a warning (:func:`felupe_untested`).
SUPPORTED = ((11, 3), (13, 0))


def _supported_text() -> str:
    (lo_major, lo_minor), _ = SUPPORTED
    return f"felupe >= {lo_major}.{lo_minor}"


def felupe_version() -> str | None:
    """The installed felupe's version, or None where it is not installed (read from the package's
    metadata, without importing it)."""
    try:
        return metadata.version("felupe")
    except metadata.PackageNotFoundError:
        return None


def _release(version: str) -> tuple[int, int]:
    m = re.match(r"(\d+)(?:\.(\d+))?", version)
    return (int(m.group(1)), int(m.group(2) or 0)) if m else (0, 0)


def felupe_problem() -> str | None:
    """Why the FE cannot run with the installed felupe (missing, or older than
    :data:`SUPPORTED`'s lowest), or None where it can."""
    version = felupe_version()
    if version is None:
        return "felupe is not installed"
    if _release(version) < SUPPORTED[0]:
        return f"felupe {version} is installed; the FE model supports {_supported_text()}"
    return None


def felupe_untested() -> str | None:
    """A warning where the installed felupe is newer than the majors lssa is tested on, else None."""
    version = felupe_version()
    (lo_major, lo_minor), (hi_major, _) = SUPPORTED
    if version is None or _release(version) < SUPPORTED[1]:
        return None
    return (
        f"felupe {version} is newer than the versions lssa's FE is tested on ({lo_major}.{lo_minor} to "
        f"{hi_major - 1}.x): check its results against a tested felupe"
    )


def check_felupe() -> str:
    """The installed felupe's version, if the FE supports it.

    Raises
    ------
    InputError
        One line naming the installed and the supported versions (the CLI's exit code 2), or
        saying how to install felupe where it is missing.
    """
    problem = felupe_problem()
    if problem is not None:
        raise InputError(f"the FE model needs felupe ({problem}): pip install 'lssa[fem]'")
    return felupe_version()


@functools.cache
def newton_options() -> dict:
    """Keywords for :func:`felupe.newtonraphson` (and ``Job.evaluate``) that only some versions
    take: ``{"atol": 0.0}`` where felupe has the absolute tolerance (12), else none."""
    import inspect

    import felupe

    return {"atol": 0.0} if "atol" in inspect.signature(felupe.newtonraphson).parameters else {}


#: How code names felupe's tensortrax hyperelastic models (the same on felupe 11 and 12).
TENSORTRAX_HYPERELASTIC = "felupe.constitution.tensortrax.Hyperelastic"
TENSORTRAX_MODELS = "felupe.constitution.tensortrax.models.hyperelastic"


def tensortrax_models_work() -> bool:
    """Whether felupe's tensortrax hyperelastic models import in the installed versions
    (:data:`TENSORTRAX_HYPERELASTIC`, :data:`TENSORTRAX_MODELS`).

    False where felupe or tensortrax is missing, or where felupe's module does not import: felupe
    12.3's needs ``tensortrax.math.no_variation``, which no release of tensortrax (0.25-0.29) has.
    """
    try:
        from felupe.constitution import tensortrax as tt

        return callable(tt.Hyperelastic) and hasattr(tt.models.hyperelastic, "mooney_rivlin")
    except (ImportError, AttributeError):
        return False
