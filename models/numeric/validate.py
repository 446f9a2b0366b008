"""Arguments checked once, for every numeric entry point: the joint vectors, the (N, 4)
arrays and the parameters. Each check raises a :class:`~models.errors.FieldError` (a
ValueError) naming the argument.

The common calls take a fast path: four Python floats in a list or tuple, a float64 numpy
array of shape (4,), and a parameter dict already seen (a hit skips the validation, whose
cost was 4× that of the evaluation itself).

>>> vector4([0.0, 1.0, 0.1, 0.0], "q")
(0.0, 1.0, 0.1, 0.0)
>>> vector4([0.0, float("nan"), 0.1, 0.0], "q")
Traceback (most recent call last):
...
models.errors.FieldError: q: every entry must be finite, got nan
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from numbers import Real
from typing import Any, NoReturn

import numpy as np
import numpy.typing as npt

from models.derivation.robot import DEFAULT_PARAMS, PARAMETERS, Parameter
from models.errors import FieldError

__all__ = [
    "PARAM_NAMES",
    "check_param",
    "matrix_n4",
    "missing",
    "param_values",
    "resolve_params",
    "vector4",
]

#: The parameters, in the order the generated code takes them.
PARAM_NAMES: tuple[str, ...] = tuple(PARAMETERS)
_DEFAULT_PARAM_VALUES: tuple[float, ...] = tuple(DEFAULT_PARAMS[n] for n in PARAM_NAMES)
_ZEROS = (0.0, 0.0, 0.0, 0.0)
_FAST_SEQUENCES = (list, tuple)


def vector4(value: Any, name: str) -> tuple[float, float, float, float]:
    """Check a joint vector.

    Parameters
    ----------
    value : array_like or None
        Four real numbers, e.g. [θ1, θ2, d3, θ4].
    name : str
        The argument's name, for the error.

    Returns
    -------
    tuple of 4 floats
        The values (zeros for None).

    Raises
    ------
    FieldError
        Naming ``name``, for a wrong shape, a non-number, NaN or inf.
    """
    if value is None:
        return _ZEROS
    if type(value) is np.ndarray and value.shape == (4,) and value.dtype == np.float64:
        value = value.tolist()
    if type(value) in _FAST_SEQUENCES and len(value) == 4:
        a, b, c, d = value
        if type(a) is float and type(b) is float and type(c) is float and type(d) is float:
            if math.isfinite(a + b + c + d):
                return a, b, c, d
    try:
        a, b, c, d = value
    except (TypeError, ValueError):
        shape = getattr(value, "shape", None)
        raise FieldError(
            f"{name}",
            f"{name}: expected 4 numbers [θ1, θ2, d3, θ4], got "
            f"{'shape ' + str(shape) if shape is not None else type(value).__name__}",
        ) from None
    out = []
    for x in (a, b, c, d):
        if isinstance(x, bool) or not isinstance(x, Real):
            raise FieldError(name, f"{name}: expected numbers, got {type(x).__name__}")
        f = float(x)
        if not math.isfinite(f):
            raise FieldError(name, f"{name}: every entry must be finite, got {f}")
        out.append(f)
    return out[0], out[1], out[2], out[3]


def check_param(name: str, value: Any) -> float:
    """Check one parameter's value against its bounds.

    Parameters
    ----------
    name : str
        A name of :data:`models.derivation.robot.PARAMETERS`.
    value : Any
        Its value (SI).

    Returns
    -------
    float
        The value, within the bounds of its :class:`models.derivation.robot.Parameter`.

    Raises
    ------
    FieldError
        Naming ``params.<name>`` (``params`` for an unknown name).
    """
    spec = PARAMETERS.get(name)
    if spec is None:
        raise FieldError(
            "params", f"params: unknown parameter {name!r}; known: {', '.join(PARAM_NAMES)}"
        )
    field = f"params.{name}"
    if isinstance(value, bool) or not isinstance(value, Real):
        raise FieldError(field, f"{field}: expected a number, got {type(value).__name__}")
    f = float(value)
    reason = _out_of_bounds(spec, f)
    if reason:
        raise FieldError(field, f"{field}: {reason}")
    return f


def _out_of_bounds(spec: Parameter, f: float) -> str:
    """Why ``f`` is not a value of ``spec`` ("" when it is one)."""
    low, high, unit = spec.minimum, spec.maximum, spec.unit
    if not math.isfinite(f):
        return f"must be finite, got {f}"
    if spec.exclusive_minimum and f <= low:
        word = "positive" if low == 0 else f"above {low:g} {unit}"
        return f"must be {word}, got {f:g} {unit}"
    if low == -high and abs(f) > high:
        return f"at most {high:g} {unit} in size, got {f:g}"
    if f < low:
        if low == 0:
            return f"must be zero or positive, got {f:g} {unit}"
        return f"at least {low:g} {unit}, got {f:g}"
    if f > high:
        return f"at most {high:g} {unit}, got {f:g}"
    return ""


def resolve_params(params: Mapping[str, Any] | None) -> dict[str, float]:
    """Return :data:`models.derivation.robot.DEFAULT_PARAMS` overridden by ``params``.

    Raises
    ------
    FieldError
        Naming ``params`` or ``params.<name>`` (see :func:`check_param`).
    """
    if params is None:
        return dict(DEFAULT_PARAMS)
    if not isinstance(params, Mapping):
        raise FieldError(
            "params", f"params: expected a mapping of names to numbers, got {type(params).__name__}"
        )
    out = dict(DEFAULT_PARAMS)
    for name, value in params.items():
        out[str(name)] = check_param(str(name), value)
    return out


#: Parameter dicts already validated: ``tuple(params.items())`` → the values in
#: :data:`PARAM_NAMES` order. A hit skips the validation, the cost of which was 4× that
#: of the evaluation itself. Booleans compare equal to 0 and 1, so a hit is taken only
#: when no value is a bool (those are refused by the validation).
_VALIDATED: dict[tuple[tuple[Any, Any], ...], tuple[float, ...]] = {}
_VALIDATED_MAX = 512


def param_values(params: Mapping[str, Any] | None) -> tuple[float, ...]:
    """Return the parameters' values in :data:`PARAM_NAMES` order, as the generated code takes them.

    Parameters
    ----------
    params : mapping or None
        Overrides of the defaults (SI); a dict already seen is not validated again.

    Returns
    -------
    tuple of float
        Every parameter's value.
    """
    if params is None:
        return _DEFAULT_PARAM_VALUES
    if type(params) is dict:
        try:
            key = tuple(params.items())
            hit = _VALIDATED.get(key)
        except TypeError:  # an unhashable value: the validation says what is wrong
            hit = key = None
        if hit is not None and bool not in map(type, params.values()):
            return hit
    else:
        key = None
    resolved = resolve_params(params)
    values = tuple(resolved[n] for n in PARAM_NAMES)
    if key is not None:
        if len(_VALIDATED) >= _VALIDATED_MAX:
            _VALIDATED.clear()
        _VALIDATED[key] = values
    return values


def missing(name: str) -> NoReturn:
    """Raise a FieldError: the argument ``name`` (a joint vector) is required."""
    raise FieldError(name, f"{name}: required, 4 numbers [θ1, θ2, d3, θ4]")


def matrix_n4(value: Any, name: str, n: int | None) -> npt.NDArray[np.float64]:
    """Check an array of N joint vectors.

    Parameters
    ----------
    value : array_like or None
        Shape (N, 4), finite numbers.
    name : str
        The argument's name, for the error.
    n : int or None
        The number of rows required (that of ``Q``); with None, ``value`` is required.

    Returns
    -------
    ndarray, shape (N, 4)
        The values as floats (zeros when ``value`` is None and ``n`` is given).

    Raises
    ------
    FieldError
        Naming ``name``, for a wrong shape or dtype, a wrong row count, NaN or inf.
    """
    if value is None:
        if n is None:
            raise FieldError(name, f"{name}: required, shape (N, 4)")
        return np.zeros((n, 4))
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError) as exc:
        raise FieldError(name, f"{name}: expected an array of shape (N, 4): {exc}") from None
    if arr.dtype == bool or not (
        np.issubdtype(arr.dtype, np.floating) or np.issubdtype(arr.dtype, np.integer)
    ):
        raise FieldError(name, f"{name}: expected numbers, got dtype {arr.dtype}")
    arr = arr.astype(float, copy=False)
    if arr.ndim != 2 or arr.shape[1] != 4:
        raise FieldError(name, f"{name}: expected shape (N, 4), got {arr.shape}")
    if n is not None and arr.shape[0] != n:
        raise FieldError(name, f"{name}: expected {n} rows like Q, got {arr.shape[0]}")
    if not np.isfinite(arr).all():
        raise FieldError(name, f"{name}: every entry must be finite")
    return arr
