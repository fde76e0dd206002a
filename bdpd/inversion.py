"""Apparent profile from the vehicle's accelerations (paper §4, Eqs. 8-9).

The road reaction on the vehicle follows from the measured accelerations and the
(assumed) masses, ``f_r = m_b a_b + m_s a_s`` (Eq. 8, gravity removed; positive up).
Applied at a massless contact node below the tyre spring of the *free* vehicle model
(Fig. 4, Eq. 9), it drives the model as the road did; the contact node then moves
along the apparent profile ``AP = r + w_b`` (road plus bridge displacement under the
wheel).

Solution with Newmark average acceleration, exactly as for Eq. 9: the massless node
is eliminated (its equation is ``k_s (u_c - u_s) = f_r``), and the free two-mass model
is split into its centre of gravity ``z = (m_b u_b + m_s u_s)/(m_b + m_s)`` — a rigid
body driven by ``f_r``, i.e. the mass-weighted acceleration integrated twice — and
the suspension stroke ``delta = u_b - u_s`` — a damped oscillator driven by
``-m_b f_r / (m_b + m_s)``. The change of coordinates is a congruence, with which
Newmark commutes, so this is the Newmark solution of Eq. 9 itself, with no Python loop
over time. It is never a plain double integration of the axle signal.
"""

from collections.abc import Mapping

import numpy as np

from bdpd import _checks
from bdpd.newmark import LTIIntegrator
from bdpd.vehicle import QuarterCar

INITIAL_CONDITIONS = ("true", "zero")


def _initial_state(
    initial_conditions: str | Mapping[str, float], true_state: tuple[float, ...]
) -> np.ndarray:
    """(u_b, u_s, v_b, v_s) the inversion starts from."""
    if isinstance(initial_conditions, str):
        if initial_conditions == "true":
            return np.array(true_state, dtype=float)
        if initial_conditions == "zero":
            return np.zeros(4)
        raise ValueError(
            f"initial_conditions must be 'true', 'zero' or a mapping with "
            f"'displacement' and/or 'velocity' errors, got {initial_conditions!r}"
        )
    if isinstance(initial_conditions, Mapping):
        unknown = set(initial_conditions) - {"displacement", "velocity"}
        if unknown:
            raise ValueError(
                f"unknown initial-condition keys {sorted(unknown)}; "
                "allowed: displacement, velocity"
            )
        du = _checks.finite(
            "initial displacement error", initial_conditions.get("displacement", 0.0)
        )
        dv = _checks.finite(
            "initial velocity error", initial_conditions.get("velocity", 0.0)
        )
        return np.array(true_state, dtype=float) + np.array([du, du, dv, dv])
    raise ValueError(
        f"initial_conditions must be 'true', 'zero' or a mapping, got {initial_conditions!r}"
    )


def apparent_profile(
    body_acceleration: np.ndarray,
    axle_acceleration: np.ndarray,
    *,
    vehicle: QuarterCar,
    dt: float,
    initial_conditions: str | Mapping[str, float] = "true",
    true_state: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0),
) -> np.ndarray:
    """Back-calculate the apparent profile from measured accelerations.

    Parameters
    ----------
    body_acceleration, axle_acceleration : ndarray
        Measured vertical accelerations of body and axle [m s-2], gravity excluded,
        positive up, sampled every ``dt``.
    vehicle : QuarterCar
        The vehicle model used for the inversion (possibly wrong: paper §7.3).
    dt : float
        Sampling interval [s].
    initial_conditions : {"true", "zero"} or mapping
        ``"true"``: start from ``true_state`` (the measured start state); ``"zero"``:
        start from rest at zero (paper §7.2); a mapping ``{"displacement": du,
        "velocity": dv}`` adds those errors [m, m s-1] to both DOFs of the true state.
    true_state : tuple
        ``(u_body, u_axle, v_body, v_axle)`` at the first sample [m, m s-1].

    Returns
    -------
    ndarray
        Apparent profile AP = r + w_b [m] (paper Eq. 9 contact-node displacement).
    """
    ab = _checks.finite_array("body_acceleration", body_acceleration)
    aa = _checks.finite_array("axle_acceleration", axle_acceleration)
    if ab.shape != aa.shape:
        raise ValueError("body and axle accelerations must have the same length")
    if ab.size < 2:
        raise ValueError("need at least two acceleration samples")
    dt = _checks.positive("dt", dt)
    ub0, us0, vb0, vs0 = _initial_state(initial_conditions, true_state)
    mb, ms = vehicle.body_mass, vehicle.axle_mass
    mt = mb + ms
    f = mb * ab + ms * aa  # road reaction on the vehicle, Eq. 8 [N]

    # centre of gravity: rigid body, Newmark average acceleration = trapezoidal rule
    acc = f / mt
    z0 = (mb * ub0 + ms * us0) / mt
    zd0 = (mb * vb0 + ms * vs0) / mt
    mean_acc = 0.5 * (acc[:-1] + acc[1:])
    vel = np.concatenate([[zd0], zd0 + dt * np.cumsum(mean_acc)])
    z = np.concatenate([[z0], z0 + np.cumsum(dt * vel[:-1] + 0.5 * dt**2 * mean_acc)])

    # suspension stroke: 1-DOF oscillator, mu d'' + c_b d' + k_b d = -(m_b/m_t) f
    mu = mb * ms / mt
    stroke = LTIIntegrator(
        np.array([[mu]]),
        np.array([[vehicle.suspension_damping]]),
        np.array([[vehicle.suspension_stiffness]]),
        dt,
    )
    d, _, _ = stroke.response(
        (-(mb / mt) * f)[:, None], np.array([ub0 - us0]), np.array([vb0 - vs0])
    )
    axle = z - (mb / mt) * d[:, 0]
    return axle + f / vehicle.tyre_stiffness
