"""Result of a pad solve: scalars and fields, with an xarray view."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # imported where used: a cached command starts without xarray
    import xarray as xr


@dataclass(frozen=True)
class PadSolution:
    """One pad at one operating point (SI units; fields (n_r, n_θ) on the solver grid).

    Tilts follow h = h_p + pitch·r·sin(θ_p − θ) + roll·(r·cos(θ_p − θ) − r_p) + offset.

    Attributes
    ----------
    load_N : float
        Film load W = ∫p dA [N].
    film_pivot_m, pitch_rad, roll_rad : float
        h_p [m] and the tilts [rad].
    pitch_moment_Nm, roll_moment_Nm, moment_residual_Nm : float
        Film moments about the pivot and the larger of their magnitudes [N·m] (≈ 0 when free).
    h_min_m, h_max_m : float
        Smallest and largest film [m].
    p_max_Pa : float
        Largest pressure [Pa].
    T_max_K, T_mean_outlet_K : float
        Largest film temperature and mean trailing-edge temperature [K].
    Re_max : float
        Largest local Reynolds number ρΩrh/μ [-].
    power_loss_W : float
        ∫Φ dA, viscous dissipation [W].
    collar_shear_power_W : float
        ∫τU dA [W], an independent integrand equal to power_loss_W up to discretisation.
    heat_carried_W, wall_heat_W : float
        Enthalpy out − in of the oil, and heat given to the walls [W];
        heat_carried_W + wall_heat_W = power_loss_W.
    flow_m3_s, side_flow_m3_s, trailing_flow_m3_s : float
        Leading-edge inflow; side and trailing outflows [m³/s]. When starved, flow_m3_s is the
        oil reaching the pad (supply plus carry-over).
    flow_demand_m3_s : float
        Leading-edge inflow the same film draws with a flooded inlet [m³/s] (= flow_m3_s when
        flooded).
    inlet_fill_fraction : float
        θ_in [-]: 1 flooded, < 1 starved (:mod:`thrustdyn.pad.cavitation`).
    supply_flow_m3_s : float or None
        Fresh oil per pad [m³/s] (:mod:`thrustdyn.pad.supply`); None: flooded, no supply given.
    inlet_layer_m : float or None
        Content h_in of the uniform-thickness inlet layer a directed supply brings to the
        leading edge (= h_sat, ``OilSupply.inlet_layer`` "uniform-thickness") [m]; None for the
        film-fraction inlet and without a directed supply.
    wetted_arc_rad : float
        Mean arc from the meniscus to the trailing edge [rad] (the pad angle when the inlet is
        filled).
    squeeze_coefficient_N_s_m : float
        −∂W/∂(∂h/∂t) > 0 for a uniform squeeze velocity, at frozen tilt and temperature [N·s/m].
    center_of_pressure_r_m, center_of_pressure_theta_rad : float
        ∫p r dA/W [m] and ∫p θ dA/W [rad].
    speed_rad_s, inlet_temperature_K : float
        Operating point.
    thermal, turbulent, free_tilt : bool
        Energy equation, turbulent coefficients, free tilt (else frozen).
    iterations : int
        Newton iterations over all THD sweeps.
    r_m, theta_rad : numpy.ndarray
        Grid coordinates [m], [rad].
    pressure_Pa, film_m, temperature_K, viscosity_Pa_s, reynolds : numpy.ndarray
        Fields [Pa], [m], [K], [Pa·s], [-].
    cavitated : numpy.ndarray
        Boolean cavitated set.
    film_offset_m : numpy.ndarray
        The additive film field of the solve [m].
    film_fraction : numpy.ndarray
        Film fraction θ [-] (the oil share of the gap), 1 on the full film.
    leading_edge_temperature_K : float or None
        Temperature of the oil entering the film, T_LE = T_in + κ(T_trailing − T_in) [K]: what
        the pad breathes (``inlet_temperature_K`` when there is no carry-over).
    supply_temperature_K : float or None
        Temperature of the fresh oil fed to a flooded housing [K], whose bath is then
        ``inlet_temperature_K`` (:mod:`thrustdyn.pad.housing`); None: the pads draw at the
        supply temperature (``inlet_temperature_K``).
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
    leading_edge_temperature_K: float | None = None
    supply_temperature_K: float | None = None
    inlet_layer_m: float | None = None

    def scalars(self) -> dict:
        """The scalar results as a plain dict (for JSON and tables).

        Returns
        -------
        dict
            Field name -> value, in the units of the names.
        """
        skip = {"r_m", "theta_rad", "pressure_Pa", "film_m", "temperature_K", "viscosity_Pa_s",
                "reynolds", "cavitated", "film_offset_m", "film_fraction"}
        return {k: v for k, v in self.__dict__.items() if k not in skip}

    def to_dataset(self) -> xr.Dataset:
        """Fields on (r, theta) and scalars as 0-d variables, each with a ``units`` attribute.

        Returns
        -------
        xarray.Dataset
        """
        import xarray as xr

        dims = ("r", "theta")
        fields = {
            "pressure": (self.pressure_Pa, "Pa", "film pressure"),
            "film": (self.film_m, "m", "film thickness"),
            "temperature": (self.temperature_K, "K", "film-averaged temperature"),
            "viscosity": (self.viscosity_Pa_s, "Pa s", "dynamic viscosity"),
            "reynolds": (self.reynolds, "1", "local Reynolds number rho*Omega*r*h/mu"),
            "cavitated": (self.cavitated, "1", "cavitated node (p = 0 by complementarity)"),
            "film_fraction": (self.film_fraction, "1", "film fraction theta (oil share of the gap)"),
            "film_offset": (self.film_offset_m, "m", "additive film field of the solve"),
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

    @classmethod
    def from_dataset(cls, ds: xr.Dataset) -> "PadSolution":
        """The solution a :meth:`to_dataset` Dataset holds (read back from NetCDF).

        A Dataset without ``supply_flow_m3_s`` is a flooded solve (None); one written before
        ``film_offset`` was stored gives a zero offset.

        Parameters
        ----------
        ds : xarray.Dataset
            PadSolution.to_dataset() form.

        Returns
        -------
        PadSolution
        """
        def field_values(name):
            return np.asarray(ds[name].values, dtype=float)

        scalars = {k: float(ds[k].values) for k in _SCALAR_UNITS if k in ds}
        scalars.setdefault("supply_flow_m3_s", None)
        pressure = field_values("pressure")
        return cls(
            **scalars,
            thermal=bool(ds.attrs["thermal"]), turbulent=bool(ds.attrs["turbulent"]),
            free_tilt=bool(ds.attrs["free_tilt"]), iterations=int(ds.attrs["iterations"]),
            r_m=np.asarray(ds["r"].values, dtype=float),
            theta_rad=np.asarray(ds["theta"].values, dtype=float),
            pressure_Pa=pressure, film_m=field_values("film"),
            temperature_K=field_values("temperature"), viscosity_Pa_s=field_values("viscosity"),
            reynolds=field_values("reynolds"),
            cavitated=np.asarray(ds["cavitated"].values, dtype=bool),
            film_offset_m=(field_values("film_offset") if "film_offset" in ds
                           else np.zeros_like(pressure)),
            film_fraction=field_values("film_fraction"))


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
    "leading_edge_temperature_K": "K", "supply_temperature_K": "K", "inlet_layer_m": "m",
}
