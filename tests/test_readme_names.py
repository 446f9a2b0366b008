"""Every ``models.X`` and ``app.X`` the README names exists, and its Python example runs."""

from __future__ import annotations

import importlib
import re
from pathlib import Path

import numpy as np
import pytest

README = (Path(__file__).resolve().parents[1] / "README.md").read_text(encoding="utf-8")
NAMES = sorted(set(re.findall(r"\b(?:models|app)(?:\.[A-Za-z_]\w*)+", README)))


def resolve(dotted: str) -> object:
    """The object ``dotted`` names: the longest importable module, then attributes."""
    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj: object = importlib.import_module(".".join(parts[:cut]))
        except ModuleNotFoundError:
            continue
        for attr in parts[cut:]:
            obj = getattr(obj, attr)
        return obj
    raise ModuleNotFoundError(dotted)


def test_the_readme_names_things() -> None:
    assert {"models.evaluate", "models.forward_dynamics", "models.derive"} <= set(NAMES)


@pytest.mark.parametrize("dotted", NAMES)
def test_each_name_in_the_readme_exists(dotted: str) -> None:
    assert resolve(dotted) is not None


def test_the_readme_python_example_runs() -> None:
    """The "From Python" block, with Q, Qd, Qdd of shape (N, 4) as it says."""
    block = README.split("## From Python", 1)[1].split("```python", 1)[1].split("```", 1)[0]
    rng = np.random.default_rng(0)
    scope: dict[str, object] = {
        "Q": rng.uniform(-1, 1, (5, 4)) * [1, 1, 0.1, 1],
        "Qd": rng.uniform(-1, 1, (5, 4)),
        "Qdd": rng.uniform(-1, 1, (5, 4)),
    }
    exec(compile(block, "README.md", "exec"), scope)  # the README's own code, not user text
    assert scope["r"]["A04"].shape == (4, 4)  # type: ignore[index]
    assert scope["batch"]["tau"].shape == (5, 4)  # type: ignore[index]


def test_models_offers_forward_dynamics_at_the_top() -> None:
    import models
    from models.numeric import dynamics

    assert models.forward_dynamics is dynamics.forward_dynamics
    assert models.forward_dynamics_batch is dynamics.forward_dynamics_batch
    qdd = models.forward_dynamics([0.0, 0.5, 0.1, 0.0], [0.0] * 4, [0.0] * 4)
    assert qdd.shape == (4,)
    assert qdd[2] == pytest.approx(9.81, rel=1e-3)  # the quill falls at g, alone on its axis
