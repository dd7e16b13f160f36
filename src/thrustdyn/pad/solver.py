"""Pad film solves: film-driven (h_p given) and load-driven (W given), free tilt by Newton.

Unknowns are scaled so that an isoviscous pad is scale-free: pitch = a·h_p/L, roll = b·h_p/L
(L = pad size), and for the load-driven problem s = ln h_p. Residuals: M_pitch/(W L),
M_roll/(W L) and ln(W/W*). The Jacobian is exact at frozen viscosity and active set:
A(h) p = b(h) gives dp = A_FF⁻¹ (db − dA·p), one extra back-substitution per unknown with the
factorisation already made (with the turbulent option, the film dependence of k(Re) is
included: dG/G = (3 − d ln k/d ln Re)·dh/h). With the energy equation the temperature is
updated after each Newton step (a coupled fixed point), until both the residuals and the
temperature change vanish.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass
from functools import lru_cache
from types import SimpleNamespace

import numpy as np

from thrustdyn.errors import ConvergenceError, FilmClosureError, InputError, SupplyTooSmallError
from thrustdyn.lubricant.oil import Lubricant
from thrustdyn.lubricant.walther import WALTHER_MIN_CST
from thrustdyn.pad.anderson import Anderson
from thrustdyn.pad.cavitation import (
    MassConservingSolution, flooded_demand_m3_s, layer_demand_m3_s, saturated_film_m,
    solve_mass_conserving, wetted_arc_rad,
)
from thrustdyn.pad.energy import (
    EnergySolution, UpwindFactorCache, collar_shear_power, implicit_heating_step, solve_energy,
)
from thrustdyn.pad.geometry import PadGeometry
from thrustdyn.pad.grid import PadGrid, pad_grid
from thrustdyn.pad.housing import BathHistory, solve_in_flooded_housing
from thrustdyn.pad.options import PadSolverOptions
from thrustdyn.pad.perturbation import FilmLinearisation, generalised_forces
from thrustdyn.pad.reynolds import (
    ReynoldsSolution,
    apply_operator,
    conductances,
    couette_rhs,
    flow_factors,
    solve_reynolds,
    squeeze_rhs,
)
from thrustdyn.pad.solution import PadSolution
from thrustdyn.pad.supply import STARVED_END_RTOL, OilSupply, as_supply
from thrustdyn.pad.turbulence import (
    LAMINAR_FLOW_COEFFICIENT, flow_factor_film_exponents, local_reynolds, turbulent_coefficients,
)
from thrustdyn.units import celsius_to_kelvin, m2_s_to_cst


@dataclass(frozen=True, eq=False)
class _Problem:
    geometry: PadGeometry
    lubricant: Lubricant
    options: PadSolverOptions
    grid: PadGrid
    speed_rad_s: float
    inlet_temperature_K: float
    offset_m: np.ndarray
    squeeze_m_s: np.ndarray
    frozen_temperature_K: np.ndarray | None
    length_m: float
    density_kg_m3: float
    rho_cp: float
    supply: OilSupply | None = None
    available_flow_m3_s: float | None = None  # oil reaching the leading edge (pad/supply.py)
    inlet_starved: bool = False  # hold σ an unknown (cavitation.solve_mass_conserving)

    @property
    def thermal(self) -> bool:
        return self.options.thermal and self.frozen_temperature_K is None

    @property
    def mass_conserving(self) -> bool:
        return self.supply is not None or self.options.cavitation == "mass_conserving"

    @functools.cached_property
    def squeeze_rhs_m3_s(self) -> np.ndarray:
        """The squeeze right-hand side (fixed for a solve, built once)."""
        return squeeze_rhs(self.grid, self.squeeze_m_s)


@dataclass(frozen=True, eq=False)
class _State:
    film_pivot_m: float
    pitch_rad: float
    roll_rad: float
    film_m: np.ndarray
    temperature_K: np.ndarray
    viscosity_Pa_s: np.ndarray
    reynolds: np.ndarray
    g_r: np.ndarray
    g_theta: np.ndarray
    shear_factor: np.ndarray | float
    conductance: object
    reynolds_solution: ReynoldsSolution
    load_N: float
    pitch_moment_Nm: float
    roll_moment_Nm: float

    @property
    def pressure_Pa(self) -> np.ndarray:
        return self.reynolds_solution.pressure_Pa


# ----------------------------------------------------------------------------- input checks
def _positive(name: str, value) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(name, value, "must be a number") from None
    if not math.isfinite(v) or v <= 0.0:
        raise InputError(name, value, "must be finite and > 0")
    return v


def _grid_field(name: str, value, shape, default=0.0, positive=False) -> np.ndarray:
    if value is None:
        return np.full(shape, default)
    a = np.asarray(value, dtype=float)
    if a.ndim == 0:
        a = np.full(shape, float(a))
    if a.shape != shape:
        raise InputError(name, f"array of shape {a.shape}", f"must be a scalar or of shape {shape} (n_r, n_theta)")
    if not np.all(np.isfinite(a)):
        raise InputError(name, "array with non-finite values", "must be finite")
    if positive and np.any(a <= 0.0):
        raise InputError(name, float(a.min()), "must be > 0 everywhere")
    return a


def _problem(geometry, lubricant, options, speed_rad_s, inlet_temperature_K, squeeze, offset, frozen_T,
             supply=None):
    if not isinstance(geometry, PadGeometry):
        raise InputError("geometry", type(geometry).__name__, "must be a PadGeometry")
    if not isinstance(lubricant, Lubricant):
        raise InputError("lubricant", type(lubricant).__name__, "must be a Lubricant")
    options = options or PadSolverOptions()
    if not isinstance(options, PadSolverOptions):
        raise InputError("options", type(options).__name__, "must be a PadSolverOptions")
    speed = _positive("speed_rad_s", speed_rad_s)
    t_in = _positive("inlet_temperature_K", inlet_temperature_K)
    grid = pad_grid(geometry, options)
    rho, rho_cp = _inlet_oil(lubricant, t_in)
    return _Problem(
        geometry=geometry, lubricant=lubricant, options=options, grid=grid,
        speed_rad_s=speed, inlet_temperature_K=t_in,
        offset_m=_grid_field("film_offset_m", offset, grid.shape),
        squeeze_m_s=_grid_field("squeeze_velocity_m_s", squeeze, grid.shape),
        frozen_temperature_K=None if frozen_T is None else _grid_field(
            "temperature_field_K", frozen_T, grid.shape, positive=True),
        length_m=geometry.pad_size_m, density_kg_m3=rho, rho_cp=rho_cp,
        **_supply_fields(as_supply(supply), geometry, options),
    )


def _inlet_oil(lubricant: Lubricant, t_in: float) -> tuple[float, float]:
    """(ρ [kg/m³], ρ c_p [J/(m³·K)]) of the oil at the inlet temperature [K], after checking
    that its laws hold there."""
    rho = float(lubricant.density_kg_m3(t_in))
    if rho <= 0.0:
        raise InputError("inlet_temperature_K", t_in, "gives a non-positive oil density")
    mu_in = float(np.min(lubricant.dynamic_viscosity_Pa_s(t_in)))
    if not math.isfinite(mu_in) or mu_in <= 0.0:
        raise (lubricant.too_viscous(t_in, f"its viscosity law gives {mu_in:g} Pa s there")
               or InputError("lubricant viscosity", mu_in, f"must be finite and > 0 at the "
                             f"inlet temperature ({t_in} K)"))
    if lubricant.constant_viscosity_Pa_s is None:
        nu_in_cSt = float(m2_s_to_cst(lubricant.kinematic_viscosity_m2_s(t_in)))
        if nu_in_cSt < WALTHER_MIN_CST:
            raise InputError(
                "inlet_temperature_K", t_in,
                f"{lubricant.name} there has {nu_in_cSt:.3g} cSt, below the {WALTHER_MIN_CST:g} cSt "
                "lower limit of its Walther viscosity law",
            )
    return rho, rho * lubricant.specific_heat(t_in)


def _supply_fields(supply: OilSupply | None, geometry: PadGeometry, options: PadSolverOptions) -> dict:
    if supply is None:
        return {}
    return dict(supply=supply,
                available_flow_m3_s=supply.available_per_pad_m3_s(geometry.n_pads, options.carry_over))


# ----------------------------------------------------------------------------- evaluation
def _film(pb: _Problem, hp: float, pitch: float, roll: float) -> np.ndarray:
    """h = h_p + pitch·r sin(θ_p − θ) + roll·(r cos(θ_p − θ) − r_p) + offset (guide §2)."""
    g = pb.grid
    return hp + pitch * g.pitch_arm_m + roll * g.roll_arm_m + pb.offset_m


def _viscosity(pb: _Problem, temperature_K) -> np.ndarray:
    """μ(T) on the grid [Pa·s] (one evaluation per temperature field: a Newton at frozen
    viscosity reuses it for every film it tries)."""
    return np.broadcast_to(pb.lubricant.dynamic_viscosity_Pa_s(temperature_K), pb.grid.shape)


def _evaluate(pb: _Problem, hp, pitch, roll, temperature_K, contact=None, viscosity_Pa_s=None,
              starved_rows=None) -> _State:
    h = _film(pb, hp, pitch, roll)
    h_min = float(h.min())
    if h_min <= 0.0:
        raise FilmClosureError("h_min_m", h_min, 0.0, "the pad touches the collar")
    mu = _viscosity(pb, temperature_K) if viscosity_Pa_s is None else viscosity_Pa_s
    g = pb.grid
    re = local_reynolds(pb.density_kg_m3, pb.speed_rad_s, g.r2d, h, mu)
    if pb.options.turbulent:
        k_r, k_t, shear = turbulent_coefficients(
            re, pb.options.turbulence_onset_reynolds, pb.options.turbulence_full_reynolds)
    else:
        k_r = k_t = LAMINAR_FLOW_COEFFICIENT
        shear = 1.0
    g_r, g_t = flow_factors(g, h, mu, k_r, k_t)
    cond = conductances(g, g_r, g_t)
    b = couette_rhs(g, h, pb.speed_rad_s) + pb.squeeze_rhs_m3_s
    if pb.mass_conserving:
        rey = _solve_mass_conserving(pb, cond, b, h, contact, starved_rows)
    else:
        rey = solve_reynolds(g, cond, b, contact, pb.options.max_active_set_iterations)
    p = rey.pressure_Pa
    load, pitch_moment, roll_moment = generalised_forces(g, p)
    return _State(
        film_pivot_m=hp, pitch_rad=pitch, roll_rad=roll, film_m=h,
        temperature_K=np.broadcast_to(temperature_K, h.shape), viscosity_Pa_s=mu, reynolds=re,
        g_r=g_r, g_theta=g_t, shear_factor=shear, conductance=cond, reynolds_solution=rey,
        load_N=float(load), pitch_moment_Nm=float(pitch_moment), roll_moment_Nm=float(roll_moment),
    )


def _solve_mass_conserving(pb: _Problem, cond, b, h, contact, starved_rows=None) -> MassConservingSolution:
    """The mass-conserving film (pad/cavitation.py), starved when pb.available_flow_m3_s is set
    (``contact``, ``starved_rows``: warm starts of its active sets)."""
    return solve_mass_conserving(pb.grid, cond, b, h, pb.speed_rad_s, pb.squeeze_m_s,
                                 pb.available_flow_m3_s, contact, pb.options.max_active_set_iterations,
                                 inlet_starved=pb.inlet_starved and pb.available_flow_m3_s is not None,
                                 inlet_layer=_inlet_layer(pb), starved_rows=starved_rows)


def _starved_rows(st: _State):
    """The state's starved interior rows of a uniform inlet layer (the next film's warm start),
    or None."""
    rows = getattr(st.reynolds_solution, "starved_rows", None)
    return None if rows is None or st.reynolds_solution.inlet_layer_m is None else rows[1:-1]


def _inlet_layer(pb: _Problem) -> str:
    """The supply's radial distribution of the oil at a starved leading edge (pad/supply.py)."""
    return "film-fraction" if pb.supply is None else pb.supply.inlet_layer


