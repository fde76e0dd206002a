"""Moving contact on the plate bridge: VBI, apparent profile and BDPD (paper §6).

The wheel runs along the line y = track (default 0.35 B from the edge y = 0, paper
Fig. 8); the load goes to the nodal DOFs through the element's own shape functions
(Eq. 6) and the displacement under the wheel is interpolated with them (Eq. 7). The
solvers, the inversion and the BDPD are the beam's code (bdpd.vbi, bdpd.inversion,
bdpd.difference), driven through ``interpolation(x, y)``.

Crossings are built once per module (about 0.2 s each for the 20 x 10 plate) and
reused; every BDPD test uses the same seeded ISO 8608 class A road with the paper's
100 m approach at 25 m/s.
"""

import json

import numpy as np
import pytest
import scipy.linalg

from bdpd.damage import SampledStiffness, sinha_crack
from bdpd.difference import bdpd, common_grid
from bdpd.inversion import apparent_profile
from bdpd.plate import BRIDGES, TRACK_FRACTION, plate_damage
from bdpd.road import iso8608_profile
from bdpd.simulation import (
    beam_bridge,
    measure,
    plate_bridge,
    plate_bridge_damage,
    wheel_track,
)
from bdpd.vbi import crossing, simulate_pass
from bdpd.vehicle import QuarterCar

SPAN = 10.0
B = BRIDGES[SPAN]["width"]  # 4.04 m
H = BRIDGES[SPAN]["thickness"]  # 0.51 m
DEPTH = 0.2
CRACK = 0.7 * SPAN
HALF = 1.5 * H  # Sinha taper half length l_c
GRID = common_grid(SPAN)
# the damaged zone x_c +- l_c, where the crack changes the stiffness
ZONE = (GRID >= CRACK - HALF) & (GRID <= CRACK + HALF)


@pytest.fixture(scope="module")
def car():
    return QuarterCar()


@pytest.fixture(scope="module")
def road():
    return iso8608_profile(-101.0, 11.0, road_class="A", seed=1)


@pytest.fixture(scope="module")
def plate_crossing():
    """crossing(band, depth, track fraction): plate crossings built once and reused
    (one eigen-analysis per damage state, one influence matrix per track)."""
    bridges, crossings = {}, {}

    def get(band=None, depth=DEPTH, track=TRACK_FRACTION):
        state = (band, depth if band else 0.0)
        if state not in bridges:
            damage = (
                None
                if band is None
                else plate_bridge_damage(span=SPAN, depth=depth, band=band)
            )
            bridges[state] = plate_bridge(span=SPAN, damage=damage)
        key = (*state, track)
        if key not in crossings:
            bridge = bridges[state]
            crossings[key] = crossing(bridge, track=wheel_track(bridge, track))
        return crossings[key]

    return get


@pytest.fixture(scope="module")
def run(car, road):
    """run(cross, solver): (pass result, apparent profile), cached."""
    cache = {}

    def get(cross, solver="coupled", tol=0.01):
        key = (id(cross), solver, tol)
        if key not in cache:
            res = simulate_pass(cross, car, road, solver=solver, tol=tol)
            ap = apparent_profile(
                res.body_acceleration,
                res.axle_acceleration,
                vehicle=car,
                dt=cross.dt,
                true_state=res.initial_state,
            )
            cache[key] = (res, ap, cross)  # keep cross alive: id() stays unique
        return cache[key][:2]

    return get


@pytest.fixture(scope="module")
def plate_bdpd(plate_crossing, run):
    """BDPD on GRID of a damaged plate band against the healthy plate (same track)."""

    def get(band, depth=DEPTH, track=TRACK_FRACTION):
        base, ap0 = run(plate_crossing(None, track=track))
        mon, ap1 = run(plate_crossing(band, depth, track))
        return bdpd(base.x, ap0, mon.x, ap1, grid=GRID)

    return get


def _beam_bdpd(run, **section):
    h = section.get("section_depth", H)
    healthy = crossing(beam_bridge(span=SPAN, **section))
    damaged = crossing(
        beam_bridge(
            span=SPAN, damage=sinha_crack(DEPTH, span=SPAN, section_depth=h), **section
        )
    )
    base, ap0 = run(healthy)
    mon, ap1 = run(damaged)
    return bdpd(base.x, ap0, mon.x, ap1, grid=GRID)


