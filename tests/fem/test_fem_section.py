"""The section's pure geometry (corners, fillets, clipped lengths, crossings) against hand geometry.

Fast: no FE solve. Every expected number is drawn by hand in the comment beside it: corner lists
typed from the layout of :mod:`lssa.fem.section`, fillet arcs ρ·φ and their chords 2ρ sin(φ/2k),
the tangent length ρ tan(φ/2) a fillet takes off each leg.
"""

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import paper_before_25
from lssa import InputError, SleeveGeometry, load_actuator
from lssa.fem import SectionSettings, build_section, section_settings
from lssa.fem import section as sec
from lssa.fem.section import (
    BASE,
    CAP,
    COLLAR,
    FILLET,
    INNER_WALL,
    OUTER_WALL,
    clipped_length,
)

PAPER = load_actuator("paper")
# the paper design as shipped before issue 25 (n = 16, S = 4.33 mm), frozen: the fold-reach and
# collar tests below were worked out by hand on its geometry (conftest.paper_before_25)
BEFORE25 = paper_before_25()


def _geometry(n=2, R2=25.0, R3=20.0, S=4.0, theta=math.radians(25)):
    return SleeveGeometry(R2, R3, R2, R3, S, theta, n)


# --- the corner polyline ---------------------------------------------------------------------


def test_corners_of_a_two_fold_section_typed_by_hand():
    # n = 2, S = 4, θ0 = 30°: pitch h = 2, top = 4; collar c = 1.5, reach w = 3 (odd levels only).
    # §2.4 of the paper: R2i is the INNER radius of the external wall, R3i the corresponding
    # (chamber-facing) radius of the internal wall, so with t = 0.5 mm (the default) the centre
    # lines lie at R2i + t/2 = 25.25 mm and R3i - t/2 = 19.75 mm (issue 25: they were on R2i and
    # R3i, the chamber one wall thickness narrower than the design's; this test failed then).
    # The loop: base (-c, R3') -> (-c, R2'), collar up to (0, R2'), the external wall's corners
    # (0, R2'), (h, R2' + w), (2h, R2'), collar up to the cap's plane, across to R3', collar down,
    # the internal wall's corners (2h, R3'), (h, R3' + w), (0, R3'), collar down to the base.
    g = _geometry(n=2, S=4.0, theta=math.radians(30))
    s = SectionSettings(collar_height=1.5, fold_fillet=0.45, junction_fillet=0.9)
    corners, radii, parts = sec._corners(g, s, 3.0)
    h = 4.0 * math.sin(math.radians(30))
    expected = [
        (-1.5, 19.75),
        (-1.5, 25.25),
        (0.0, 25.25),
        (h, 28.25),
        (2 * h, 25.25),
        (2 * h + 1.5, 25.25),
        (2 * h + 1.5, 19.75),
        (2 * h, 19.75),
        (h, 22.75),
        (0.0, 19.75),
    ]
    assert corners == pytest.approx(np.array(expected), abs=1e-12)
    # junction fillets where a collar meets a plate, fold fillets at the folds and the wall ends
    assert radii.tolist() == [0.9, 0.9, 0.45, 0.45, 0.45, 0.9, 0.9, 0.45, 0.45, 0.45]
    # the part of the segment after each corner
    assert parts.tolist() == [
        BASE,
        COLLAR,
        OUTER_WALL,
        OUTER_WALL,
        COLLAR,
        CAP,
        COLLAR,
        INNER_WALL,
        INNER_WALL,
        COLLAR,
    ]


def test_corners_of_an_odd_fold_count_end_at_the_reach():
    # n = 3: the top (k = 3, odd) lies out at the reach on both walls, so does the cap; the
    # centre lines half the 0.5 mm wall off the chamber-facing radii R2i = 25, R3i = 20
    g = _geometry(n=3, S=4.0, theta=math.radians(30))
    s = SectionSettings(collar_height=1.5)
    corners, radii, parts = sec._corners(g, s, 2.5)
    h = 2.0
    expected = [
        (-1.5, 19.75),
        (-1.5, 25.25),
        (0.0, 25.25),
        (h, 27.75),
        (2 * h, 25.25),
        (3 * h, 27.75),
        (3 * h + 1.5, 27.75),
        (3 * h + 1.5, 22.25),
        (3 * h, 22.25),
        (2 * h, 19.75),
        (h, 22.25),
        (0.0, 19.75),
    ]
    assert corners == pytest.approx(np.array(expected), abs=1e-12)
    assert parts.tolist() == [
        BASE,
        COLLAR,
        OUTER_WALL,
        OUTER_WALL,
        OUTER_WALL,
        COLLAR,
        CAP,
        COLLAR,
        INNER_WALL,
        INNER_WALL,
        INNER_WALL,
        COLLAR,
    ]
    assert len(radii) == 2 * 3 + 6


# --- the filleted centre line ----------------------------------------------------------------


def _square(side=5.0, ccw=True):
    corners = np.array([[0.0, 0.0], [side, 0.0], [side, side], [0.0, side]])
    return corners if ccw else corners[::-1].copy()


@pytest.mark.parametrize("ccw", [True, False])
def test_centre_line_of_a_filleted_square(ccw):
    # A 5 x 5 square with ρ = 1 fillets at its four corners (a quarter turn each), sampled at
    # most 0.35 mm and 0.3 rad apart: each arc gets max(ceil(1·(π/2)/0.35) = 5, ceil((π/2)/0.3)
    # = 6) = 6 equal pieces, each straight side of 5 - 2·1 = 3 mm ceil(3/0.35) = 9. So 4·(6 + 9)
    # samples; the closed polyline through them is 4·3 of straight sides and 4·6 chords of
    # 2ρ sin(π/4/6). Either orientation: the fillets lie inside the square, every arc sample at
    # ρ from its centre (1, 1), (4, 1), (4, 4) or (1, 4).
    corners = _square(ccw=ccw)
    radii = np.ones(4)
    parts = np.array([BASE, COLLAR, CAP, INNER_WALL])
    xs, ts, ps = sec._centre_line(corners, radii, parts, 0.35, 0.3)
    assert len(xs) == 4 * (6 + 9)
    closed = np.vstack([xs, xs[:1]])
    perimeter = np.linalg.norm(np.diff(closed, axis=0), axis=1).sum()
    assert perimeter == pytest.approx(4 * 3 + 4 * 6 * 2 * math.sin(math.pi / 24), rel=1e-12)
    # samples: arcs first at each corner (FILLET), then the straight part labelled as its segment
    arc = ps == FILLET
    assert arc.sum() == 24
    centres = np.array([[1.0, 1.0], [4.0, 1.0], [4.0, 4.0], [1.0, 4.0]])
    d = np.linalg.norm(xs[arc][:, None, :] - centres[None], axis=-1).min(axis=1)
    assert d == pytest.approx(np.ones(24), abs=1e-12)
    straight = xs[~arc]
    # every straight sample on a side of the square, 1 mm at least from its corners
    on_side = np.minimum.reduce(
        [
            np.abs(straight[:, 0]),
            np.abs(straight[:, 0] - 5),
            np.abs(straight[:, 1]),
            np.abs(straight[:, 1] - 5),
        ]
    )
    assert on_side == pytest.approx(np.zeros(36), abs=1e-12)
    along = np.where(np.isclose(straight[:, 0] % 5, 0), straight[:, 1], straight[:, 0])
    assert (along >= 1 - 1e-12).all() and (along <= 4 + 1e-12).all()
    # the straight samples step 3/9 apart along a side
    first = xs[6:15]
    assert np.linalg.norm(np.diff(first, axis=0), axis=1) == pytest.approx(np.full(8, 1 / 3), rel=1e-12)
    # labels: each side's straight samples carry the part of the segment after its corner
    labels = ps[~arc].reshape(4, 9)
    assert labels[:, 0].tolist() == parts.tolist() and (labels == labels[:, :1]).all()
    # tangents: unit; on the straight parts the side's direction, on an arc perpendicular to the
    # radius, turning from the incoming side's direction
    assert np.linalg.norm(ts, axis=1) == pytest.approx(np.ones(len(ts)), abs=1e-12)
    side = np.diff(np.vstack([corners, corners[:1]]), axis=0) / 5
    assert ts[~arc].reshape(4, 9, 2) == pytest.approx(np.broadcast_to(side[:, None, :], (4, 9, 2)), abs=1e-12)
    nearest = centres[np.argmin(np.linalg.norm(xs[arc][:, None, :] - centres[None], axis=-1), axis=1)]
    assert np.sum(ts[arc] * (xs[arc] - nearest), axis=1) == pytest.approx(np.zeros(24), abs=1e-12)
    assert ts[0] == pytest.approx(side[-1], abs=1e-12)  # the first arc starts along the last side