def _linearisation(pb: _Problem, st: _State) -> FilmLinearisation:
    """The state's film at frozen viscosity and active set (exact linearisation, the turbulent
    coefficients' dependence on the film through Re included)."""
    o = pb.options
    exponents = flow_factor_film_exponents(
        st.reynolds, o.turbulent, o.turbulence_onset_reynolds, o.turbulence_full_reynolds)
    return FilmLinearisation(
        grid=pb.grid, reynolds_solution=st.reynolds_solution, film_m=st.film_m, g_r=st.g_r,
        g_theta=st.g_theta, film_exponents=exponents, speed_rad_s=pb.speed_rad_s)


# ----------------------------------------------------------------------------- Newton
class _Unknowns:
    """Map between scaled Newton unknowns z and (h_p, pitch, roll); residuals and Jacobian."""

    def __init__(self, pb: _Problem, mode: str, hp: float, load_N: float | None):
        self.pb, self.mode, self.hp, self.load = pb, mode, hp, load_N

    def physical(self, z):
        hp = math.exp(z[0]) if self.mode == "load" else self.hp
        a, b = (z[1], z[2]) if self.mode == "load" else (z[0], z[1])
        return hp, a * hp / self.pb.length_m, b * hp / self.pb.length_m

    def residual(self, st: _State) -> np.ndarray:
        w = st.load_N
        if not w > 0.0:
            return np.full(3 if self.mode == "load" else 2, np.inf)
        wl = w * self.pb.length_m
        r = [st.pitch_moment_Nm / wl, st.roll_moment_Nm / wl]
        return np.array([math.log(w / self.load)] + r if self.mode == "load" else r)

    def tolerances(self) -> np.ndarray:
        o = self.pb.options
        tol = [o.moment_tolerance, o.moment_tolerance]
        return np.array([o.load_tolerance] + tol if self.mode == "load" else tol)

    def jacobian(self, st: _State) -> np.ndarray:
        g, L = self.pb.grid, self.pb.length_m
        hp = st.film_pivot_m
        dh = [hp / L * g.pitch_arm_m, hp / L * g.roll_arm_m]
        if self.mode == "load":
            dh.insert(0, st.film_m - self.pb.offset_m)  # ∂h/∂s, s = ln h_p
        return self.residual_change(st, _linearisation(self.pb, st).force_sensitivities(dh))

    def residual_change(self, st: _State, dq: np.ndarray) -> np.ndarray:
        """First-order change of the residuals at ``st`` for changes ``dq`` of (W, M_pitch,
        M_roll) (shape (3,) or (3, k): one column per perturbation)."""
        w = st.load_N
        wl = w * self.pb.length_m
        rp, rr = st.pitch_moment_Nm / wl, st.roll_moment_Nm / wl
        rows = [dq[1] / wl - rp * dq[0] / w, dq[2] / wl - rr * dq[0] / w]
        if self.mode == "load":
            rows.insert(0, dq[0] / w)
        return np.array(rows)


@lru_cache(maxsize=128)
def _slider_ratio_for_offset(offset: float) -> float:
    """h_in/h_out of the infinite plane slider whose centre of pressure is at `offset`·L
    (initial guess only)."""
    xi = np.linspace(0.0, 1.0, 401)

    def cp(k):
        h = 1.0 + (k - 1.0) * (1.0 - xi)
        i2, i3 = np.trapezoid(h**-2, xi), np.trapezoid(h**-3, xi)
        h_star = i2 / i3
        dp = (h - h_star) / h**3
        p = np.concatenate([[0.0], np.cumsum(0.5 * (dp[1:] + dp[:-1]) * np.diff(xi))])
        return np.trapezoid(p * xi, xi) / np.trapezoid(p, xi)

    lo, hi = 1.05, 20.0
    if offset <= cp(lo):
        return lo
    if offset >= cp(hi):
        return hi
    for _ in range(40):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if cp(mid) < offset else (lo, mid)
    return math.sqrt(lo * hi)


def _initial_tilt(pb: _Problem) -> tuple[float, float]:
    """Scaled (a, b): a planar pitch giving the infinite-slider film ratio for the pivot offset."""
    geo = pb.geometry
    k = _slider_ratio_for_offset(geo.pivot_offset)
    alpha = (k - 1.0) / (geo.pivot_offset + k * (1.0 - geo.pivot_offset))
    return alpha * pb.length_m / (geo.pivot_radius_m * geo.pad_angle_rad), 0.0


def _guess_tilt(pb: _Problem, guess: PadSolution | None) -> np.ndarray:
    """Scaled tilt (a, b) from a neighbouring solution, else the plane-slider estimate."""
    if guess is None:
        return np.array(_initial_tilt(pb))
    if not isinstance(guess, PadSolution) or guess.pressure_Pa.shape != pb.grid.shape:
        raise InputError("initial_guess", type(guess).__name__, f"must be a PadSolution on the grid {pb.grid.shape}")
    scale = pb.length_m / guess.film_pivot_m
    return np.array([guess.pitch_rad * scale, guess.roll_rad * scale])


def _initial_film_for_load(pb: _Problem, load_N: float) -> float:
    """Isoviscous infinite-slider estimate h ≈ sqrt(0.16 μ U L² B / W) at the mean radius."""
    geo = pb.geometry
    mu = float(np.mean(pb.lubricant.dynamic_viscosity_Pa_s(pb.inlet_temperature_K)))
    arc = geo.mean_radius_m * geo.pad_angle_rad
    return math.sqrt(0.16 * mu * pb.speed_rad_s * geo.mean_radius_m * arc**2 * geo.radial_width_m / load_N)


def _solve(pb: _Problem, mode: str, hp: float, z0: np.ndarray, load_N: float | None, guess=None,
           bath=None):
    """_solve_coupled, with a film temperature beyond the lubricant's laws (a THD runaway on a
    film far too thin for the speed) reported against the input that caused it. ``bath``: the
    inlet at a flooded housing's balance (``_solve_coupled``; flooded inlet only)."""
    try:
        if pb.supply is not None:
            return _solve_supplied(pb, mode, hp, z0, load_N, guess)
        return _solve_coupled(pb, mode, hp, z0, load_N, guess, bath)
    except InputError as error:
        if error.field != "temperature_K" or not pb.thermal:
            raise
        field, value = ("load_N", load_N) if mode == "load" else ("film_m", hp)
        raise InputError(
            field, value,
            f"the THD film temperature runs away to {error.value:.4g} K, beyond the range of "
            f"the {pb.lubricant.name} property laws (film far too thin for this speed)",
        ) from None


MAX_STEP_FILM_CHANGE = 0.25
"""Largest |ln(h_min'/h_min)| of one step of the starved continuation: a larger change is a jump
to another equilibrium, and the step is halved."""


def _solve_supplied(pb: _Problem, mode: str, hp: float, z0, load_N, guess=None):
    """A finite supply: the flooded equilibrium first (mass-conserving film, σ = 0); if the
    oil reaching the leading edge is below what it draws, the starved equilibrium continued
    from it in the available flow (geometric steps, halved when a step fails: the starved
    pad has other, unconnected equilibria a cold start can fall into).

    Without a flooded neighbour (a cold start, or a starved warm start) the starved film is
    first solved directly, the inlet void σ one more unknown of the complementarity
    (``pad/cavitation.py``): accepted only when it converges within the continuation steps'
    iteration budget with the inlet starved (σ > 0), so that a direct solve landing on a
    filled film (an unconnected equilibrium of the starved pad, or a supply above the demand)
    is never returned in place of the flooded equilibrium and its continuation. Starved
    equilibria reached directly equal the continued ones to the Newton tolerances
    (tests/pad/test_supply.py).

    Rule for a cold load-driven start fed a uniform-thickness layer (stated): no direct
    solve. ``solve_pad_load`` first follows the starved branch down in the load from the
    onset of starvation (``_starved_load_from_onset``, the branch the side tables follow;
    near the onset, NEAR_ONSET_DEMAND_RATIO, the flooded pad at the load continued in the
    supply, ``_continue_in_supply``); only when that fails does it come here, where the flooded pad at that load is continued
    in the supply down to it. The free pad fed a uniform layer has other, rolled starved
    equilibria at light loads that a direct cold solve can land on (bearing #2, 135 l/min a
    side, THD, 5 kN per side: pivot film 54.0 µm, roll 0.13 mrad, against 57.18 µm and
    0.007 mrad on the branch; tests/pad/test_default_inlet_layer.py). Warm starts (the
    tables, the continuations) keep the direct solve."""
    # a cold load-driven start fed a uniform layer: no direct solve (it can land on a rolled
    # equilibrium of the free pad); the flooded pad continued in the supply (below)
    direct_allowed = not (guess is None and mode == "load" and _inlet_layer(pb) == "uniform-thickness")
    if direct_allowed and (guess is None or _starved_guess(guess)):
        if guess is None and mode == "load":  # the cold start's film, kept inside the saturated gap
            h_start = min(hp, STARVED_START_FILM_FRACTION * saturated_film_m(
                pb.grid, pb.available_flow_m3_s, pb.speed_rad_s))
            z_start = np.array([math.log(h_start), *z0[1:]]) if h_start > 0.0 else None
        else:
            h_start, z_start = hp, z0
        direct = None if z_start is None else _solve_starved_directly(
            pb, mode, h_start, z_start, load_N, guess)
        if direct is not None:
            return direct
    st, en, total, demand = _solve_flooded_supplied(pb, mode, hp, z0, load_N, guess)
    if pb.available_flow_m3_s >= demand:
        return st, en, total
    return _continue_in_supply(pb, mode, hp, load_N, st, en, total, demand)


