"""The coupled axial–lateral rotor of a case (issue 10): build, linear and nonlinear analyses.

One function builds the coupled rotor of a case (:func:`case_coupled_rotor`: the rig's FE rotor,
one 3-DOF collar law per installed bearing at its collar, the case's axial chain or the one-mass
model's rigid loader); :func:`coupled_analysis` runs what ``thrustdyn coupled`` and the ``coupled``
stage of ``thrustdyn run`` report:

- classified modes at the case speed with the axial probe participation
  (models.coupled.linear), the coupled Campbell diagram;
- probe and collar receptances for an axial force, a lateral force and an unbalance;
- nonlinear responses on the Craig–Bampton reduced system (models.coupled.reduced): harmonic
  balance with continuation and Floquet stability for the paper's axial harmonic force, a
  lateral harmonic force and a forward-rotating force of the unbalance's amplitude, each
  reported at the probe and the collar, harmonics k·ω of the probe signal (super-harmonics:
  the HB is periodic with the excitation period);
- the probe spectrum of a time integration started on the HB orbit of the lateral force at
  its probe peak (sub-harmonics, if any, can only show there).

Collars: bearing k of ``collar_order`` (default the case's bearings) sits at collar k of the rig
rotor (#1 drive end, #2 non-drive end); the collar face is the annulus between the shaft and
collar radii of the rig rotor's parameter set. Unbalance: the ISO 1940 balance grade G
(e·Ω = G) of the whole rotor mass, at the node nearest mid-span, U = m·G/Ω at the case speed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from thrustdyn.errors import InputError
from thrustdyn.limits import FREQUENCIES
from thrustdyn.units import mm_s_to_m_s, rad_s_to_hz, rpm_to_rad_s


@dataclass(frozen=True)
class CoupledOptions:
    """Choices of the coupled analysis (every field has a documented default).

    Parameters
    ----------
    probe_radius_m, probe_angle_rad : float
        Axial probe on the probe collar's face at radius r [m] and angle φ [rad] (x towards y).
    probe_collar : int
        Index of the collar the probe faces (in collar_order).
    misalignment_rad : float
        Static tilt of every bearing's pads against its collar [rad] (about the x axis).
    campbell_speeds_rpm : tuple of float
        (min, max) of the coupled Campbell diagram [rpm].
    n_speeds : int
        Speeds of the Campbell diagram.
    band_Hz : tuple of float
        Band of the mode table, the receptances and the nonlinear responses [Hz].
    n_frequencies : int
        Frequencies of the receptances.
    max_frequency_Hz : float
        Modes kept in the Campbell diagram up to this frequency [Hz].
    reduction_cutoff_Hz : float
        Craig–Bampton cut-off of the reduced nonlinear system [Hz].
    harmonics : int
        H of the harmonic balance (≥ 2: the quadratic tilt term gives 2ω).
    axial_force_N : float
        Amplitude of the axial harmonic force on the probe collar's node [N] (the paper's
        A0; the CLI and the stage pass the case's [excitation] amplitude).
    lateral_force_N : float
        Amplitude of the lateral harmonic force (x direction) at mid-span [N].
    balance_grade_mm_s : float
        ISO 1940 balance grade G [mm/s] of the unbalance (0: no unbalance response).
    nonlinear : bool
        Compute the nonlinear responses and the probe spectrum.
    spectrum_periods : int
        Excitation periods of the time integration, even and ≥ 8: the first two are
        discarded, so the window holds an even number ≥ 6 of periods and a ½-order line
        sits on its own bin, 3 bins from the Hann-widened 1X line.
    max_points : int
        Continuation points per nonlinear response.
    """

    probe_radius_m: float = 0.12
    probe_angle_rad: float = 0.0
    probe_collar: int = -1
    misalignment_rad: float = 0.0
    campbell_speeds_rpm: tuple[float, float] = (6000.0, 15000.0)
    n_speeds: int = 31
    band_Hz: tuple[float, float] = (50.0, 300.0)
    n_frequencies: int = 251
    max_frequency_Hz: float = 600.0
    reduction_cutoff_Hz: float = 1500.0
    harmonics: int = 3
    axial_force_N: float = 700.0
    lateral_force_N: float = 700.0
    balance_grade_mm_s: float = 2.5
    nonlinear: bool = True
    spectrum_periods: int = 8
    max_points: int = 400


def rig_face_radii_m() -> tuple[float, float]:
    """(inner, outer) radius of the rig's collar faces [m]: shaft and collar radii (Table 2)."""
    from thrustdyn.parameter_sets.rig_rotor import RIG_ROTOR
    from thrustdyn.units import mm_to_m

    return (0.5 * mm_to_m(RIG_ROTOR["shaft_diameter_mm"]),
            0.5 * mm_to_m(RIG_ROTOR["collar_diameter_mm"]))


