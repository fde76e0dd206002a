"""Apparent profile from the vehicle's accelerations (paper §4, Eqs. 8-9).

:func:`apparent_profile` is the quarter car's (below, unchanged);
:func:`apparent_profiles` generalises it to any linear vehicle, one AP per
independently suspended axle and one per rigid axle group (its docstring).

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
Newmark commutes, so this is the Newmark solution of Eq. 9 itself: the trapezoidal
sums and the stroke's three-term recurrence (:func:`oscillator_response`) run as one
compiled loop (:func:`bdpd.vbi.kernels.quarter_car_ap`, a pass's inversion costs
microseconds). It is never a plain double integration of the axle signal.
"""

import functools
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import scipy.signal

from bdpd import _checks
from bdpd.newmark import LTIIntegrator
from bdpd.vehicle import QuarterCar
from bdpd.vehicle.linear import as_linear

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
    from bdpd.vbi.kernels import quarter_car_ap  # lazy: numba

    out = np.empty(ab.size)
    quarter_car_ap(
        np.ascontiguousarray(ab),
        np.ascontiguousarray(aa),
        float(vehicle.body_mass),
        float(vehicle.axle_mass),
        float(vehicle.suspension_damping),
        float(vehicle.suspension_stiffness),
        float(vehicle.tyre_stiffness),
        dt,
        float(ub0),
        float(us0),
        float(vb0),
        float(vs0),
        out,
    )
    return out


def oscillator_response(
    force: np.ndarray,
    *,
    mass: float,
    damping: float,
    stiffness: float,
    dt: float,
    u0: float,
    v0: float,
) -> np.ndarray:
    """Newmark (average acceleration) displacement of a 1-DOF oscillator [m].

    ``m u'' + c u' + k u = force`` from ``u0``, ``v0``: after the first step, the
    scheme (the trapezoidal rule) is the three-term recurrence

        (m + c dt/2 + k dt^2/4) u[n+1] - (2 m - k dt^2/2) u[n]
            + (m - c dt/2 + k dt^2/4) u[n-1] = dt^2/4 (f[n+1] + 2 f[n] + f[n-1]),

    run by :func:`scipy.signal.lfilter`: no eigen-decomposition, so a new vehicle
    model (a truck error per pass) costs a filter, not a set-up.
    """
    n = force.size
    u = np.empty(n)
    u[0] = u0
    if n == 1:
        return u
    a0 = (force[0] - damping * v0 - stiffness * u0) / mass
    s_eff = mass + 0.5 * dt * damping + 0.25 * dt**2 * stiffness
    a1 = (
        force[1]
        - stiffness * (u0 + dt * v0 + 0.25 * dt**2 * a0)
        - damping * (v0 + 0.5 * dt * a0)
    ) / s_eff
    u[1] = u0 + dt * v0 + 0.25 * dt**2 * (a0 + a1)
    if n == 2:
        return u
    a1n = -(2.0 * mass - 0.5 * dt**2 * stiffness) / s_eff
    a2n = (mass - 0.5 * dt * damping + 0.25 * dt**2 * stiffness) / s_eff
    b0n = 0.25 * dt**2 / s_eff
    num, den = [b0n, 2.0 * b0n, b0n], [1.0, a1n, a2n]
    # state of the transposed direct form after samples 0 and 1 (as lfiltic)
    zi = [
        2.0 * b0n * force[1] + b0n * force[0] - a1n * u[1] - a2n * u[0],
        b0n * force[1] - a2n * u[1],
    ]
    u[2:], _ = scipy.signal.lfilter(num, den, force[2:], zi=zi)
    return u


# -- several axles: any linear vehicle ----------------------------------------------