def _continue_in_supply(pb: _Problem, mode: str, hp: float, load_N, st: _State,
                        en: EnergySolution, total: int, demand: float):
    """The starved equilibrium continued in the available flow from the flooded state
    ``st`` (which demands ``demand`` > the oil available at the leading edge): geometric steps
    from ``demand`` down to ``pb.available_flow_m3_s``, the first straight to it, halved when a
    step fails, grown ×1.5 after a success. Returns (state, energy, iterations); raises a
    SupplyTooSmallError where the continuation stops."""
    target = pb.available_flow_m3_s
    if target <= 0.0:
        _raise_dry(pb, mode, load_N, hp)
    current, q, log_step = (st, en), demand, math.log(target / demand)
    for _ in range(40):
        q_next = target if abs(log_step) >= abs(math.log(target / q)) else q * math.exp(log_step)
        # a step that converges does so in a few tens of iterations; a failing one is cut short
        step_pb = dataclasses.replace(pb, available_flow_m3_s=q_next, options=pb.options.model_copy(
            update={"max_iterations": min(pb.options.max_iterations, DIRECT_STARVED_ITERATIONS)}))
        try:
            z = _z_of(step_pb, mode, current[0])
            s_, e_, n = _solve_coupled(step_pb, mode, current[0].film_pivot_m, z, load_N,
                                       _warm_start_fields(pb, current[0]))
            if abs(math.log(s_.film_m.min() / current[0].film_m.min())) > MAX_STEP_FILM_CHANGE:
                # a jump to another equilibrium (e.g. a hot thin THD film), not the branch
                raise ConvergenceError("starved pad continuation", float(s_.film_m.min()),
                                       float(current[0].film_m.min()), 1, "h_min jumped")
        except ConvergenceError:
            log_step *= 0.5
            if abs(log_step) < 0.02:
                break
            continue
        current, q, total = (s_, e_), q_next, total + n
        if q == target:
            if not s_.reynolds_solution.free.any():
                _raise_dry(pb, mode, load_N, hp)
            return s_, e_, total
        log_step *= 1.5
    _raise_dry(pb, mode, load_N, hp, q)


def _warm_start_fields(pb: _Problem, st: _State) -> SimpleNamespace:
    """A state as the warm start ``_solve_coupled`` reads from a neighbouring solution: its
    cavitated set and temperature field."""
    return SimpleNamespace(cavitated=st.reynolds_solution.contact, thermal=pb.thermal,
                           temperature_K=np.array(st.temperature_K))


def _solve_flooded_supplied(pb: _Problem, mode: str, hp: float, z0, load_N, guess=None):
    """The flooded equilibrium of a supplied pad (σ = 0) and the flow it demands at its leading
    edge: (state, energy solution, iterations, demand [m³/s]).

    Today's film (options.cavitation) first; with a cavitated zone inside the pad the
    Swift–Stieber and mass-conserving films differ, and the latter is the one supplied. The
    demand is the leading-edge inflow, or for a uniform-thickness layer the supply whose layer
    floods every row (``pad.cavitation.layer_demand_m3_s``)."""
    st, en, total = _solve_coupled(
        dataclasses.replace(pb, supply=None, available_flow_m3_s=None), mode, hp, z0, load_N, guess)
    if not isinstance(st.reynolds_solution, MassConservingSolution) and st.reynolds_solution.contact.any():
        st, en, n = _solve_coupled(dataclasses.replace(pb, available_flow_m3_s=None), mode,
                                   st.film_pivot_m, _z_of(pb, mode, st), load_N, guess)
        total += n
    demand = en.leading_edge_inflow_m3_s
    if _inlet_layer(pb) == "uniform-thickness":
        demand = layer_demand_m3_s(pb.grid, st.conductance, st.pressure_Pa, st.film_m,
                                   pb.speed_rad_s)
    return st, en, total, demand


def _solve_starved_directly(pb: _Problem, mode: str, hp: float, z0, load_N, guess):
    """The starved equilibrium straight from z0 (with σ free), or None when that solve fails
    or ends with a filled inlet.

    From a starved warm start (a neighbour on the starved branch) the inlet is held starved
    during the solve (``inlet_starved``: σ an unknown of sign free, no switch to a fed inlet):
    towards the branch's flat end σ → 0⁺ and the complementarity's switch is a kink on which
    the Newton stalls. The state is kept only if it ends with σ > 0, where it is the
    complementarity's solution."""
    direct_pb = dataclasses.replace(pb, inlet_starved=_starved_guess(guess),
                                    options=pb.options.model_copy(update={
                                        "max_iterations": min(pb.options.max_iterations,
                                                              DIRECT_STARVED_ITERATIONS)}))
    try:
        st, en, n = _solve_coupled(direct_pb, mode, hp, z0, load_N, guess)
    except (ConvergenceError, FilmClosureError):
        return None
    rey = st.reynolds_solution
    if rey.inlet_void <= 0.0 or not rey.free.any():
        return None
    return st, en, n


STARVED_START_FILM_FRACTION = 0.7
"""Cold start of a load-driven starved solve: its pivot film at most this fraction of h_sat
(``pad.cavitation.saturated_film_m``), inside the gap the oil fills (the starved pads of the
project's bearings run at 0.87–0.97 h_sat): a thicker start carries almost no load and the
Newton falls onto a filled film of another equilibrium. Only the start: the result is the
converged equilibrium."""

DIRECT_STARVED_ITERATIONS = 30
"""Newton iterations per energy sweep of a direct starved solve (and of a continuation step):
one that converges does so in a few tens; a failing one is cut short."""


def _starved_guess(guess) -> bool:
    """A warm start that is itself a starved solution (its inlet not filled)."""
    return isinstance(guess, PadSolution) and guess.inlet_fill_fraction < 1.0


def _raise_dry(pb: _Problem, mode: str, load_N, hp, reached=None):
    what = f"load_N = {load_N:.4g}" if mode == "load" else f"film_m = {hp:.4g} m"
    # ``reached``: where the continuation in the supply from the flooded pad (at this load or
    # film) stopped; a step-size limit of that continuation, not a bound on the supply
    extra = "" if reached is None else (
        f" (followed from the flooded pad in the supply at this {'load' if mode == 'load' else 'film'}, "
        f"the starved equilibrium was continued down to {reached:.4g} m³/s of oil at the "
        "leading edge and no further"
        + ("; at a given pivot film the free pad flattens as it starves: a load-driven solve "
           "gives the film a starved pad runs at)" if mode == "tilt" else ")"))
    raise SupplyTooSmallError(
        "supply_flow_m3_s", pb.supply.flow_m3_s,
        f"the oil supply ({pb.supply.per}) forms no film at {what}{extra}")


def _refuse_supply_below_min_film(pb: _Problem) -> None:
    """Refuse, before any solve, a directed supply whose flat gap is below ``min_film_m``.

    Downstream of a starved film's pressure peak the oil is carried by Couette flow alone and
    side leakage only removes oil, so at the trailing edge Σ_i c_i (Ω r_i Δr/2) h_te,i <= Q:
    h_min <= h_sat = Q / Σ_i c_i (Ω r_i Δr/2) (``saturated_film_m``). A steady film fed Q with
    h_sat < min_film_m is inadmissible at every load and pivot film.
    """
    if pb.supply is None or not pb.supply.directed:
        return
    h_sat = saturated_film_m(pb.grid, pb.available_flow_m3_s, pb.speed_rad_s)
    if h_sat < pb.options.min_film_m:
        raise SupplyTooSmallError(
            "supply_flow_m3_s", pb.supply.flow_m3_s,
            f"{pb.available_flow_m3_s:.4g} m³/s of oil at a leading edge fills a flat gap of "
            f"h_sat = {h_sat:.4g} m only, and a fed film's h_min <= h_sat: below min_film_m = "
            f"{pb.options.min_film_m:.4g} m at every load",
            saturated_film_m=h_sat, min_film_m=pb.options.min_film_m)


def _z_of(pb: _Problem, mode: str, st: _State) -> np.ndarray:
    """Scaled Newton unknowns of a state (inverse of _Unknowns.physical)."""
    scale = pb.length_m / st.film_pivot_m
    tilt = [st.pitch_rad * scale, st.roll_rad * scale]
    return np.array([math.log(st.film_pivot_m)] + tilt if mode == "load" else tilt)


INNER_SLACK_PER_K = 1e-4
"""Inner Newton residual allowed per kelvin of the last THD sweep's temperature change
(|r| <= 1e-4·max|ΔT|/K, never below the tolerances): a viscosity error of β·ΔT (β ~ 0.03 /K)
moves the film residuals far more, so a tighter inner solve would be discarded by the next
sweep. Only the path: the state returned meets the tolerances."""

INNER_SLACK_MIN = 1e3
"""Below this factor on the tolerances the inner Newton is solved exactly (slack 1): the step
it would save is cheaper than the extra sweep a loose last Newton would need."""

INNER_ENERGY_FRACTION = 1e-3
"""Tolerance of the deferred-correction energy solve inside a THD sweep, as a fraction of the
last sweep's max|ΔT| (an inexact inner solve; a looser one, 1e-2, leaves an error of the size
of the next sweep's change and costs two more sweeps on the default grid)."""

INNER_SLACK_FIRST = 1e-2
"""Inner Newton residual allowed on the first sweep (at the inlet temperature, before any
energy solve)."""