def case_coupled_rotor(case, curves: dict, *, misalignment_rad: float = 0.0,
                       chain_spec=None, static_load_N: float | None = None,
                       journal_damping_Ns_m: float = 0.0, collar_order=None):
    """The coupled rotor of a case at its operating point.

    Parameters
    ----------
    case : Case
        Its bearings (one or two), operating point, rotor and static-load mode.
    curves : dict of str to BearingCurves
        Free-tilt curves of every bearing of the case (case_bearing_laws).
    misalignment_rad : float
        Static tilt of the pads against the collar [rad], every bearing (collar_law).
    chain_spec : ChainSpec or None
        The axial chain (case [chain] or the rig preset); None: the one-mass model's supports
        (bearings on ground, #1 on a rigid loader in loader mode).
    static_load_N : float or None
        Static load [N] (None: the case's).
    journal_damping_Ns_m : float
        Damping of each journal support [N·s/m] (the lateral stage's rotor: 0).
    collar_order : sequence of str or None
        Bearing names in collar order (collar 1, collar 2); default the case's bearings.

    Returns
    -------
    CoupledRotor

    Raises
    ------
    InputError
        More than two bearings, a bearing not in collar_order.
    FilmClosureError
        A misalignment the films cannot carry (named ``misalignment_rad``).
    """
    from thrustdyn.bearing.collar_law import collar_law
    from thrustdyn.case import build_rig_rotor, case_bearings, rig_nodes_for
    from thrustdyn.models.coupled import CollarSpec, from_chain
    from thrustdyn.studies.chain_stiffness import case_chain

    names = [b.name for b in case.bearings]
    order = list(collar_order) if collar_order is not None else names
    if len(order) > 2:
        raise InputError("bearings", order, "the rig rotor has two collars (#1, #2)")
    for name in names:
        if name not in order:
            raise InputError("bearings", name, f"not one of the collars {order}")
    if not np.isfinite(misalignment_rad):
        raise InputError("misalignment_rad", misalignment_rad, "must be finite")
    bearings = case_bearings(case)
    laws = {n: collar_law(bearings[n], curves[n], misalignment_rad=misalignment_rad)
            for n in names}
    chain = case_chain(case, {n: curves[n] for n in names}, chain_spec, static_load_N,
                       excitation=False)
    rotor = build_rig_rotor(None, (0.0, 0.0), journal_damping_Ns_m)
    nodes = rig_nodes_for(rotor.node_positions_m).collars
    radii = rig_face_radii_m()
    film_laws, specs = {}, {}
    from thrustdyn.models.axial.chain import FilmLink

    for link in chain.links:
        if isinstance(link, FilmLink):
            bearing = next(n for n in names if curves[n] is link.law)
            film_laws[link.name] = laws[bearing]
            specs[link.name] = CollarSpec(nodes[order.index(bearing)], radii)
    return from_chain(rotor, chain, film_laws, specs, speed_rpm=case.operating.speed_rpm)


@dataclass(frozen=True)
class _CollarFilm:
    """A collar seen by ``models.axial.dead_band``: its bearing name and its bearing curves
    (their ``dead_band_m``)."""

    name: str
    law: object


@dataclass(frozen=True)
class _CollarPositions:
    """The coupled rotor seen by ``models.axial.dead_band.band_faces``: its internal force and
    each collar's axial position in its bearing frame."""

    system: object

    def internal_force(self, x, v):
        return self.system.internal_force(x, v)

    def film_positions(self, u):
        return np.stack([self.system.collar_pose(j, u)[0]
                         for j in range(len(self.system.collars))])