def zone_peak(curve):
    """max |BDPD| over the damaged zone x_c +- l_c (6.235 .. 7.765 m)."""
    return float(np.max(np.abs(curve[ZONE])))


def span_peak(curve):
    return float(np.max(np.abs(curve)))


# --- moving contact: Eqs. 6-7 on the plate -----------------------------------------


def test_wheel_rows_are_the_element_shape_functions(plate_crossing):
    """Eq. 7: interpolation reproduces every field of the ACM element exactly, and
    Eq. 6 (its transpose) is the work-equivalent load of a point force."""
    fe = plate_crossing().bridge.fe
    rng = np.random.default_rng(0)
    x = rng.uniform(0, SPAN, 50)
    y = rng.uniform(0, B, 50)
    xy = fe.node_coordinates
    c = rng.normal(size=12)

    def field(px, py, dx=0, dy=0):
        # 12-term ACM polynomial (and its derivatives), in metres
        terms = {
            (0, 0): 1,
            (1, 0): px,
            (0, 1): py,
            (2, 0): px**2,
            (1, 1): px * py,
            (0, 2): py**2,
            (3, 0): px**3,
            (2, 1): px**2 * py,
            (1, 2): px * py**2,
            (0, 3): py**3,
            (3, 1): px**3 * py,
            (1, 3): px * py**3,
        }
        out = 0.0
        for ci, (p, q) in zip(c, terms, strict=True):
            if p < dx or q < dy:
                continue
            coef = np.prod(np.arange(p, p - dx, -1)) * np.prod(np.arange(q, q - dy, -1))
            out = out + ci * coef * px ** (p - dx) * py ** (q - dy)
        return out

    nodal = np.zeros(fe.n_full_dofs)
    nodal[0::3] = field(xy[:, 0], xy[:, 1])
    nodal[1::3] = field(xy[:, 0], xy[:, 1], dy=1)  # theta_x = +dw/dy
    nodal[2::3] = -field(xy[:, 0], xy[:, 1], dx=1)  # theta_y = -dw/dx
    for yi in (y, np.full_like(x, 0.35 * B)):
        n = fe.interpolation_full(x, yi)
        got = n @ nodal
        np.testing.assert_allclose(got, field(x, yi), rtol=1e-10, atol=1e-10)
        assert n.getnnz(axis=1).max() <= 12  # one element's 12 DOFs per row
    # Eq. 6: the load vector of a point force P carries P and its moments
    n = fe.interpolation_full(x, y).toarray()
    f = -165_789.0 * n  # rows: load vectors of the wheel at (x_i, y_i)
    np.testing.assert_allclose(f[:, 0::3].sum(axis=1), -165_789.0, rtol=1e-12)
    # virtual work with the rigid rotation w = y (theta_x = 1): moment P * y
    np.testing.assert_allclose(
        f[:, 0::3] @ xy[:, 1] + f[:, 1::3].sum(axis=1), -165_789.0 * y, rtol=1e-10
    )


def test_crossing_influence_equals_direct_newmark_on_the_plate(plate_crossing):
    """G of the crossing (modal, all 649 modes) = direct Newmark integration of
    M u'' + C u' + K u = N(x_k, y)^T F_k on the plate's physical DOFs.
    Measured: 4.5e-12 of the peak."""
    cross = plate_crossing("third-1")
    bridge, fe = cross.bridge, cross.bridge.fe
    assert bridge.omega.size == fe.n_dofs == 649
    dt, first = cross.dt, cross.first_on_bridge
    x = cross.x[first:]
    nmat = fe.interpolation(x, cross.track).toarray()  # (nb, n)
    rng = np.random.default_rng(1)
    force = -165_789.0 * (1 + 0.1 * rng.standard_normal(x.size))
    alpha, beta = bridge.rayleigh
    k, m = fe.stiffness, fe.mass
    c = alpha * m + beta * k
    keff = scipy.linalg.lu_factor(k + 4 / dt**2 * m + 2 / dt * c)
    u = np.zeros(fe.n_dofs)
    v = np.zeros_like(u)
    a = np.zeros_like(u)
    w = np.empty(x.size)
    for i in range(x.size):  # from rest, force applied at step i
        rhs = nmat[i] * force[i] + m @ (4 / dt**2 * u + 4 / dt * v + a)
        rhs += c @ (2 / dt * u + v)
        u1 = scipy.linalg.lu_solve(keff, rhs)
        a = 4 / dt**2 * (u1 - u) - 4 / dt * v - a
        v = 2 / dt * (u1 - u) - v
        u = u1
        w[i] = nmat[i] @ u
    np.testing.assert_allclose(
        cross.influence @ force, w, rtol=0, atol=1e-9 * np.abs(w).max()
    )
    assert cross.track == pytest.approx(0.35 * B)


