"""One drive-by measurement: a pass, its apparent profile, and the dataset.

This composes the physics modules for the CLI and the workflow; it adds no physics.
"""

import json
from collections.abc import Mapping

import numpy as np
import xarray as xr

from bdpd import _checks
from bdpd.beam import beam_model, table2_section
from bdpd.damage import SampledStiffness, StiffnessFactor, sinha_crack
from bdpd.dataset import pass_dataset
from bdpd.inversion import apparent_profile
from bdpd.modal import ModalBridge, modal_bridge
from bdpd.road import RoadProfile, SmoothProfile
from bdpd.vbi import Crossing, crossing, simulate_pass
from bdpd.vehicle import QuarterCar


def beam_damage(
    *,
    span: float,
    depth: float = 0.0,
    at: float = 0.7,
    section_depth: float | None = None,
    stiffness: SampledStiffness | None = None,
) -> StiffnessFactor | None:
    """Damage of a beam bridge: a Sinha crack of ``depth`` at ``at`` L, or a field.

    ``stiffness`` (a sampled EI(x)/EI0 field) and a crack ``depth > 0`` are exclusive.
    """
    depth = _checks.in_range("damage depth", depth, 0.0, 1.0, closed_high=False)
    _checks.in_range("damage position (fraction of span)", at, 0.0, 1.0)
    if stiffness is not None:
        if depth > 0:
            raise ValueError(
                "give either a crack depth or a stiffness-factor field, not both"
            )
        return stiffness
    if depth == 0:
        return None
    h = table2_section(span).depth if section_depth is None else section_depth
    return sinha_crack(depth, span=span, section_depth=h, at=at)


def beam_bridge(
    *,
    span: float = 10.0,
    elements: int = 100,
    damping_ratio: float = 0.03,
    damage: StiffnessFactor | None = None,
    modes: int | None = None,
    **section,
) -> ModalBridge:
    """Beam bridge in modal coordinates (Table 2 section by default)."""
    fe = beam_model(span=span, elements=elements, damage=damage, **section)
    return modal_bridge(fe, damping_ratio=damping_ratio, modes=modes)


def measure(
    cross: Crossing,
    *,
    vehicle: QuarterCar | None = None,
    road: RoadProfile | None = None,
    solver: str = "coupled",
    tol: float = 0.01,
    inversion_vehicle: QuarterCar | None = None,
    initial_conditions: str | Mapping[str, float] = "true",
    accelerations: tuple[np.ndarray, np.ndarray] | None = None,
) -> xr.Dataset:
    """Simulate a pass and back-calculate its apparent profile.

    Parameters
    ----------
    cross : Crossing
        Bridge and kinematics (:func:`bdpd.vbi.crossing`).
    vehicle : QuarterCar, optional
        The true vehicle (default :class:`QuarterCar`).
    road : RoadProfile, optional
        Road along the wheel path (default smooth).
    solver, tol
        VBI solver and its tolerance (:func:`bdpd.vbi.simulate_pass`).
    inversion_vehicle : QuarterCar, optional
        Vehicle model used by the inversion (default: the true one).
    initial_conditions
        Of the inversion: ``"true"``, ``"zero"`` or an error mapping.
    accelerations : tuple of ndarray, optional
        Measured (e.g. noisy) body and axle accelerations to invert instead of the
        simulated ones.
    """
    vehicle = QuarterCar() if vehicle is None else vehicle
    road = SmoothProfile() if road is None else road
    result = simulate_pass(cross, vehicle, road, solver=solver, tol=tol)
    body, axle = (
        (result.body_acceleration, result.axle_acceleration)
        if accelerations is None
        else accelerations
    )
    model = vehicle if inversion_vehicle is None else inversion_vehicle
    ap = apparent_profile(
        body,
        axle,
        vehicle=model,
        dt=cross.dt,
        initial_conditions=initial_conditions,
        true_state=result.initial_state,
    )
    inversion = {"vehicle": model.describe(), "initial_conditions": initial_conditions}
    return pass_dataset(result, ap, attrs={"inversion": json.dumps(inversion)})


__all__ = ["beam_bridge", "beam_damage", "crossing", "measure"]