def collar_dead_band(system):
    """The dead-band set of a coupled rotor's static equilibrium, or None when it is a point.

    Where every collar floats in its bearing's dead band (a directed supply, no film on either
    side: zero film force, stiffness and damping) a zero-load static state is a set; its ends,
    the collar resting on a face, are found as for the axial chain
    (:func:`thrustdyn.models.axial.dead_band.band_faces`, on the collars' axial positions;
    same assumption: the free motion is one-dimensional, else no faces).

    Parameters
    ----------
    system : CoupledRotor
        With its collars' laws (``law.curves``: BearingCurves).

    Returns
    -------
    DeadBandState or None
    """
    from thrustdyn.models.axial.dead_band import band_faces

    films = [_CollarFilm(c.name, getattr(c.law, "curves", None)) for c in system.collars]
    return band_faces(_CollarPositions(system), films, system.equilibrium_state)


def _mid_node(system) -> int:
    z = np.asarray(system.rotor.node_positions_m)
    return int(np.argmin(np.abs(z - 0.5 * (z[0] + z[-1]))))


@dataclass(frozen=True)
class CoupledAnalysis:
    """Results of :func:`coupled_analysis` (linear always; nonlinear ones None if not asked).

    Attributes
    ----------
    system : CoupledRotor
    probe : AxialProbe
    modes : CoupledModes
        At the case speed, up to options.max_frequency_Hz.
    campbell : CoupledCampbell
    receptances : dict of str to Receptance
        'axial force', 'lateral force', 'unbalance'.
    nonlinear : dict of str to CoupledFrequencyResponse
        'axial force', 'lateral force', 'unbalance' (rotating force of the unbalance's
        amplitude m·e·Ω² at the case speed, swept in frequency).
    spectrum : ProbeSpectrum or None
        Probe spectrum of the time integration (lateral force at its probe peak).
    dead_band : DeadBandState or None
        The dead-band set of a zero-load static state where every collar floats in its
        bearing's dead band (:func:`collar_dead_band`), else None.
    face_modes : tuple of CoupledModes
        The modes with the collar resting on each face of that set (``dead_band.faces``).
    reduced_dofs : int
        DOFs of the reduced nonlinear system.
    unbalance_kg_m : float
        U = m·G/Ω [kg·m].
    options : CoupledOptions
    """

    system: object
    probe: object
    modes: object
    campbell: object
    receptances: dict
    nonlinear: dict = field(default_factory=dict)
    spectrum: object = None
    reduced_dofs: int = 0
    unbalance_kg_m: float = 0.0
    options: CoupledOptions = CoupledOptions()
    dead_band: object = None
    face_modes: tuple = ()

    def band_modes(self, modes=None) -> list[dict]:
        """Mode records (natural_frequency_Hz, damped_frequency_Hz, damping_ratio, kind,
        axial_probe_participation, ...) of the oscillating modes whose damped frequency lies
        inside options.band_Hz (real roots are never modes: ``summary()["non_oscillating"]``)."""
        lo, hi = self.options.band_Hz
        modes = self.modes if modes is None else modes
        records = modes.as_records()
        return [records[i] for i in modes.select(lo, hi)]

    def summary(self) -> dict:
        """JSON-able key numbers: modes in the band, nonlinear response peaks, spectrum lines;
        in a dead-band set also ``dead_band_um`` and ``faces``."""
        out = {"dof": int(self.system.n_dof), "reduced_dof": int(self.reduced_dofs),
               "speed_rpm": float(self.system.speed_rpm),
               "probe": {"collar": int(self.probe.collar), "radius_m": self.probe.radius_m,
                         "angle_rad": self.probe.angle_rad},
               "misalignment_rad": self.options.misalignment_rad,
               "unbalance_kg_m": self.unbalance_kg_m,
               "modes": self.band_modes(),
               "non_oscillating": self.modes.non_oscillating_records()}
        if self.dead_band is not None:  # a zero-load state in the collars' dead bands: a set
            out["dead_band_um"] = self.dead_band.bands_um
            out["faces"] = [
                {"face": face.face, "bearing": face.bearing, "position_um": face.position_um,
                 "modes": self.band_modes(modes),
                 "non_oscillating": modes.non_oscillating_records()}
                for face, modes in zip(self.dead_band.faces, self.face_modes)]
        nl = {}
        for name, r in self.nonlinear.items():
            i = int(np.argmax(r.probe_harmonics_m[:, 1]))
            c = self.probe.collar
            nl[name] = {"points": int(r.response.n_points), "success": bool(r.response.success),
                        "stability_method": r.response.stability_method,
                        "unstable_points": int(np.sum(~r.response.stable)),
                        "probe_peak_frequency_Hz": float(r.frequency_Hz[i]),
                        "probe_harmonics_at_peak_m": _floored(r.probe_harmonics_m[i]),
                        "collar_axial_harmonics_at_peak_m":
                            _floored(r.collar_axial_harmonics_m[i, c]),
                        "collar_tilt_harmonics_at_peak_rad":
                            _floored(r.collar_tilt_harmonics_rad[i, c])}
        if nl:
            out["nonlinear"] = nl
        if self.spectrum is not None:
            out["probe_spectrum"] = self._spectrum_lines()
        return out

    def _spectrum_lines(self) -> dict:
        """The probe spectrum's lines at 0.5x, 1x, 2x, 3x: a line the starting HB orbit holds
        (order k = 1..H) is below the floor where the orbit's harmonic k is (zero by symmetry);
        any other line where it is at most the spectrum's floor (spectrum.noise_floor_m)."""
        from thrustdyn.solvers.noise_floor import reported

        s = self.spectrum
        f0 = s.excitation_frequency_Hz
        r = self.nonlinear.get("lateral force")
        start = None if r is None else r.probe_harmonics_m[int(np.argmax(
            r.probe_harmonics_m[:, 1]))]
        lines = {}
        for k in (0.5, 1, 2, 3):
            a = s.amplitude_at(k * f0)
            if start is not None and float(k).is_integer() and 1 <= k < start.size:
                zero = start[int(k)] == 0.0
            else:
                zero = a <= s.noise_floor_m
            lines[f"{k:g}x"] = reported(a, zero)
        return {"excitation_frequency_Hz": f0, "amplitude_at_m": lines,
                "noise_floor_m": float(s.noise_floor_m)}

    def datasets(self) -> dict:
        """{file stem: xarray.Dataset} of every result (modes, campbell, receptances, ...)."""
        out = {"coupled_modes": self.modes.to_dataset(),
               "coupled_campbell": self.campbell.to_dataset()}
        for name, r in self.receptances.items():
            out[f"receptance_{name.replace(' ', '_')}"] = r.to_dataset()
        for name, r in self.nonlinear.items():
            out[f"nonlinear_{name.replace(' ', '_')}"] = r.to_dataset()
        if self.spectrum is not None:
            out["probe_spectrum"] = self.spectrum.to_dataset()
        return out