def _temperature_floor_K(pb: _Problem) -> float:
    """No film temperature can fall below the coldest oil or wall (maximum principle) [K]."""
    o = pb.options
    if o.wall_heat_transfer_W_m2K > 0.0 and o.wall_temperature_C is not None:
        return min(pb.inlet_temperature_K, celsius_to_kelvin(o.wall_temperature_C))
    return pb.inlet_temperature_K


def _with_inlet(pb: _Problem, inlet_temperature_K: float) -> _Problem:
    """The same problem with another inlet (oil) temperature [K] (its ρ c_p and checks)."""
    t_in = _positive("inlet_temperature_K", inlet_temperature_K)
    rho, rho_cp = _inlet_oil(pb.lubricant, t_in)
    return dataclasses.replace(pb, inlet_temperature_K=t_in, density_kg_m3=rho, rho_cp=rho_cp)


def _balanced_temperature(pb: _Problem, temperature_K, energy_K, inlet_K=None) -> np.ndarray | None:
    """The film's heat balance applied to one sweep of a film-driven THD solve: the next
    temperature field from the energy solution E(T) at the field T, its rise scaled with the
    film's mean viscosity, instead of the plain step E(T).

    At a given film the Poiseuille flow q ∝ h³∇p/μ does not depend on the viscosity (p ∝ μ),
    so the shear power ∝ μ and the temperature rise above the inlet R = E − T_in scale with
    the film's mean viscosity: R(T') ≈ R·μ(T̄')/μ(T̄). The balanced field is T_b + s·R with s
    the root of s = μ(T_b + s·R̄)/μ(T̄) (R̄, T̄ the mean rise and temperature; T_b the next
    inlet, ``inlet_K``, default the present one: a flooded housing's bath moves the whole
    field; a scalar root monotone in s, by Newton in its bracket). It removes the coupling's dominant
    mode, the mean level's response −β·R̄ (β = −d ln μ/dT), which is large on a thin film:
    the plain step overshoots by about that, tens of kelvins, and the fixed point iterated
    plainly converges only linearly. The fixed point is the same: s = 1 exactly where
    E(T) = T at the same inlet. None where the balance has no root within the lubricant's
    laws (the plain step then, under the plain safeguard)."""
    t_in = pb.inlet_temperature_K
    t_next = t_in if inlet_K is None else float(inlet_K)
    rise = energy_K - t_in
    mean_rise = float(np.mean(rise))
    if not mean_rise > 0.0:
        return None
    point = pb.lubricant.viscosity_point
    try:
        mu_0 = point(float(np.mean(temperature_K)))[0]
        lo, hi = 0.0, max(1.0, point(t_next)[0] / mu_0)
        scale = min(1.0, hi)  # a converging fixed point has s -> 1
        for _ in range(BALANCE_MAX_ITERATIONS):  # Newton on the bracket [lo, hi]
            mu, slope = point(t_next + scale * mean_rise)
            ratio = mu / mu_0
            excess = scale - ratio  # increasing in s: μ falls with T
            if excess == 0.0:
                break
            lo, hi = (scale, hi) if excess < 0.0 else (lo, scale)
            derivative = 1.0 - slope * mean_rise * ratio
            step = scale - excess / derivative if derivative > 0.0 else math.nan
            step = step if lo < step < hi else 0.5 * (lo + hi)
            done = abs(step - scale) <= BALANCE_SCALE_TOLERANCE * scale
            scale = step
            if done:
                break
    except InputError:  # a rise beyond the lubricant's laws
        return None
    return t_next + scale * rise


BALANCE_MAX_ITERATIONS = 60
"""Newton (bisection where it leaves the bracket) iterations on a sweep's rise scale s."""

BALANCE_SCALE_TOLERANCE = 1e-13
"""Relative step of s at which its root is taken: far below the THD tolerance relative to a
rise (1e-6 K of ~100 K), so that the balanced map is smooth to round-off near its fixed point."""


def _solve_coupled(pb: _Problem, mode: str, hp: float, z0: np.ndarray, load_N: float | None, guess=None,
                   bath=None):
    """Energy fixed point T -> E(equilibrium at μ(T)), Anderson-accelerated, around a Newton
    equilibrium (tilt / load) converged at frozen viscosity. Returns (state, energy, iterations).

    Each sweep's step: a film-driven sweep's balanced map (:func:`_balanced_temperature`)
    until its change is below IMPLICIT_HEATING_BELOW_K, then (and a load-driven sweep's from
    the first) the change with the shear heating's viscosity feedback taken implicitly
    (:func:`thrustdyn.pad.energy.implicit_heating_step`, a Newton step on the fixed point
    with the local part of its Jacobian); converged when max|E(T) − T| <= the temperature
    tolerance, whatever the path. A warm start's first field is the neighbour's rise scaled
    to this film or load (:func:`_warm_start_temperature`). A mass-conserving film takes
    neither (:func:`_takes_linearised_sweeps`): its sweeps keep the film-driven step (the
    balanced map, or E(T) − T for a load) and its warm start the neighbour's field.

    ``bath`` (a :class:`thrustdyn.pad.housing.HousingBalance`): the inlet temperature is one
    more unknown of the fixed point, the bath of a flooded housing, T_b -> T_b + step(T_b, P)
    (``bath.bath_step_K``) mixed with the field by the same Anderson step; converged when the
    field is and ``bath.converged`` (the balance's root within its tolerance). Returns (state,
    energy, iterations, problem at the final inlet temperature)."""
    o = pb.options
    unk = _Unknowns(pb, mode, hp, load_N)
    z = np.array(z0, dtype=float)
    if pb.frozen_temperature_K is not None:
        temperature = pb.frozen_temperature_K
    else:
        temperature = np.full(pb.grid.shape, pb.inlet_temperature_K)
    contact = rows = None
    warm = False  # a thermal warm start: its first sweep's Newton exact
    if guess is not None:  # warm start from a neighbouring solution (same grid)
        contact = guess.cavitated
        if pb.thermal and guess.thermal:
            if _takes_linearised_sweeps(pb):
                temperature = _warm_start_temperature(pb, mode, hp, load_N, guess)
                warm = True
            else:  # the neighbour's own field
                temperature = np.maximum(guess.temperature_K, pb.inlet_temperature_K)
    total = 0
    mixer = Anderson(depth=5)
    t_floor = _temperature_floor_K(pb)
    d_temp = np.inf
    jacobian = previous = None
    coupled = False  # whether the bath is in the fixed point yet
    factors = UpwindFactorCache()
    implicit = False  # whether the sweeps take the heating implicitly (from the first, load-driven)
    for _ in range(o.max_coupling_iterations):
        # inexact inner solves: the equilibrium and the deferred correction only need to beat
        # the outer change (a film residual of INNER_SLACK_PER_K per kelvin of the last sweep's
        # change, an energy error of INNER_ENERGY_FRACTION of it); exact once the change is
        # small, so that the state returned meets the tolerances; a warm start's first sweep
        # exact (its field is near the fixed point: a loose equilibrium would be the first
        # sweep's largest error)
        if math.isinf(d_temp):
            allowed = 0.0 if warm else INNER_SLACK_FIRST
        else:
            allowed = min(INNER_SLACK_PER_K * d_temp, INNER_SLACK_FIRST)
        slack = allowed / float(np.max(unk.tolerances())) if pb.thermal else 1.0
        if not slack >= INNER_SLACK_MIN:  # nearly there: an exact Newton now saves a last sweep
            slack = 1.0
        viscosity = slope = None
        if pb.thermal:  # μ(T) and its slope (the implicit heating's) from one evaluation
            viscosity, slope = pb.lubricant.viscosity_and_slope(temperature)
        state, z, n, jacobian, converged = _newton(pb, unk, z, temperature, contact, slack, jacobian,
                                                   rows, previous, viscosity)
        previous = state
        total += n
        contact, rows = state.reynolds_solution.contact, _starved_rows(state)
        energy = _energy(pb, state, max(1e-2 * o.temperature_tolerance_K,
                                        min(INNER_ENERGY_FRACTION * d_temp, 0.1)), factors)
        if not pb.thermal:
            return state, energy, total
        change = energy.temperature_K - temperature
        d_temp = float(np.max(np.abs(change)))
        if bath is None or (not coupled and mode == "load" and d_temp > bath.coupling_start_K):
            # the film's field first (its power is not yet the bath's to balance)
            if d_temp <= o.temperature_tolerance_K and converged and (
                    bath is None or bath.converged(pb.inlet_temperature_K, energy.power_loss_W)):
                return (state, energy, total) if bath is None else (state, energy, total, pb)
            if not implicit and bath is None and _takes_linearised_sweeps(pb) and (
                    mode == "load" or d_temp <= IMPLICIT_HEATING_BELOW_K):
                implicit = True  # from here on the sweeps take the heating implicitly
                if mode != "load":
                    mixer.reset()  # another map: a fresh history
            if implicit:
                target = None
                step = implicit_heating_step(energy, change,
                                             _heating_slope(pb, state, energy, slope))
            else:  # a film-driven sweep: the fixed point of the balanced map (the same one)
                target = _balanced_temperature(pb, temperature, energy.temperature_K) if (
                    mode != "load") else None
                step = change if target is None else target - temperature
            proposal = mixer.step(temperature, step)
            proposal = np.maximum(proposal, t_floor)
        else:
            t_b = pb.inlet_temperature_K
            if (d_temp <= o.temperature_tolerance_K and converged
                    and bath.converged(t_b, energy.power_loss_W)):
                return state, energy, total, pb
            if not coupled:  # the bath joins the fixed point: a fresh Anderson history
                coupled = True
                mixer.reset()
                bath.couple(energy.power_loss_W, energy.temperature_K)
            bath_step = bath.bath_step_K(t_b, energy.power_loss_W)
            target = _balanced_temperature(pb, temperature, energy.temperature_K,
                                           t_b + bath_step) if mode != "load" else None
            if target is not None:  # the field follows the bath's step through the balance
                mixed = mixer.step(np.append(temperature, t_b),
                                   np.append(target - temperature, bath_step))
                field = mixed[:-1].reshape(temperature.shape)
            else:  # unknowns (T − T_b, T_b): a bath step carries the field's rise along with it
                mixed = mixer.step(np.append(temperature - t_b, t_b), np.append(change, bath_step))
            t_next = max(float(mixed[-1]), bath.floor_K)
            if t_next == t_b == bath.floor_K:  # held at the floor: no root above it
                raise ConvergenceError("flooded housing's bath with the film", d_temp,
                                       o.temperature_tolerance_K, total,
                                       "the balance asks a bath colder than its supply")
            d_bath = abs(t_next - t_b)
            if d_bath > o.max_temperature_step_K:
                t_next = t_b + (t_next - t_b) * (o.max_temperature_step_K / d_bath)
                mixer.reset()
            if target is not None:  # the floor or the safeguard moved the bath: the field with it
                field = field + (t_next - float(mixed[-1]))
            else:
                field = mixed[:-1].reshape(temperature.shape) + t_next
            if t_next != t_b:
                pb = _with_inlet(pb, t_next)
                unk = _Unknowns(pb, mode, hp, load_N)
                t_floor = _temperature_floor_K(pb)
            proposal = np.maximum(field, t_floor)
        if target is not None:
            proposal = _safeguarded_balanced_step(temperature, proposal, target,
                                                  o.max_temperature_step_K, mixer, t_floor)
        else:
            step = float(np.max(np.abs(proposal - temperature)))
            if step > o.max_temperature_step_K:  # safeguard: the first sweeps at cold viscosity overshoot
                proposal = temperature + (proposal - temperature) * (o.max_temperature_step_K / step)
                mixer.reset()
        temperature = proposal
    raise ConvergenceError(
        f"pad {mode} THD coupling", d_temp, o.temperature_tolerance_K, o.max_coupling_iterations,
        "max temperature change [K] between energy sweeps",
    )


