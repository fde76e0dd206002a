"""Truck-property errors of any vehicle model: one multiplier per property name.

The inversion's vehicle model is the true vehicle with each *property name* scaled by
one factor (paper §7.3: 10 % sigma per property), e.g. ``suspension_stiffness``
multiplies the stiffness of every suspension of the vehicle, ``body_mass`` the mass
of every body (tractor and trailer alike). Geometry (axle spacing, centre of gravity,
articulation, wheel positions) is never scaled.

=========================  =========  ========  ==================================
property name               quarter    half car  articulated_5axle
=========================  =========  ========  ==================================
``body_mass``               m_b        m_B       tractor and trailer masses
``body_pitch_inertia``      --         I_B       tractor and trailer pitch inertias
``axle_mass``               m_s        m_Gj      every axle or group mass
``suspension_stiffness``    k_b        k_Sj      every suspension
``suspension_damping``      c_b        c_Sj      every suspension
``tyre_stiffness``          k_s        k_Tj      every tyre
``tyre_damping``            --         c_Tj      every tyre
=========================  =========  ========  ==================================

A name the model lacks (``--``) must keep the multiplier 1; a user-defined
``linear`` vehicle has matrices, not named properties, and accepts only 1s.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace

from bdpd import _checks
from bdpd.vehicle.articulated import ArticulatedTruck
from bdpd.vehicle.half_car import HalfCar
from bdpd.vehicle.quarter_car import QuarterCar

SCALED_PROPERTIES: tuple[str, ...] = (
    "body_mass",
    "axle_mass",
    "suspension_stiffness",
    "suspension_damping",
    "tyre_stiffness",
    "body_pitch_inertia",
    "tyre_damping",
)
"""Property names a multiplier may scale (the first five: the quarter car's)."""


def _model_name(vehicle) -> str:
    if isinstance(vehicle, QuarterCar):
        return "quarter_car"
    if isinstance(vehicle, HalfCar):
        return "half_car"
    if isinstance(vehicle, ArticulatedTruck):
        return "articulated_5axle"
    return "linear"


def _times(values: tuple, f: float) -> tuple:
    return tuple(v * f for v in values)


def scaled_vehicle(vehicle, multipliers: Mapping[str, float]):
    """``vehicle`` with each named property multiplied by its factor.

    Parameters
    ----------
    vehicle : QuarterCar, HalfCar, ArticulatedTruck or LinearVehicle
        The true vehicle.
    multipliers : mapping of str to float
        Factor (> 0, dimensionless) per name of :data:`SCALED_PROPERTIES`; missing
        names keep 1.

    Returns
    -------
    A vehicle of the same model (the same object when every factor is 1).

    Raises
    ------
    ValueError
        An unknown name, a factor <= 0, or a factor other than 1 for a property the
        model does not have (naming both).
    """
    unknown = sorted(set(multipliers) - set(SCALED_PROPERTIES))
    if unknown:
        raise ValueError(
            f"unknown vehicle properties {unknown}; allowed: "
            f"{', '.join(SCALED_PROPERTIES)}"
        )
    f = {k: _checks.positive(f"multiplier for {k}", v) for k, v in multipliers.items()}
    active = {k: v for k, v in f.items() if v != 1.0}
    if not active:
        return vehicle
    model = _model_name(vehicle)
    if model == "quarter_car":
        lacking = sorted(set(active) - set(SCALED_PROPERTIES[:5]))
    elif model == "linear":
        lacking = sorted(active)
    else:
        lacking = []
    if lacking:
        what = (
            "a user-defined linear vehicle has matrices, not named properties"
            if model == "linear"
            else f"the {model} has no {', '.join(lacking)}"
        )
        raise ValueError(
            f"multiplier for {', '.join(lacking)} must be 1: {what} (got "
            f"{', '.join(f'{k} = {active[k]:g}' for k in lacking)})"
        )
    if model == "quarter_car":
        return vehicle.scaled(**active)
    if model == "half_car":
        changes = {}
        for name, factor in active.items():
            value = getattr(vehicle, name)
            changes[name] = (
                _times(value, factor) if isinstance(value, tuple) else value * factor
            )
        return replace(vehicle, **changes)
    return _scaled_truck(vehicle, active)


def _scaled_truck(truck: ArticulatedTruck, f: Mapping[str, float]) -> ArticulatedTruck:
    def body(b):
        return replace(
            b,
            mass=b.mass * f.get("body_mass", 1.0),
            pitch_inertia=b.pitch_inertia * f.get("body_pitch_inertia", 1.0),
        )

    suspensions = tuple(
        replace(
            s,
            stiffness=s.stiffness * f.get("suspension_stiffness", 1.0),
            damping=s.damping * f.get("suspension_damping", 1.0),
        )
        for s in truck.suspensions
    )
    axles = tuple(
        replace(a, mass=a.mass * f.get("axle_mass", 1.0)) for a in truck.axles
    )
    return replace(
        truck,
        tractor=body(truck.tractor),
        trailer=body(truck.trailer),
        suspensions=suspensions,
        axles=axles,
        tyre_stiffness=_times(truck.tyre_stiffness, f.get("tyre_stiffness", 1.0)),
        tyre_damping=_times(truck.tyre_damping, f.get("tyre_damping", 1.0)),
    )


__all__ = ["SCALED_PROPERTIES", "scaled_vehicle"]