def test_centre_line_arc_pieces_follow_the_element_size():
    # ρ = 2 on the same square (sides 5 - 4 = 1 mm straight), size 0.45, arc_step 1 rad: an arc
    # of 2·π/2 = 3.14 mm takes ceil(3.14/0.45) = 7 pieces (the angle alone would ask 2), a side
    # ceil(1/0.45) = 3; the chords then sum to 4·7·2·2 sin(π/28)
    xs, _, ps = sec._centre_line(_square(), np.full(4, 2.0), np.zeros(4, int), 0.45, 1.0)
    assert (ps == FILLET).sum() == 28 and len(xs) == 4 * (7 + 3)
    closed = np.vstack([xs, xs[:1]])
    perimeter = np.linalg.norm(np.diff(closed, axis=0), axis=1).sum()
    assert perimeter == pytest.approx(4 * 1 + 4 * 7 * 4 * math.sin(math.pi / 28), rel=1e-12)


def test_centre_line_has_no_arc_where_it_runs_straight_on():
    # a corner on a straight line (no turn) gets no arc
    line = np.array([[0.0, 0.0], [2.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]])
    xs, _, ps = sec._centre_line(line, np.ones(5), np.zeros(5, int), 10.0, math.pi / 4)
    # four quarter turns with 2 pieces each (π/2 / (π/4)); the corner (2, 0) turns by 0: no arc
    assert (ps == FILLET).sum() == 8 and len(xs) == 8 + 5


def test_fillets_that_do_not_fit_a_segment_are_one_clear_error():
    # a 1 mm square side with two quarter-turn fillets of ρ needs 2 ρ tan(π/4) = 2ρ; ρ = 0.6 wants
    # 1.2 mm. The message names the part, where the segment starts, its length and the need.
    parts = np.array([CAP, COLLAR, BASE, COLLAR])
    with pytest.raises(
        InputError,
        match=r"^the cap segment at z = 0 mm, r = 0 mm is 1 mm long, too short for its fillets \(they need 1\.2 mm\): reduce fold_fillet or junction_fillet$",
    ):
        sec._centre_line(_square(1.0), np.full(4, 0.6), parts, 0.1)
    # the second side (from corner (1, 0)) too short on its own: one fillet bigger at its end
    with pytest.raises(
        InputError, match=r"the collar segment at z = 1 mm, r = 0 mm .* \(they need 1\.1 mm\)"
    ):
        sec._centre_line(_square(1.0), np.array([0.4, 0.5, 0.6, 0.4]), parts, 0.1)
    # exactly used up (ρ = 0.5: 2·0.5·tan(π/4) = 1, to rounding): no straight part left, refused
    with pytest.raises(InputError, match="too short for its fillets"):
        sec._centre_line(_square(1.0), np.full(4, 0.5), parts, 0.1)
    # just fits
    xs, _, _ = sec._centre_line(_square(1.0), np.full(4, 0.49), parts, 0.1)
    assert len(xs) > 4


def test_centre_line_straight_on_and_doubling_back_with_rounding():
    # (0, 0) -> (0.1, 0.7) -> (0.4, 2.8) runs straight on, but the dot product of the two unit
    # directions rounds to 1 + 2e-16: the turn there is 0 (no arc, nothing undefined), the samples
    # go from the first segment's straight part to the second's
    b = np.array([0.1, 0.1 * 7])
    corners = np.array([[0.0, 0.0], b, 4 * b, [-3.0, 2.0]])
    u = np.diff(corners[:3], axis=0) / np.linalg.norm(np.diff(corners[:3], axis=0), axis=1)[:, None]
    assert np.sum(u[0] * u[1]) > 1.0  # the rounding this test is about
    parts = np.array([BASE, COLLAR, CAP, INNER_WALL])
    xs, ts, ps = sec._centre_line(corners, np.full(4, 0.1), parts, 0.5)
    assert np.isfinite(xs).all() and np.isfinite(ts).all()
    runs = [int(p) for i, p in enumerate(ps) if i == 0 or p != ps[i - 1]]
    assert runs == [FILLET, BASE, COLLAR, FILLET, CAP, FILLET, INNER_WALL]
    # a segment that doubles back (a turn of π, its dot product rounding to -1 - 2e-16) leaves no
    # room for any fillet: tan(π/2) is 1.6e16
    with pytest.raises(InputError, match="too short for its fillets"):
        sec._centre_line(np.array([[0.0, 0.0], [0.1, 1.0]]), np.full(2, 0.1), np.array([CAP, BASE]), 0.5)


def test_centre_line_a_slight_bend_gets_one_arc_piece():
    # a turn of 0.1 rad on ρ = 1: an arc of 0.1 mm, below size 0.5 and below arc_step π/12:
    # one piece, one sample; the other corners turn by π/2 (three) and π/2 - 0.1 (one): 4 or 3
    # pieces by length (ceil(ρ φ / 0.5)), 6 by angle (φ / (π/12) = 6 and 5.6): 6 each
    corners = np.array([[0.0, 0.0], [10.0, 0.0], [20.0, 10.0 * math.tan(0.1)], [20.0, 20.0], [0.0, 20.0]])
    xs, _, ps = sec._centre_line(corners, np.ones(5), np.zeros(5, int), 0.5)
    arcs = [len(list(g)) for k, g in itertools.groupby(ps) if k == FILLET]
    assert arcs[1] == 1 and sorted(arcs) == [1, 6, 6, 6, 6]


