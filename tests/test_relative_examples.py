"""The relative-motion examples run and assert what they show."""

import importlib.util
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_orbital_rate_fig7_example(tmp_path):
    out = tmp_path / "fig7.png"
    figures = _load("orbital_rate_fig7").main(out)  # the example asserts its claims itself
    assert out.stat().st_size > 10_000
    # Figures stated in docs/validation.md.
    assert figures["j2j6_eq17_error_rad_s"] == pytest.approx(1.300e-4, rel=0.01)
    assert figures["j2j6_bd_error_rad_s"] == pytest.approx(2.75e-6, rel=0.02)
    assert figures["point_mass_bd_minus_eq17_rad_s"] == pytest.approx(3.58e-7, rel=0.02)
