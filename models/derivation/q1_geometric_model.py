"""Question 1: Denavit-Hartenberg parameters and the direct geometric model.

1(a) the DH table is :func:`models.derivation.robot.dh_table`; 1(b) the elementary
transforms ``A_i`` (written ``^{i-1}A_i``) and their products ``⁰A₂, ⁰A₃, ⁰A₄``,
simplified so that sums of angles appear as ``c_{12}``, ``s_{124}``…
"""

from __future__ import annotations

from typing import TypeAlias

import sympy as sp

from models.derivation import symbols as s  # noqa: F401  (used by the doctests)
from models.derivation.robot import DHRow, dh_table

#: The arm's frames in R0, ``⁰A₁, ⁰A₂, ⁰A₃, ⁰A₄``, each Matrix shape (4, 4): what
#: :func:`cumulative_transforms` returns, and what questions 2 and 3 read the bodies from.
Frames: TypeAlias = tuple[sp.Matrix, ...]


def rot_z(angle: sp.Expr) -> sp.Matrix:
    """Return the homogeneous rotation about z by ``angle``, Matrix shape (4, 4)."""
    c, si = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[c, -si, 0, 0], [si, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


def rot_x(angle: sp.Expr) -> sp.Matrix:
    """Return the homogeneous rotation about x by ``angle``, Matrix shape (4, 4)."""
    c, si = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[1, 0, 0, 0], [0, c, -si, 0], [0, si, c, 0], [0, 0, 0, 1]])


def trans(x: sp.Expr = 0, y: sp.Expr = 0, z: sp.Expr = 0) -> sp.Matrix:
    """Return the homogeneous translation by (x, y, z), Matrix shape (4, 4)."""
    return sp.Matrix([[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]])


def dh_transform(row: DHRow) -> sp.Matrix:
    """Return the standard DH transform of one row of the table.

    Parameters
    ----------
    row : DHRow
        α, a, θ, d of one joint.

    Returns
    -------
    sympy.Matrix, shape (4, 4)
        ``Rot_z(θ)·Trans_z(d)·Trans_x(a)·Rot_x(α)``.

    Examples
    --------
    >>> dh_transform(DHRow(alpha=sp.pi, a=s.a2, theta=s.theta2, d=0))[:3, :3]
    Matrix([
    [cos(theta_2),  sin(theta_2),  0],
    [sin(theta_2), -cos(theta_2),  0],
    [           0,             0, -1]])
    """
    return rot_z(row.theta) * trans(z=row.d) * trans(x=row.a) * rot_x(row.alpha)


def simplify_angles(m: sp.Matrix) -> sp.Matrix:
    """Simplify each entry of ``m`` so that products of sines and cosines become sums of angles."""
    return m.applyfunc(lambda e: sp.trigsimp(sp.expand_trig(e)))


def elementary_transforms(theta3: sp.Expr = sp.S.Zero) -> tuple[sp.Matrix, ...]:
    """Return the four elementary transforms of the DH table.

    Parameters
    ----------
    theta3 : sympy.Expr
        The constant angle of the prismatic joint (see :func:`models.derivation.robot.dh_table`).

    Returns
    -------
    tuple of 4 sympy.Matrix, shape (4, 4)
        ``⁰A₁, ¹A₂, ²A₃, ³A₄``.
    """
    return tuple(simplify_angles(dh_transform(row)) for row in dh_table(theta3))


def cumulative_transforms(elementary: tuple[sp.Matrix, ...]) -> Frames:
    """Compose the elementary transforms.

    Parameters
    ----------
    elementary : tuple of sympy.Matrix, shape (4, 4)
        ``⁰A₁, ¹A₂, ²A₃, ³A₄``.

    Returns
    -------
    Frames
        ``⁰A₁, ⁰A₂, ⁰A₃, ⁰A₄``, simplified in c_ij / s_ij form.
    """
    products = []
    current = sp.eye(4)
    for a in elementary:
        current = simplify_angles(current * a)
        products.append(current)
    return tuple(products)
