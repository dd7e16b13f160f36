"""A lubricant as validated data: viscosity (Walther, from two catalogue points), density,
specific heat and thermal conductivity versus temperature."""

from __future__ import annotations

import math

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from thrustdyn.errors import InputError, input_error_from_validation
from thrustdyn.lubricant.walther import (
    WALTHER_MIN_CST,
    WALTHER_SHIFT_CST,
    walther_coefficients,
    walther_kinematic_viscosity_cSt,
    walther_point,
    walther_viscosity_and_slope,
)
from thrustdyn.units import celsius_to_kelvin, cst_to_m2_s, kelvin_to_celsius

REFERENCE_DENSITY_TEMPERATURE_K = celsius_to_kelvin(15.0)

WALTHER_EXTRAPOLATION_COLD_K = 20.0
"""How far below the cold catalogue point t1 the Walther line is trusted [K]. Below it the
viscosity of a mineral oil rises faster than the line (the oil nears its pour point, waxes
form), so a film computed there is an extrapolation of the law, not a prediction."""
WALTHER_EXTRAPOLATION_HOT_K = 50.0
"""How far above the hot catalogue point t2 the Walther line is trusted [K] (also capped where
ν falls to the 2 cSt lower end of the simple ASTM D341 form)."""


class _Validated(BaseModel):
    """Frozen, extra-forbidding model whose validation errors are InputError."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    def __init__(self, **data):
        try:
            super().__init__(**data)
        except ValidationError as error:
            raise input_error_from_validation(error, type(self).__name__) from None


class Lubricant(_Validated):
    """Oil properties versus temperature, as validated data.

    Viscosity: Walther / ASTM D341 through the catalogue points (T1, ν1) and (T2, ν2); dynamic
    viscosity μ = ν·ρ(T). Density: ρ(T) = ρ_15·(1 − α·(T − 15 °C)). Specific heat and
    conductivity constant. ``constant_viscosity_Pa_s`` replaces the Walther law by a constant
    (isoviscous studies and tests).

    Parameters
    ----------
    name : str
        Name of the oil.
    t1_C, t2_C : float
        Catalogue temperatures [°C] (default 40 and 100 °C), t2_C > t1_C.
    nu1_cSt, nu2_cSt : float
        Kinematic viscosities there [cSt], nu2_cSt < nu1_cSt, both > 2 cSt.
    density_15C_kg_m3 : float
        ρ at 15 °C [kg/m³].
    density_coefficient_per_K : float
        Thermal expansion coefficient α [1/K].
    specific_heat_J_kgK : float
        c_p [J/(kg·K)].
    thermal_conductivity_W_mK : float
        k [W/(m·K)].
    constant_viscosity_Pa_s : float, optional
        A constant dynamic viscosity [Pa·s] replacing the Walther law.
    source : str
        Where the data come from.

    Raises
    ------
    InputError
        On a value out of range or catalogue points out of order.

    References
    ----------
    ASTM D341, Standard practice for viscosity-temperature equations for liquid petroleum
    products.
    """

    name: str
    t1_C: float = Field(40.0, description="First catalogue temperature [°C]")
    nu1_cSt: float = Field(gt=2.0, description="Kinematic viscosity at t1_C [cSt]")
    t2_C: float = Field(100.0, description="Second catalogue temperature [°C]")
    nu2_cSt: float = Field(gt=2.0, description="Kinematic viscosity at t2_C [cSt]")
    density_15C_kg_m3: float = Field(870.0, gt=500.0, lt=1500.0)
    density_coefficient_per_K: float = Field(6.4e-4, ge=0.0, lt=5e-3)
    specific_heat_J_kgK: float = Field(1950.0, gt=0.0)
    thermal_conductivity_W_mK: float = Field(0.13, gt=0.0)
    constant_viscosity_Pa_s: float | None = Field(None, gt=0.0)
    source: str = ""

    @model_validator(mode="after")
    def _check_points(self):
        if self.t2_C <= self.t1_C:
            raise ValueError(f"t2_C = {self.t2_C} must exceed t1_C = {self.t1_C}")
        if self.nu2_cSt >= self.nu1_cSt:
            raise ValueError(
                f"nu2_cSt = {self.nu2_cSt} must be below nu1_cSt = {self.nu1_cSt} "
                "(viscosity falls with temperature)"
            )
        return self

    @property
    def walther_AB(self) -> tuple[float, float]:
        """Walther constants (A, B) of log10 log10(ν + 0.7) = A − B·log10 T, ν in cSt, T in K."""
        return walther_coefficients(
            celsius_to_kelvin(self.t1_C), self.nu1_cSt, celsius_to_kelvin(self.t2_C), self.nu2_cSt
        )

    @property
    def validity_range_C(self) -> tuple[float, float]:
        """Temperatures over which the viscosity law is trusted [°C].

        From t1_C − WALTHER_EXTRAPOLATION_COLD_K to the lower of t2_C + WALTHER_EXTRAPOLATION_HOT_K
        and the temperature where the Walther ν falls to WALTHER_MIN_CST (the lower end of
        the simple ASTM D341 form: log10 T = (A − log10 log10(2 + 0.7))/B). A constant-viscosity
        oil is bounded only by its density law.

        Returns
        -------
        (float, float)
            Coldest and hottest trusted temperature [°C].
        """
        if self.constant_viscosity_Pa_s is not None:
            hot_K = REFERENCE_DENSITY_TEMPERATURE_K + 1.0 / self.density_coefficient_per_K \
                if self.density_coefficient_per_K > 0 else np.inf
            return kelvin_to_celsius(0.0), float(kelvin_to_celsius(hot_K))
        a, b = self.walther_AB
        t_min_cst_K = 10.0 ** ((a - np.log10(np.log10(WALTHER_MIN_CST + WALTHER_SHIFT_CST))) / b)
        hot_C = min(self.t2_C + WALTHER_EXTRAPOLATION_HOT_K, kelvin_to_celsius(float(t_min_cst_K)))
        return self.t1_C - WALTHER_EXTRAPOLATION_COLD_K, hot_C

    def validity_findings(self, coldest_K: float, hottest_K: float, where: str = "") -> list[str]:
        """Sentences naming temperatures outside :attr:`validity_range_C` (warnings).

        Parameters
        ----------
        coldest_K, hottest_K : float
            Coldest and hottest temperature the oil is used at [K].
        where : str
            What the temperatures are of (prefix of the sentences).

        Returns
        -------
        list of str
            One sentence per end exceeded; empty when both lie inside.
        """
        lo_C, hi_C = self.validity_range_C
        prefix = f"{where}: " if where else ""
        found = []
        cold_C = kelvin_to_celsius(float(coldest_K))
        hot_C = kelvin_to_celsius(float(hottest_K))
        if cold_C < lo_C:
            found.append(f"{prefix}oil temperature {cold_C:.1f} °C is below the validity of "
                         f"the {self.name} viscosity law ({lo_C:g} °C): results are an "
                         "extrapolation, not a prediction")
        if hot_C > hi_C:
            found.append(f"{prefix}oil temperature {hot_C:.1f} °C is above the validity of "
                         f"the {self.name} viscosity law ({hi_C:.4g} °C): results are an "
                         "extrapolation, not a prediction")
        return found

    def too_viscous(self, inlet_temperature_K: float, detail: str) -> InputError | None:
        """The error of an inlet colder than the viscosity law's range where the solver
        failed: the oil is too viscous there (None when the inlet lies inside the range,
        the failure then has another cause).

        Parameters
        ----------
        inlet_temperature_K : float
            Oil inlet temperature [K].
        detail : str
            What failed (appended to the reason).

        Returns
        -------
        InputError or None
            Naming ``inlet_temperature_C`` with the temperature in °C (as given).
        """
        lo_C, _ = self.validity_range_C
        cold_C = round(float(kelvin_to_celsius(float(inlet_temperature_K))), 9)
        if not cold_C < lo_C:
            return None
        return InputError("inlet_temperature_C", cold_C, (
            f"the oil is too viscous: {self.name} is below its viscosity law's range (from "
            f"{lo_C:g} °C) and {detail}"))

    def density_kg_m3(self, temperature_K):
        """Density ρ(T) = ρ_15·(1 − α·(T − 288.15 K)).

        Parameters
        ----------
        temperature_K : float or array_like
            Temperature T [K].

        Returns
        -------
        numpy.ndarray
            ρ [kg/m³], of the shape of ``temperature_K``.
        """
        t = np.asarray(temperature_K, dtype=float)
        return self.density_15C_kg_m3 * (
            1.0 - self.density_coefficient_per_K * (t - REFERENCE_DENSITY_TEMPERATURE_K)
        )

    def kinematic_viscosity_m2_s(self, temperature_K):
        """Kinematic viscosity ν(T) (Walther), or μ_const/ρ(T) for a constant-viscosity oil.

        Parameters
        ----------
        temperature_K : float or array_like
            Temperature T [K].

        Returns
        -------
        numpy.ndarray
            ν [m²/s], of the shape of ``temperature_K``.
        """
        if self.constant_viscosity_Pa_s is not None:
            return self.constant_viscosity_Pa_s / self.density_kg_m3(temperature_K)
        a, b = self.walther_AB
        return cst_to_m2_s(walther_kinematic_viscosity_cSt(temperature_K, a, b))

    def dynamic_viscosity_Pa_s(self, temperature_K):
        """Dynamic viscosity μ(T) = ν(T)·ρ(T), or the constant viscosity if one is set.

        Parameters
        ----------
        temperature_K : float or array_like
            Temperature T [K], finite and > 0.

        Returns
        -------
        numpy.ndarray
            μ [Pa·s], of the shape of ``temperature_K``.

        Raises
        ------
        InputError
            For a non-finite or non-positive temperature, or one beyond the density law (ρ <= 0).
        """
        t = _checked_temperature(temperature_K)
        if self.constant_viscosity_Pa_s is not None:
            return np.full_like(t, self.constant_viscosity_Pa_s) if t.ndim else np.float64(
                self.constant_viscosity_Pa_s
            )
        return self.kinematic_viscosity_m2_s(t) * self._density_in_range(t)

    def _density_in_range(self, t):
        """ρ(T) of checked temperatures, refused (InputError) beyond the density law (ρ <= 0)."""
        rho = self.density_kg_m3(t)
        if np.any(rho <= 0.0):
            raise InputError("temperature_K", float(np.max(t)), "beyond the range of the density law")
        return rho

    def viscosity_point(self, temperature_K: float) -> tuple[float, float]:
        """μ(T) and d ln μ/dT at one temperature, as Python floats: the values of
        :meth:`dynamic_viscosity_Pa_s` and :meth:`viscosity_temperature_slope` from one
        evaluation of the laws (for scalar root finding).

        Parameters
        ----------
        temperature_K : float
            Temperature T [K], finite and > 0.

        Returns
        -------
        viscosity_Pa_s, slope_per_K : float
            μ [Pa·s] and d ln μ/dT [1/K] (0 at constant viscosity).

        Raises
        ------
        InputError
            As :meth:`dynamic_viscosity_Pa_s`.
        """
        t = float(temperature_K)
        if not (math.isfinite(t) and t > 0.0):
            raise InputError("temperature_K", t, "must be finite and > 0 K")
        if self.constant_viscosity_Pa_s is not None:
            return float(self.constant_viscosity_Pa_s), 0.0
        alpha = self.density_coefficient_per_K
        rho = self.density_15C_kg_m3 * (1.0 - alpha * (t - REFERENCE_DENSITY_TEMPERATURE_K))
        if rho <= 0.0:
            raise InputError("temperature_K", t, "beyond the range of the density law")
        a, b = self.walther_AB
        nu_cst, dlog_nu = walther_point(t, a, b)
        return float(cst_to_m2_s(nu_cst)) * rho, dlog_nu - self.density_15C_kg_m3 * alpha / rho

    def viscosity_temperature_slope(self, temperature_K):
        """Viscosity-temperature slope d ln μ/dT = d ln ν/dT + d ln ρ/dT (0 at constant viscosity).

        Parameters
        ----------
        temperature_K : float or array_like
            Temperature T [K].

        Returns
        -------
        numpy.ndarray
            d ln μ/dT [1/K].

        Raises
        ------
        InputError
            As :meth:`dynamic_viscosity_Pa_s`.
        """
        return self.viscosity_and_slope(temperature_K)[1]

    def viscosity_and_slope(self, temperature_K):
        """μ(T) and d ln μ/dT from one evaluation of the laws: the numbers of
        :meth:`dynamic_viscosity_Pa_s` and :meth:`viscosity_temperature_slope` (a THD sweep
        needs both at one temperature field).

        Parameters
        ----------
        temperature_K : float or array_like
            Temperature T [K], finite and > 0.

        Returns
        -------
        viscosity_Pa_s, slope_per_K : numpy.ndarray
            μ [Pa·s] and d ln μ/dT [1/K] (0 at constant viscosity), of the shape of
            ``temperature_K``.

        Raises
        ------
        InputError
            As :meth:`dynamic_viscosity_Pa_s`.
        """
        t = _checked_temperature(temperature_K)
        if self.constant_viscosity_Pa_s is not None:
            return self.dynamic_viscosity_Pa_s(t), np.zeros_like(t)
        rho = self._density_in_range(t)
        a, b = self.walther_AB
        nu_cst, dlog_nu = walther_viscosity_and_slope(t, a, b)
        rho_slope = -self.density_15C_kg_m3 * self.density_coefficient_per_K / rho
        return cst_to_m2_s(nu_cst) * rho, dlog_nu + rho_slope

    def specific_heat(self, temperature_K=None) -> float:
        """Specific heat c_p (constant).

        Parameters
        ----------
        temperature_K : float, optional
            Temperature [K] (unused: the property is constant).

        Returns
        -------
        float
            c_p [J/(kg·K)].
        """
        return self.specific_heat_J_kgK

    def thermal_conductivity(self, temperature_K=None) -> float:
        """Thermal conductivity k (constant).

        Parameters
        ----------
        temperature_K : float, optional
            Temperature [K] (unused: the property is constant).

        Returns
        -------
        float
            k [W/(m·K)].
        """
        return self.thermal_conductivity_W_mK


def _checked_temperature(temperature_K) -> np.ndarray:
    t = np.asarray(temperature_K, dtype=float)
    if not np.all(np.isfinite(t)) or np.any(t <= 0.0):
        bad = t[~np.isfinite(t) | (t <= 0.0)].ravel()[0]
        raise InputError("temperature_K", float(bad), "must be finite and > 0 K")
    return t
