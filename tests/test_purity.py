"""guidance/ and autopilot/ stay pure Python + math/numpy (issue 3, house style 4).

They never import jsbsim, the simulator package ``sim``, yaml or matplotlib (checked on the AST
of every .py file under them, so a lazy import inside a function is caught too), and importing
them in a fresh interpreter does not load jsbsim.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PURE_PACKAGES = ("guidance", "autopilot")
FORBIDDEN = ("jsbsim", "sim", "yaml", "matplotlib")


def _modules_imported(tree: ast.AST) -> list[tuple[str, int]]:
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(alias.name, node.lineno) for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.append((node.module, node.lineno))
        elif (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Attribute | ast.Name)
            and getattr(node.func, "attr", getattr(node.func, "id", "")) == "import_module"
            and node.args
            and isinstance(node.args[0], ast.Constant)
            and isinstance(node.args[0].value, str)
        ):
            found.append((node.args[0].value, node.lineno))
    return found


def _pure_files() -> list[Path]:
    files = sorted(p for pkg in PURE_PACKAGES for p in (ROOT / pkg).rglob("*.py"))
    assert files, "no source files found under guidance/ and autopilot/"
    return files


@pytest.mark.parametrize("path", _pure_files(), ids=lambda p: str(p.relative_to(ROOT)))
def test_no_forbidden_imports(path):
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    bad = [
        f"{path.relative_to(ROOT)}:{line} imports {mod}"
        for mod, line in _modules_imported(tree)
        if mod.split(".")[0] in FORBIDDEN
    ]
    assert not bad, "; ".join(bad)


def test_detector_catches_forbidden_imports():
    # the checker itself must be able to fail
    src = "import jsbsim\nfrom sim.plant import X\ndef f():\n    import yaml\n"
    mods = [m for m, _ in _modules_imported(ast.parse(src))]
    assert mods == ["jsbsim", "sim.plant", "yaml"]


def test_importing_guidance_and_autopilot_does_not_load_jsbsim():
    code = (
        "import importlib, pkgutil, sys\n"
        "import guidance, autopilot\n"
        "for pkg in (guidance, autopilot):\n"
        "    for m in pkgutil.walk_packages(pkg.__path__, pkg.__name__ + '.'):\n"
        "        importlib.import_module(m.name)\n"
        "bad = sorted(k for k in sys.modules if k.split('.')[0] in "
        "('jsbsim', 'sim', 'yaml', 'matplotlib'))\n"
        "print(','.join(bad))\n"
    )
    res = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120
    )
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == "", f"loaded: {res.stdout.strip()}"
