"""Result of a pad solve: scalars and fields, with an xarray view."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import xarray as xr


@dataclass(frozen=True)
class PadSolution:
    """One pad at one operating point (SI units; fields (n_r, n_theta) on the solver grid).

    Tilts follow h = h_p + pitch·r·sin(θ_p − θ) + roll·(r·cos(θ_p − θ) − r_p) + offset.
    ``squeeze_coefficient_N_s_m`` = −∂W/∂(∂h/∂t) > 0 for a uniform squeeze velocity, at frozen
    tilt and temperature (the pad's squeeze-film damping coefficient). power_loss_W = ∫Φ dA
    (dissipation), collar_shear_power_W = ∫τU dA (independent integrand, equal up to
    discretisation), heat_carried_W = enthalpy out − in of the oil (= power_loss_W by
    construction, adiabatic; with wall heat transfer heat_carried_W + wall_heat_W =
    power_loss_W). flow_m3_s: leading-edge inflow; side/trailing: outflows. iterations: total
    Newton iterations (over all THD sweeps).

    Oil supply (pad/supply.py, pad/cavitation.py): flow_demand_m3_s is the leading-edge inflow
    the same film draws with a flooded inlet (= flow_m3_s when flooded); inlet_fill_fraction
    θ_in (1 flooded, < 1 starved: then flow_m3_s is the oil reaching the pad, supply plus
    carry-over); supply_flow_m3_s the fresh oil per pad (None: flooded, no supply given);
    wetted_arc_rad the mean arc from the meniscus to the trailing edge (the pad angle when
    the inlet is filled); film_fraction θ (n_r, n_theta), 1 on the full film.
    """

    load_N: float
    film_pivot_m: float
    pitch_rad: float
    roll_rad: float
    pitch_moment_Nm: float
    roll_moment_Nm: float
    moment_residual_Nm: float
    h_min_m: float
    h_max_m: float
    p_max_Pa: float
    T_max_K: float
    T_mean_outlet_K: float
    Re_max: float
    power_loss_W: float
    collar_shear_power_W: float
    heat_carried_W: float
    wall_heat_W: float
    flow_m3_s: float
    side_flow_m3_s: float
    trailing_flow_m3_s: float
    flow_demand_m3_s: float
    inlet_fill_fraction: float
    supply_flow_m3_s: float | None
    wetted_arc_rad: float
    squeeze_coefficient_N_s_m: float
    center_of_pressure_r_m: float
    center_of_pressure_theta_rad: float
    speed_rad_s: float
    inlet_temperature_K: float
    thermal: bool
    turbulent: bool
    free_tilt: bool
    iterations: int
    r_m: np.ndarray = field(repr=False)
    theta_rad: np.ndarray = field(repr=False)
    pressure_Pa: np.ndarray = field(repr=False)
    film_m: np.ndarray = field(repr=False)
    temperature_K: np.ndarray = field(repr=False)
    viscosity_Pa_s: np.ndarray = field(repr=False)
    reynolds: np.ndarray = field(repr=False)
    cavitated: np.ndarray = field(repr=False)
    film_offset_m: np.ndarray = field(repr=False)
    film_fraction: np.ndarray = field(repr=False)

    def scalars(self) -> dict:
        """The scalar results as a plain dict (for JSON / tables)."""
        skip = {"r_m", "theta_rad", "pressure_Pa", "film_m", "temperature_K", "viscosity_Pa_s",
                "reynolds", "cavitated", "film_offset_m", "film_fraction"}
        return {k: v for k, v in self.__dict__.items() if k not in skip}

    def to_dataset(self) -> xr.Dataset:
        """Fields on (r, theta) and scalars as 0-d variables, each with a ``units`` attribute."""
        dims = ("r", "theta")
        fields = {
            "pressure": (self.pressure_Pa, "Pa", "film pressure"),
            "film": (self.film_m, "m", "film thickness"),
            "temperature": (self.temperature_K, "K", "film-averaged temperature"),
            "viscosity": (self.viscosity_Pa_s, "Pa s", "dynamic viscosity"),
            "reynolds": (self.reynolds, "1", "local Reynolds number rho*Omega*r*h/mu"),
            "cavitated": (self.cavitated, "1", "cavitated node (p = 0 by complementarity)"),
            "film_fraction": (self.film_fraction, "1", "film fraction theta (oil share of the gap)"),
        }
        ds = xr.Dataset(
            {k: (dims, np.asarray(v), {"units": u, "long_name": n}) for k, (v, u, n) in fields.items()},
            coords={
                "r": ("r", self.r_m, {"units": "m", "long_name": "radius"}),
                "theta": ("theta", self.theta_rad, {"units": "rad", "long_name": "angle from leading edge"}),
            },
        )
        for k, v in self.scalars().items():
            if v is None:  # no supply given (flooded): nothing to store
                continue
            if k in _SCALAR_UNITS:
                ds[k] = ((), float(v), {"units": _SCALAR_UNITS[k]})
            else:
                ds.attrs[k] = int(v) if isinstance(v, (bool, np.bool_)) else v
        return ds


_SCALAR_UNITS = {
    "load_N": "N", "film_pivot_m": "m", "pitch_rad": "rad", "roll_rad": "rad",
    "pitch_moment_Nm": "N m", "roll_moment_Nm": "N m", "moment_residual_Nm": "N m",
    "h_min_m": "m", "h_max_m": "m", "p_max_Pa": "Pa", "T_max_K": "K", "T_mean_outlet_K": "K",
    "Re_max": "1", "power_loss_W": "W", "collar_shear_power_W": "W", "heat_carried_W": "W", "wall_heat_W": "W",
    "flow_m3_s": "m3/s", "side_flow_m3_s": "m3/s", "trailing_flow_m3_s": "m3/s",
    "flow_demand_m3_s": "m3/s", "inlet_fill_fraction": "1", "supply_flow_m3_s": "m3/s",
    "wetted_arc_rad": "rad",
    "squeeze_coefficient_N_s_m": "N s/m", "center_of_pressure_r_m": "m",
    "center_of_pressure_theta_rad": "rad", "speed_rad_s": "rad/s", "inlet_temperature_K": "K",
}
