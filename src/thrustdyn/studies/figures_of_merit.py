"""Figures of merit of a case: the named outputs a study can ask for, each a small function of
one point's models (:class:`PointModels`), computed lazily so a point pays only for what its
outputs need.

=============================  ==========  ==================================================
output                         units       what
=============================  ==========  ==================================================
natural_frequency_Hz           Hz          least damped linearised axial mode at the static
                                           equilibrium
damping_ratio                  1           its damping ratio
overdamped                     1           1 if that mode is overdamped, else 0
crest_frequency_Hz             Hz          frequency of the largest response amplitude (HB,
                                           the case's excitation and band)
crest_amplitude_um             µm          that amplitude (zero-to-peak, shaft)
crest_interior                 1           1 if the crest lies inside the band (a resonance)
n_folds                        1           folds of the frequency response
bistable                       1           1 if two stable responses coexist somewhere in
                                           the band at the case's excitation, else 0
bistable_width_Hz              Hz          total width of the bi-stable intervals (0: none)
bistable_low_Hz/high_Hz        Hz          the widest bi-stable interval (NaN: none)
min_film_um                    µm          smallest film over the frequency response
static_min_film_um             µm          smallest film at the static equilibrium
tilting_stiffness_Nm_rad       N·m/rad     collar tilting stiffness per bearing (dim bearing)
bending_frequency_Hz           Hz          rig bending modes with those collar springs at
                                           the case's speed (dim bending_mode)
bending_proximity              1           min over bending modes of |f_axial/f_bending − 1|
axial_near_bending             1           1 if bending_proximity <= near_bending_fraction
=============================  ==========  ==================================================

The HB response is :func:`thrustdyn.solvers.continuation.frequency_response` over the case's
[excitation] band with its harmonics; the tilting stiffness is
:func:`thrustdyn.bearing.collar_tilting_stiffness` at each bearing's collar position in the
static equilibrium (one-mass model) or at its zero-load equilibrium (chain); the bending modes
are :func:`thrustdyn.models.lateral.modal_analysis` of :func:`thrustdyn.case.case_rig_rotor`
(the case's [rotor] assumptions), bearing k of the case at collar k.
"""

from __future__ import annotations

import functools
import json
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from thrustdyn.errors import InputError
from thrustdyn.solvers.system import film_thicknesses
from thrustdyn.units import hz_to_rad_s, m_to_um, rad_s_to_hz


def least_damped_mode(system) -> tuple[float, float, bool]:
    """The least damped linearised mode of a MechanicalSystem at its static equilibrium.

    Parameters
    ----------
    system : MechanicalSystem
        The point's axial system.

    Returns
    -------
    tuple of (float, float, bool)
        Natural frequency [Hz], damping ratio [-] and whether the mode is overdamped, by the
        convention of :func:`thrustdyn.solvers.linear.linear_modes`.
    """
    from thrustdyn.solvers.linear import linear_modes_at

    modes = linear_modes_at(system)
    j = modes.least_damped
    return (float(modes.natural_frequency_Hz[j]), float(modes.damping_ratio[j]),
            bool(modes.overdamped[j]))


def point_bearings(case) -> dict:
    """A study point's bearings: name -> DoubleSidedBearing (with the [chain] pad pivots).

    Parameters
    ----------
    case : Case
        The point's case.

    Returns
    -------
    dict
    """
    from thrustdyn.case import case_bearings, film_pivots, parse_chain_spec

    pivots = None
    if case.chain is not None:
        pivots = film_pivots(parse_chain_spec(case.chain), [b.name for b in case.bearings])
    return case_bearings(case, pivots=pivots)


