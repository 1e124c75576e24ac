"""Lazy imports of the heavy libraries (open3d, pybullet, pinocchio).

Importing godhs_bt must stay cheap so that the CLI starts fast; modules that
need a heavy library call :func:`require` at the point of use. A missing
library, or one whose system dependency is missing, becomes a
:class:`~godhs_bt.errors.MissingDependencyError` that names the command that
installs it.
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Callable, Mapping
from types import ModuleType
from typing import Any

from godhs_bt.errors import MissingDependencyError

# module -> (pip package, system libraries it loads at import time and the Debian package providing them)
_PACKAGES: dict[str, tuple[str, dict[str, str]]] = {
    "open3d": ("open3d", {"libusb-1.0": "libusb-1.0-0"}),
    "pybullet": ("pybullet", {}),
    "pybullet_data": ("pybullet", {}),
    "pinocchio": ("pin", {}),
    "ollama": ("ollama", {}),
}


def one_blas_thread() -> None:
    """Have numpy's and scipy's OpenBLAS run on one thread, in this process if neither is imported
    yet and in the processes it spawns, unless ``OPENBLAS_NUM_THREADS`` says otherwise.

    The planner's and the sensors' matrices are small (a cloud times a 3 x 3 rotation, 6 x 6 IK
    steps), and OpenBLAS's threads cost more than they share: back-projecting a 320 x 240 capture
    took 23 ms with its threads beside a second worker, 3 ms on one. A search runs its planner on a
    thread of its own, and a benchmark a process per core, which keep the cores busy.
    """
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


def require(module: str) -> ModuleType:
    """Import ``module`` or raise MissingDependencyError with the install command.

    Args:
        module: the importable module name, e.g. ``"open3d"``.

    Returns:
        The imported module.
    """
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        package, system_libs = _PACKAGES.get(module, (module.split(".")[0], {}))
        text = str(exc)
        for lib, debian_package in system_libs.items():
            if lib in text:
                raise MissingDependencyError(
                    module,
                    package,
                    hint=f"its system library {lib} is missing: run `apt-get install {debian_package}`",
                ) from exc
        raise MissingDependencyError(module, package) from exc


def import_target(target: str) -> Any:
    """The object that ``"module:attribute"`` names, imported now (a bare ``"module"``: the module).

    Raises:
        ImportError, AttributeError: as importing or the lookup raise them; callers name the target.
    """
    module_name, _, attribute = target.partition(":")
    module = importlib.import_module(module_name)
    return getattr(module, attribute) if attribute else module


def lazy_exports(namespace: dict[str, Any], exports: Mapping[str, str]) -> Callable[[str], Any]:
    """A module ``__getattr__`` that imports each of a package's exports on first use.

    So that importing the package (and the CLI) stays cheap. Each export is kept in the
    module's namespace once imported, so it is looked up only once.

    Args:
        namespace: the package's ``globals()``.
        exports: name -> ``"module:attribute"``, or ``"module"`` when the attribute has the name.
    """

    def __getattr__(name: str) -> Any:
        target = exports.get(name)
        if target is None:
            raise AttributeError(f"module {namespace['__name__']!r} has no attribute {name!r}")
        value = import_target(target if ":" in target else f"{target}:{name}")
        namespace[name] = value
        return value

    return __getattr__