@dataclass(frozen=True, eq=False)
class ApparentProfiles:
    """Apparent profiles of a multi-axle vehicle (one per contact, samples x contacts).

    Attributes
    ----------
    profiles : ndarray (N, contacts)
        AP [m], positive up.
    names : tuple of str
        ``axle<k>`` for an independently suspended axle, ``group<k>-<l>`` for the
        tyres k..l of a rigid axle group (1-based tyre numbers).
    tyres : tuple of tuple of int
        The tyres (0-based) of each contact.
    weights : ndarray (contacts, tyres)
        What each AP estimates: ``AP_c = sum_k weights[c, k] (r_k + w_b,k)``, the
        road plus bridge displacement under the tyres (1 for an independent axle; the
        tyre-stiffness weights ``kt_k / sum kt`` over a group).
    offsets : ndarray (contacts,)
        Where each AP lies [m behind the first axle]: the same weighted mean of its
        tyres' positions.
    time_constants : ndarray (contacts,)
        ``tau_c = sum ct / sum kt`` [s] of each contact's tyres (0 without tyre
        damping).
    filtered : ndarray (N, contacts)
        ``AP + tau AP'`` [m]: with tyre damping, what the accelerations determine
        exactly (``sum_k weights[c, k] (p_k + tau_c p'_k)``, ``p' = r' v + dw/dt + v
        dw/dx``); ``profiles`` then follows by the trapezoidal rule, exact up to the
        rule's error (first order in dt where the contact slope jumps: an axle
        entering the bridge, the kinks of a sampled road). Equal to ``profiles``
        without tyre damping.
    """

    profiles: np.ndarray
    names: tuple
    tyres: tuple
    weights: np.ndarray
    offsets: np.ndarray
    time_constants: np.ndarray
    filtered: np.ndarray


def required_sensors(vehicle) -> tuple[str, ...]:
    """The named model's standard sensors: ``axle<k>`` and ``body_above_axle<k>``.

    Any subset of a vehicle's sensors that determines all its DOF accelerations will
    do (e.g. on the 5-axle truck the body above one tridem wheel is redundant);
    :func:`apparent_profiles` refuses a set that does not.
    """
    return tuple(as_linear(vehicle).sensors)


def _null(a: np.ndarray, tol: float = 1e-10) -> np.ndarray:
    u, s, vt = np.linalg.svd(a)
    rank = int(np.sum(s > tol * max(s[0], 1e-300)))
    return vt[rank:].T


def _rank(a: np.ndarray) -> int:
    s = np.linalg.svd(a, compute_uv=False)
    return int(np.sum(s > 1e-10 * max(s[0], 1e-300))) if s.size else 0


@functools.lru_cache(maxsize=32)
def _model(lin, names: tuple, dt: float):
    """Everything of the inversion that depends on the model, sensors and dt only."""
    n = lin.dofs
    rows = np.array([lin.sensors[s] for s in names])
    if _rank(rows) < n:
        raise ValueError(
            f"the sensors {list(names)} do not determine the {n} DOF accelerations of "
            f"the vehicle ({', '.join(lin.dof_names)}); it needs e.g. all of "
            f"{', '.join(lin.sensors)}"
        )
    m, c, k, t = lin.mass, lin.damping, lin.stiffness, lin.tyre_map
    psi = _null(k)  # rigid modes of the free vehicle
    if psi.size and np.max(np.abs(c @ psi)) > 1e-8 * max(np.max(np.abs(c)), 1.0):
        raise ValueError("damping acts on a rigid mode of the free vehicle")
    rig = psi.T @ t.T  # (rigid modes x tyres): tyre forces -> rigid generalised forces
    if _rank(rig) != _rank(t):
        raise ValueError(
            "the tyre forces' generalised forces are not identifiable from the "
            "accelerations (the free vehicle has too few rigid modes)"
        )
    # generalised contact force g = T^T lambda, lambda solving rig lambda = psi^T M a
    gmap = t.T @ np.linalg.pinv(rig) @ psi.T @ m @ np.linalg.pinv(rows)  # g = gmap y
    flex = _null(psi.T @ m)  # M-orthogonal complement of the rigid modes
    v = np.hstack([psi, flex])
    contacts = []
    for tyres in lin.groups():
        one = np.zeros(lin.axles)
        one[list(tyres)] = 1.0
        xi = np.linalg.lstsq(t, one, rcond=None)[0]  # T xi = 1_G: sum f_G = xi . g
        if np.max(np.abs(t @ xi - one)) > 1e-9:
            raise ValueError(f"the resultant on tyres {tyres} is not identifiable")
        kt, ct = lin.tyre_stiffness[list(tyres)], lin.tyre_damping[list(tyres)]
        if np.any(ct > 0) and np.ptp(ct / kt) > 1e-12 * np.max(ct / kt):
            raise ValueError(
                f"tyre_damping of the axle group {tyres} must be proportional to its "
                "tyre_stiffness (the group's apparent profile needs one time constant)"
            )
        contacts.append((tyres, xi, kt.sum(), ct.sum()))
    integ = None
    if flex.shape[1]:
        integ = LTIIntegrator(
            flex.T @ m @ flex, flex.T @ c @ flex, flex.T @ k @ flex, dt
        )
    return rows, gmap, psi, flex, np.linalg.inv(v), integ, contacts