class PointModels:
    """The models of one study point, built on first use and kept.

    Parameters
    ----------
    case : Case
        The point's case.
    settings : StudySettings
        The study's [settings].
    curves_memo : dict, optional
        Bearing-curve memo shared by the points of one task (key: the bearing's inputs).
    cache_dir : str, optional
        Bearing cache folder (None: the default one).
    node_grids : dict, optional
        The study's shared side tables (``Study.node_grids``): the curves are interpolated on
        them (:func:`thrustdyn.bearing.node_tables.curves_from_node_tables`); None: solved.
    """

    def __init__(self, case, settings, curves_memo: dict | None = None, cache_dir=None,
                 node_grids: dict | None = None):
        self.node_grids = node_grids
        self.case = case
        self.settings = settings
        self.memo = {} if curves_memo is None else curves_memo
        self.cache_dir = cache_dir

    @functools.cached_property
    def bearings(self) -> dict:
        """Bearing name -> DoubleSidedBearing (with the [chain] pad pivots)."""
        return point_bearings(self.case)

    @functools.cached_property
    def laws(self) -> dict:
        """Bearing name -> BearingCurves, shared through the memo by points with the same
        bearing inputs."""
        from thrustdyn.bearing import compute_curves
        from thrustdyn.bearing.cache import canonical

        out = {}
        for name, bearing in self.bearings.items():
            key = json.dumps([canonical(bearing), self.settings.n_positions], sort_keys=True)
            if key not in self.memo and self.node_grids is not None:
                from thrustdyn.bearing.node_tables import curves_from_node_tables

                self.memo[key] = curves_from_node_tables(
                    bearing, self.node_grids, self.settings.n_positions, cache_dir=self.cache_dir)
            elif key not in self.memo:
                self.memo[key] = compute_curves(bearing, n_positions=self.settings.n_positions,
                                                workers=1, cache_dir=self.cache_dir)
            out[name] = self.memo[key]
        return out

    @functools.cached_property
    def axial(self):
        """The case's CaseSystem (one-mass model or chain) with these laws."""
        from thrustdyn.case import case_axial_system

        return case_axial_system(self.case, laws=self.laws, floating=True)

    def design_checks(self) -> list[str]:
        """Design checks of the point's bearings at its static equilibrium
        (thrustdyn.case.system_design_checks), when the outputs built its bearing laws.

        Returns
        -------
        list of str
            One sentence per finding; empty when none, when no output needed the laws, or
            when the point has no equilibrium (its outputs' errors say so).
        """
        from thrustdyn.case import system_design_checks
        from thrustdyn.errors import ThrustdynError

        if "laws" not in self.__dict__:
            return []
        try:
            return system_design_checks(self.axial.system, self.laws, self.equilibrium)
        except ThrustdynError:
            return []

    @functools.cached_property
    def equilibrium(self) -> np.ndarray:
        """Static equilibrium of the axial system [m], (n_dof,)."""
        from thrustdyn.solvers.harmonic_balance import static_equilibrium

        return np.asarray(static_equilibrium(self.axial.system), dtype=float).ravel()

    @functools.cached_property
    def mode(self) -> tuple[float, float, bool]:
        """:func:`least_damped_mode` of the axial system."""
        return least_damped_mode(self.axial.system)

    @functools.cached_property
    def response(self):
        """The HB frequency response over the case's excitation band (a one-mass model
        floating at zero load in its dead bands: the exact free-mass orbit,
        :func:`thrustdyn.models.axial.floating.floating_response`)."""
        from thrustdyn.models.axial.floating import axial_frequency_response

        exc = self.case.excitation
        band = (hz_to_rad_s(exc.frequency_min_Hz), hz_to_rad_s(exc.frequency_max_Hz))
        return axial_frequency_response(self.axial.system, band, exc.harmonics)

    @functools.cached_property
    def tilting_stiffness_Nm_rad(self) -> np.ndarray:
        """Collar tilting stiffness of each bearing [N·m/rad], in case order."""
        from thrustdyn.bearing import collar_tilting_stiffness, zero_load_equilibrium

        system = self.axial.system
        if hasattr(system, "collar_positions") and self.axial.kind == "one-mass":
            x = np.asarray(system.collar_positions(self.equilibrium[:1]), dtype=float)[:, 0]
        else:
            x = [zero_load_equilibrium(law).x_m for law in self.laws.values()]
        out = []
        for (name, bearing), x_m in zip(self.bearings.items(), x):
            if self.settings.tilting_stiffness == "first order":
                out.append(_first_order_tilting_stiffness(bearing, self.laws[name], float(x_m)))
                continue
            tilt = collar_tilting_stiffness(bearing, float(x_m), workers=1,
                                            curves=self.laws[name], cache_dir=self.cache_dir)
            out.append(tilt.total_Nm_rad)
        return np.array(out)

    @functools.cached_property
    def bending_frequency_Hz(self) -> np.ndarray:
        """First rig bending modes with the collar springs, at the case's speed [Hz]."""
        from thrustdyn.case import case_rig_rotor
        from thrustdyn.models.lateral import modal_analysis

        k = self.tilting_stiffness_Nm_rad
        pair = (float(k[0]), float(k[1]) if k.size > 1 else 0.0)
        rotor = case_rig_rotor(self.case, pair)
        modes = modal_analysis(rotor, self.case.operating.speed_rpm, self.settings.n_bending_modes)
        return np.asarray(modes.frequency_Hz, dtype=float)[: self.settings.n_bending_modes]