IMPLICIT_HEATING_BELOW_K = 10.0
"""Largest max|ΔT| of a film-driven THD sweep [K] from which the next sweeps take the heating
implicitly (:func:`thrustdyn.pad.energy.implicit_heating_step`) instead of the balanced map
(:func:`_balanced_temperature`, whose scalar root of the film's heat balance carries a cold
start, hundreds of kelvins off, to the fixed point's neighbourhood). Load-driven sweeps take it
from the first (at a given load the mean rise hardly depends on the viscosity: no balance). A
choice of path only: the fixed point and its tolerance are the same."""


def _takes_linearised_sweeps(pb: _Problem) -> bool:
    """Whether a THD solve's sweeps take the heating implicitly and its warm start the
    neighbour's rise scaled (:func:`_warm_start_temperature`): a film of fixed extent (the
    flooded and Reynolds-cavitation pads), not a mass-conserving one.

    Both rest on the flooded film at a frozen extent: the implicit step linearises the shear
    heating at frozen film, pressure and flow, and the scaling takes the flow ∝ Uh and the
    heated area as they are. A mass-conserving film (a supplied, starved pad or JFO
    cavitation) moves its wetted extent and carries the supply's flow with the temperature,
    which neither sees: there they cost more band factorisations and film solves than they
    save in sweeps. A choice of path only: the fixed point and its tolerance are the same."""
    return not pb.mass_conserving


def _warm_start_temperature(pb: _Problem, mode: str, hp: float, load_N: float | None,
                            guess) -> np.ndarray:
    """The first temperature field of a THD solve warm-started from ``guess`` [K]: the
    neighbouring solution's rise above its inlet scaled to this film or load, on this inlet.

    An isoviscous pad is self-similar in its film (free tilt): p ∝ μUL/h², the dissipation
    ∝ μU²/h and the flow ∝ Uh, so the rise R ∝ μ/h² at a given pivot film and R ∝ W at a given
    load (W ∝ μUL³/h²). Load-driven: R·W/W_guess. Film-driven (free tilt): R·(h_guess/h)²
    with the viscosity's response to the new level balanced (:func:`_balanced_temperature`:
    rise scale s = (h_guess/h)²·μ(T_in + s R̄)/μ(T̄_guess)). Frozen tilts and other warm starts
    (a state's fields, the same point): the guess's field itself. Never below the inlet. Only
    the start: the fixed point is the same."""
    t_in = pb.inlet_temperature_K
    temperature = guess.temperature_K
    if isinstance(guess, PadSolution) and mode != "frozen":
        rise = guess.temperature_K - guess.inlet_temperature_K
        if mode == "load":
            if guess.load_N > 0.0:
                temperature = t_in + rise * (load_N / guess.load_N)
        else:
            scaled = _balanced_temperature(
                pb, guess.temperature_K, t_in + rise * (guess.film_pivot_m / hp) ** 2)
            if scaled is not None:
                temperature = scaled
    return np.maximum(temperature, t_in)


def _heating_slope(pb: _Problem, st: _State, en: EnergySolution, slope) -> np.ndarray:
    """D = ∂s/∂T <= 0 of each node's heat source s = φΦA/(ρc_p) through its shear heating
    φ C_f μ(T) U²/h (U = Ωr), at frozen film, pressure and flow [m³/s]
    (:func:`thrustdyn.pad.energy.implicit_heating_step`); ``slope``: d ln μ/dT [1/K] at the
    state's temperature field."""
    g = pb.grid
    u = pb.speed_rad_s * g.r2d
    return (en.fill_fraction * st.shear_factor * st.viscosity_Pa_s * u**2 / st.film_m * slope
            * (g.area_m2 / pb.rho_cp))


def _safeguarded_balanced_step(temperature, proposal, target, cap_K: float, mixer: Anderson,
                               floor_K: float):
    """The proposal of a balanced sweep (:func:`_balanced_temperature`) under the THD
    safeguard: its mean change is the heat balance's estimate of the film's level, kept up to
    the balance's own mean change (or ``cap_K`` if larger; Anderson's extrapolation beyond
    it is not trusted); the shape (the change less its mean) is capped at ``cap_K``, as the
    plain step is: on a cold start the balance scales the rise at its cold viscosity, whose
    hot spots overshoot. A capped step restarts ``mixer``; no temperature below ``floor_K``
    (the maximum principle's floor) [K]."""
    change = proposal - temperature
    shift = float(np.mean(change))
    level = max(cap_K, abs(float(np.mean(target - temperature))))
    shape = change - shift
    spread = float(np.max(np.abs(shape)))
    if abs(shift) <= level and spread <= cap_K:
        return proposal
    mixer.reset()
    shift = math.copysign(min(abs(shift), level), shift)
    return np.maximum(temperature + shift + shape * min(1.0, cap_K / spread), floor_K)


def _newton(pb: _Problem, unk: _Unknowns, z, temperature, contact, slack=1.0, jacobian=None,
            rows=None, previous=None, viscosity_Pa_s=None):
    """Newton on the scaled unknowns at frozen viscosity. Returns (state, z, iterations,
    jacobian, converged).

    ``slack`` >= 1 multiplies the tolerances (an inexact inner solve of the THD coupling while
    the temperature is still far from its fixed point); ``converged`` says whether the
    residuals met the tolerances themselves. ``jacobian``: one from a previous temperature
    field, tried for the first step (kept only when it cuts the residual tenfold); every other
    step is Newton's, with the exact Jacobian of its state. ``contact``, ``rows``: warm starts
    of the film's active sets (each later film starts from the last one's). ``previous``: the
    state the last sweep's Newton ended on (at z, the previous temperature field); with the
    ``jacobian`` its first film is predicted for this field (``_viscosity_predictor``).
    ``viscosity_Pa_s``: μ(temperature) [Pa·s] when already evaluated."""
    o = pb.options
    mu = _viscosity(pb, temperature) if viscosity_Pa_s is None else np.broadcast_to(
        viscosity_Pa_s, pb.grid.shape)
    if unk.mode == "frozen":
        return _evaluate(pb, *unk.physical(z), temperature, contact, mu, rows), z, 1, None, True
    predicted = _viscosity_predictor(pb, unk, z, previous, jacobian, mu)
    state = None
    if predicted is not None:
        try:
            state = _evaluate(pb, *unk.physical(predicted), temperature, contact, mu, rows)
            z = predicted
        except FilmClosureError:
            state = None
    if state is None:
        state = _evaluate(pb, *unk.physical(z), temperature, contact, mu, rows)
    res_norm = np.inf
    for it in range(1, o.max_iterations + 1):
        residual = unk.residual(state)
        if not np.all(np.isfinite(residual)):
            raise ConvergenceError(f"pad {unk.mode} equilibrium", float("inf"), 1.0, it,
                                   f"non-positive load W = {state.load_N:.3e} N")
        res_norm = float(np.max(np.abs(residual) / unk.tolerances()))
        if res_norm <= slack:
            return state, z, it, jacobian, res_norm <= 1.0
        if unk.mode == "load" and state.film_m.min() < o.min_film_m and residual[0] < 0.0:
            _raise_closure(pb, state, unk.load)
        if jacobian is not None and it == 1:  # a previous field's Jacobian: a chord step
            trial = _chord_step(pb, unk, z, residual, jacobian, temperature, contact, mu,
                                _starved_rows(state))
            if trial is not None:
                z, state = trial
                continue
        jacobian = unk.jacobian(state)
        z, state = _newton_step(pb, unk, z, state, residual, temperature,
                                state.reynolds_solution.contact, mu, jacobian, _starved_rows(state))
    raise ConvergenceError(
        f"pad {unk.mode} equilibrium", res_norm, 1.0, o.max_iterations,
        "max residual scaled by its tolerance",
    )


def _viscosity_predictor(pb: _Problem, unk: _Unknowns, z, previous: _State | None, jacobian,
                         mu_new) -> np.ndarray | None:
    """The unknowns predicted for a new viscosity field from the last sweep's state, or None.

    The last sweep's equilibrium ``previous`` (at ``z``) is moved to the new viscosity μ' at
    frozen film and cavitated set: the flow factors G = h³/(kμ) scale as (μ/μ')^(e − 2)
    (e = d ln G/d ln h at frozen viscosity, 3 laminar, so G ∝ 1/μ), the pressure change is
    δp = −A_FF⁻¹ δA·p with the state's factorisation (one back-substitution), and the
    residual change follows from its generalised forces; the step is the chord step
    z − J⁻¹(r + δr) with the Jacobian kept from an earlier state. Only a start: the film at the
    predicted unknowns is evaluated and Newton goes on from it. Swift–Stieber films only (a
    mass-conserving film's void and inlet unknowns move too): None otherwise."""
    if previous is None or jacobian is None or not pb.thermal:
        return None
    rey = previous.reynolds_solution
    if isinstance(rey, MassConservingSolution):
        return None
    o = pb.options
    ratio = previous.viscosity_Pa_s / mu_new
    e_r, e_t = flow_factor_film_exponents(
        previous.reynolds, o.turbulent, o.turbulence_onset_reynolds, o.turbulence_full_reynolds)
    dg_r = previous.g_r * (ratio ** (e_r - 2.0) - 1.0)
    dg_t = previous.g_theta * (ratio ** (e_t - 2.0) - 1.0)
    d_cond = conductances(pb.grid, dg_r, dg_t)
    dp = rey.solve_free(-apply_operator(d_cond, rey.pressure_Pa))
    dr = unk.residual_change(previous, generalised_forces(pb.grid, dp))
    residual = unk.residual(previous) + dr
    dz = _stale_newton_step(jacobian, residual)
    return None if dz is None else z + dz


