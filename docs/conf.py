"""Sphinx configuration of lssa's documentation (``make docs``; output in ``docs/_build/html``).

Three parts are generated on every build, from the package itself:

- the API reference (``api/generated/``): autosummary, one page per name in ``__all__`` of
  :data:`API_PACKAGES` (templates in ``_templates/autosummary``);
- the command-line reference (``cli/commands/``): one page per command of ``lssa.cli.COMMANDS``,
  written here and rendered by sphinx-click;
- the example gallery (``auto_examples/``): sphinx-gallery runs ``gallery/plot_*.py``, and lists
  on each API page the examples that use it (``api/backreferences/``).

These folders are git-ignored.
"""

from __future__ import annotations

import importlib
import inspect
import os
import re
import types
from pathlib import Path

from sphinx.ext import autosummary

import lssa
from lssa.cli import COMMANDS

HERE = Path(__file__).resolve().parent

os.environ.setdefault("MPLBACKEND", "Agg")  # the gallery's figures are drawn off-screen

project = "lssa"
author = "the lssa authors"
copyright = "lssa authors, BSD-3-Clause"  # noqa: A001 - Sphinx's name
version = release = lssa.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_parser",
    "sphinx_click",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
default_role = "literal"  # `x` in a docstring or a command's help is code
smartquotes = False  # options and quotes as typed: --free, "C=1.5 dm3/(s*bar), b=0.3"
templates_path = ["_templates"]
html_static_path = ["_static"]
exclude_patterns = ["_build", "gallery"]  # gallery/: sphinx-gallery's input; its output is auto_examples/

# -- the theme -------------------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = f"lssa {release}"
html_css_files = ["lssa.css"]
html_theme_options = {
    "navbar_align": "left",
    "show_toc_level": 2,
    "navigation_with_keys": False,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": ["sphinx-version", "theme-version"],
}
html_sidebars = {"index": []}  # the landing page is one column
html_show_sourcelink = False

# -- the user guide (Markdown) ---------------------------------------------------------------------
myst_heading_anchors = 3  # `[text](page.md#a-heading)` links, as GitHub makes them
myst_enable_extensions = ["deflist"]

# -- the API reference -----------------------------------------------------------------------------
#: The packages whose ``__all__`` the reference documents, name by name, with a heading each.
API_PACKAGES = {
    "lssa": "The flat API: designs, the force model, its solvers and results",
    "lssa.units": "Units at the edges",
    "lssa.errors": "Errors and warnings",
    "lssa.materials": "Hyperelastic materials: models, fits, stability, export",
    "lssa.dynamics": "The sleeve in time: valve, chamber, load, hysteresis",
    "lssa.fem": "The finite-element model (felupe)",
    "lssa.report": "The report: its sections, figures and HTML",
    "lssa.design": "Designing a sleeve: design spaces and their constraints",
    "lssa.design.sweep": "Sweeps of a design space to Parquet",
    "lssa.design.tolerance": "Tolerance bands and Sobol sensitivity",
    "lssa.design.optimize": "Constrained multi-objective optimisation (pymoo)",
    "lssa.design.surrogate": "The FE-trained stiffness surrogate",
    "lssa.design.fe_check": "The FE check of chosen designs beside the stiffness they were chosen with",
    "lssa.design.distributed": "Sweeps and FE samples on Dask",
    "lssa.design.explore": "The explorer in the browser (Panel)",
    # modules of the packages without a namespace of their own, that the guide and the gallery use
    "lssa.model.static_load": "The static-load test (Fig. 6) modelled",
    "lssa.identify.compare": "Model against measurement: RMSE, MAE, R²",
    "lssa.identify.calibrate": "Identifying a design's unknowns from tests",
    "lssa.identify.diagnostics": "The pressure area the data imply, and the hypotheses",
    "lssa.io.experiments": "Test data files as experiments",
    "lssa.io.tensile": "Tensile test files for the material fits",
    "lssa.io.daq": "Actuator logs: their steady plateaus",
    "lssa.io.paper": "The paper's published values",
}

