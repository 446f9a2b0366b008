"""The error a bad input raises: a ValueError that names its field.

The API answers it with a 422 whose ``loc`` is the field, the CLI with a one-line
message, the GUI with a notice; none of them reads the field back out of the text.

Examples
--------
>>> err = FieldError("params.m1", "params.m1: must be positive, got -1 kg")
>>> err.loc, str(err)
(('params', 'm1'), 'params.m1: must be positive, got -1 kg')
>>> isinstance(err, ValueError)
True
"""

from __future__ import annotations

__all__ = ["FieldError"]


class FieldError(ValueError):
    """A bad input, naming its field.

    Parameters
    ----------
    field : str
        The field, dotted as in the request: ``"q"``, ``"params.m1"``, ``"control.bandwidth"``.
    message : str
        The sentence for a person, which starts with the field's name.
    """

    def __init__(self, field: str, message: str) -> None:
        super().__init__(message)
        self.field = field

    @property
    def loc(self) -> tuple[str, ...]:
        """The field as a path, as in a 422's ``loc`` after ``"body"``."""
        return tuple(self.field.split("."))

    def __reduce__(self) -> tuple[type[FieldError], tuple[str, str]]:
        # Crosses to and from the worker processes whole, field included.
        return (type(self), (self.field, str(self)))