def _stale_newton_step(jacobian, residual) -> np.ndarray | None:
    """The step −J⁻¹·r of a Jacobian from another state (the chord step, the viscosity
    predictor), or None where J is singular or the step is not finite or moves a scaled
    unknown by more than 1 (the log of the film or a tilt over it: beyond a start's reach)."""
    try:
        dz = np.linalg.solve(jacobian, -residual)
    except np.linalg.LinAlgError:
        return None
    if not np.all(np.isfinite(dz)) or float(np.max(np.abs(dz))) > 1.0:
        return None
    return dz


CHORD_REDUCTION = 0.1
"""A chord step (the Jacobian of an earlier temperature field) is kept when it cuts the
residual norm at least this much; otherwise the exact Jacobian is built (a speed choice only:
the converged state meets the same tolerances)."""


def _chord_step(pb, unk: _Unknowns, z, residual, jacobian, temperature, contact, mu, rows=None):
    """(z, state) after a full step with a stale Jacobian, or None when it does not cut the
    residual by CHORD_REDUCTION (or fails)."""
    dz = _stale_newton_step(jacobian, residual)
    if dz is None:
        return None
    trial = z + dz
    try:
        st = _evaluate(pb, *unk.physical(trial), temperature, contact, mu, rows)
    except FilmClosureError:
        return None
    r = unk.residual(st)
    if not np.all(np.isfinite(r)) or np.linalg.norm(r) > CHORD_REDUCTION * np.linalg.norm(residual):
        return None
    return trial, st


def _newton_step(pb, unk: _Unknowns, z, state, residual, temperature, contact, mu=None, jac=None,
                 rows=None):
    """Newton step with a step cap and backtracking on the scaled residual norm."""
    if jac is None:
        jac = unk.jacobian(state)
    try:
        dz = np.linalg.solve(jac, -residual)
    except np.linalg.LinAlgError:
        dz = -np.linalg.lstsq(jac, residual, rcond=None)[0]
    cap = 1.0
    biggest = float(np.max(np.abs(dz)))
    if biggest > cap:
        dz *= cap / biggest
    merit = float(np.linalg.norm(residual))
    step = 1.0
    best = None
    for _ in range(30):
        trial = z + step * dz
        try:
            st = _evaluate(pb, *unk.physical(trial), temperature, contact, mu, rows)
            r = unk.residual(st)
        except FilmClosureError:
            st, r = None, None
        if r is not None and np.all(np.isfinite(r)):
            norm = float(np.linalg.norm(r))
            if norm <= (1.0 - 1e-4 * step) * merit or step < 1e-3:
                return trial, st
            if best is None or norm < best[0]:
                best = (norm, trial, st)
        step *= 0.5
    if best is not None:
        return best[1], best[2]
    raise ConvergenceError("pad Newton line search", merit, 0.0, 30, "no admissible step")


def _energy(pb: _Problem, st: _State, tolerance_K: float | None = None,
            factor_cache: UpwindFactorCache | None = None) -> EnergySolution:
    o = pb.options
    return solve_energy(
        pb.grid, st.conductance, st.pressure_Pa, st.film_m, st.viscosity_Pa_s, st.g_r, st.g_theta,
        pb.speed_rad_s, st.reynolds_solution.contact, pb.inlet_temperature_K, pb.rho_cp,
        st.shear_factor, o.carry_over, second_order=pb.thermal,
        tolerance_K=1e-2 * o.temperature_tolerance_K if tolerance_K is None else tolerance_K,
        initial_temperature_K=st.temperature_K if pb.thermal else None,
        wall_heat_transfer_W_m2K=o.wall_heat_transfer_W_m2K,
        wall_temperature_K=None if o.wall_temperature_C is None else celsius_to_kelvin(o.wall_temperature_C),
        factor_cache=factor_cache, **_oil_fluxes(st.reynolds_solution),
    )


def _oil_fluxes(rey) -> dict:
    """The mass-conserving film's oil fluxes and film fraction for the energy equation."""
    if not isinstance(rey, MassConservingSolution):
        return {}
    return dict(oil_fluxes=(rey.oil_flux_r_m3_s, rey.oil_flux_theta_m3_s),
                fill_fraction=rey.film_fraction)


def _raise_closure(pb: _Problem, st: _State, load_N: float):
    rey = st.reynolds_solution
    if pb.supply is not None and isinstance(rey, MassConservingSolution) and rey.inlet_void > 0.0:
        raise SupplyTooSmallError(
            "supply_flow_m3_s", pb.supply.flow_m3_s,
            f"the starved film (inlet fill fraction {rey.inlet_fill_fraction:.3g}) carries "
            f"load_N = {load_N:.4g} only below min_film_m = {pb.options.min_film_m:.3g} m "
            f"(at h_min = {st.film_m.min():.3g} m it carries {st.load_N:.4g} N): the supply "
            "is too small for this load",
        )
    raise FilmClosureError(
        "load_N", load_N, None,
        f"it needs h_min < min_film_m = {pb.options.min_film_m:.3g} m "
        f"(at h_min = {st.film_m.min():.3g} m the pad carries {st.load_N:.4g} N)",
    )


# ----------------------------------------------------------------------------- results
def _supply_results(pb: _Problem, st: _State, en: EnergySolution) -> dict:
    """flow_demand_m3_s, inlet_fill_fraction, supply_flow_m3_s, wetted_arc_rad, film_fraction."""
    rey = st.reynolds_solution
    g = pb.grid
    if isinstance(rey, MassConservingSolution):
        fill, sigma = rey.film_fraction, rey.inlet_void
        demand = rey.leading_edge_inflow_m3_s
        if sigma > 0.0:  # starved: what the same film would draw flooded
            b = couette_rhs(g, st.film_m, pb.speed_rad_s) + squeeze_rhs(g, pb.squeeze_m_s)
            demand = flooded_demand_m3_s(g, st.conductance, b, st.film_m, pb.speed_rad_s,
                                         pb.squeeze_m_s, rey.contact)
    else:
        fill, sigma, demand = en.fill_fraction, 0.0, en.leading_edge_inflow_m3_s
    supply = None if pb.supply is None else pb.supply.flow_per_pad_m3_s(pb.geometry.n_pads)
    layer = getattr(rey, "inlet_layer_m", None)
    extra = {} if layer is None else {"inlet_layer_m": float(layer)}
    return dict(**extra,
        flow_demand_m3_s=float(demand), inlet_fill_fraction=1.0 - float(sigma),
        supply_flow_m3_s=supply, wetted_arc_rad=wetted_arc_rad(g, fill, rey.contact),
        film_fraction=np.array(fill, dtype=float),
    )


def _squeeze_coefficient(pb: _Problem, st: _State) -> float:
    """−∂W/∂(∂h/∂t) for a uniform ∂h/∂t at frozen tilt, temperature and active set [N·s/m]."""
    return -float(_linearisation(pb, st).force_sensitivities(squeeze_rates=[1.0])[0, 0])


def _result(pb: _Problem, st: _State, en: EnergySolution, iterations: int, free_tilt: bool) -> PadSolution:
    g = pb.grid
    p = st.pressure_Pa
    w = st.load_N
    temperature = np.array(st.temperature_K, dtype=float)
    shear_power = collar_shear_power(
        g, p, st.film_m, st.viscosity_Pa_s, pb.speed_rad_s, en.fill_fraction, st.shear_factor)
    if w > 0.0:
        cp_r, cp_t = g.integrate(p * g.r2d) / w, g.integrate(p * g.theta2d) / w
    else:  # no load (fully cavitated / flat): report the pad centroid, never NaN
        cp_r, cp_t = g.integrate(g.r2d) / g.integrate(1.0), 0.5 * pb.geometry.pad_angle_rad
    thermal = pb.thermal
    supply_fields = _supply_results(pb, st, en)
    return PadSolution(
        load_N=w, film_pivot_m=st.film_pivot_m, pitch_rad=st.pitch_rad, roll_rad=st.roll_rad,
        pitch_moment_Nm=st.pitch_moment_Nm, roll_moment_Nm=st.roll_moment_Nm,
        moment_residual_Nm=max(abs(st.pitch_moment_Nm), abs(st.roll_moment_Nm)),
        h_min_m=float(st.film_m.min()), h_max_m=float(st.film_m.max()), p_max_Pa=float(p.max()),
        T_max_K=float(temperature.max()),
        T_mean_outlet_K=en.trailing_temperature_K if thermal else float(np.mean(temperature[:, -1])),
        Re_max=float(st.reynolds.max()), power_loss_W=en.power_loss_W,
        collar_shear_power_W=shear_power, heat_carried_W=en.heat_carried_W,
        wall_heat_W=en.wall_heat_W,
        flow_m3_s=en.leading_edge_inflow_m3_s, side_flow_m3_s=en.side_outflow_m3_s,
        trailing_flow_m3_s=en.trailing_outflow_m3_s,
        **supply_fields,
        squeeze_coefficient_N_s_m=_squeeze_coefficient(pb, st),
        center_of_pressure_r_m=cp_r, center_of_pressure_theta_rad=cp_t,
        speed_rad_s=pb.speed_rad_s, inlet_temperature_K=pb.inlet_temperature_K,
        thermal=thermal, turbulent=pb.options.turbulent, free_tilt=free_tilt,
        iterations=iterations, r_m=g.r_m.copy(), theta_rad=g.theta_rad.copy(),
        pressure_Pa=p.copy(), film_m=st.film_m.copy(), temperature_K=temperature,
        viscosity_Pa_s=np.array(st.viscosity_Pa_s, dtype=float),
        reynolds=np.array(st.reynolds, dtype=float),
        cavitated=st.reynolds_solution.contact.copy(), film_offset_m=pb.offset_m.copy(),
        leading_edge_temperature_K=float(en.leading_edge_temperature_K),
    )