@dataclass(frozen=True)
class Output:
    """A named figure of merit.

    Parameters
    ----------
    name : str
        Its name (with its unit).
    units : str
        Units attribute of its variable.
    long_name : str
        The quantity in words, lower case (the ``long_name`` attribute; figures capitalise it
        and add the units).
    fn : callable
        PointModels -> float (or a 1-D array along ``dim``).
    dim : str, optional
        The dimension of a vector output (None: a scalar).
    note : str
        Extra attribute (e.g. what NaN means).
    needs_rig_rotor : bool
        Whether it needs the rig's lateral rotor (its bearings' collars; a case with more than
        two bearings has none).
    """

    name: str
    units: str
    long_name: str
    fn: Callable[[PointModels], Any]
    dim: str | None = None
    note: str = ""
    needs_rig_rotor: bool = False


def _crest(m: PointModels) -> tuple[float, float]:
    r = m.response
    if r.peak is not None:
        return rad_s_to_hz(r.peak.omega_rad_s), float(r.peak.amplitude_m)
    j = int(np.argmax(r.amplitude_m[:, 0]))
    return rad_s_to_hz(r.omega_rad_s[j]), float(r.amplitude_m[j, 0])


def _crest_interior(m: PointModels) -> float:
    r = m.response
    f, _ = _crest(m)
    lo, hi = rad_s_to_hz(r.omega_rad_s.min()), rad_s_to_hz(r.omega_rad_s.max())
    tol = 1e-9 * (hi - lo)
    return float(lo + tol < f < hi - tol)


def _widest(m: PointModels) -> tuple[float, float] | None:
    intervals = m.response.bistable_intervals
    if not intervals:
        return None
    lo, hi = max(intervals, key=lambda b: b[1] - b[0])
    return rad_s_to_hz(lo), rad_s_to_hz(hi)


def _first_order_tilting_stiffness(bearing, curves, x_m: float) -> float:
    """Collar tilting stiffness [N·m/rad] at x_m, the first-order limit of both sides' pad sets
    from the curves' side stiffness (:func:`thrustdyn.bearing.first_order_collar_tilting_stiffness`)."""
    from thrustdyn.bearing import first_order_collar_tilting_stiffness

    return first_order_collar_tilting_stiffness(bearing, curves, x_m).total_Nm_rad


def _static_min_film_um(m: PointModels) -> float:
    system = m.axial.system
    x = m.equilibrium.reshape(-1, 1)
    films = film_thicknesses(system, x)
    return float(m_to_um(np.min(films)))


def _proximity(m: PointModels) -> float:
    f_axial = m.mode[0]
    bend = m.bending_frequency_Hz
    return float(np.min(np.abs(f_axial / bend - 1.0)))