def test_ap_identity_on_the_plate(plate_crossing, run):
    """AP = road + displacement under the wheel (noise-free, true model, true ICs).

    Measured: ~2e-13 m for both solvers."""
    for band in (None, "third-1"):
        for solver in ("coupled", "iterative"):
            res, ap = run(plate_crossing(band), solver)
            assert np.abs(res.bridge_displacement).max() > 1e-3  # really on a bridge
            err = np.max(np.abs(ap - (res.road_profile + res.bridge_displacement)))
            assert err <= 1e-9, (band, solver, err)


def test_solvers_agree_on_the_plate(plate_crossing, run):
    # Measured (third-1 at 20 %): tol 1e-10 -> 6e-14 of the peak w_b (8 iterations);
    # the paper's 1 % -> 3.4e-5 (3 iterations).
    cross = plate_crossing("third-1")
    ref, _ = run(cross, "coupled")
    scale = np.abs(ref.bridge_displacement).max()
    tight, _ = run(cross, "iterative", 1e-10)
    paper, _ = run(cross, "iterative", 0.01)
    for name in ("bridge_displacement", "body_acceleration", "contact_force"):
        r = getattr(ref, name)
        s = np.abs(r).max() if name != "bridge_displacement" else scale
        assert np.max(np.abs(getattr(tight, name) - r)) <= 1e-8 * s, name
        assert np.max(np.abs(getattr(paper, name) - r)) <= 1e-3 * s, name


def test_track_mirror_symmetry(plate_crossing, run):
    """The deck is symmetric about y = B/2: the wheel at 0.35 B over the healthy
    plate sees what it sees at 0.65 B, and third-1 (from y = 0) seen from 0.35 B is
    third-3 seen from 0.65 B. This pins the numbering of the bands to the edge the
    track is measured from. Measured: 1e-12 and 5e-11 of the peak."""
    a, _ = run(plate_crossing(None, track=0.35))
    b, _ = run(plate_crossing(None, track=0.65))
    scale = np.abs(a.bridge_displacement).max()
    assert np.max(np.abs(a.bridge_displacement - b.bridge_displacement)) < 1e-9 * scale
    c, _ = run(plate_crossing("third-1", track=0.35))
    d, _ = run(plate_crossing("third-3", track=0.65))
    assert np.max(np.abs(c.bridge_displacement - d.bridge_displacement)) < 1e-9 * scale


def test_wheel_nearer_the_free_edge_deflects_the_plate_more(plate_crossing, run):
    # Torsion of the deck: peak w_b under the wheel, measured 3.22 / 2.56 / 2.50 mm
    # at y = 0, 0.35 B, 0.5 B. A beam model cannot show this.
    peaks = [
        np.abs(run(plate_crossing(None, track=t))[0].bridge_displacement).max()
        for t in (0.0, 0.35, 0.5)
    ]
    assert peaks[0] > peaks[1] > peaks[2]
    assert peaks[2] / peaks[0] < 0.9


# --- BDPD ------------------------------------------------------------------------------


def test_no_damage_gives_zero_bdpd_and_depth_grows_it(plate_crossing, run, plate_bdpd):
    # depth 0 in any band is the healthy plate
    assert plate_bridge_damage(span=SPAN, depth=0.0, band="third-1") is None
    peaks = [span_peak(plate_bdpd("full", d)) for d in (0.1, 0.2)]
    assert 0 < peaks[0] < peaks[1]
    assert 1e-5 < peaks[1] < 1e-3  # "of order 1e-4 m" (measured 2.75e-4 m)


