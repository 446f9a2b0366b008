"""``models/`` stands alone: it imports nothing of ``app``, viser or FastAPI (nor their stack).

Two checks: a fresh interpreter that imports every module of the package has none of them in
``sys.modules``; and no ``import`` statement anywhere in ``models/`` (a lazy one inside a
function included) names them.
"""

from __future__ import annotations

import ast
import json
import os
import subprocess
import sys
from pathlib import Path

import models

ROOT = Path(__file__).resolve().parents[1]
MODELS = Path(models.__file__).resolve().parent
#: Top-level packages ``models`` must never import.
FORBIDDEN = ("app", "viser", "fastapi", "starlette", "uvicorn")

_PROBE = """
import importlib, json, pkgutil, sys
import models
names = sorted(m.name for m in pkgutil.walk_packages(models.__path__, "models."))
for name in names:
    importlib.import_module(name)
print(json.dumps({"imported": names, "modules": sorted(sys.modules)}))
"""


def test_importing_every_models_module_loads_no_app_viser_or_fastapi() -> None:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    out = subprocess.run(
        [sys.executable, "-c", _PROBE],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    result = json.loads(out.stdout.splitlines()[-1])
    expected = sorted(_module_names())
    assert result["imported"] == expected
    loaded = {name.split(".")[0] for name in result["modules"]}
    assert loaded.isdisjoint(FORBIDDEN), sorted(loaded & set(FORBIDDEN))


def _module_names() -> list[str]:
    """Every module and subpackage of ``models`` (its files, its subfolders' too)."""
    names = []
    for path in MODELS.rglob("*.py"):
        parts = path.relative_to(MODELS).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        if parts:
            names.append(".".join(("models", *parts)))
    return names


def _imported_packages(source: str) -> set[str]:
    packages: set[str] = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            packages.update(alias.name.split(".")[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            packages.add(node.module.split(".")[0])
    return packages


def test_no_import_statement_in_models_names_app_viser_or_fastapi() -> None:
    offenders = {
        path.name: sorted(_imported_packages(path.read_text(encoding="utf-8")) & set(FORBIDDEN))
        for path in sorted(MODELS.rglob("*.py"))
    }
    assert {name: found for name, found in offenders.items() if found} == {}


def test_the_import_scan_sees_lazy_imports() -> None:
    """The scan above would catch an import hidden in a function."""
    source = "def f():\n    from app.values.panels import numbers\n    import viser.transforms\n"
    assert _imported_packages(source) == {"app", "viser"}