# ----------------------------------------------------------------------------- public API
def solve_pad_film(
    geometry: PadGeometry,
    lubricant: Lubricant,
    *,
    film_m: float,
    speed_rad_s: float,
    inlet_temperature_K: float,
    options: PadSolverOptions | None = None,
    tilt: tuple[float, float] | None = None,
    squeeze_velocity_m_s=0.0,
    film_offset_m=None,
    temperature_field_K=None,
    initial_guess: PadSolution | None = None,
    supply: OilSupply | None = None,
    bath_history: BathHistory | None = None,
) -> PadSolution:
    """Film-driven pad: the pivot film h_p is given; load, tilts and fields are returned.

    Reynolds (finite volumes, Swift–Stieber cavitation) with, by default, the adiabatic energy
    equation (a fixed point on the temperature); free tilt by Newton on the pivot moments with
    the exact Jacobian at frozen viscosity (:mod:`thrustdyn.pad.perturbation`).

    Parameters
    ----------
    geometry : PadGeometry
        The pad.
    lubricant : Lubricant
        The oil.
    film_m : float
        Pivot film h_p [m].
    speed_rad_s : float
        Collar speed Ω [rad/s].
    inlet_temperature_K : float
        Oil supply temperature [K].
    options : PadSolverOptions, optional
        Grid, physics switches, tolerances; default ``PadSolverOptions()``.
    tilt : (float, float), optional
        None: free pad, (pitch, roll) found so that the pivot moments vanish;
        (pitch_rad, roll_rad): frozen tilt [rad].
    squeeze_velocity_m_s : float or numpy.ndarray
        ∂h/∂t [m/s], scalar or (n_r, n_θ).
    film_offset_m : numpy.ndarray, optional
        Additive film field (n_r, n_θ) [m], e.g. a collar tilt plane built on
        :func:`thrustdyn.pad.pad_grid`.
    temperature_field_K : numpy.ndarray, optional
        Frozen temperature field [K] (no energy equation).
    initial_guess : PadSolution, optional
        A solution at a neighbouring point on the same grid (warm start of tilt, temperature
        and cavitation set; the converged result does not depend on it).
    supply : OilSupply, optional
        The oil fed to the pads (flow per pad or per bearing side [m³/s],
        :class:`thrustdyn.pad.supply.OilSupply`); None: flooded inlet. Directed: a supply below
        the flooded demand starves the inlet (mass-conserving film,
        :mod:`thrustdyn.pad.cavitation`). Flooded housing: the flooded pad at the bath
        temperature of the housing's energy balance (:mod:`thrustdyn.pad.housing`). The supply
        temperature is ``inlet_temperature_K``.
    bath_history : BathHistory, optional
        In a flooded housing, the bath roots of the neighbouring films already solved (a
        run of films): this film's bath solve starts from them and adds its own
        (:func:`thrustdyn.pad.housing.solve_in_flooded_housing`); the root is the same to the
        bath tolerance.

    Returns
    -------
    PadSolution

    Raises
    ------
    InputError
        Bad input, or a THD temperature beyond the lubricant's laws.
    FilmClosureError
        If h_min falls below ``options.min_film_m``, or if the supply fills no film
        (field ``supply_flow_m3_s``).
    ConvergenceError
        If Newton, the active set or the THD coupling does not converge.
    """
    supply = as_supply(supply)
    film = dict(film_m=film_m, speed_rad_s=speed_rad_s, options=options, tilt=tilt,
                squeeze_velocity_m_s=squeeze_velocity_m_s, film_offset_m=film_offset_m,
                temperature_field_K=temperature_field_K)
    if supply is not None and not supply.directed:  # a flooded housing: the pad in its bath
        def in_bath(bath_K, guess):
            return _solve_film(geometry, lubricant, inlet_temperature_K=bath_K,
                               initial_guess=guess, **film)

        def with_bath(bath_K, guess, balance):  # the bath one more unknown of the THD fixed point
            return _solve_film(geometry, lubricant, inlet_temperature_K=bath_K,
                               initial_guess=guess, bath=balance, **film)
        return solve_in_flooded_housing(in_bath, supply, geometry.n_pads, lubricant,
                                        inlet_temperature_K, initial_guess,
                                        history=bath_history, film_m=film_m,
                                        solve_with_bath=with_bath)
    return _solve_film(geometry, lubricant, inlet_temperature_K=inlet_temperature_K,
                       initial_guess=initial_guess, supply=supply, **film)


def _solve_film(geometry, lubricant, *, film_m, speed_rad_s, inlet_temperature_K, options, tilt,
                squeeze_velocity_m_s, film_offset_m, temperature_field_K, initial_guess,
                supply=None, bath=None) -> PadSolution:
    """solve_pad_film's film-driven solve at one inlet temperature; ``bath``: the inlet at a
    flooded housing's balance instead, from ``inlet_temperature_K`` (``_solve_coupled``; a
    THD pad with a flooded inlet, else ``ConvergenceError``)."""
    pb = _problem(geometry, lubricant, options, speed_rad_s, inlet_temperature_K,
                  squeeze_velocity_m_s, film_offset_m, temperature_field_K, supply)
    if bath is not None and not (pb.thermal and pb.supply is None):
        raise ConvergenceError("flooded housing's bath with the film", math.inf,
                               0.0, 0, "needs a THD pad with a flooded inlet")
    if not np.any(np.asarray(squeeze_velocity_m_s, dtype=float)):  # a steady film's bound
        _refuse_supply_below_min_film(pb)
    hp = _positive("film_m", film_m)
    if hp + float(pb.offset_m.max()) < pb.options.min_film_m:
        # the planar film equals h_p at the pivot, inside the pad: h_min <= h_p + max(offset)
        raise FilmClosureError(
            "film_m", hp, pb.options.min_film_m, "the film at the pivot is below options.min_film_m")
    if tilt is None:
        z0 = _guess_tilt(pb, initial_guess)
        if bath is None:
            st, en, it = _solve(pb, "tilt", hp, z0, None, initial_guess)
        else:
            st, en, it, pb = _solve(pb, "tilt", hp, z0, None, initial_guess, bath)
    else:
        try:
            pitch, roll = (float(t) for t in tilt)
        except (TypeError, ValueError):
            raise InputError("tilt", tilt, "must be None or (pitch_rad, roll_rad)") from None
        if not (math.isfinite(pitch) and math.isfinite(roll)):
            raise InputError("tilt", tilt, "must be finite")
        L = pb.length_m
        z0 = np.array([pitch * L / hp, roll * L / hp])
        if bath is None:
            st, en, it = _solve(pb, "frozen", hp, z0, None, initial_guess)
        else:
            st, en, it, pb = _solve(pb, "frozen", hp, z0, None, initial_guess, bath)
    if st.film_m.min() < pb.options.min_film_m:
        raise FilmClosureError(
            "h_min_m", float(st.film_m.min()), pb.options.min_film_m,
            f"film_m = {hp:.4g} m gives a film below options.min_film_m",
        )
    return _result(pb, st, en, it, free_tilt=tilt is None)


def solve_pad_load(
    geometry: PadGeometry,
    lubricant: Lubricant,
    *,
    load_N: float,
    speed_rad_s: float,
    inlet_temperature_K: float,
    options: PadSolverOptions | None = None,
    film_offset_m=None,
    initial_guess: PadSolution | None = None,
    supply: OilSupply | None = None,
) -> PadSolution:
    """Load-driven free pad: the pivot film h_p and the tilts that carry load_N on this pad.

    Newton on (ln h_p, pitch, roll) for ln(W/W*) = 0 and zero pivot moments, exact Jacobian at
    frozen viscosity.

    Parameters
    ----------
    geometry : PadGeometry
        The pad.
    lubricant : Lubricant
        The oil.
    load_N : float
        Load W* of the pad [N].
    speed_rad_s : float
        Collar speed Ω [rad/s].
    inlet_temperature_K : float
        Oil supply temperature [K].
    options : PadSolverOptions, optional
        Grid, physics switches, tolerances.
    film_offset_m : numpy.ndarray, optional
        Additive film field [m].
    initial_guess : PadSolution, optional
        A solution at a neighbouring point on the same grid (warm start).
    supply : OilSupply, optional
        The oil fed to the pads (flow per pad or per bearing side [m³/s],
        :class:`thrustdyn.pad.supply.OilSupply`); None: flooded inlet. Directed: a supply below
        the flooded demand starves the inlet (mass-conserving film,
        :mod:`thrustdyn.pad.cavitation`). Flooded housing: the flooded pad at the bath
        temperature of the housing's energy balance (:mod:`thrustdyn.pad.housing`). The supply
        temperature is ``inlet_temperature_K``.

    Returns
    -------
    PadSolution

    Raises
    ------
    InputError
        Bad input.
    FilmClosureError
        If that load needs a film below ``options.min_film_m``; naming ``supply_flow_m3_s``
        when the supply is too small for the load.
    ConvergenceError
        If the solve does not converge.
    """
    supply = as_supply(supply)
    if supply is not None and not supply.directed:  # a flooded housing: the pad in its bath
        def in_bath(bath_K, guess):
            return solve_pad_load(geometry, lubricant, load_N=load_N, speed_rad_s=speed_rad_s,
                                  inlet_temperature_K=bath_K, options=options,
                                  film_offset_m=film_offset_m, initial_guess=guess)
        return solve_in_flooded_housing(in_bath, supply, geometry.n_pads, lubricant,
                                        inlet_temperature_K, initial_guess)
    pb = _problem(geometry, lubricant, options, speed_rad_s, inlet_temperature_K, 0.0,
                  film_offset_m, None, supply)
    _refuse_supply_below_min_film(pb)
    w = _positive("load_N", load_N)
    if initial_guess is None and pb.supply is not None and _inlet_layer(pb) == "uniform-thickness":
        def warm(load, guess):
            return solve_pad_load(geometry, lubricant, load_N=load, speed_rad_s=speed_rad_s,
                                  inlet_temperature_K=inlet_temperature_K, options=options,
                                  film_offset_m=film_offset_m, initial_guess=guess, supply=supply)
        from_onset = _starved_load_from_onset(pb, w, warm)
        if from_onset is not None:
            return from_onset
    if _starved_guess(initial_guess):  # the starved film hardly moves with the load
        h0 = initial_guess.film_pivot_m
    elif initial_guess is not None:
        # W ∝ h⁻² scaling from the neighbouring solution
        h0 = initial_guess.film_pivot_m * math.sqrt(initial_guess.load_N / w)
    else:
        h0 = _initial_film_for_load(pb, w)
    a0, b0 = _guess_tilt(pb, initial_guess)
    try:
        st, en, it = _solve(pb, "load", h0, np.array([math.log(h0), a0, b0]), w, initial_guess)
    except FilmClosureError as error:
        if pb.supply is None or error.what != "supply_flow_m3_s" or initial_guess is not None:
            raise
        return _starved_load_from_above(geometry, lubricant, w, error, speed_rad_s=speed_rad_s,
                                        inlet_temperature_K=inlet_temperature_K, options=options,
                                        film_offset_m=film_offset_m, supply=supply)
    if st.film_m.min() < pb.options.min_film_m:
        _raise_closure(pb, st, w)
    return _result(pb, st, en, it, free_tilt=True)


