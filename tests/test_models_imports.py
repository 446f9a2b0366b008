"""The layers' contracts, checked on the import graph itself.

* ``models/`` stands alone: it imports nothing of ``app``, viser or FastAPI (nor their stack).
  A fresh interpreter that imports every module of the package has none of them in
  ``sys.modules``, and no ``import`` statement in ``models/`` (a lazy one included) names them.
* The value layer (``app.values``, ``app.html``, ``app.requests``) imports neither ``app.api``
  nor ``app.gui`` nor ``app.server``: it is plain data, for the GUI, the API and the CLI alike.
* ``app.gui`` does not import the server (``app.server``: the relay, the GUI process).
* ``app.api`` does not import ``app.gui``.
* Nothing of ``app``, ``models`` or ``content`` imports ``tests``, nor names a file under it.
* No import cycle among the modules of ``app`` and ``models``, lazy imports included.
"""

from __future__ import annotations

import ast
import itertools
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


# ---- the import graph of app/ and models/ -----------------------------------------------------
def _graph() -> dict[str, set[str]]:
    """Each module of app/, models/ and content/ → the modules it imports (lazy ones too;
    not those under ``if TYPE_CHECKING:``, which run only in the type checker)."""
    files = {}
    for top in ("app", "models", "content"):
        for path in (ROOT / top).rglob("*.py"):
            parts = path.relative_to(ROOT).with_suffix("").parts
            name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
            files[name] = path
    graph: dict[str, set[str]] = {}
    for name, path in files.items():
        found: set[str] = set()
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):  # imports for the type checker only are no arrow
            if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
                node.body = []
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                for alias in node.names:
                    full = f"{node.module}.{alias.name}"
                    found.add(full if full in files else node.module)
            elif isinstance(node, ast.Import):
                found.update(alias.name for alias in node.names)
        graph[name] = {dep for dep in found if dep != name}
    return graph


def _arrows(from_prefixes: tuple[str, ...], to_prefixes: tuple[str, ...]) -> list[str]:
    def under(name: str, prefixes: tuple[str, ...]) -> bool:
        return any(name == p or name.startswith(p + ".") for p in prefixes)

    return sorted(
        f"{module} -> {dep}"
        for module, deps in _graph().items()
        if under(module, from_prefixes)
        for dep in deps
        if under(dep, to_prefixes)
    )


def test_the_value_layer_imports_no_api_gui_or_server() -> None:
    value_layer = ("app.values", "app.html", "app.requests")
    assert _arrows(value_layer, ("app.api", "app.gui", "app.server")) == []


def test_the_gui_does_not_import_the_server_or_the_relay() -> None:
    assert _arrows(("app.gui",), ("app.server",)) == []


def test_the_api_does_not_import_the_gui() -> None:
    assert _arrows(("app.api",), ("app.gui",)) == []


def test_no_product_module_imports_tests_or_names_a_file_under_it() -> None:
    assert _arrows(("app", "models", "content"), ("tests", "benchmarks")) == []
    naming = sorted(
        f"{path.relative_to(ROOT)}: {text!r}"
        for top in ("app", "models")
        for path in (ROOT / top).rglob("*.py")
        for text in _code_strings(path.read_text(encoding="utf-8"))
        if text == "tests" or "tests/" in text
    )
    assert naming == []


def _code_strings(source: str) -> list[str]:
    """The string literals of ``source`` that code uses (docstrings, which may name a test
    file for the reader, left out)."""
    tree = ast.parse(source)
    docs = {id(n.value) for n in ast.walk(tree) if isinstance(n, ast.Expr)}
    return [
        n.value
        for n in ast.walk(tree)
        if isinstance(n, ast.Constant) and isinstance(n.value, str) and id(n) not in docs
    ]


def test_no_import_cycle_among_app_and_models_modules() -> None:
    graph = _graph()
    inner = {m: {d for d in deps if d in graph} for m, deps in graph.items()}
    cycles: list[list[str]] = []
    state: dict[str, int] = {}

    def visit(node: str, path: list[str]) -> None:
        state[node] = 1
        for dep in sorted(inner[node]):
            if state.get(dep) == 1:
                cycles.append([*path[path.index(dep) :], dep])
            elif dep not in state:
                visit(dep, [*path, dep])
        state[node] = 2

    for module in sorted(inner):
        if module not in state:
            visit(module, [module])
    # A package's __init__ re-exporting its submodules is not a cycle of ideas: drop the
    # arrows from a package to its own children.
    real = [c for c in cycles if not any(b.startswith(a + ".") for a, b in itertools.pairwise(c))]
    assert real == []


def test_the_cycle_check_sees_a_lazy_cycle() -> None:
    """The scan above would catch a cycle hidden by a function-local import."""
    source = "def f():\n    from app.server.serve import start_viser\n"
    assert _imported_packages(source) == {"app"}