def test_full_width_plate_bdpd_is_close_to_the_beam(plate_bdpd, run):
    """Full-width crack on the plate vs the 1-D beam at the same depth (paper Fig. 9:
    "nearly the 1-D result").

    Compared with the beam of the plate's own section (I = B H^3/12, A = B H, same
    E, rho, crack), the differences are the 2-D physics, each bounded or measured on
    its own: (a) Poisson's ratio 0.2 stiffens the plate by at most 1/(1 - nu^2),
    i.e. the displacement by at most nu^2 = 4 % (test_plate: 0.8 % for a line load on
    this free-edged deck); (b) the concentrated wheel load at 0.35 B bends the deck
    locally and twists it (with nu = 0 the plate BDPD differs from the beam's by
    2.6 % of the peak at 0.35 B, 2.1 % at 0.5 B); (c) 20 instead of 100 elements
    along the span (0.15 % on the beam) and rotary inertia (~0.1 % on f1). (a) and
    (b) have opposite signs; we allow 5 % of the beam's peak |BDPD| everywhere on
    the span. Measured: 2.7 % (2.7-3.0 % on seeds 1-5 and a smooth road), peak
    ratio plate/beam 0.976.

    The paper's Table 2 beam (I = 0.0434 m^4, A = 2.04 m^2, 2.9 % / 1 % below
    B H^3/12 and B H) is more flexible and has f1 = 8.75 instead of 8.83 Hz, which
    shifts the phase of the first-mode part of the BDPD: the plate's peak is 6 %
    below it (max difference 9.5 % of its peak); we check only that the peak is
    within 10 % of it and below it.
    """
    plate = plate_bdpd("full")
    equal = _beam_bdpd(run, second_moment=B * H**3 / 12, area=B * H, section_depth=H)
    scale = span_peak(equal)
    assert np.max(np.abs(plate - equal)) <= 0.05 * scale
    assert 1 - 0.05 < span_peak(plate) / scale < 1 + 0.05
    table2 = _beam_bdpd(run)
    assert 0.90 < span_peak(plate) / span_peak(table2) < 1.0


def test_locality_thirds(plate_bdpd):
    """Crack across one third of the width, wheel at 0.35 B (thirds counted from the
    track's edge y = 0: third-1 = [0, B/3], third-2 = [B/3, 2B/3] holds the track,
    third-3 = [2B/3, B] is farthest). Measured over the damaged zone x_c +- l_c
    (max |BDPD|, um): 67.8 / 56.3 / 51.1; BDPD at the crack -58.9 / -48.9 / -24.4.

    The span-wide peak is *not* used here: it sits at x ~ 5.6 m, before the crack,
    and belongs to the first-mode vibration whose phase drifts with the frequency
    change. That change is global, not local: third-1 and third-3 lower f1 by the
    same 1.03 % (mirror images), third-2 by 0.94 %, so the span-wide peaks are
    82.1 / 71.1 / 74.4 um and do not order with the distance to the track."""
    curves = {k: plate_bdpd(f"third-{k}") for k in (1, 2, 3)}
    zone = {k: zone_peak(v) for k, v in curves.items()}
    at = {k: abs(float(np.interp(CRACK, GRID, v))) for k, v in curves.items()}
    # the third farthest from the track gives the smallest BDPD at the damage
    assert zone[3] < 0.95 * min(zone[1], zone[2]), zone
    assert at[3] < 0.6 * min(at[1], at[2]), at
    # third-1 (next to the track, with the free edge y = 0) is the clearest
    assert zone[1] > zone[2] and at[1] > at[2]


def test_locality_tenths(plate_bdpd):
    """B/10 strips: tenth-4 = [0.3 B, 0.4 B] holds the track, tenth-10 = [0.9 B, B]
    is the far edge. Measured zone peaks: 19.6 vs 12.7 um (tenth-1, at the near
    edge: 18.3 um); span-wide peaks 19.6 vs 19.7 um (first-mode part again)."""
    near, far = plate_bdpd("tenth-4"), plate_bdpd("tenth-10")
    assert zone_peak(near) > 1.3 * zone_peak(far)
    assert abs(np.interp(CRACK, GRID, near)) > 2 * abs(np.interp(CRACK, GRID, far))


@pytest.mark.parametrize(
    ("tenth", "third"), [("tenth-1", "third-1"), ("tenth-4", "third-2")]
)
def test_narrow_damage_gives_smaller_bdpd(plate_bdpd, tenth, third):
    # The B/10 strip lies inside the B/3 one; measured span peaks 22.8 vs 82.1 and
    # 19.6 vs 71.1 um, zone peaks 18.3 vs 67.8 and 19.6 vs 56.3 um.
    narrow, wide = plate_bdpd(tenth), plate_bdpd(third)
    assert span_peak(narrow) < 0.5 * span_peak(wide)
    assert zone_peak(narrow) < 0.5 * zone_peak(wide)


