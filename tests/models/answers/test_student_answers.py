"""Student answers, as students write them, with the verdict or refusal each must get.

The expected results are written from a derivation by hand, not from the checker:

* ⁰A₄ = [[c124, s124, 0, a1 c1 + a2 c12], [s124, −c124, 0, a1 s1 + a2 s12],
  [0, 0, −1, d4 − d3], [0, 0, 0, 1]];
* ω₄/₀ = (θ̇1 + θ̇2 + θ̇4) z₀; V_E = (−a1 s1 θ̇1 − a2 s12 (θ̇1 + θ̇2),
  a1 c1 θ̇1 + a2 c12 (θ̇1 + θ̇2), −ḋ3); det ²J = a1 a2 s2 = −det ⁰J;
* 2T₁ = m1 lG1² θ̇1², 2T₂ = m2 [(a1² + lG2² + 2 a1 lG2 c2) θ̇1² + lG2² θ̇2²
  + 2 (lG2² + a1 lG2 c2) θ̇1 θ̇2], 2T₃ = m3 [(a1² + a2² + 2 a1 a2 c2) θ̇1² + a2² θ̇2² + ḋ3²
  + 2 (a2² + a1 a2 c2) θ̇1 θ̇2], 2T₄ = I4 (θ̇1 + θ̇2 + θ̇4)²;
* H12 = m2 (lG2² + a1 lG2 c2) + m3 (a2² + a1 a2 c2) + I4, H22 = m2 lG2² + m3 a2² + I4,
  H33 = m3, H14 = H24 = H44 = I4;
* V = −m3 g d3 (up to a constant), G = (0, 0, −m3 g, 0);
* B12 = −a1 s2 (m2 lG2 + m3 a2) = −B21, C112 = 2 B12; τ1 = H11 θ̈1 + H12 θ̈2 + H14 θ̈4
  + B12 θ̇2² + C112 θ̇1 θ̇2, τ2 = H21 θ̈1 + H22 θ̈2 + H24 θ̈4 + B21 θ̇1², τ3 = m3 d̈3 − m3 g,
  τ4 = I4 (θ̈1 + θ̈2 + θ̈4).

Each row: the result, the text, and ``right`` (with the first hint, if any), ``wrong``
with the first hint, or ``invalid`` with the kind of refusal.
"""

from __future__ import annotations

import time
from collections import Counter

import pytest

from models.answers import answer_check as ac
from models.answers.notation import NotationError

R, W, X = "right", "wrong", "invalid"
TO_COMPUTE = "course_term_to_compute"

# The full expansion of 2T, as pasted from a sheet (about 360 characters).
TWO_T = (
    "m1*lG1^2*th1d^2 + m2*a1^2*th1d^2 + m2*lG2^2*th1d^2 + 2*m2*a1*lG2*c2*th1d^2"
    " + m2*lG2^2*th2d^2 + 2*m2*lG2^2*th1d*th2d + 2*m2*a1*lG2*c2*th1d*th2d"
    " + m3*a1^2*th1d^2 + m3*a2^2*th1d^2 + 2*m3*a1*a2*c2*th1d^2 + m3*a2^2*th2d^2"
    " + m3*d3d^2 + 2*m3*a2^2*th1d*th2d + 2*m3*a1*a2*c2*th1d*th2d + I4*th1d^2"
    " + I4*th2d^2 + I4*th4d^2 + 2*I4*th1d*th2d + 2*I4*th1d*th4d + 2*I4*th2d*th4d"
)
# The same with spaces around *, as some students type (about 480 characters).
TWO_T_SPACED = TWO_T.replace("*", " * ")
# The same in LaTeX, as copied from notes (about 510 characters).
TWO_T_LATEX = (
    r"m_1 l_{G_1}^{2} \dot{\theta}_1^{2} + m_2 \left[a_1^{2} + l_{G_2}^{2}"
    r" + 2 a_1 l_{G_2} \cos\theta_2\right] \dot{\theta}_1^{2} + m_2 l_{G_2}^{2}"
    r" \dot{\theta}_2^{2} + 2 m_2 \left(l_{G_2}^{2} + a_1 l_{G_2} c_{2}\right)"
    r" \dot{\theta}_1 \dot{\theta}_2 + m_3 \left[a_1^{2} + a_2^{2} + 2 a_1 a_2 c_2\right]"
    r" \dot{\theta}_1^{2} + m_3 a_2^{2} \dot{\theta}_2^{2} + m_3 \dot{d}_3^{2}"
    r" + 2 m_3 \left(a_2^{2} + a_1 a_2 c_2\right) \dot{\theta}_1 \dot{\theta}_2"
    r" + I_4 \left(\dot{\theta}_1 + \dot{\theta}_2 + \dot{\theta}_4\right)^{2}"
)

