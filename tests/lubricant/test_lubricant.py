"""Lubricant: Walther/ASTM D341 against the guide's published constants and catalogue points."""

import numpy as np
import pytest

from thrustdyn.errors import InputError
from thrustdyn.case import build_lubricant
from thrustdyn.lubricant import Lubricant
from thrustdyn.units import celsius_to_kelvin


def test_vg32_walther_constants_match_guide():
    # guide §1: A ≈ 9.5308, B ≈ 3.7466 (4 decimals given -> 1e-4 tolerance)
    a, b = build_lubricant("ISO VG32").walther_AB
    assert a == pytest.approx(9.5308, abs=1e-4)
    assert b == pytest.approx(3.7466, abs=1e-4)


@pytest.mark.parametrize("t_C, nu_cSt", [(45.0, 26.1), (55.0, 18.0), (75.0, 9.7)])
def test_vg32_viscosity_at_guide_temperatures(t_C, nu_cSt):
    # guide values are rounded to 0.1 cSt
    nu = float(build_lubricant("ISO VG32").kinematic_viscosity_m2_s(celsius_to_kelvin(t_C))) * 1e6
    assert nu == pytest.approx(nu_cSt, abs=0.06)


@pytest.mark.parametrize("name, nu40, nu100", [("ISO VG32", 32.0, 5.4), ("ISO VG46", 46.0, 6.8), ("ISO VG68", 68.0, 8.7)])
def test_catalogue_points_are_reproduced(name, nu40, nu100):
    oil = build_lubricant(name)
    nu = oil.kinematic_viscosity_m2_s(celsius_to_kelvin(np.array([40.0, 100.0]))) * 1e6
    np.testing.assert_allclose(nu, [nu40, nu100], rtol=1e-10)


def test_dynamic_viscosity_density_and_slope():
    oil = build_lubricant("VG32")
    t = celsius_to_kelvin(55.0)
    rho = float(oil.density_kg_m3(t))
    assert rho == pytest.approx(870.0 * (1 - 6.4e-4 * 40.0))
    assert float(oil.dynamic_viscosity_Pa_s(t)) == pytest.approx(float(oil.kinematic_viscosity_m2_s(t)) * rho)
    # d ln(mu)/dT against a central difference of the law itself (independent route)
    d = 1e-3
    fd = (np.log(oil.dynamic_viscosity_Pa_s(t + d)) - np.log(oil.dynamic_viscosity_Pa_s(t - d))) / (2 * d)
    assert float(oil.viscosity_temperature_slope(t)) == pytest.approx(float(fd), rel=1e-6)


def test_exponential_fit_is_not_walther():
    # guide §1: an exponential through 45 and 75 °C misses the 55 °C value by >= several %
    oil = build_lubricant("ISO VG32")
    t = celsius_to_kelvin(np.array([45.0, 55.0, 75.0]))
    nu = oil.kinematic_viscosity_m2_s(t)
    b = np.log(nu[2] / nu[0]) / (t[2] - t[0])
    nu55_exp = nu[0] * np.exp(b * (t[1] - t[0]))
    assert abs(nu55_exp / nu[1] - 1.0) > 0.03


def test_names_and_errors():
    assert build_lubricant("iso vg 46").name == "ISO VG46"
    with pytest.raises(InputError, match="lubricant"):
        build_lubricant("VG1000")
    with pytest.raises(InputError, match="nu2_cSt"):
        Lubricant(name="bad", nu1_cSt=10.0, nu2_cSt=20.0)
    with pytest.raises(InputError, match="constant_viscosity_Pa_s"):
        Lubricant(name="bad", nu1_cSt=32.0, nu2_cSt=5.4, constant_viscosity_Pa_s=0.0)
    with pytest.raises(InputError, match="temperature_K"):
        build_lubricant("VG32").dynamic_viscosity_Pa_s(-1.0)


@pytest.mark.parametrize("t_C", [20.0, 55.0, 120.0, 300.0])
def test_viscosity_point_equals_the_array_laws(t_C):
    # the scalar form against the array laws (another code path) and the slope against a
    # central difference of ln μ
    oil = build_lubricant("ISO VG32")
    t = celsius_to_kelvin(t_C)
    mu, slope = oil.viscosity_point(t)
    assert isinstance(mu, float) and isinstance(slope, float)
    assert mu == pytest.approx(float(oil.dynamic_viscosity_Pa_s(t)), rel=1e-13)
    assert slope == pytest.approx(float(oil.viscosity_temperature_slope(t)), rel=1e-12)
    d = 1e-3
    fd = (np.log(oil.dynamic_viscosity_Pa_s(t + d)) - np.log(oil.dynamic_viscosity_Pa_s(t - d))) / (2 * d)
    assert slope == pytest.approx(float(fd), rel=1e-6)


def test_viscosity_and_slope_equal_the_separate_laws():
    # one evaluation for a field: the numbers of dynamic_viscosity_Pa_s and
    # viscosity_temperature_slope (bit for bit), the slope against a central difference of ln μ
    oil = build_lubricant("ISO VG32")
    t = celsius_to_kelvin(np.array([[20.0, 55.0], [120.0, 300.0]]))
    mu, slope = oil.viscosity_and_slope(t)
    assert mu.shape == slope.shape == t.shape
    np.testing.assert_array_equal(mu, oil.dynamic_viscosity_Pa_s(t))
    np.testing.assert_array_equal(slope, oil.viscosity_temperature_slope(t))
    d = 1e-3
    fd = (np.log(oil.dynamic_viscosity_Pa_s(t + d)) - np.log(oil.dynamic_viscosity_Pa_s(t - d))) / (2 * d)
    np.testing.assert_allclose(slope, fd, rtol=1e-6)
    iso = Lubricant(name="isoviscous", nu1_cSt=32.0, nu2_cSt=5.4, constant_viscosity_Pa_s=0.0155)
    mu, slope = iso.viscosity_and_slope(t)
    np.testing.assert_array_equal(mu, np.full(t.shape, 0.0155))
    np.testing.assert_array_equal(slope, np.zeros(t.shape))
    with pytest.raises(InputError, match="temperature_K"):
        oil.viscosity_and_slope(np.array([330.0, -1.0]))
    with pytest.raises(InputError, match="density law"):
        oil.viscosity_and_slope(np.array([330.0, 5000.0]))


def test_viscosity_point_constant_oil_and_errors():
    iso = Lubricant(name="isoviscous", nu1_cSt=32.0, nu2_cSt=5.4, constant_viscosity_Pa_s=0.0155)
    assert iso.viscosity_point(330.0) == (0.0155, 0.0)
    oil = build_lubricant("ISO VG32")
    for bad in (-1.0, 0.0, float("nan")):
        with pytest.raises(InputError, match="temperature_K"):
            oil.viscosity_point(bad)
    with pytest.raises(InputError, match="density law"):
        oil.viscosity_point(5000.0)
