"""Sphinx configuration of the godhs-bt documentation.

Built strictly, as CI builds it: ``sphinx-build -W --keep-going -b html docs build/docs``, so that
a broken link, a missing page or a docstring autodoc cannot read fails the build. Pages are
Markdown (myst-parser); the API pages are made by autodoc from the docstrings (Google style, read
by napoleon). Nothing is fetched while building: no intersphinx, so the build runs offline.
"""

from __future__ import annotations

import functools
import re
from pathlib import Path
from typing import Any

import godhs_bt

project = "godhs-bt"
author = "godhs-bt developers"
copyright = "godhs-bt developers"
release = godhs_bt.__version__
version = release

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.viewcode",
]

source_suffix = {".md": "markdown"}
root_doc = "index"
# A code block without a language is shown as it is written: commands, trees, outputs.
highlight_language = "text"
exclude_patterns = ["_scripts"]

# Markdown: ```{directive} fences, :::{note} blocks, headings as link targets (page.md#heading).
myst_enable_extensions = ["colon_fence", "deflist"]
myst_heading_anchors = 3

# API pages: members in the order of the source, type hints in the signature, a class's
# constructor apart from its name; the summary tables of a package's exports (the exports
# directive below) generate no pages of their own.
autodoc_default_options = {"members": True, "member-order": "bysource", "show-inheritance": True}
autodoc_typehints = "signature"
autodoc_class_signature = "separated"
autosummary_generate = False
napoleon_google_docstring = True
napoleon_numpy_docstring = False
napoleon_attr_annotations = True

# A type in a signature is linked to its class and shown by its name alone.
python_use_unqualified_type_names = True

html_theme = "furo"
html_title = f"godhs-bt {release}"
html_static_path: list[str] = []


def _canonical_name(package: str, name: str) -> str:
    """Where ``package.name`` is defined: ``godhs_bt.Behaviour`` is ``godhs_bt.bt.behaviour.Behaviour``."""
    import importlib
    import sys

    obj = getattr(importlib.import_module(package), name)
    module = getattr(obj, "__module__", None)
    qualname = getattr(obj, "__qualname__", None)
    if isinstance(module, str) and isinstance(qualname, str) and module.startswith(package):
        return f"{module}.{qualname}"
    # A constant has no module of its own: the submodule that holds the same object.
    for module_name, candidate in sorted(sys.modules.items()):
        if module_name.startswith(package + ".") and vars(candidate).get(name) is obj:
            return f"{module_name}.{name}"
    return f"{package}.{name}"


def _is_documented_kind(package: str, name: str) -> bool:
    """A class or a function has a docstring of its own; a constant shows its type's."""
    import importlib
    import inspect

    obj = getattr(importlib.import_module(package), name)
    return inspect.isclass(obj) or inspect.isroutine(obj)


@functools.cache
def _imported_names(module_name: str) -> dict[str, str]:
    """The project's names a module can use in its annotations, each with its full dotted name:
    the classes it defines and what it imports, under ``TYPE_CHECKING`` too."""
    import ast
    import importlib

    module = importlib.import_module(module_name)
    path = getattr(module, "__file__", None)
    if not path or not path.endswith(".py"):
        return {}
    tree = ast.parse(Path(path).read_text(encoding="utf-8"))
    package = module_name if path.endswith("__init__.py") else module_name.rpartition(".")[0]
    names = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*parts, *([node.module] if node.module else [])])
            for alias in node.names:
                names[alias.asname or alias.name] = f"{base}.{alias.name}"
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            names[node.name] = f"{module_name}.{node.name}"
    return {name: full for name, full in names.items() if full.startswith("godhs_bt.")}


def _qualify(text: str | None, module_name: str) -> str | None:
    """Bare names of a signature written in full, so that a name two modules define (the
    capability ``Base`` and the simulator's ``Base``) links to the one this module means."""
    if not text:
        return text
    names = _imported_names(module_name)
    if not names:
        return text
    alternatives = "|".join(map(re.escape, sorted(names, key=len, reverse=True)))
    pattern = re.compile(rf"(?<![\w.])({alternatives})\b")
    return pattern.sub(lambda m: names[m[1]], text)


def _qualify_signature(
    app: Any,
    what: str,
    name: str,
    obj: Any,
    options: Any,
    signature: str | None,
    return_annotation: str | None,
) -> tuple[str | None, str | None]:
    """Sphinx's ``autodoc-process-signature``: the signature with the project's names in full."""
    module_name = getattr(obj, "__module__", None)
    if not isinstance(module_name, str) or not module_name.startswith("godhs_bt"):
        return signature, return_annotation
    return _qualify(signature, module_name), _qualify(return_annotation, module_name)


def setup(app: Any) -> dict[str, Any]:
    """Add the ``exports`` directive: a package's public names (its ``__all__``) in a summary
    table, each linked to the module that defines it, so that the table stays what the package
    exports."""
    import importlib

    from docutils import nodes
    from docutils.statemachine import StringList
    from sphinx.ext.autosummary import Autosummary

    class Exports(Autosummary):
        required_arguments = 1
        has_content = False

        def run(self) -> list[Any]:
            package = self.arguments[0]
            names = [n for n in importlib.import_module(package).__all__ if not n.startswith("__")]
            named = [n for n in names if _is_documented_kind(package, n)]
            constants = [_canonical_name(package, n) for n in names if n not in named]
            self.content = StringList([f"~{_canonical_name(package, n)}" for n in named])
            self.options["nosignatures"] = True
            self.arguments = []
            # The names are given in full; autosummary refuses names under the current module.
            module = self.env.ref_context.pop("py:module", None)
            try:
                table = super().run()
            finally:
                if module is not None:
                    self.env.ref_context["py:module"] = module
            if not constants:
                return table
            paragraph = nodes.paragraph("", "Constants: ")
            for i, constant in enumerate(constants):
                paragraph += nodes.literal(constant, constant)
                paragraph += nodes.Text(", " if i < len(constants) - 1 else ".")
            return [*table, paragraph]

    app.add_directive("exports", Exports)
    app.connect("autodoc-process-signature", _qualify_signature)
    return {"parallel_read_safe": True}