autosummary_generate = True
autosummary_ignore_module_all = False  # a package's page lists its __all__ and nothing else
autosummary_imported_members = True
autodoc_typehints = "none"  # numpydoc's Parameters give every type (and its unit)
autodoc_member_order = "groupwise"
autodoc_default_options = {"exclude-members": "__init__, __new__, __post_init__"}

numpydoc_show_class_members = False  # the class template lists members itself
numpydoc_class_members_toctree = False
numpydoc_attributes_as_param_list = True


def _kind(value) -> str:
    if isinstance(value, types.ModuleType):
        return "Modules"
    if inspect.isclass(value):
        return "Exceptions and warnings" if issubclass(value, BaseException) else "Classes"
    if callable(value):
        return "Functions"
    return "Constants"


def _documentable(value) -> bool:
    return isinstance(value, types.ModuleType) or inspect.isclass(value) or inspect.isroutine(value)


def api_groups():
    """Each package's ``__all__`` sorted into kinds (classes, functions, ...), for the templates.

    A name already documented under an earlier package (``lssa.materials.Material`` is
    ``lssa.Material``) gets no second page: the package's page links to the first one.
    Returns the groups, the aliases and a map from each documented object to its page's name.
    """
    order = ["Classes", "Functions", "Exceptions and warnings", "Constants", "Modules"]
    groups, aliases, documented, subclasses = {}, {}, {}, set()
    for package in API_PACKAGES:
        module = importlib.import_module(package)
        kinds: dict[str, list[str]] = {}
        for name in module.__all__:
            value, entry = getattr(module, name), name
            if _documentable(value) and id(value) in documented:
                aliases.setdefault(package, []).append((name, documented[id(value)]))
                continue
            if _documentable(value):
                documented[id(value)] = f"{package}.{name}"
            if inspect.isclass(value) and value.__bases__ != (object,):
                subclasses.add(f"{package}.{name}")
            kinds.setdefault(_kind(value), []).append(entry)
        groups[package] = [
            (kind, sorted(kinds[kind], key=lambda e: e.rsplit(".", 1)[-1].lower()))
            for kind in order
            if kind in kinds
        ]
    return groups, aliases, documented, subclasses


API_GROUPS, API_ALIASES, DOCUMENTED, SUBCLASSES = api_groups()
autosummary_context = {
    "api_groups": API_GROUPS,
    "api_aliases": API_ALIASES,
    "api_titles": API_PACKAGES,
    "api_subclasses": SUBCLASSES,  # classes whose page names their bases (not for a bare `object`)
}

#: Abbreviations whose full stop does not end a docstring's first sentence, the summary
#: autosummary's tables show ("Net force ... (Eq. 14)", not "Net force ... (Eq.").
_ABBREVIATION = re.compile(r"\b(Eqs?|Figs?|Sect|e\.g|i\.e|cf|vs)\.(?=\s)")
_STOP = "\ue000"  # stands for such a full stop while the summary is cut (a private-use character)


def _summary_past_abbreviations(extract):
    def extract_summary(doc, *args, **kwargs):
        kept = [_ABBREVIATION.sub(lambda m: m.group(1) + _STOP, line) for line in doc]
        return extract(kept, *args, **kwargs).replace(_STOP, ".")

    return extract_summary


autosummary.extract_summary = _summary_past_abbreviations(autosummary.extract_summary)


def _lookup(dotted: str):
    """The object a dotted name inside lssa names, or None."""
    parts = dotted.split(".")
    for i in range(len(parts), 0, -1):
        try:
            value = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        for part in parts[i:]:
            value = getattr(value, part, None)
            if value is None:
                return None
        return value
    return None


def documented_name(target: str) -> str | None:
    """Where the reference documents `target`: ``lssa.model.geometry.SleeveGeometry`` is on the page of
    ``lssa.SleeveGeometry`` (a method or attribute of it on the same page), or None."""
    parts = target.split(".")
    if parts[0] != "lssa":
        return None
    for i in range(len(parts), 1, -1):
        value = _lookup(".".join(parts[:i]))
        if value is not None and id(value) in DOCUMENTED:
            return ".".join([DOCUMENTED[id(value)], *parts[i:]])
    return None