_NO_INTERVAL = "NaN: no bi-stable interval at this point"
OUTPUTS: dict[str, Output] = {o.name: o for o in (
    Output("natural_frequency_Hz", "Hz", "natural frequency of the least damped axial mode",
           lambda m: m.mode[0]),
    Output("damping_ratio", "1", "damping ratio of the least damped axial mode",
           lambda m: m.mode[1] if np.isfinite(m.mode[1]) else np.nan,
           note="NaN: no film stiffness (the collar floats at zero load in a dead band)"),
    Output("overdamped", "1", "least damped axial mode overdamped (1) or not (0)",
           lambda m: float(m.mode[2])),
    Output("crest_frequency_Hz", "Hz", "frequency of the largest response amplitude",
           lambda m: _crest(m)[0]),
    Output("crest_amplitude_um", "um", "largest response amplitude of the shaft (0-pk)",
           lambda m: m_to_um(_crest(m)[1])),
    Output("crest_interior", "1", "crest inside the excitation band (1) or at its edge (0)",
           _crest_interior),
    Output("n_folds", "1", "folds of the frequency response", lambda m: float(len(m.response.folds))),
    Output("bistable", "1", "two stable responses somewhere in the band (1) or not (0)",
           lambda m: float(bool(m.response.bistable_intervals))),
    Output("bistable_width_Hz", "Hz", "total width of the bi-stable intervals",
           lambda m: float(sum(rad_s_to_hz(hi - lo) for lo, hi in m.response.bistable_intervals))),
    Output("bistable_low_Hz", "Hz", "lower end of the widest bi-stable interval",
           lambda m: np.nan if _widest(m) is None else _widest(m)[0], note=_NO_INTERVAL),
    Output("bistable_high_Hz", "Hz", "upper end of the widest bi-stable interval",
           lambda m: np.nan if _widest(m) is None else _widest(m)[1], note=_NO_INTERVAL),
    Output("min_film_um", "um", "smallest film over the frequency response",
           lambda m: m_to_um(float(np.min(m.response.min_film_m)))),
    Output("static_min_film_um", "um", "smallest film at the static equilibrium",
           _static_min_film_um),
    Output("tilting_stiffness_Nm_rad", "N*m/rad", "collar tilting stiffness, both sides",
           lambda m: m.tilting_stiffness_Nm_rad, dim="bearing"),
    Output("bending_frequency_Hz", "Hz", "rig bending frequency with the collar tilting stiffness",
           lambda m: m.bending_frequency_Hz, dim="bending_mode", needs_rig_rotor=True),
    Output("bending_proximity", "1", "distance to the nearest bending mode, min |f_axial/f_bending − 1|",
           _proximity, needs_rig_rotor=True),
    Output("axial_near_bending", "1", "axial mode near a bending mode (1) or not (0)",
           lambda m: float(_proximity(m) <= m.settings.near_bending_fraction),
           note="near: bending_proximity <= near_bending_fraction of the [settings]",
           needs_rig_rotor=True),
)}
"""The registry of outputs, by name."""


def check_outputs(names, field: str = "outputs") -> list[str]:
    """The output names, checked against :data:`OUTPUTS`.

    Parameters
    ----------
    names : iterable of str
        Output names.
    field : str, optional
        Field name reported by InputError.

    Returns
    -------
    list of str
        The names, in order.

    Raises
    ------
    InputError
        An unknown or repeated name.
    """
    names = list(names)
    for name in names:
        if name not in OUTPUTS:
            raise InputError(field, name, f"unknown output; outputs are {sorted(OUTPUTS)}")
    if len(set(names)) != len(names):
        raise InputError(field, names, "each output once")
    return names


def check_case_outputs(names, case, field: str = "outputs") -> None:
    """Outputs that model the rig rotor need at most two bearings (bearing k at collar k).

    Parameters
    ----------
    names : iterable of str
        Output names (keys of OUTPUTS).
    case : Case
        The case.
    field : str, optional
        Field name reported by InputError.

    Raises
    ------
    InputError
        A rig-rotor output on a case with more than two bearings.
    """
    for name in names:
        if OUTPUTS[name].needs_rig_rotor and len(case.bearings) > 2:
            raise InputError(field, name, f"the rig rotor has two collars; the case has "
                             f"{len(case.bearings)} bearings")


def output_size(name: str, case, settings) -> int | None:
    """Length of a vector output for a case (None: a scalar).

    Parameters
    ----------
    name : str
        Output name (a key of OUTPUTS).
    case : Case
        The case (its number of bearings).
    settings : StudySettings
        The study's settings (n_bending_modes).

    Returns
    -------
    int or None
        The number of bearings, of bending modes, or None for a scalar output.
    """
    dim = OUTPUTS[name].dim
    if dim is None:
        return None
    if dim == "bearing":
        return len(case.bearings)
    return int(settings.n_bending_modes)


def compute_outputs(models: PointModels, names) -> tuple[dict[str, Any], dict[str, str]]:
    """Every requested output of one point.

    A ThrustdynError (a film that would close, a solver that did not converge, bad input met
    in the physics) fails only the outputs that need the failing model.

    Parameters
    ----------
    models : PointModels
        The point's models.
    names : sequence of str
        Output names (:data:`OUTPUTS`).

    Returns
    -------
    values : dict
        Output -> float or list of floats (absent where it failed).
    errors : dict
        Output -> the one-line error that failed it.
    """
    from thrustdyn.errors import ThrustdynError

    values, errors = {}, {}
    for name in names:
        try:
            value = OUTPUTS[name].fn(models)
        except ThrustdynError as error:
            errors[name] = f"{type(error).__name__}: {error}"
            continue
        if np.ndim(value):
            values[name] = [float(v) for v in np.asarray(value, dtype=float).ravel()]
        else:
            values[name] = float(value)
    return values, errors