# --- lengths between planes ------------------------------------------------------------------


def test_clipped_length_of_hand_drawn_polylines():
    # a 3-4-5 segment from z = -1 to z = 2 (r 0 -> 4): between z = 0 and 1 lies a third of its 5 mm
    line = np.array([[-1.0, 0.0], [2.0, 4.0]])
    assert clipped_length(line, 0.0, 1.0) == pytest.approx(5 / 3, rel=1e-12)
    assert clipped_length(line[::-1], 0.0, 1.0) == pytest.approx(5 / 3, rel=1e-12)  # either direction
    assert clipped_length(line, -5.0, 5.0) == pytest.approx(5.0, rel=1e-12)  # all of it
    assert clipped_length(line, 3.0, 5.0) == 0.0  # none of it
    assert clipped_length(line, 1.0, 7.0) == pytest.approx(5 / 3, rel=1e-12)  # the upper third
    # horizontal pieces (dz = 0) count in full where they lie inside the band, the planes
    # included, and not at all outside it
    flat = np.array([[0.0, 0.0], [0.0, 2.0], [1.0, 2.0], [1.0, 5.0], [3.0, 5.0], [3.0, 6.0]])
    # pieces: r 0..2 at z = 0 (2 mm), z 0..1 at r = 2 (1 mm), r 2..5 at z = 1 (3 mm), z 1..3 at
    # r = 5 (2 mm), r 5..6 at z = 3 (1 mm)
    assert clipped_length(flat, 0.0, 1.0) == pytest.approx(2 + 1 + 3, rel=1e-12)
    assert clipped_length(flat, 0.0, 3.0) == pytest.approx(2 + 1 + 3 + 2 + 1, rel=1e-12)
    assert clipped_length(flat, 0.5, 2.0) == pytest.approx(0.5 + 3 + 1, rel=1e-12)
    assert clipped_length(flat, 1.0, 1.0) == pytest.approx(3.0, rel=1e-12)  # only the piece on z = 1
    assert clipped_length(flat, 3.5, 9.0) == 0.0
    assert clipped_length(flat, 0.2, 0.5) == pytest.approx(0.3, rel=1e-12)  # inside the rise z 0..1