def _floored(values) -> list:
    """JSON list of harmonics, "below the floor" where a value was floored to exactly 0
    (solvers.noise_floor)."""
    from thrustdyn.solvers.noise_floor import reported

    return [reported(v, v == 0.0) for v in np.asarray(values, dtype=float)]


def coupled_analysis(system, options: CoupledOptions = CoupledOptions()) -> CoupledAnalysis:
    """Linear and nonlinear analyses of a coupled rotor (module docstring).

    Parameters
    ----------
    system : CoupledRotor
        E.g. from :func:`case_coupled_rotor`.
    options : CoupledOptions

    Returns
    -------
    CoupledAnalysis

    Raises
    ------
    InputError
        A probe outside the collar face, bad ranges.
    """
    from thrustdyn.models.coupled import (
        AxialProbe, coupled_campbell, coupled_modes, excitation_vector, receptance,
        unbalance_vectors,
    )
    from thrustdyn.models.coupled.linear import check_probe

    o = options
    lo, hi = (float(v) for v in o.band_Hz)
    if not (np.isfinite(lo) and np.isfinite(hi) and 0 < lo < hi):
        raise InputError("band_Hz", o.band_Hz, "need 0 < min < max")
    if o.spectrum_periods < 8 or o.spectrum_periods % 2:
        raise InputError("spectrum_periods", o.spectrum_periods, "must be even and >= 8")
    FREQUENCIES.check("n_frequencies", o.n_frequencies)
    collar = o.probe_collar if o.probe_collar >= 0 else len(system.collars) - 1
    probe = check_probe(system, AxialProbe(collar, float(o.probe_radius_m),
                                           float(o.probe_angle_rad)))
    modes = coupled_modes(system, probe=probe, max_frequency_Hz=o.max_frequency_Hz)
    band = collar_dead_band(system)
    faces = () if band is None else tuple(
        coupled_modes(system, probe=probe, max_frequency_Hz=o.max_frequency_Hz,
                      state=face.state_m) for face in band.faces)
    campbell = coupled_campbell(system, *o.campbell_speeds_rpm, o.n_speeds, probe=probe,
                                max_frequency_Hz=o.max_frequency_Hz,
                                reduction_cutoff_Hz=5 * o.max_frequency_Hz)
    node = system.collars[collar].node
    mid = _mid_node(system)
    f = np.linspace(lo, hi, o.n_frequencies)
    rec = {"axial force": receptance(system, f, "axial force", node, probe),
           "lateral force": receptance(system, f, "lateral force", mid, probe),
           "unbalance": receptance(system, f, "unbalance", mid, probe)}
    omega = rpm_to_rad_s(system.speed_rpm)
    u = np.arange(0, system.rotor.mass_matrix.shape[0], 4)  # rigid translation in x: 1ᵀM_uu1
    mass = float(np.sum(system.rotor.mass_matrix[np.ix_(u, u)]))
    U = mass * mm_s_to_m_s(o.balance_grade_mm_s) / omega if omega > 0 else 0.0
    analysis = CoupledAnalysis(system, probe, modes, campbell, rec, unbalance_kg_m=U, options=o,
                               dead_band=band, face_modes=faces)
    if not o.nonlinear:
        return analysis
    from thrustdyn.models.coupled.reduced import nonlinear_response, reduce

    exc = {"axial force": (excitation_vector(system, "axial", node, o.axial_force_N), None),
           "lateral force": (excitation_vector(system, "lateral_x", mid, o.lateral_force_N),
                             None)}
    if U > 0:
        exc["unbalance"] = unbalance_vectors(system, mid, U)
    base = reduce(system, cutoff_Hz=o.reduction_cutoff_Hz)
    responses = {}
    for name, (f_sin, f_cos) in exc.items():
        red = base.with_excitation(f_sin, f_cos)
        responses[name] = nonlinear_response(red, (lo, hi), probe, harmonics=o.harmonics,
                                             max_points=o.max_points)
    spectrum = _probe_spectrum(base, exc["lateral force"], responses["lateral force"], probe,
                               o.spectrum_periods)
    return CoupledAnalysis(system, probe, modes, campbell, rec, responses, spectrum, base.n_dof,
                           U, o, band, faces)


