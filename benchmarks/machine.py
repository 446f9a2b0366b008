"""What the benchmarks print about the machine they ran on."""

from __future__ import annotations

import os
import platform
from collections.abc import Mapping
from pathlib import Path


def cpu_model() -> str:
    """The processor's model name (from /proc/cpuinfo on Linux)."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def usable_cores() -> int:
    """The cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def describe_machine(libraries: Mapping[str, str]) -> dict[str, object]:
    """The machine and the versions a benchmark ran with (``libraries``: name to version),
    and OPENBLAS_CORETYPE when it is set."""
    out: dict[str, object] = {
        "cpu": cpu_model(),
        "cores_logical": os.cpu_count(),
        "cores_usable": usable_cores(),
        "python": platform.python_version(),
        "implementation": platform.python_implementation(),
        **libraries,
        "platform": platform.platform(),
    }
    if "OPENBLAS_CORETYPE" in os.environ:
        out["OPENBLAS_CORETYPE"] = os.environ["OPENBLAS_CORETYPE"]
    return out


def print_machine(described: Mapping[str, object]) -> None:
    """Print :func:`describe_machine`'s description, one line a key."""
    print("== machine")
    for key, value in described.items():
        print(f"{key:>18}: {value}")