def test_clipped_length_of_flat_pieces_warns_nothing():
    # horizontal pieces divide by dz = 0 (and 0/0 where a plane passes through them): ignored,
    # no RuntimeWarning for the user
    import warnings

    flat = np.array([[0.0, 0.0], [0.0, 2.0], [1.0, 2.0]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert clipped_length(flat, 0.0, 1.0) == pytest.approx(3.0, rel=1e-12)
        assert clipped_length(flat, 0.5, 1.0) == pytest.approx(0.5, rel=1e-12)


def test_wall_runs_split_at_the_cap():
    xs = np.arange(10.0).reshape(5, 2)
    outer, inner = sec._wall_runs(xs, 2)
    assert outer.tolist() == xs[:3].tolist()
    assert inner.tolist() == xs[2:].tolist() + [xs[0].tolist()]  # back round to the first sample


# --- the fold reach that keeps the walls n S long ----------------------------------------------


def _filleted_wall_length(w, g, rho):
    """A wall's centre-line length between z = 0 and the top, by hand: legs L = √(h² + w²) at
    α = atan(w/h) from the axis; the n - 1 folds turn by 2α (each takes ρ tan α off both legs
    and adds an arc 2αρ), the two ends turn by α from the vertical collar (ρ tan(α/2) off the
    leg, and of the arc ρα only the part above the plane: its points rise ρ (sin a - tan(α/2))
    at angle a, so ρ (α - asin(tan(α/2))))."""
    h = g.fold_length * math.sin(g.fold_angle)
    n = g.fold_walls
    a = math.atan2(w, h)
    L = math.hypot(h, w)
    straight = n * L - 2 * rho * math.tan(a / 2) - 2 * (n - 1) * rho * math.tan(a)
    arcs = (n - 1) * 2 * a * rho + 2 * rho * (a - math.asin(math.tan(a / 2)))
    return straight + arcs


def _reach_by_hand(g, rho):
    from scipy.optimize import brentq

    target = g.fold_walls * g.fold_length
    return brentq(
        lambda w: _filleted_wall_length(w, g, rho) - target,
        0.5 * g.fold_length,
        3 * g.fold_length,
        xtol=1e-12,
    )


@pytest.mark.parametrize(
    "g, rho",
    [
        (BEFORE25.geometry, 0.4),
        (BEFORE25.geometry, 0.6),
        (_geometry(n=5, S=6.0, theta=math.radians(15), R2=40.0, R3=20.0), 0.5),
    ],
)
def test_fold_reach_against_the_hand_length_of_a_filleted_wall(g, rho):
    # the code samples each arc every 2° (its chords are short by (2°)²/24 = 5e-5 of the arc):
    # over a wall's arcs of about (n - 1) 2α ρ < 20 mm that is < 1e-3 mm of length, and the
    # length grows by about n w/L > 3 mm a mm of reach, so the reaches agree to 3e-4 mm
    s = SectionSettings(fold_fillet=rho)
    w = sec._fold_reach(g, s)
    assert w == pytest.approx(_reach_by_hand(g, rho), abs=3e-4)
    # both walls are the same polyline shifted by R3 - R2 (and so equally long), n S to 1e-6
    # (brentq's xtol 1e-7 on w) against the code's own sampling, 2e-3 against the exact arcs
    outer, inner = sec._wall_lengths(g, s, w)
    assert outer == pytest.approx(g.fold_walls * g.fold_length, abs=1e-5)
    assert inner == pytest.approx(outer, abs=1e-9)
    assert _filleted_wall_length(w, g, rho) == pytest.approx(g.fold_walls * g.fold_length, abs=2e-3)


def test_fold_reach_just_below_a_collar_limit():
    # a 1.1 mm collar holds its 0.8 mm junction fillet and the fold fillet's ρ tan(α/2) (α the
    # wall's turn from the collar) only while tan(α/2) < 0.75, α < 73.7°, w < h tan 73.7° = 6.3 mm:
    # the reach of the paper's walls (α = 70.8° at w = 5.27 mm) lies just below it, and is found
    # by steps small enough not to jump past the limit
    g = BEFORE25.geometry
    s = SectionSettings(collar_height=1.1)
    assert sec._fold_reach(g, s) == pytest.approx(_reach_by_hand(g, 0.4), abs=3e-4)
    with pytest.raises(InputError, match="the collar segment"):
        sec._wall_lengths(g, s, 6.4)  # past the limit


def test_a_fold_fillet_that_cannot_keep_the_length_is_one_clear_error():
    # S = 1, θ0 = 25°: pitch S sin θ0 = 0.4226 mm, less than the 2ρ = 0.6 mm a fold's arc needs
    # at any reach; the message names the fillet, the pitch and n S
    g = _geometry(n=4, S=1.0)
    with pytest.raises(InputError) as err:
        sec._fold_reach(g, SectionSettings(fold_fillet=0.3, wall_thickness=0.4))
    assert str(err.value) == (
        "fold_fillet = 0.3 mm does not fit the fold pitch S sin θ0 = 0.4226 mm: no rounded fold keeps the wall length "
        "n S = 4 mm (a fold's arc rises 2 ρ cos θ, more than the pitch): a smaller fold_fillet or a larger fold_angle"
    )


# --- thickness, crossings and distances ------------------------------------------------------


def test_thickness_blends_linearly_along_the_collars():
    # walls 0.5, base 1.1 below z = 0, cap 0.8 above the top = n S sin θ0 = 2 · 4 · 0.5 = 4,
    # collars 2 mm: halfway down the lower collar (z = -1) 0.5 + 0.6/2, beyond it the plate's
    g = _geometry(n=2, S=4.0, theta=math.radians(30))
    s = SectionSettings(wall_thickness=0.5, base_thickness=1.1, cap_thickness=0.8, collar_height=2.0)
    z = np.array([-3.0, -2.0, -1.0, -0.5, 0.0, 2.0, 4.0, 4.5, 5.0, 6.0, 7.0])
    xs = np.stack([z, np.full_like(z, 22.0)], axis=1)
    t = sec._thickness(xs, np.zeros(len(z), int), g, s)
    expected = [1.1, 1.1, 0.8, 0.65, 0.5, 0.5, 0.5, 0.575, 0.65, 0.8, 0.8]
    assert t == pytest.approx(expected, abs=1e-12)


def test_segments_cross_only_properly():
    # a: the diagonal (0,0)-(2,2); b: the other diagonal (crosses), a segment touching a's end
    # (not proper), a parallel one, one ending on a's middle (a T: not proper), one past a's end
    a0, a1 = np.array([[0.0, 0.0]]), np.array([[2.0, 2.0]])
    b0 = np.array([[0.0, 2.0], [2.0, 2.0], [0.0, 1.0], [0.0, 2.0], [3.0, 0.0]])
    b1 = np.array([[2.0, 0.0], [3.0, 1.0], [1.0, 2.0], [1.0, 1.0], [3.0, 6.0]])
    assert sec._segments_cross(a0, a1, b0, b1).tolist() == [[True, False, False, False, False]]
    # pairwise, (n, m): two a's against the five b's; b against itself: no segment crosses itself
    a0 = np.array([[0.0, 0.0], [2.5, 1.0]])
    a1 = np.array([[2.0, 2.0], [4.0, 1.0]])
    assert sec._segments_cross(a0, a1, b0, b1).tolist() == [
        [True, False, False, False, False],
        [False, False, False, False, True],
    ]
    assert not sec._segments_cross(b0, b1, b0, b1).diagonal().any()
    # T-junctions from the other side: b (2, 0)-(1, 1) ends on a's middle, and a (0, 0)-(1, 1)
    # ends on b (0, 2)-(2, 0): touching, not crossing
    assert sec._segments_cross(
        np.array([[0.0, 0.0]]), np.array([[2.0, 2.0]]), np.array([[2.0, 0.0]]), np.array([[1.0, 1.0]])
    ).tolist() == [[False]]
    assert sec._segments_cross(
        np.array([[0.0, 0.0]]), np.array([[1.0, 1.0]]), np.array([[0.0, 2.0]]), np.array([[2.0, 0.0]])
    ).tolist() == [[False]]


def test_segments_cross_far_from_the_origin_among_short_segments():
    # where the sleeve is (z, r around (20, 25) mm) and with its 0.25 mm segments: a zigzag of
    # 40 short segments along z and one short segment across its 7th (by hand: the zigzag's
    # segment 6 runs from (21.5, 25) to (21.75, 25.1), the crossing one from (21.6, 24.9) to
    # (21.65, 25.2), both through z = 21.6..21.65); a copy moved 1 mm up crosses nothing. The
    # broad phase must find the pair from the true midpoints, and the answer is a bool matrix
    z = 20.0 + 0.25 * np.arange(41)
    r = 25.0 + 0.1 * (np.arange(41) % 2)
    a0, a1 = np.stack([z[:-1], r[:-1]], axis=1), np.stack([z[1:], r[1:]], axis=1)
    b0, b1 = np.array([[21.6, 24.9], [21.6, 25.9]]), np.array([[21.65, 25.2], [21.65, 26.2]])
    out = sec._segments_cross(a0, a1, b0, b1)
    assert out.dtype == bool and out.shape == (40, 2)
    assert np.argwhere(out).tolist() == [[6, 0]]


def test_point_segment_distance_by_hand():
    # segment (0,0)-(4,0) and a degenerate one at (1, 1); points above the middle, past each end,
    # on the segment
    a = np.array([[0.0, 0.0], [1.0, 1.0]])
    b = np.array([[4.0, 0.0], [1.0, 1.0]])
    p = np.array([[2.0, 3.0], [-3.0, 4.0], [7.0, -4.0], [1.0, 0.0]])
    d = sec._point_segment_distance(p, a, b)
    assert d[:, 0] == pytest.approx([3.0, 5.0, 5.0, 0.0], abs=1e-12)
    assert d[:, 1] == pytest.approx([math.hypot(1, 2), math.hypot(4, 3), math.hypot(6, 5), 1.0], abs=1e-12)
    # a short segment away from the origin, (3, 1)-(3, 1.5): a point beside it, one below its end
    d = sec._point_segment_distance(
        np.array([[5.0, 1.2], [3.0, -2.0]]), np.array([[3.0, 1.0]]), np.array([[3.0, 1.5]])
    )
    assert d[:, 0] == pytest.approx([2.0, 3.0], abs=1e-12)


# --- settings and their errors -----------------------------------------------------------------


@pytest.mark.parametrize(
    "changes, message",
    [
        ({"wall_thickness": True}, "wall_thickness = True: must be a number"),
        ({"cap_thickness": "1 mm"}, "cap_thickness = '1 mm': must be a number"),
        ({"base_thickness": 0.0}, "base_thickness = 0.0: must be positive and finite"),
        ({"collar_height": -1.0}, "collar_height = -1.0: must be positive and finite"),
        ({"element_size": math.inf}, "element_size = inf: must be positive and finite"),
        ({"fold_fillet": math.nan}, "fold_fillet = nan: must be positive and finite"),
        ({"contact_penalty": -1.0}, "contact_penalty = -1.0: must be positive and finite (0: no contact)"),
        ({"element_order": 3}, "element_order = 3: must be 1 or 2"),
        ({"elements_through_wall": 2.5}, "elements_through_wall = 2.5: must be a whole number >= 1"),
        (
            {"bulk_ratio": 999.0},
            "bulk_ratio = 999: must be at least 1000 (bulk modulus / μ0 of a nearly-incompressible TPU)",
        ),
    ],
)
def test_section_settings_refuse_bad_values_by_name(changes, message):
    with pytest.raises(InputError) as err:
        SectionSettings(**changes)
    assert str(err.value) == message


def test_section_settings_edges_and_whole_numbers():
    s = SectionSettings(contact_penalty=0.0, bulk_ratio=1000, elements_through_wall=3.0, element_order=2.0)
    assert s.contact_penalty == 0.0 and s.bulk_ratio == 1000
    assert s.elements_through_wall == 3 and type(s.elements_through_wall) is int
    assert s.element_order == 2 and type(s.element_order) is int
    assert SectionSettings(elements_through_wall=np.int64(4)).elements_through_wall == 4
    assert SectionSettings(wall_thickness=np.float64(0.45)).wall_thickness == 0.45


def test_fem_table_reading_and_its_errors():
    s = section_settings(
        {
            "wall_thickness": "0.06 cm",
            "elements_through_wall": 3,
            "element_order": 2,
            "bulk_ratio": 2000,
            "contact_penalty": 0,
        }
    )
    assert s.wall_thickness == pytest.approx(0.6) and (s.elements_through_wall, s.element_order) == (3, 2)
    assert s.bulk_ratio == 2000.0 and s.contact_penalty == 0.0 and isinstance(s.contact_penalty, float)
    assert section_settings(None) == SectionSettings() and section_settings({}) == SectionSettings()
    s = section_settings({"elements_through_wall": 1, "element_order": 1})  # the least whole numbers
    assert (s.elements_through_wall, s.element_order) == (1, 1)
    for key, raw in (("elements_through_wall", True), ("elements_through_wall", 0), ("element_order", 1.0)):
        with pytest.raises(InputError) as err:
            section_settings({key: raw}, where="d.toml: [fem]")
        assert str(err.value) == f"d.toml: [fem]: {key} = {raw!r}: must be a whole number >= 1"
    for raw in (True, "5000"):
        with pytest.raises(InputError) as err:
            section_settings({"bulk_ratio": raw}, where="d.toml: [fem]")
        assert str(err.value) == f"d.toml: [fem]: bulk_ratio = {raw!r}: must be a number"
    with pytest.raises(InputError) as err:
        section_settings({"element_order": 3}, where="d.toml: [fem]")
    assert str(err.value) == "d.toml: [fem]: element_order = 3: must be 1 or 2"
    with pytest.raises(InputError, match=r"^\[fem\]: unknown key 'wall'"):  # where by default
        section_settings({"wall": "1 mm"})
    with pytest.raises(InputError) as err:
        section_settings({"wall": "1 mm"}, where="d.toml: [fem]")
    assert str(err.value).startswith(
        "d.toml: [fem]: unknown key 'wall' (expected one of base_thickness, bulk_ratio,"
    )
    with pytest.raises(InputError, match=r"^d\.toml: \[fem\] collar_height: expected a length"):
        section_settings({"collar_height": "2 kPa"}, where="d.toml: [fem]")


@pytest.mark.parametrize(
    "changes, message",
    [
        # fold_fillet must exceed t/2 = 0.25, exactly 0.25 too
        ({"fold_fillet": 0.25}, "fold_fillet = 0.25 mm: must exceed half the wall thickness (0.25 mm)"),
        # the thicker plate counts: the cap's 1.2 (not the base's 1.0), 0.6 not above it
        (
            {"cap_thickness": 1.2, "junction_fillet": 0.6},
            "junction_fillet = 0.6 mm: must exceed half the cap and base thickness (0.6 mm)",
        ),
        (
            {"base_thickness": 1.4, "junction_fillet": 0.7},
            "junction_fillet = 0.7 mm: must exceed half the cap and base thickness (0.7 mm)",
        ),
        (
            {"base_thickness": 1.6, "junction_fillet": 0.9, "collar_height": 0.8},
            "collar_height = 0.8 mm: must exceed half the cap and base thickness (0.8 mm), or the plates reach into the folds",
        ),
    ],
)
def test_plate_and_fillet_errors(changes, message):
    with pytest.raises(InputError) as err:
        build_section(PAPER.geometry, SectionSettings(**changes))
    assert str(err.value) == message


def test_layout_errors_name_the_sizes():
    # Issue 25: R2i and R3i are the chamber-facing radii, so a chamber 0.8 mm wide (R2i - R3i)
    # stays 0.8 mm wide under a 0.9 mm wall (it was refused: the centre lines were on R2i, R3i and
    # the chamber 0.8 - 0.9 mm wide). At the collars' straight start the chamber is 0.8 mm wide up
    # to the collars' thinning towards the 0.4 mm plates, at most (0.9 - 0.4) / 2 a side.
    g = SleeveGeometry(20.8, 20.0, 20.8, 20.0, 6.0, math.radians(60), 2)
    plates = dict(cap_thickness=0.4, base_thickness=0.4, junction_fillet=0.3)
    s = build_section(g, SectionSettings(wall_thickness=0.9, fold_fillet=0.5, **plates))
    r_in, r_out = s.cap_radii
    assert 20.0 - 0.25 <= r_in <= 20.0 and 20.8 <= r_out <= 20.8 + 0.25
    # an inner radius of 0.2 mm: the internal wall's surface (t/2 = 0.25 inside) passes the axis
    g = SleeveGeometry(10.0, 0.2, 10.0, 0.2, 4.33, math.radians(25), 4)
    with pytest.raises(InputError) as err:
        build_section(g, SectionSettings())
    assert (
        str(err.value)
        == "the section reaches the axis (r <= 0): the walls' radii are too small for their thickness"
    )


def test_a_section_close_to_the_axis_is_built():
    # R3i = 1.2 mm: the internal collar's chamber-facing surface lies t/2 = 0.25 mm inside it,
    # at r = 0.95 mm: near the axis, but off it
    g = SleeveGeometry(10.0, 1.2, 10.0, 1.2, 4.33, math.radians(25), 4)
    s = build_section(g, SectionSettings())
    assert 0 < s.points[:, 1].min() <= 0.95 + 1e-9


def test_fold_spacing_error_names_the_legs_angle():
    # S = 1, θ0 = 70°, n = 4, ρ = 0.46: the legs lie 2 h cos θ' apart, θ' = atan(h / w) their angle
    # from the horizontal, h = sin 70° = 0.9397 and w the solved reach
    g = SleeveGeometry(30.0, 20.0, 30.0, 20.0, 1.0, math.radians(70), 4)
    s = SectionSettings(wall_thickness=0.9, fold_fillet=0.46)
    w = sec._fold_reach(g, s)
    h = math.sin(math.radians(70))
    leg = math.atan2(h, w)
    with pytest.raises(InputError) as err:
        build_section(g, s)
    assert str(err.value) == (
        f"wall_thickness = 0.9 mm is not less than the fold spacing 2 S sin θ0 cos θ' = {2 * h * math.cos(leg):.4g} mm "
        f"(θ' = {math.degrees(leg):.3g}°, the legs' angle between the rounded folds): the folds of a wall would overlap"
    )
    assert 2 * h * math.cos(leg) < 0.9 < 2 * h * math.cos(math.radians(70)) * 1.5


def test_walls_too_close_name_the_clearance_and_the_nesting():
    # the earlier paper geometry (R2i 25, R3i 20, S 8.068, θ0 10°, n 6) nests; its legs lie
    # Δ h / √(h² + w²) apart (see below), Δ = R2i - R3i + t = 5.6 mm between the centre lines
    # (the chamber-facing surfaces at R2i, R3i), less than a 0.6 mm wall
    g = SleeveGeometry(24.6, 20.0, 25.0, 20.0, 8.068, math.radians(10), 6)
    s = SectionSettings(fold_fillet=0.4, wall_thickness=0.6)
    h = 8.068 * math.sin(math.radians(10))
    gap = 5.6 * h / math.hypot(h, sec._fold_reach(g, s))
    with pytest.raises(InputError) as err:
        build_section(g, s)
    assert str(err.value) == (
        f"wall_thickness = 0.6 mm is not less than the {gap:.4g} mm between the two walls' centre lines (nested walls: "
        "the internal wall's folds reach past R2i): the internal and external walls would cross"
    )


@pytest.mark.parametrize("R2, S, theta, n, t", [(25.0, 8.0, 10.0, 6, 0.3), (24.0, 15.0, 60.0, 2, 0.5)])
def test_nested_walls_clearance_is_the_legs_distance(R2, S, theta, n, t):
    # nested walls (R3i + w > R2i): the walls' legs are parallel, the internal wall's shifted by
    # Δ = R2i - R3i + t along r (the centre lines, t/2 off the chamber-facing R2i, R3i), so they lie Δ sin θ' = Δ h / √(h² + w²) apart. The second design
    # has two tall folds (h = 13 mm): the nearest point of the external leg to a point of the
    # internal one lies Δ w h / L² = 1.7 mm lower, so the band in which the clearance is measured
    # must reach up the whole stack.
    g = SleeveGeometry(R2, 20.0, R2, 20.0, S, math.radians(theta), n)
    s = build_section(g, SectionSettings(wall_thickness=t))
    h = S * math.sin(math.radians(theta))
    assert s.nested and s.fold_reach > R2 - 20.0
    # the legs' distance, sampled at element_size 0.5 along the legs: to 1e-9 (straight parts
    # are exact, the nearest point lies on a straight leg)
    assert s.clearance == pytest.approx((R2 - 20.0 + t) * h / math.hypot(h, s.fold_reach), rel=1e-9)


def test_a_junction_fillet_past_half_the_collar_is_not_a_crossing():
    # junction_fillet 1.0 on a 1.5 mm collar: the fillet between the internal collar and the base
    # rises to z = -0.5, inside the band (z >= -c/2) where the walls' clearance is measured. The
    # loop's first sample lies on it and was counted in both walls: a clearance of 0 and "the
    # walls would cross" (fixed). The walls are as far apart as with the default collars: their
    # least distance lies between the folds, which the collars do not change.
    g = BEFORE25.geometry
    s = build_section(
        g, SectionSettings(base_thickness=1.9, collar_height=1.5, junction_fillet=1.0, fold_fillet=0.26)
    )
    assert s.clearance > 1.0 and not s.nested
    assert s.clearance == pytest.approx(
        build_section(g, SectionSettings(fold_fillet=0.26)).clearance, rel=1e-9
    )


def test_a_collar_too_short_for_its_fillets_says_so():
    # a 1 mm collar under a 0.8 mm junction fillet and the wall's 0.4 mm fold fillet (0.4 tan(α/2)
    # more): no reach of the folds changes that, so the error names the collar (it named the fold
    # pitch before)
    with pytest.raises(
        InputError,
        match=rf"^the collar segment at z = -1 mm, r = {PAPER.geometry.outer_wall_radius + 0.25:.4g} mm is 1 mm long, "
        "too short for its fillets",  # the external collar's centre line: R2i + t/2
    ):
        build_section(PAPER.geometry, SectionSettings(collar_height=1.0, junction_fillet=0.8))


# --- the meshed section ------------------------------------------------------------------------


def test_meshed_section_of_an_odd_fold_count():
    # n = 5: the top is at an outer apex, so the cap spans R3i + w .. R2i + w; plates of unequal
    # thickness: base bottom at -c - 0.8/2, cap top at n h + c + 1.2/2
    g = SleeveGeometry(30.0, 20.0, 30.0, 20.0, 4.33, math.radians(25), 5)
    s = build_section(g, SectionSettings(cap_thickness=1.2, base_thickness=0.8, elements_through_wall=3))
    w = s.fold_reach
    top = 5 * 4.33 * math.sin(math.radians(25))
    assert s.top == pytest.approx(top, rel=1e-12)
    # measured on the mesh where the collars turn straight: at most the collars' thickening
    # towards the cap, (1.2 - 0.5) / 2 = 0.35 mm, inside the chamber-facing R3i + w, R2i + w
    r_in, r_out = s.cap_radii
    assert 20.0 + w <= r_in <= 20.0 + w + 0.35 and 30.0 + w - 0.35 <= r_out <= 30.0 + w
    assert s.cap_area == pytest.approx(math.pi * (r_out**2 - r_in**2), rel=1e-12)
    assert not s.nested
    assert s.height == pytest.approx(top + 2 * 2.0 + (1.2 + 0.8) / 2, rel=1e-12)
    assert s.points[s.cap_top, 0] == pytest.approx(np.full(len(s.cap_top), top + 2.0 + 0.6), abs=1e-12)
    assert s.points[s.base_bottom, 0] == pytest.approx(np.full(len(s.base_bottom), -2.0 - 0.4), abs=1e-12)
    # the cap's outer face: its straight part, from R2i + w - ρj towards R3i + w + ρj, in steps
    # of at most the element size
    r = s.points[s.cap_top, 1]
    # (the collars' centre lines at R2i + t/2 and R3i - t/2, t = 0.5 mm)
    assert (
        r.max() == pytest.approx(30.25 + w - 0.8, abs=1e-12)
        and 19.75 + w + 0.8 < r.min() < 19.75 + w + 0.8 + 0.5
    )
    # through the thickness: m + 1 = 4 points evenly spaced, the centre line their middle, the
    # plates' and walls' thickness end to end
    m = s.through.shape[1] - 1
    assert (
        m == 3
        and s.points.shape == (len(s.centre_line) * 4, 2)
        and s.cells.shape == (len(s.centre_line) * 3, 4)
    )
    ends = s.points[s.through[:, -1]] - s.points[s.through[:, 0]]
    steps = np.diff(s.points[s.through], axis=1)
    assert steps == pytest.approx(np.broadcast_to(ends[:, None, :] / 3, steps.shape), abs=1e-12)
    assert 0.5 * (s.points[s.through[:, 0]] + s.points[s.through[:, -1]]) == pytest.approx(
        s.centre_line, abs=1e-12
    )
    t = np.linalg.norm(ends, axis=1)
    assert t[s.part == sec.BASE] == pytest.approx(
        np.full(np.count_nonzero(s.part == sec.BASE), 0.8), abs=1e-12
    )
    assert t[s.part == sec.CAP] == pytest.approx(np.full(np.count_nonzero(s.part == sec.CAP), 1.2), abs=1e-12)
    walls = (s.part == sec.OUTER_WALL) | (s.part == sec.INNER_WALL)
    assert t[walls] == pytest.approx(np.full(np.count_nonzero(walls), 0.5), abs=1e-12)

    # the chamber surface inside the centre line, the outer surface outside it: the enclosed
    # areas (shoelace) nest, and the cells tile the strip between them
    def enclosed(loop):
        x, y = loop[:, 0], loop[:, 1]
        return 0.5 * abs(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))

    a_in, a_mid, a_out = enclosed(s.points[s.chamber]), enclosed(s.centre_line), enclosed(s.points[s.surface])
    assert a_in < a_mid < a_out
    p = s.points[s.cells]
    cell_area = 0.5 * np.sum(
        p[:, :, 0] * np.roll(p[:, :, 1], -1, 1) - np.roll(p[:, :, 0], -1, 1) * p[:, :, 1], axis=1
    )
    assert (cell_area > 0).all() and cell_area.sum() == pytest.approx(a_out - a_in, rel=1e-9)
    assert s.chamber.tolist() == s.through[:, -1].tolist() and s.surface.tolist() == s.through[:, 0].tolist()


def test_wall_lengths_of_a_section_moved_up():
    # every point moved up by d = 1 mm: the cap's plane moves with it (lift d), the base's stays at
    # z = 0, so each wall now counts, besides its n S, the lowest d of its collar below it: the
    # straight collar, d - ρ tan(α/2), and the part of the fold fillet at z = 0 that was below
    # the plane, ρ asin(tan(α/2)) (α = atan(w/h) the turn there, see _filleted_wall_length). A
    # radial shift changes nothing. The mesh samples that arc (a turn α = 71° here) in 5 pieces of
    # 14°, chords short by (0.25 rad)²/24 = 2.6e-3 of their length, and the chord that crosses
    # z = 0 is cut by its z fraction: 3e-3 mm.
    g = PAPER.geometry
    s = build_section(g, SectionSettings())
    h = g.fold_length * math.sin(g.fold_angle)
    a = math.atan2(s.fold_reach, h)
    rho = s.settings.fold_fillet
    extra = 1.0 - rho * math.tan(a / 2) + rho * math.asin(math.tan(a / 2))
    rest = np.array(s.wall_lengths())
    assert np.array(s.wall_lengths(s.points + [1.0, 0.0])) - rest == pytest.approx([extra, extra], abs=3e-3)
    assert np.array(s.wall_lengths(s.points + [0.0, 2.0])) == pytest.approx(rest, abs=1e-9)
    # everything up by d = 0.5, the cap's outer face by 2d: the planes now lie d below the walls'
    # ends and d above them, and each wall counts the same extra piece at both ends (the fold
    # fillet at the top turns by α too)
    moved = s.points + [0.5, 0.0]
    moved[s.cap_top, 0] += 0.5
    extra = 0.5 - rho * math.tan(a / 2) + rho * math.asin(math.tan(a / 2))
    assert np.array(s.wall_lengths(moved)) - rest == pytest.approx([2 * extra, 2 * extra], abs=6e-3)
    assert np.array(s.wall_lengths(s.points.copy())) == pytest.approx(rest, abs=1e-12)


def test_part_names_mesh_and_plot():
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.collections import PolyCollection

    s = build_section(PAPER.geometry, SectionSettings(element_size=1.0))
    names = [s.part_name(label) for label in (BASE, COLLAR, OUTER_WALL, CAP, INNER_WALL, FILLET)]
    assert names == ["base", "collar", "outer wall", "cap", "inner wall", "fillet"]
    mesh = s.mesh()
    assert (mesh.npoints, mesh.ncells, mesh.cell_type) == (len(s.points), len(s.cells), "quad")
    ax = s.plot()
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("radius r [mm]", "axial position z [mm]")
    assert ax.figure.get_size_inches().tolist() == [4.0, 6.0]  # a tall figure for a tall section
    assert ax.get_aspect() == 1.0
    (polys,) = [c for c in ax.collections if isinstance(c, PolyCollection)]
    paths = polys.get_paths()
    assert len(paths) == len(s.cells)
    # drawn as (r, z): the first cell's corners swapped
    assert paths[0].vertices[:4] == pytest.approx(s.points[s.cells[0]][:, ::-1], abs=1e-12)
    # on deformed points, into given axes, with a style of one's own
    import matplotlib.pyplot as plt

    _, ax2 = plt.subplots()
    assert s.plot(ax2, points=s.points + [3.0, 0.0], facecolor="red") is ax2
    (moved,) = ax2.collections
    assert moved.get_paths()[0].vertices[:4] == pytest.approx(
        s.points[s.cells[0]][:, ::-1] + [0.0, 3.0], abs=1e-12
    )
    assert moved.get_facecolor()[0][:3] == pytest.approx((1.0, 0.0, 0.0))
    assert moved.get_linewidth()[0] == pytest.approx(0.3)
    plt.close("all")


@settings(max_examples=10, deadline=None)
@given(
    n=st.integers(2, 9),
    S=st.floats(4.0, 9.0),
    theta=st.floats(15.0, 40.0),
    rho=st.floats(0.26, 0.4),
)
def test_any_design_keeps_each_wall_n_s_long(n, S, theta, rho):
    # property: for any design whose fillets fit (pitch S sin θ0 >= 1 mm > 2ρ), the solved reach
    # is the hand one of a filleted wall (n - 1 folds turning 2α, two ends turning α) and both
    # walls are n S long between the base's and the cap's planes (tolerances as in the
    # parametrized test above)
    g = SleeveGeometry(40.0, 20.0, 40.0, 20.0, S, math.radians(theta), n)
    s = SectionSettings(fold_fillet=rho)
    w = sec._fold_reach(g, s)
    assert w == pytest.approx(_reach_by_hand(g, rho), abs=3e-4)
    outer, inner = sec._wall_lengths(g, s, w)
    assert outer == pytest.approx(n * S, abs=1e-5) and inner == pytest.approx(n * S, abs=1e-5)


def test_the_cap_area_is_the_chamber_the_mesh_has_with_walls_where_the_paper_puts_them():
    # Issue 25. §2.4: R2i is the inner radius of the external wall, R3i the corresponding radius
    # of the internal wall: the chamber's surfaces are at R2i = 25 and R3i = 20 mm. With plates
    # as thick as the wall (no thickening along the collars) the chamber's top edge, measured on
    # the mesh, is exactly there, and the area the pressure pushes the cap with is
    # π (25² - 20²) = 706.858 mm² (typed by hand). Before the fix the centre lines lay on R2i
    # and R3i: the mesh's chamber was π (24.75² - 20.25²) = 636.17 mm² while cap_area reported
    # the design's 706.86 (the 693 vs 762 mm² on the paper design).
    g = SleeveGeometry(25.0, 20.0, 25.0, 20.0, 4.33, math.radians(25), 6)
    s = build_section(
        g, SectionSettings(wall_thickness=0.5, cap_thickness=0.5, base_thickness=0.5, junction_fillet=0.4)
    )
    assert s.cap_radii == pytest.approx((20.0, 25.0), abs=1e-9)
    assert s.cap_area == pytest.approx(706.858347, abs=1e-5)
    # the chamber-facing surface of the straight collars, node by node: r = 25 and 20 mm
    r = s.points[s.chamber, 1]
    z = s.points[s.chamber, 0]
    straight = (z > s.top + 0.5) & (z < s.top + 1.5)  # middle of the 2 mm collars
    assert np.sort(np.unique(np.round(r[straight], 9))).tolist() == [20.0, 25.0]
    # thicker plates thicken the collars towards the cap: the chamber there is narrower, and the
    # reported area follows the mesh (less than the design's annulus, by at most the thickening)
    s = build_section(g, SectionSettings(wall_thickness=0.5))
    assert math.pi * (24.75**2 - 20.25**2) < s.cap_area < 706.858347


@pytest.mark.parametrize("n", [5, 6])
def test_the_cap_radii_are_the_thickened_collars_chamber_faces_at_the_plane(n):
    # Plates thicker than the wall thicken the collars linearly, t(z) = t_w + (t_c - t_w)(z - top)/c
    # over the collar height c above the walls' top (the module's rule): a straight collar's
    # chamber face is then the straight line r = r_c ± t(z)/2 about its centre line r_c (R3i - t_w/2
    # and R2i + t_w/2, plus the fold reach for odd n). The cap radii are where that face crosses
    # the plane z0 at which the collars turn straight (their lowest straight centre-line samples
    # above the top, the higher of the two sides): R3i - t_w/2 + t(z0)/2 and R2i + t_w/2 - t(z0)/2.
    # A linear interpolation between nodes on that line is exact: 1e-9 mm.
    from lssa.fem.section import COLLAR

    g = SleeveGeometry(30.0, 20.0, 30.0, 20.0, 4.33, math.radians(25), n)
    cfg = SectionSettings(cap_thickness=1.2, base_thickness=0.8, elements_through_wall=3)
    s = build_section(g, cfg)
    z = s.centre_line[:, 0]
    collar = (s.part == COLLAR) & (z > s.top)
    r = s.centre_line[:, 1]
    mid = 0.5 * (r[collar].min() + r[collar].max())
    z0 = max(z[collar & (r > mid)].min(), z[collar & (r <= mid)].min())
    assert s.top < z0 < s.top + cfg.collar_height
    t = cfg.wall_thickness + (1.2 - cfg.wall_thickness) * (z0 - s.top) / cfg.collar_height
    w = s.fold_reach if n % 2 else 0.0
    r_in, r_out = s.cap_radii
    assert r_in == pytest.approx(20.0 + w - cfg.wall_thickness / 2 + t / 2, abs=1e-9)
    assert r_out == pytest.approx(30.0 + w + cfg.wall_thickness / 2 - t / 2, abs=1e-9)
    assert s.cap_area == pytest.approx(math.pi * (r_out**2 - r_in**2), rel=1e-12)


def test_every_quad_of_a_section_is_counter_clockwise():
    # the quads are oriented counter-clockwise in (x = z, y = r): each one's shoelace area
    # ½ Σ (x_k y_{k+1} - x_{k+1} y_k) is positive, and they add up to the strip's area (the
    # quads tile it); n = 5 and 6, thin and thick plates
    for n, cfg in ((5, SectionSettings(cap_thickness=1.2, base_thickness=0.8)), (6, SectionSettings())):
        g = SleeveGeometry(30.0, 20.0, 30.0, 20.0, 4.33, math.radians(25), n)
        s = build_section(g, cfg)
        p = s.points[s.cells]
        x, y = p[:, :, 0], p[:, :, 1]
        area = 0.5 * (x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y).sum(axis=1)
        assert (area > 0).all()


def test_the_last_checks_name_a_mesh_that_folds_or_a_surface_that_crosses(monkeypatch):
    # The named layout errors come first (_check_layout); with them skipped, a section whose
    # walls cross (the docstring's nested walls, 0.6 mm thick where 0.573 mm separate the centre
    # lines) reaches the catch-all checks of the mesh itself, which name where: a point of the
    # section, z within its height (-c - t/2 .. n h + c + t/2) and r within its radii.
    g = SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, math.radians(10), 6)
    monkeypatch.setattr(sec, "_check_layout", lambda *args: 1.0)
    with pytest.raises(InputError) as err:
        build_section(g, SectionSettings(wall_thickness=0.6))
    message = str(err.value)
    import re

    found = re.match(
        r"^the (mesh folds over itself|section's surface crosses itself) near z = (\S+) mm, r = (\S+) mm",
        message,
    )
    assert found, message
    z, r = float(found.group(2)), float(found.group(3))
    top = 6 * 8.0 * math.sin(math.radians(10))
    assert -2.0 - 0.3 <= z <= top + 2.0 + 0.3 and 19.0 <= r <= 27.0
    if found.group(1).startswith("section"):
        assert message.endswith(": thinner walls, smaller fillets or a wider chamber")


def test_a_mesh_that_folds_over_itself_is_named_where(monkeypatch):
    # A thickness turned negative at one centre-line sample k swaps the section's two surfaces
    # there, so the quads on either side of that sample fold over (their shoelace areas change
    # sign however the quads are listed): the error names a point of those quads, within about
    # an element (0.5 mm here) of the sample.
    g = SleeveGeometry(30.0, 20.0, 30.0, 20.0, 4.33, math.radians(25), 6)
    thickness = sec._thickness
    at = {}

    def flipped(xs, ps, geometry, settings):
        t = thickness(xs, ps, geometry, settings).copy()
        k = len(xs) // 3
        at["sample"] = xs[k]
        t[k] = -t[k]
        return t

    monkeypatch.setattr(sec, "_thickness", flipped)
    with pytest.raises(InputError) as err:
        build_section(g, SectionSettings())
    import re

    found = re.match(r"^the mesh folds over itself near z = (\S+) mm, r = (\S+) mm$", str(err.value))
    assert found, str(err.value)
    z, r = float(found.group(1)), float(found.group(2))
    assert abs(z - at["sample"][0]) <= 0.5 and abs(r - at["sample"][1]) <= 0.5