def _probe_spectrum(base, excitation, response, probe, periods: int):
    """Time integration (integrate's default method, LSODA) from the HB orbit at the probe peak
    of a response; the spectrum of the probe signal after the first two periods (an even number
    of periods), with the floor of the lines the orbit does not hold
    (solvers.noise_floor.spectrum_floor: max(rtol, |c_H|/|c_1|) of the 1x line, c_k the orbit's
    probe harmonics)."""
    from thrustdyn.models.coupled.reduced import probe_spectrum
    from thrustdyn.solvers import integrate
    from thrustdyn.solvers.noise_floor import spectrum_floor
    from thrustdyn.solvers.time_integration import SineExcitation

    r = response.response
    i = int(np.argmax(response.probe_harmonics_m[:, 1]))
    omega = float(r.omega_rad_s[i])
    Q = r.coefficients_m[i]
    H = (Q.shape[0] - 1) // 2
    x0 = Q[0] + sum(Q[2 * k - 1] for k in range(1, H + 1))
    v0 = sum(k * omega * Q[2 * k] for k in range(1, H + 1))
    period = 2 * math.pi / omega
    red = base.with_excitation(*excitation)
    t_end = periods * period
    t_eval = np.linspace(0.0, t_end, 64 * periods + 1)
    rtol = 1e-6
    tr = integrate(red, (0.0, t_end), excitation=SineExcitation(omega), x0=x0, v0=v0,
                   t_eval=t_eval, rtol=rtol)
    h = response.probe_harmonics_m[i]
    spectrum = probe_spectrum(tr, red, probe, t_start_s=2 * period,
                              excitation_frequency_Hz=rad_s_to_hz(omega), n_samples=2048)
    return spectrum.with_floor(spectrum_floor(rtol, abs(h[H]) / abs(h[1])))