ONSET_LOAD_MARGIN = 1.2
"""Factor on the estimated onset load W (Q_demand/Q)² of a cold start's search for a flooded
pad (a flooded film's demand ∝ h ∝ W^(-1/2)): the heavier load tried next lies past the onset."""

ONSET_WALK_LOAD_RATIO = 0.5
"""First load ratio of one warm step down the starved branch from the onset (halved in log
when a step fails, grown back ×1.5 after a success)."""


def _lighter_on_branch(sol: PadSolution, lighter: PadSolution) -> PadSolution:
    """``lighter`` (a solve at a lighter load warm-started from ``sol``) if it lies on the
    starved branch, whose film W(h) grows as the load falls; a film that fell is a jump to
    another equilibrium: a ConvergenceError (the load walks then shorten their step)."""
    if lighter.film_pivot_m < sol.film_pivot_m:
        raise ConvergenceError("starved pad load continuation", lighter.film_pivot_m,
                               sol.film_pivot_m, 1, "film fell as the load fell")
    return lighter


def _starved_load_from_onset(pb: _Problem, load_N: float, warm) -> PadSolution | None:
    """A cold load-driven start fed a uniform-thickness layer: the branch the side tables
    follow, reached from the onset of starvation. None when it cannot be followed (the caller
    then uses the continuation in the supply, and from heavier loads).

    The flooded pad at ``load_N`` first: its demand at or below the supply, it is the answer
    (a flooded inlet, as the supply continuation gives). Demanding at most
    NEAR_ONSET_DEMAND_RATIO × the supply (near the onset), it is continued in the supply at
    ``load_N`` (``_near_onset_in_supply``). Otherwise, or when that stops, the onset load, where the
    flooded demand falls to the supply, estimated from W·(Q_demand/Q)² (a flooded film's demand
    ∝ h ∝ W^(-1/2)) and passed by ONSET_LOAD_MARGIN, is solved flooded (a state on the branch:
    at the onset the starved and flooded equilibria meet), and the starved branch is followed
    down in the load by warm-started steps (``warm(load_N, guess) -> PadSolution``; a step whose
    film falls as the load falls is a jump to another equilibrium and is refused). The free pad
    fed a uniform layer has rolled starved equilibria at light loads that a direct cold solve
    can land on; a cold start on this branch costs a few flooded solves and a few warm steps,
    against many failing steps of the supply continuation at a light load. The flooded solves
    that only start a continuation are converged to START_TEMPERATURE_TOLERANCE_K and
    START_RESIDUAL_TOLERANCE (the continuations then to the options' tolerances); a fed pad's
    answer to the options' tolerances (FED_DECISION_RTOL)."""
    target = pb.available_flow_m3_s
    w = load_N
    z0, near = np.array([math.log(_initial_film_for_load(pb, w)), *_initial_tilt(pb)]), None
    # the flooded solves here are starts of the continuations, converged only so far
    start_pb = dataclasses.replace(pb, options=pb.options.model_copy(update={
        "temperature_tolerance_K": max(pb.options.temperature_tolerance_K, START_TEMPERATURE_TOLERANCE_K),
        "moment_tolerance": max(pb.options.moment_tolerance, START_RESIDUAL_TOLERANCE),
        "load_tolerance": max(pb.options.load_tolerance, START_RESIDUAL_TOLERANCE)}))
    for _ in range(6):
        try:
            st, en, it, demand = _solve_flooded_supplied(start_pb, "load", math.exp(z0[0]), z0, w,
                                                         near)
            if near is None and demand <= (1.0 + FED_DECISION_RTOL) * target:
                # perhaps fed: the answer itself, to the full tolerances
                st, en, n, demand = _solve_flooded_supplied(
                    pb, "load", st.film_pivot_m, _z_of(pb, "load", st), w, _warm_start_fields(pb, st))
                it += n
        except (ConvergenceError, FilmClosureError, InputError):
            return None
        if demand <= target:
            break
        if near is None and demand <= NEAR_ONSET_DEMAND_RATIO * target:
            near_onset = _near_onset_in_supply(pb, w, st, en, it, demand)
            if near_onset is not None:
                return near_onset
        heavier = w * (ONSET_LOAD_MARGIN * (demand / target) ** 2)
        # the heavier load's solve starts from this one: film scaled as W^(-1/2), the same
        # scaled tilt, temperature and cavitated set (only the start; the state is converged)
        z0 = _z_of(pb, "load", st)
        z0[0] += 0.5 * math.log(w / heavier)
        near = _warm_start_fields(pb, st)
        w = heavier
    else:
        return None
    if st.film_m.min() < pb.options.min_film_m:
        return None
    sol = _result(pb, st, en, it, free_tilt=True)
    log_step = math.log(ONSET_WALK_LOAD_RATIO)
    while sol.load_N > load_N * (1.0 + 1e-9):
        lighter_N = max(sol.load_N * math.exp(log_step), load_N)
        try:
            lighter = _lighter_on_branch(sol, warm(lighter_N, sol))
        except (FilmClosureError, ConvergenceError):
            log_step *= 0.5
            if abs(log_step) < 0.02:
                return None
            continue
        sol, log_step = lighter, max(1.5 * log_step, math.log(ONSET_WALK_LOAD_RATIO))
    return sol


START_TEMPERATURE_TOLERANCE_K = 1e-2
"""Temperature tolerance [K] of the flooded solves that only start the continuations of a
cold starved load-driven pad (``_starved_load_from_onset``; the options' own when looser):
the continuations converge to the full tolerances from any start near the branch (the
starved film's temperature differs from the flooded one's by kelvins)."""

START_RESIDUAL_TOLERANCE = 1e-6
"""Load and moment tolerance of those starting flooded solves (the options' own when looser)."""

FED_DECISION_RTOL = 1e-2
"""A starting flooded solve whose demand is within this fraction above the supply is solved
again to the full tolerances before deciding fed or starved (the loose start's demand is
within ~1e-4 of the converged one's): a fed pad's answer is that converged flooded state."""

NEAR_ONSET_DEMAND_RATIO = 2.0
"""Largest ratio of the flooded pad's demand to the oil available at which a cold
load-driven start fed a uniform layer continues the flooded pad at its own load in the
supply (``_near_onset_in_supply``) instead of walking down from the onset. Stated rule, from
comparisons with the walk: below it the two agree to the Newton tolerances (decamillo-1 and
-2, THD, 21 × 31, supplies 0.65-0.95 of the flooded inflow: pivot films, tilts and fill
within 1e-8 relative; tests/pad/test_default_inlet_layer.py); the points where a supply
continuation at the fixed load ends on another equilibrium demand 4.3-34× the supply."""


def _near_onset_in_supply(pb: _Problem, load_N: float, st: _State, en: EnergySolution, it: int,
                          demand: float) -> PadSolution | None:
    """Near the onset of starvation (the flooded pad at ``load_N``, ``st``, demands at most
    NEAR_ONSET_DEMAND_RATIO × the oil available): the starved equilibrium continued in the
    supply from it at the same load (``_continue_in_supply``), one flooded solve fewer than
    the walk from the onset and no onset solve. None when the continuation stops (the caller
    then walks down from the onset)."""
    try:
        st, en, it = _continue_in_supply(pb, "load", st.film_pivot_m, load_N, st, en, it, demand)
    except (ConvergenceError, FilmClosureError):
        return None
    if st.film_m.min() < pb.options.min_film_m:
        return None
    return _result(pb, st, en, it, free_tilt=True)


def _starved_load_from_above(geometry, lubricant, load_N, error, **run) -> PadSolution:
    """A light load on a starved pad whose continuation in the flow (at that load) meets a
    fold: the starved branch reached from a heavier load (a thinner, more starved film, 4ᵏ·W)
    and followed down in the load, warm-started (loads ×0.75). Raises ``error`` if no heavier
    load has a starved film either, and a :class:`SupplyTooSmallError` naming the lightest
    load the branch was followed to when it ends (a fold) above ``load_N``."""
    for k in range(1, 5):
        try:
            sol = solve_pad_load(geometry, lubricant, load_N=load_N * 4.0**k, **run)
        except (FilmClosureError, ConvergenceError):
            continue
        start_N = sol.load_N
        failed = None  # the lightest load tried without a starved equilibrium
        while sol.load_N > load_N * (1.0 + 1e-9):
            w = (max(0.75 * sol.load_N, load_N) if failed is None
                 else float(np.sqrt(sol.load_N * failed)))
            if failed is not None and sol.load_N / failed <= 1.0 + STARVED_END_RTOL:
                break  # the branch's end, located in load (as the bearing tables locate it)
            try:
                sol = _lighter_on_branch(sol, solve_pad_load(
                    geometry, lubricant, load_N=w, initial_guess=sol, **run))
            except (FilmClosureError, ConvergenceError):
                failed = w
        if failed is not None:
            supply = as_supply(run["supply"])
            raise SupplyTooSmallError(
                "supply_flow_m3_s", supply.flow_m3_s,
                f"the oil supply ({supply.per}) forms no film at load_N = {load_N:.4g}: its "
                f"starved branch, followed down in the load from {start_N:.4g} N, ends at "
                f"{sol.load_N:.4g} N (pivot film {sol.film_pivot_m:.4g} m, inlet fill fraction "
                f"{sol.inlet_fill_fraction:.3g}): no lighter starved equilibrium was found on it "
                "(a fold, README 'Oil supply')", lightest_load_N=sol.load_N,
                film_pivot_m=sol.film_pivot_m)
        return sol
    raise error
