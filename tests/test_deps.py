"""Heavy libraries are imported lazily, and a missing one says how to install it."""

from __future__ import annotations

import subprocess
import sys

import pytest

from godhs_bt import deps
from godhs_bt.errors import MissingDependencyError


def test_importing_the_framework_pulls_in_no_heavy_library() -> None:
    code = (
        "import sys, godhs_bt, godhs_bt.cli, godhs_bt.bt.spec, godhs_bt.bt.registry, godhs_bt.bt.runner;"
        "godhs_bt.bt.spec.load_spec(godhs_bt.bt.spec.bundled_trees()['demo.yaml']);"
        "print(sorted(m for m in ('open3d', 'pybullet', 'pinocchio') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_require_imports_what_is_there() -> None:
    assert deps.require("json").dumps([1]) == "[1]"


def test_a_missing_module_names_the_pip_package() -> None:
    with pytest.raises(MissingDependencyError) as info:
        deps.require("no_such_module_godhs")
    assert "pip install no_such_module_godhs" in str(info.value)


def test_a_missing_system_library_names_the_debian_package(monkeypatch: pytest.MonkeyPatch) -> None:
    def fail(name: str) -> None:
        raise ImportError("libusb-1.0.so.0: cannot open shared object file: No such file or directory")

    monkeypatch.setattr(deps.importlib, "import_module", fail)
    with pytest.raises(MissingDependencyError) as info:
        deps.require("open3d")
    assert "pip install open3d" in str(info.value) and "apt-get install libusb-1.0-0" in str(info.value)


def test_the_heavy_libraries_import_on_this_machine() -> None:
    # The set-up installs them; this fails loudly when a system library is missing.
    for module in ("open3d", "pybullet", "pinocchio"):
        assert deps.require(module) is not None


def test_blas_runs_on_one_thread_unless_the_user_says_otherwise(monkeypatch: pytest.MonkeyPatch) -> None:
    import os

    from godhs_bt.deps import one_blas_thread

    monkeypatch.delenv("OPENBLAS_NUM_THREADS", raising=False)
    one_blas_thread()
    assert os.environ["OPENBLAS_NUM_THREADS"] == "1"
    monkeypatch.setenv("OPENBLAS_NUM_THREADS", "4")
    one_blas_thread()
    assert os.environ["OPENBLAS_NUM_THREADS"] == "4"
    # The command line sets it before numpy loads, so that its own OpenBLAS runs on one thread.
    monkeypatch.delenv("OPENBLAS_NUM_THREADS")
    probe = (
        "import os\nfrom godhs_bt import cli\ntry:\n    cli.main(['--version'])\nexcept SystemExit:\n    pass\n"
        "print(os.environ.get('OPENBLAS_NUM_THREADS'))"
    )
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout
    assert out.strip().splitlines()[-1] == "1"