ANSWERS: list[tuple[str, str, str, str | None]] = [
    # --- 1b: ⁰A₄ -----------------------------------------------------------------------------
    ("A04[0,3]", "a1*c1 + a2*c12", R, None),
    ("A04[0,3]", "a1 c1 + a2 c12", R, None),  # implicit products
    ("A04[0,3]", "a1c1 + a2c12", X, "glued_names"),  # names run together: refused, with a fix
    ("A04[0,3]", r"a_1 \cos\theta_1 + a_2 \cos(\theta_1 + \theta_2)", R, None),
    ("A04[0,3]", "a1*cos(q1) + a2*cos(q1 + q2)", R, None),
    ("A04[0,3]", "a1*c1 + a2*(c1*c2 - s1*s2)", R, None),
    ("A04[0,3]", "a1*c1 + a2*c21", R, None),  # c21 = cos(θ2 + θ1)
    ("A04[0,3]", "a1*c1 - a2*c12", W, "sign_terms"),
    ("A04[0,3]", "a1*c1", W, "missing_terms"),
    ("A04[0,3]", "a1*s1 + a2*s12", W, "sin_cos"),
    ("A04[0,3]", "a1*c2 + a2*c12", W, "wrong_variable"),
    ("A04[0,3]", "a1 + a2", W, "missing_variable"),  # the q = 0 check is not the model
    ("A04[0,3]", "a1*c1 + a2*c12 + th3", R, "theta3_zero"),
    ("A04[1,3]", "a1 s1 + a2 s12", R, None),
    ("A04[1,3]", "a1*sin(theta_1) + a2*sin(theta_1 + theta_2)", R, None),
    ("A04[0,0]", "c124", R, None),
    ("A04[0,0]", "cos(θ1 + θ2 + θ4)", R, None),
    ("A04[0,0]", "c12*c4 - s12*s4", R, "simplify_further"),
    ("A04[0,0]", "c12", W, "missing_variable"),
    ("A04[1,1]", "-c124", R, None),
    ("A04[1,1]", "c124", W, "sign"),
    ("A04[0,1]", "s124", R, None),
    ("A04[2,2]", "-1", R, None),
    ("A04[2,3]", "d4 - d3", R, None),
    ("A04[2,3]", "-(d_3 - d_4)", R, None),
    ("A04[2,3]", "d3 - d4", W, "sign"),
    ("A04[2,3]", "d4 + d3", W, "sign_terms"),
    # Powers of functions (right; 1b asks for the simplest form, 1, so it says so).
    ("A04[3,3]", "cos²(θ1) + sin²(θ1)", R, "simplify_further"),
    ("A04[3,3]", "cos^2(th1) + sin^2(th1)", R, "simplify_further"),
    ("A04[3,3]", "sin²θ2 + cos²θ2", R, "simplify_further"),
    ("A04[3,3]", "sin θ2^2 + cos θ2^2", X, "ambiguous_function_power"),
    ("A04[0,2]", "0", R, None),
    # --- 2a: ω₄/₀ and V_E -----------------------------------------------------------------
    ("omega_4[2]", "th1d + th2d + th4d", R, None),
    ("omega_4[2]", "θ̇1 + θ̇2 + θ̇4", R, None),
    ("omega_4[2]", "θ1' + θ2' + θ4'", R, None),  # primes
    ("omega_4[2]", "θ1′ + θ2′ + θ4′", R, None),
    ("omega_4[2]", "theta1_dot + theta2_dot + theta4_dot", R, None),
    ("omega_4[2]", "thetadot1 + thd2 + t4d", R, None),
    ("omega_4[2]", "q1d + q2d + q4d", R, None),
    ("omega_4[2]", r"\dot{\theta}_1 + \dot{\theta}_2 + \dot{\theta}_4", R, None),
    ("omega_4[2]", r"\dot\theta_1 + \dot{\theta_2} + \dot{\theta}_{4}", R, None),
    ("omega_4[2]", "theta_1 + theta_2 + theta_4", W, "wrong_variables"),  # q for q̇
    ("omega_4[2]", "th1d + th2d - th4d", W, "sign_terms"),
    ("omega_4[2]", "th1d + th2d + d3d + th4d", W, "extra_terms"),
    ("omega_4[2]", "th1d + th2d + th3d + th4d", R, "theta3_constant"),  # θ̇3 is 0 (said)
    ("omega_4[0]", "0", R, None),
    ("v_E[0]", "-a1*s1*th1d - a2*s12*(th1d + th2d)", R, None),
    ("v_E[0]", "-(a1 s1 + a2 s12) θ̇1 - a2 s12 θ̇2", R, None),
    ("v_E[0]", "-a1 s1 θ1' - a2 s12 [θ1' + θ2']", R, None),
    ("v_E[0]", "-a1*s1*th1d - a2*s12*th1d", W, "missing_terms"),
    ("v_E[1]", "a1 c1 th1d + a2 c12 (th1d + th2d)", R, None),
    ("v_E[2]", "-d3d", R, None),
    ("v_E[2]", "-ḋ3", R, None),
    ("v_E[2]", "-d3'", R, None),
    ("v_E[2]", "-q3d", R, None),
    ("v_E[2]", "-d3_dot", R, None),
    ("v_E[2]", r"-\dot{d}_3", R, None),
    ("v_E[2]", "-d3", W, "wrong_variable"),
    ("v_E[2]", "-th3d", W, "theta3_constant"),  # θ̇3 is 0: ḋ3 meant?
    # --- 2c: det J ----------------------------------------------------------------------------
    ("det_J_R2", "a1*a2*s2", R, None),
    ("det_J_R2", "a1 a2 sin(θ2)", R, None),
    ("det_J_R2", "a1*a2*sin(theta2)", R, None),
    ("det_J_R2", "-a1*a2*s2", W, "other_frame"),  # det ⁰J: the frame is named
    ("det_J_R0", "a1*a2*s2", W, "other_frame"),
    ("det_J_R0", "-a1*a2*s2", R, None),
    ("det_J_R2", "a1*a2*c2", W, "sin_cos"),
    ("det_J_R2", "a1*a2*sqrt(1 - c2^2)", W, "equal_on_range"),  # s2 only for 0 ≤ θ2 ≤ π
    ("det_J_R2", "a1*a2*s2 + 1/1000000", W, "extra_terms"),  # exact, not numeric
    ("det_J_R2", "0,5*a1*a2*s2*2", R, None),  # decimal comma
    ("det_J_R2", "a1*a2*s2*(1,5 - 0,5)", R, None),
    ("det_J_R2", "a1*a2*s2*1, 5", X, "comma"),
    # --- 3a: 2T and H -----------------------------------------------------------------------
    ("2T1", "m1*lG1^2*th1d^2", R, None),
    ("2T1", "m1 lG1² θ̇1²", R, None),
    ("2T1", "m1*l_G1^2*θ1'^2", R, None),
    ("2T1", "m1*lg1^2*theta_1_dot^2", R, None),
    ("2T1", r"m_1 l_{G_1}^{2} \dot{\theta}_1^{2}", R, None),
    ("2T1", r"2 \cdot \frac{1}{2} m_1 l_{G_1}^2 \dot{\theta}_1^2", R, None),
    ("2T1", "m1*lG1*th1d^2", W, "missing_square"),
    ("2T1", "m1*lG1^2*th1d", W, "missing_square"),
    ("2T1", "2*m1*lG1^2*th1d^2", W, "factor"),  # an extra 2 (not "a forgotten 2")
    ("2T1", "m1*lG1^2*th1d^2/2", W, "factor"),  # T1, not 2T1
    ("2T1", "0,5*m1*lG1^2*th1d^2", W, "factor"),
    ("2T1", "1/2 m1 lG1^2 th1d^2", W, "factor"),  # read (1/2)·m1·…
    ("2T1", "1/2m1*lG1^2*th1d^2", X, "ambiguous_division"),
    ("2T1", "m1*lG1^2*th1^2", W, "wrong_variable"),
    (
        "2T2",
        "m2*[a1^2 + lG2^2 + 2*a1*lG2*c2]*th1d^2 + m2*lG2^2*th2d^2"
        " + 2*m2*[lG2^2 + a1*lG2*c2]*th1d*th2d",
        R,
        None,
    ),  # square brackets, as printed
    (
        "2T2",
        "m2 (a1² + lG2² + 2a1 lG2 c2) θ̇1² + m2 lG2² θ̇2² + 2m2 (lG2² + a1 lG2 c2) θ̇1 θ̇2",
        R,
        None,
    ),
    ("2T2", "m2*(a1^2 + lG2^2 + 2*a1*lG2*c2)*th1d^2 + m2*lG2^2*th2d^2", W, "missing_terms"),
    (
        "2T2",
        "m2*(a1^2 + lG2 + 2*a1*lG2*c2)*th1d^2 + m2*lG2^2*th2d^2"
        " + 2*m2*(lG2^2 + a1*lG2*c2)*th1d*th2d",
        W,
        "power_terms",
    ),
    (
        "2T3",
        "m3*(a1^2 + a2^2 + 2*a1*a2*c2)*th1d^2 + m3*a2^2*th2d^2 + m3*d3d^2"
        " + 2*m3*(a2^2 + a1*a2*c2)*th1d*th2d",
        R,
        None,
    ),
    (
        "2T3",
        "m3*(a1^2 + a2^2 + 2*a1*a2*c2)*th1d^2 + m3*a2^2*th2d^2 + m3*d3^2"
        " + 2*m3*(a2^2 + a1*a2*c2)*th1d*th2d",
        W,
        "wrong_variable",
    ),  # the printed erratum
    (
        "2T3",
        "m3 [(a1 + a2 c2)² + (a2 s2)²] θ̇1² + m3 a2² θ̇2² + m3 ḋ3² + 2 m3 (a2² + a1 a2 c2) θ̇1 θ̇2",
        R,
        None,
    ),  # an unusual equivalent form
    ("2T4", "I4*(th1d + th2d + th4d)^2", R, None),
    ("2T4", "I4 (θ1' + θ2' + θ4')²", R, None),
    (
        "2T4",
        "I_4 \\left(\\dot{\\theta}_1 + \\dot{\\theta}_2 + \\dot{\\theta}_4\\right)^{2}",
        R,
        None,
    ),
    ("2T4", "I4*(th1d^2 + th2d^2 + th4d^2)", W, "missing_terms"),
    ("2T", TWO_T, R, None),
    ("2T", TWO_T_SPACED, R, None),
    ("2T", TWO_T_LATEX, R, None),
    ("2T", TWO_T.replace("+ m3*d3d^2", "+ m3*d3^2"), W, "wrong_variable"),
    ("H[0,1]", "m2*(lG2^2 + a1*lG2*c2) + m3*(a2^2 + a1*a2*c2) + I4", R, None),
    ("H[1,0]", "m2 lG2² + m3 a2² + a1 c2 (m2 lG2 + m3 a2) + I4", R, None),
    ("H[1,1]", "m2*lG2^2 + m3*a2^2 + I4", R, None),
    ("H[1,1]", "m2*lG2^2 + m3*a2^2", W, "missing_terms"),
    ("H[2,2]", "m3", R, None),
    ("H[0,3]", "I4", R, None),
    ("H[0,2]", "m3", W, "should_be_zero"),
    ("H[0,0]", "H11", X, "course_term_elsewhere"),
    # --- 2b: ⁰J entry by entry (row 6: ω_z; column 3: the prismatic joint, V_E = −ḋ3 z₀) ---
    ("J_R0[5,0]", "1", R, None),
    ("J_R0[5,2]", "0", R, None),
    ("J_R0[2,2]", "-1", R, None),
    ("J_R0[2,2]", "1", W, "sign"),
    # --- 3b: V and G -------------------------------------------------------------------------
    ("V", "-m3*g*d3", R, None),
    ("V", "-m3*g*d3 + 5", R, "up_to_constant"),
    ("V", "m3*g*(d4 - d3)", R, "up_to_constant"),  # a constant that is not a number
    ("V", "-m3 g d3 + m1 g d4", R, "up_to_constant"),
    ("V", "m3*g*d3", W, "sign"),
    ("V", "-m3*g*(d3 + th1)", W, "extra_terms"),  # θ1 is no constant
    ("G[2]", "-m3*g", R, None),
    ("G[2]", "-g m3", R, None),
    ("G[2]", "m3*g", W, "gravity_sign"),  # the convention G = ∂V/∂q, named
    ("G[2]", "0", W, "is_not_zero"),
    ("G[0]", "0", R, None),
    ("G[0]", "m3*g", W, "should_be_zero"),
    # --- 3c: B, C, τ --------------------------------------------------------------------------
    ("B[0,1]", "-a1*s2*(m2*lG2 + m3*a2)", R, None),
    ("B[0,1]", "-a1 s2 (m2 lG2 + m3 a2)", R, None),
    ("B[0,1]", "a1*s2*(m2*lG2 + m3*a2)", W, "sign"),  # the printed B12, which is B21
    ("B[0,1]", "-a1*s2*(m2*lG2 + m3*a2)*th2d^2", W, "coefficient_only"),
    ("B[1,0]", "a1 s2 (m2 lG2 + m3 a2)", R, None),
    ("C[0,0]", "-2a1 s2 (m2 lG2 + m3 a2)", R, None),
    ("C[0,0]", "-2*a1*s2*(m2*lG2 + m3*a2)", R, None),
    ("C[0,0]", "2a1 s2 (m2 lG2 + m3 a2)", W, "sign"),  # the printed C112
    ("C[0,0]", "-a1*s2*(m2*lG2 + m3*a2)", W, "factor"),
    ("C[0,0]", "-2a1 s2(m2 lG2 + m3 a2)", R, None),  # s2(…) is s2 times (…)
    ("C[1,0]", "0", R, None),
    # B and C are what 3(c) asks to compute: a τ that names them is refused.
    ("tau1", "H11*th1dd + H12*th2dd + H14*th4dd + B12*th2d^2 + C112*th1d*th2d", X, TO_COMPUTE),
    ("tau1", "H11 θ1'' + H12 θ2'' + H14 θ4'' + B12 θ2'² + C112 θ1' θ2'", X, TO_COMPUTE),
    ("tau1", "H11*th1dd + H12*th2dd + H14*th4dd + C121*th1d*th2d", X, TO_COMPUTE),
    (
        "tau1",
        "H11*th1dd + H12*th2dd + H14*th4dd - a1*s2*(m2*lG2 + m3*a2)*th2d^2"
        " - 2*a1*s2*(m2*lG2 + m3*a2)*th1d*th2d",
        R,
        None,
    ),
    (
        "tau1",
        "H11*th1dd + H12*th2dd + H14*th4dd + a1*s2*(m2*lG2 + m3*a2)*th2d^2"
        " + 2*a1*s2*(m2*lG2 + m3*a2)*th1d*th2d",
        W,
        "sign_terms",
    ),  # the printed τ1
    (
        "tau1",
        "H11*th1dd + H12*th2dd + H14*th4dd - a1*s2*(m2*lG2 + m3*a2)*th2d^2",
        W,
        "missing_terms",
    ),
    (
        "tau1",
        r"H_{11}\ddot{\theta}_1 + H_{12}\ddot{\theta}_2 + H_{14}\ddot{\theta}_4"
        r" + B_{12}\dot{\theta}_2^2 + C_{112}\dot{\theta}_1\dot{\theta}_2",
        X,
        TO_COMPUTE,
    ),
    ("tau2", "H21*th1dd + H22*th2dd + H24*th4dd + B21*th1d^2", X, TO_COMPUTE),
    ("tau2", "H21 th1dd + H22 th2dd + H24 th4dd + a1 s2 (m2 lG2 + m3 a2) th1d²", R, None),
    ("tau3", "m3*d3dd - m3*g", R, None),
    ("tau3", "H33*d3'' + G3", R, None),
    ("tau3", "m3 (d̈3 - g)", R, None),
    ("tau3", "H33*th3dd - m3*g", W, "theta3_constant"),  # the printed τ3
    ("tau3", "m3*d3dd + m3*g", W, "sign_terms"),
    ("tau4", "I4*(th1dd + th2dd + th4dd)", R, None),
    ("tau4", "H41 θ̈1 + H42 θ̈2 + H44 θ̈4", R, None),
    ("tau4", "I4*(th1d + th2d + th4d)", W, "wrong_variables"),  # q̇ for q̈
    # --- refusals a student can read ---------------------------------------------------------
    ("A04[0,3]", "a1*c1 + a2*c12 =", X, "equation"),
    ("A04[0,3]", "x = a1*c1 + a2*c12", X, "equation"),
    ("A04[0,3]", "a1*c1 + a2*c12)", X, "unopened"),
    ("A04[0,3]", "a1*(c1 + a2*c12", X, "unclosed"),
    ("A04[0,3]", "a1*[c1 + a2*c12)", X, "mismatched"),
    ("A04[0,3]", "a1*c1 +", X, "missing_operand"),
    ("A04[0,3]", "a1 2", X, "missing_operator"),
    ("A04[0,3]", "a1*cos(th1, th2)", X, "comma"),
    ("A04[0,3]", "a1*cos^-1(th1)", X, "function_power"),
    ("A04[0,3]", "a1*sin 2θ1", X, "bare_number_argument"),
    ("A04[0,3]", r"a_1 \mathrm{c}_1", X, "unknown_command"),
    ("A04[0,3]", "a1*x1", X, "unknown_name"),
    ("A04[0,3]", "A1*c1", X, "unknown_name"),  # with the suggestion a1
    ("A04[0,3]", "a1*c1 + a2*c12 ; ", X, "unexpected_symbol"),
    ("A04[0,3]", "a1*c1 + a2*c12 # fin", X, "unexpected_symbol"),
    ("2T1", "m1*lG1^2*th1d'''", X, "derivative_order"),
    ("2T1", "m1'*lG1^2*th1d^2", X, "derivative_of_constant"),
    ("2T1", "m1*lG1^2*th5d^2", X, "unknown_joint"),
    ("2T1", "m1*lG1^2*th1d^2**2", X, "ambiguous_power"),
    ("2T1", "m1*lG1^2.5", X, "exponent"),
    ("2T1", "1.2.3*m1", X, "number_format"),
    ("2T1", "m1*lG1^2*th1d^2 a", X, "unknown_name"),
    ("2T1", "()", X, "empty_group"),
    ("2T1", "а1", X, "bad_character"),  # Cyrillic a
    ("2T1", "m1\u200b*lG1", X, "invisible_character"),
    ("2T1", "   ", X, "empty"),
    ("2T1", r"\frac{1}", X, "latex_argument"),
    ("2T1", r"\dot{m_1 + m_2}", X, "latex_argument"),
]