def resolve_alias(app, env, node, contnode):
    """A reference to a public object by the path of the module that defines it, resolved to its page."""
    if node.get("refdomain") != "py":
        return None
    target = node.get("reftarget", "")
    candidates = [target]
    if node.get("py:module"):
        candidates.append(f"{node['py:module']}.{target}")
    for candidate in candidates:
        name = documented_name(candidate)
        if name and name != target:
            domain = env.get_domain("py")
            return domain.resolve_xref(
                env, node["refdoc"], app.builder, node["reftype"], name, node, contnode
            )
    return None


# -- the command-line reference --------------------------------------------------------------------
CLI_PAGES = HERE / "cli" / "commands"


#: Outside double backquotes and `code`, the characters reStructuredText would read as markup in a
#: command's help: it is written for a terminal (``*MATERIAL``, ``|alpha|``), not as reST.
_MARKUP = re.compile(r"(``.*?``|`[^`]*`)|([*|])")


def _escape(text: str) -> str:
    return _MARKUP.sub(lambda m: m.group(1) or "\\" + m.group(2), text)


def plain_help(app, ctx, lines):
    """The help text sphinx-click renders, as the terminal shows it (``lines`` changed in place).

    Markup characters are escaped, and a paragraph click keeps verbatim (``\\b``) that introduces
    indented command lines ("Example:") becomes a shell code block.
    """
    out, i = [], 0
    while i < len(lines):
        line = lines[i]
        body = line.lstrip()
        indent = line[: len(line) - len(body)]
        if body.startswith("| "):  # sphinx-click's line block for click's \b paragraphs
            block = []
            while i < len(lines) and lines[i].lstrip().startswith("| "):
                block.append(lines[i].lstrip()[2:])
                i += 1
            head, rest = block[0], block[1:]
            if head.rstrip().endswith(":") and rest and all(r.startswith(" ") for r in rest):
                out += [indent + _escape(head), "", indent + ".. code-block:: shell", ""]
                out += [indent + "   " + r for r in rest] + [""]
            else:
                out += [indent + "| " + _escape(b) for b in block]
            continue
        out.append(line if not body or body.startswith(".. ") else indent + _escape(body))
        i += 1
    lines[:] = out


def write_cli_pages() -> None:
    """One page per command of ``lssa.cli.COMMANDS`` (rendered by sphinx-click), and the index's
    table of them, in the order of ``COMMANDS``; files are rewritten only when they change."""
    CLI_PAGES.mkdir(parents=True, exist_ok=True)
    wanted = {}
    for name, (target, _) in COMMANDS.items():
        wanted[f"{name}.rst"] = f".. _cli-{name}:\n\n.. click:: {target}\n   :prog: lssa {name}\n"
    rows = "".join(
        f"   * - :ref:`lssa {name} <cli-{name}>`\n     - {_escape(summary)}\n"
        for name, (_, summary) in COMMANDS.items()
    )
    wanted["summary.inc"] = (
        ".. list-table::\n   :widths: 1 3\n\n"
        + rows
        + "\n.. toctree::\n   :hidden:\n\n"
        + "".join(f"   commands/{name}\n" for name in COMMANDS)
    )
    for path in CLI_PAGES.iterdir():
        if path.name not in wanted:
            path.unlink()
    for filename, text in wanted.items():
        path = CLI_PAGES / filename
        if not path.exists() or path.read_text(encoding="utf-8") != text:
            path.write_text(text, encoding="utf-8")


write_cli_pages()

# -- the gallery -----------------------------------------------------------------------------------
sphinx_gallery_conf = {
    "examples_dirs": "gallery",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "within_subsection_order": "FileNameSortKey",
    "image_scrapers": ("matplotlib",),
    "reset_modules": ("matplotlib",),
    "remove_config_comments": True,
    "download_all_examples": False,
    "show_memory": False,
    "min_reported_time": 1,
    "doc_module": ("lssa",),
    "backreferences_dir": "api/backreferences",
}


def setup(app):
    app.connect("missing-reference", resolve_alias)
    for event in (
        "sphinx-click-process-description",
        "sphinx-click-process-options",
        "sphinx-click-process-arguments",
    ):
        app.connect(event, plain_help)
