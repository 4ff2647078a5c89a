"""The cluster potential field: constants, gradient, peaks (docs/models/potential_field.md)."""

import math

import numpy as np
import pytest
from formflight.cluster import field, field_constants, field_peak

D, KO = 1000.0, 200.0


def test_constants_follow_from_spacing_and_keep_out():
    k = field_constants(D, KO)
    # L = d / 4: second neighbours at 1.6 d pull with exp(-2.4) = 9 % of the nearest's ridge.
    assert k["ridge_length_m"] == pytest.approx(D / 4, rel=1e-14)
    assert math.exp(-0.6 / k["lambda"]) == pytest.approx(math.exp(-2.4), rel=1e-12)
    # Peak at d: 6 c = exp(-1/lambda) / lambda; a = c d^6 for k = 1.
    assert 6 * k["c"] == pytest.approx(math.exp(-1 / k["lambda"]) / k["lambda"], rel=1e-14)
    assert k["a_m6"] == pytest.approx(k["c"] * D**6, rel=1e-14)
    # The field has no peak unless lambda > 1/7: q''(1) = exp(-1/l)(1/l)(1/l - 7) < 0.
    lam = k["lambda"]
    assert math.exp(-1 / lam) / lam * (1 / lam - 7) < 0


def test_reach_is_the_second_root_of_the_closed_form():
    # Beyond the peak q'(rho) = 0 again where 7 ln rho + ln(6 c lambda) = -rho/lambda... i.e.
    # 7 ln rho = (rho - 1) / lambda; check the returned root satisfies it.
    k = field_constants(D, KO)
    rho, lam = k["reach"], k["lambda"]
    assert 7 * math.log(rho) == pytest.approx((rho - 1) / lam, rel=1e-9)
    # ... and it exceeds two spacings (satellites on opposite sides of a third attract).
    assert rho > 2.0


def test_gradient_matches_finite_differences():
    rng = np.random.default_rng(5)
    src = rng.uniform(-2000, 2000, (4, 3))
    pts = rng.uniform(-1500, 1500, (20, 3))
    for s in (None, 5000.0):
        q, g = field(pts, src, D, KO, working_spacing_m=s)
        h = 1e-3
        for c in range(3):
            e = np.zeros(3)
            e[c] = h
            qp, _ = field(pts + e, src, D, KO, working_spacing_m=s)
            qm, _ = field(pts - e, src, D, KO, working_spacing_m=s)
            fd = (qp - qm) / (2 * h)
            np.testing.assert_allclose(g[:, c], fd, rtol=1e-6, atol=1e-9 * np.abs(g).max())


def test_single_peak_at_the_spacing_and_scaled_peak():
    # Closed form: one satellite's field peaks at r = d (or at the working spacing s).
    p = field_peak([700.0, 300.0, 100.0], np.zeros((1, 3)), D, KO)
    assert np.linalg.norm(p) == pytest.approx(D, rel=1e-9)
    p = field_peak([700.0, 300.0, 100.0], np.zeros((1, 3)), D, KO, working_spacing_m=4000.0)
    assert np.linalg.norm(p) == pytest.approx(4000.0, rel=1e-9)
    # And on a radial line the grid maximum falls on d.
    r = np.linspace(300.0, 3000.0, 27001)
    q, _ = field(np.column_stack([r, 0 * r, 0 * r]), np.zeros((1, 3)), D, KO)
    assert r[np.argmax(q)] == pytest.approx(D, abs=0.1)


def test_two_satellites_give_the_equilateral_apex():
    # Two satellites one spacing apart: on the bisector the net field is 2 q(r), highest
    # at r = d, the apex of the equilateral triangle.
    src = np.array([[0.0, 0.0, 0.0], [D, 0.0, 0.0]])
    p = field_peak([300.0, 600.0, 0.0], src, D, KO, planar=True)
    np.testing.assert_allclose(p, [D / 2, D * math.sqrt(3) / 2, 0.0], atol=1e-6)


@pytest.mark.parametrize("spacing,keep_out,ridge,msg", [
    (1000.0, 600.0, None, "keep_out_m"),
    (-1.0, 100.0, None, "spacing_m"),
    (1000.0, 200.0, 100.0, "ridge_length_m"),
])
def test_bad_constants_name_the_field(spacing, keep_out, ridge, msg):
    with pytest.raises(ValueError, match=msg):
        field_constants(spacing, keep_out, ridge)