def _outcome(quantity: str, text: str) -> tuple[str, str | None]:
    try:
        _expr, result = ac.check_text(quantity, text)
    except NotationError as exc:
        return X, exc.kind
    return result.verdict, result.hint


@pytest.mark.parametrize(("quantity", "text", "verdict", "hint"), ANSWERS)
def test_student_answer(quantity: str, text: str, verdict: str, hint: str | None) -> None:
    assert _outcome(quantity, text) == (verdict, hint)


def test_the_table_is_large_and_varied() -> None:
    """At least 100 answers, every question, right, wrong and refused ones."""
    assert len(ANSWERS) >= 100
    assert {ac.catalogue()[q].question for q, *_ in ANSWERS} == set(ac.QUESTIONS)
    counts = Counter(verdict for _q, _t, verdict, _h in ANSWERS)
    assert min(counts[R], counts[W], counts[X]) >= 25, counts
    assert len(TWO_T_SPACED) > 450 and len(TWO_T_LATEX) > 500


def test_a_pasted_expansion_is_checked_in_well_under_a_second() -> None:
    """The longest answers of the table, checked in this process (no worker, no limit):
    the 1 s limit of the app is far away (timings printed, not asserted)."""
    for text in (TWO_T, TWO_T_SPACED, TWO_T_LATEX):
        started = time.perf_counter()
        assert _outcome("2T", text) == (R, None)
        print(
            f"\n2T pasted, {len(text)} characters: {(time.perf_counter() - started) * 1000:.0f} ms"
        )


def test_report_forms_read_and_refused() -> None:
    """How many of the table's forms are read and how many refused, and why (printed)."""
    refused = Counter(h for _q, _t, verdict, h in ANSWERS if verdict == X)
    read = sum(1 for *_x, verdict, _h in ANSWERS if verdict != X)
    print(f"\nforms read: {read}, refused: {sum(refused.values())}: {dict(refused)}")
    assert read + sum(refused.values()) == len(ANSWERS)