# --- datasets --------------------------------------------------------------------------


def test_dataset_records_the_wheel_track(plate_crossing, road):
    ds = measure(plate_crossing(None, track=0.5), road=road)
    assert ds.attrs["bridge_model"] == "plate"
    assert ds.attrs["track_y"] == pytest.approx(0.5 * B)
    assert ds.attrs["track_fraction"] == pytest.approx(0.5)
    assert ds.attrs["deck_width"] == pytest.approx(B)
    inputs = json.loads(ds.attrs["inputs"])
    assert inputs["track"] == pytest.approx(0.5 * B)
    assert inputs["track_fraction"] == pytest.approx(0.5)
    assert inputs["bridge"]["model"] == "plate"
    np.testing.assert_allclose(
        ds.apparent_profile, ds.road_profile + ds.bridge_displacement, atol=1e-9
    )
    # a crossing without a track runs on the model's default 0.35 B, recorded as such
    default = crossing(plate_crossing().bridge, track=None)
    ds = measure(default, road=road)
    assert ds.attrs["track_y"] == pytest.approx(0.35 * B)
    assert json.loads(ds.attrs["inputs"])["track_fraction"] == pytest.approx(0.35)
    np.testing.assert_array_equal(default.influence, plate_crossing().influence)


def test_beam_dataset_has_no_track(road):
    ds = measure(crossing(beam_bridge(span=SPAN)), road=road)
    assert ds.attrs["bridge_model"] == "beam"
    assert "track_y" not in ds.attrs and "track_fraction" not in ds.attrs


# --- bad input -------------------------------------------------------------------------


def test_track_outside_the_deck_is_rejected(plate_crossing):
    bridge = plate_crossing().bridge
    for y in (-0.01, B + 0.01):
        with pytest.raises(ValueError, match=r"transverse position.*\[0, 4.04\]"):
            crossing(bridge, track=y)
    for fraction in (-0.1, 1.1, float("nan")):
        with pytest.raises(ValueError, match="track"):
            wheel_track(bridge, fraction)
    assert wheel_track(bridge, 0.0) == 0.0 and wheel_track(bridge, 1.0) == B
    with pytest.raises(ValueError, match="beam bridge has no transverse position"):
        wheel_track(beam_bridge(span=SPAN))
    with pytest.raises(ValueError, match="beam bridge has no transverse position"):
        crossing(beam_bridge(span=SPAN), track=1.0)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"elements_x": 0}, "elements_x"),
        ({"elements_y": 0}, "elements_y"),
        ({"elements_x": 2.5}, "elements_x"),
        ({"poisson": 0.5}, "poisson"),
        ({"span": 12.0}, "Table 2"),
    ],
)
def test_bad_plate_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        plate_bridge(**kwargs)


@pytest.mark.parametrize(
    ("band", "match"),
    [
        ("0:5", r"outside the deck \[0, 4.04\]"),
        ("-1:1", "outside the deck"),
        ((3.0, 4.5), "outside the deck"),
        ("third-4", "index must be 1..3"),
        ("tenth-0", "index must be 1..10"),
        ("1:1", "zero or negative width"),
        ((2.0, 2.0), "zero or negative width"),
        ("2:1", "zero or negative width"),
        ("half", "unknown damage band"),
    ],
)
def test_bad_damage_bands(band, match):
    # checked whatever the depth, 0 included
    for depth in (0.0, DEPTH):
        with pytest.raises(ValueError, match=match):
            plate_bridge_damage(span=SPAN, depth=depth, band=band)


def test_stiffness_field_on_the_plate_is_full_width():
    field = SampledStiffness([0, 6, 7, 8, 10], [1, 1, 0.6, 1, 1])
    assert plate_bridge_damage(span=SPAN, stiffness=field) is field
    with pytest.raises(ValueError, match="full width"):
        plate_bridge_damage(span=SPAN, stiffness=field, band="third-1")
    with pytest.raises(ValueError, match="not both"):
        plate_bridge_damage(span=SPAN, depth=0.1, stiffness=field)
    # a band in metres covering the deck is the full width
    assert plate_bridge_damage(span=SPAN, stiffness=field, band=f"0:{B}") is field
    damage = plate_damage(DEPTH, span=SPAN, band=f"0:{B}")
    assert damage.y0 == 0.0 and damage.y1 == B
