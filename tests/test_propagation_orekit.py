"""Agreement with Orekit (stored reference, validation/orekit/README.md) on the same force
model and constants: EGM2008 J2..J6, 10 orbits from a 650 km, 98 deg orbit."""

from pathlib import Path

import formflight as ff
import numpy as np
from formflight.io.tables import read_table

REF = Path(__file__).resolve().parents[1] / "validation" / "orekit" / "egm2008_zonal6_10orbits.csv"
POS = ["pos_eci_x_m", "pos_eci_y_m", "pos_eci_z_m"]
VEL = ["vel_eci_x_m_s", "vel_eci_y_m_s", "vel_eci_z_m_s"]


def load():
    cols = read_table(REF)
    return cols["t_s"], np.column_stack([cols[c] for c in POS + VEL])


def test_dop853_agrees_with_orekit_within_1_cm_over_10_orbits():
    t, ref = load()
    duration = t[-1]
    res = ff.propagate(ref[0], duration, integrator="dop853", rtol=1e-13, atol=1e-9, step=300.0)
    np.testing.assert_array_equal(res.t, t)  # the same output grid
    err = np.linalg.norm(res.states[:, :3] - ref[:, :3], axis=1)
    assert err.max() < 0.01, err.max()
    assert np.linalg.norm(res.states[-1, 3:] - ref[-1, 3:]) < 1e-5


def test_rk4_1s_agrees_with_orekit_within_1_cm_after_10_orbits():
    t, ref = load()
    res = ff.propagate(ref[0], t[-1], integrator="rk4", step=1.0)
    idx = np.searchsorted(res.t, t)
    np.testing.assert_array_equal(res.t[idx], t)
    err = np.linalg.norm(res.states[idx, :3] - ref[:, :3], axis=1)
    assert err.max() < 0.01, err.max()
