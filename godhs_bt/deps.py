"""Lazy imports of the heavy libraries (open3d, pybullet, pinocchio).

Importing godhs_bt must stay cheap so that the CLI starts fast; modules that
need a heavy library call :func:`require` at the point of use. A missing
library, or one whose system dependency is missing, becomes a
:class:`~godhs_bt.errors.MissingDependencyError` that names the command that
installs it.
"""

from __future__ import annotations

import importlib
from types import ModuleType

from godhs_bt.errors import MissingDependencyError

# module -> (pip package, system libraries it loads at import time and the Debian package providing them)
_PACKAGES: dict[str, tuple[str, dict[str, str]]] = {
    "open3d": ("open3d", {"libusb-1.0": "libusb-1.0-0"}),
    "pybullet": ("pybullet", {}),
    "pybullet_data": ("pybullet", {}),
    "pinocchio": ("pin", {}),
    "ollama": ("ollama", {}),
}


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