def apparent_profiles(
    accelerations: Mapping[str, np.ndarray],
    *,
    vehicle,
    dt: float,
    initial_conditions: str | Mapping[str, float] = "true",
    true_state=None,
) -> ApparentProfiles:
    """Apparent profile under every axle of a linear vehicle (Eqs. 8-9 generalised).

    The paper's quarter-car inversion, for any :class:`~bdpd.vehicle.LinearVehicle`:

    1. DOF accelerations ``a`` from the sensors (least squares; several sensors may
       over-determine them).
    2. Road reactions (Eq. 8 generalised): the free vehicle ``M u'' + C u' + K u =
       T^T f`` projected on its rigid modes ``Psi`` (``K Psi = 0``: bounce and pitch
       of each rigid assembly) gives ``Psi^T T^T f = Psi^T M a`` -- momentum and
       angular momentum, no suspension state needed -- and hence the generalised
       contact force ``g = T^T f`` (unique when ``rank(Psi^T T^T) = rank(T)``).
    3. The free vehicle model driven by ``g`` (Eq. 9) with the same Newmark scheme:
       split into its rigid part (the M-weighted mean of the measured accelerations
       integrated by the trapezoidal rule) and its flexible part (an oscillator
       driven by ``g``), a congruence with which Newmark commutes. Never a plain
       double integration of one accelerometer.
    4. For an independently suspended axle k, ``f_k`` is identified and ``AP_k`` solves
       ``kt_k AP_k + ct_k AP_k' = f_k + kt_k z_k + ct_k z_k'`` (``z`` the top of the
       tyre; with ``ct_k = 0`` simply ``AP_k = z_k + f_k / kt_k``, exact; otherwise
       the trapezoidal rule from the initial contact point, exact only up to the
       rule's error: see ``ApparentProfiles.filtered``).

    **Axle groups.** Several tyres on one rigid group (the tridem: 3 tyres, 2 DOFs)
    leave the individual tyre forces unidentifiable: only their resultant (and
    moment) is. What is identifiable, and returned, is one AP per group: the
    tyre-stiffness-weighted mean ``sum kt_k (r_k + w_k) / sum kt_k`` of the profile
    under its tyres, located at the same weighted mean of their positions (for equal
    tyres: the mean under the three wheels, at the middle one). It needs the group's
    tyre damping proportional to its tyre stiffness (else ValueError).

    Parameters
    ----------
    accelerations : mapping
        Sensor name -> readings [m s-2], gravity excluded, positive up, every ``dt``.
        The named models' sensors are ``axle<k>`` (on axle k, or on wheel k of a
        group) and ``body_above_axle<k>`` (on the body above it): all of them, or any
        subset that still determines every DOF acceleration (else ValueError).
    vehicle : any vehicle model
        The model used for the inversion (possibly wrong: paper §7.3).
    dt : float
        Sampling interval [s].
    initial_conditions : {"true", "zero"} or mapping
        ``"true"``: start from ``true_state``; ``"zero"``: from rest at zero (paper
        §7.2); ``{"displacement": du, "velocity": dv}``: the true state plus a rigid
        vertical translation du [m] and velocity dv [m s-1].
    true_state : VehicleState
        DOF displacements and velocities and the contact rates at the first sample
        (:attr:`bdpd.vbi.AxlePassResult.initial_state`); required unless ``"zero"``.

    Returns
    -------
    ApparentProfiles
    """
    lin = as_linear(vehicle)
    if not isinstance(accelerations, Mapping) or not accelerations:
        raise ValueError("accelerations must be a mapping of sensor name -> signal")
    unknown = sorted(set(accelerations) - set(lin.sensors))
    if unknown:
        raise ValueError(
            f"unknown sensors {unknown}; this vehicle has {', '.join(lin.sensors)}"
        )
    names = tuple(s for s in lin.sensors if s in accelerations)
    y = np.stack([_checks.finite_array(s, accelerations[s]) for s in names], axis=1)
    if y.shape[0] < 2:
        raise ValueError("need at least two acceleration samples")
    dt = _checks.positive("dt", dt)
    rows, gmap, psi, flex, vinv, integ, contacts = _model(lin, names, dt)
    na = lin.axles
    u0, v0, pd0 = _initial_state_axles(initial_conditions, true_state, lin)
    g = y @ gmap.T  # generalised contact forces (N, n)
    a = y @ np.linalg.pinv(rows).T
    q0, qd0 = vinv @ u0, vinv @ v0
    nr = psi.shape[1]
    # rigid part: M-projection of the measured accelerations, trapezoidal rule
    m_proj = np.linalg.solve(psi.T @ lin.mass @ psi, psi.T @ lin.mass)
    acc = a @ m_proj.T
    mean_acc = 0.5 * (acc[:-1] + acc[1:])
    vr = np.vstack([qd0[:nr], qd0[:nr] + dt * np.cumsum(mean_acc, axis=0)])
    ur = np.vstack(
        [q0[:nr], q0[:nr] + np.cumsum(dt * vr[:-1] + 0.5 * dt**2 * mean_acc, axis=0)]
    )
    u = ur @ psi.T
    v = vr @ psi.T
    if integ is not None:
        uf, vf, _ = integ.response(g @ flex, q0[nr:], qd0[nr:])
        u += uf @ flex.T
        v += vf @ flex.T
    z, zd = u @ lin.tyre_map.T, v @ lin.tyre_map.T
    kt, ct = lin.tyre_stiffness, lin.tyre_damping
    top = kt * z + ct * zd
    prof, cnames, tyres_all, weights, offsets, taus, filt = [], [], [], [], [], [], []
    for tyres, xi, kc, cc in contacts:
        idx = list(tyres)
        rho = (g @ xi + top[:, idx].sum(axis=1)) / kc
        wts = np.zeros(na)
        wts[idx] = kt[idx] / kc
        filt.append(rho)
        taus.append(cc / kc)
        if cc > 0:
            tau = cc / kc
            kap = dt / (2 * tau)
            alpha, beta = (1 - kap) / (1 + kap), kap / (1 + kap)
            p0 = rho[0] - tau * (wts @ pd0)
            p = np.empty_like(rho)
            p[0] = p0
            p[1:], _ = scipy.signal.lfilter(
                [beta, beta], [1.0, -alpha], rho[1:], zi=[beta * rho[0] + alpha * p0]
            )
            rho = p
        prof.append(rho)
        tyres_all.append(tuple(tyres))
        weights.append(wts)
        offsets.append(float(wts @ lin.axle_spacing))
        k0, k1 = tyres[0] + 1, tyres[-1] + 1
        cnames.append(f"axle{k0}" if len(tyres) == 1 else f"group{k0}-{k1}")
    return ApparentProfiles(
        profiles=np.stack(prof, axis=1),
        names=tuple(cnames),
        tyres=tuple(tyres_all),
        weights=np.array(weights),
        offsets=np.array(offsets),
        time_constants=np.array(taus),
        filtered=np.stack(filt, axis=1),
    )


def _initial_state_axles(initial_conditions, true_state, lin):
    """(u0, v0, contact rates) the multi-axle inversion starts from."""
    n, na = lin.dofs, lin.axles
    if isinstance(initial_conditions, str) and initial_conditions == "zero":
        return np.zeros(n), np.zeros(n), np.zeros(na)
    if not (isinstance(initial_conditions, Mapping) or initial_conditions == "true"):
        raise ValueError(
            f"initial_conditions must be 'true', 'zero' or a mapping with "
            f"'displacement' and/or 'velocity' errors, got {initial_conditions!r}"
        )
    if true_state is None:
        raise ValueError("true_state is required unless initial_conditions='zero'")
    u0 = np.asarray(true_state.displacement, dtype=float).copy()
    v0 = np.asarray(true_state.velocity, dtype=float).copy()
    pd0 = np.asarray(true_state.contact_rate, dtype=float).copy()
    if u0.shape != (n,) or v0.shape != (n,) or pd0.shape != (na,):
        raise ValueError("true_state does not match the vehicle's DOFs and axles")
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
        u0 += du * lin.translation
        v0 += dv * lin.translation
    return u0, v0, pd0
