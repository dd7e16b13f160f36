"""Stage nonsmooth: the collar through a dead band at the rig's oil supplies (issue 21, item 7;
beyond the paper). compute() returns NonsmoothData; figures:
thrustdyn.plots.rig_stages.nonsmooth_figures; report:
thrustdyn.studies.rig.sections.nonsmooth_sections.

Cases: the Table 4 nominal points of the axial load study (bearings #1 and #2, 260 µm) and of
the 600 µm studies (``STUDIES``; the oil temperature study's nominal point is the clearance
study's, computed once), at the flow stage's supplies and arrangements, from the flow stage's
curves (``flow.FLOW_POSITIONS`` positions, read from the bearing layer's cache once that stage
has run). On the grid ``[studies.nonsmooth] load_kN`` of static loads:

- backbones (studies.rattling): the free conservative oscillation of the rotor mass on each
  bearing's law under the load, frequency against amplitude (released at rest
  ``backbone_heights_um`` above its static position; the exact piecewise period, no
  harmonic truncation). Assumed: that bearing alone holds the shaft (as the flow stage);
- forced responses over the case's band (60-270 Hz) to the paper's axial excitation (the
  case's [excitation] amplitude on the shaft): harmonic balance with continuation and
  Floquet stability on the case's one-mass model (bearing #1 on the loader with two
  bearings; the thrust on the shaft for the one-bearing 600 µm cases), the folds, period
  doublings and Neimark-Sacker points located along each response;
- the response regime at each (load, flow): period-1, period-doubling (a sub-harmonic line at
  half the forcing somewhere in the band), Neimark-Sacker (a quasi-periodic window), or,
  where the load lies inside the dead band's edge jump (the one-mass model has no static
  position there: a starved film ending at its fold acts as a stop), the contact criterion
  of a mass on a stop: held (A0 < W: the stop's reaction W − A0·sin ωt never vanishes) or
  lifting off every cycle (A0 > W: an impacting oscillator, classified by time integration
  in issue 21's tests but not here);
- a 1X collar runout (studies.collar_runout): the axial force and moment lines at 1X and at
  the pad-passing frequency N·Ω of a face runout ``runout_um`` (zero-to-peak at the pivot
  radius, an assumed input) at the static position under each load, and the axial response
  to each axial line (the rotor mass on the loaded face, linearised there).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import xarray as xr

from thrustdyn.studies.rig.points import DataFile
from thrustdyn.studies.rig.settings import TABLE4_TITLES
from thrustdyn.units import hz_to_rad_s, kn_to_n, m_to_um, n_to_kn, rad_s_to_hz, rpm_to_rad_s, \
    um_to_m

STUDIES = ("load", "clearance", "speed")
"""Table 4 studies whose nominal points are computed (temperature = clearance's point)."""
REGIMES = ("no curves", "period-1", "period-doubling", "neimark-sacker", "held on the stop",
           "lifts off the stop", "no response", "unstable period-1",
           "period-k (time integration)", "quasi-periodic (time integration)",
           "chaotic (time integration)", "not settled (time integration)")
"""Response regime codes (the ``regime`` variable indexes this tuple). A response with points
that do not balance between their AFT samples takes its regime from the event-located time
integration at its worst point (``REGIME_METHODS``): period-1, or one of the last four ("not
settled": nearby motions still converge at the end of the window, λ₁ < 0, onto an attractor
it has not reached; neither a torus nor chaos; or chaos or a torus not established beyond
round-off, by two standard errors and by a second window of the motion; each after one more
transient and window, periodic where that window is: solvers.steady_state, the reason in
``not_settled_reason``)."""
REGIME_METHODS = ("harmonic balance", "time integration", "harmonic balance, not integrated")
"""How a response's regime was found (the ``regime_method`` variable indexes this tuple):
harmonic balance with Floquet stability (every point balanced between its AFT samples, or
no HB response); the steady state by event-located time integration at the response's worst
unresolved point (its HB orbit crosses a jump of the law); or harmonic balance although some
points are unresolved, because that integration failed."""
LINES = ("1X", "pad passing")
RIG_FLOW_L_MIN = 166.6
"""The rig's supply per bearing [l/min] (the flow stage's rig point)."""
ORIGINS = ("lift-off", "no HB response", "HB not resolved")
"""Why a point's steady state was integrated in time (LiftOffMotion.origin)."""
AFT_REFINED_PER_RESPONSE = 1
"""Points of a response whose AFT refinement is tried (the largest check residual first;
solvers.adaptive_harmonics.resolve_response): the others that miss stay unresolved (a
refinement to H 63, N 4096 costs about a second of CPU on the one-mass model)."""
UNRESOLVED_INTEGRATIONS_PER_CASE = None
"""Responses per case whose worst unresolved point is integrated in time (those with the
largest AFT check residual first; each integration costs about as much as a lift-off point);
None: every response with unresolved points (their regimes are the integrations')."""
LIOUVILLE_ORDERS = 1.0
"""Largest Liouville gap [orders of magnitude] of a response whose stability is trusted."""
LIFT_OFF_PERIODS = (40, 16, 10)
"""Forcing periods of the lift-off integration: transient, Poincaré section (4 × the largest
period told apart, 4), the Lyapunov estimate's first window (only where the section is not
periodic; extended up to ``LIFT_OFF_LYAPUNOV_MAX_PERIODS``)."""
LIFT_OFF_LYAPUNOV_MAX_PERIODS = 20
"""The largest window of the lift-off states' λ₁ [forcing periods]: from the first window of
``LIFT_OFF_PERIODS`` (10) the window doubles, each after a lead-in as long as itself (the
pair's transient; solvers.steady_state.lyapunov_estimate), until its two halves agree: at most
2 × 20 periods of two trajectories beyond the section. A state whose halves still disagree at
20 periods (halves of 10) is "not settled". The cap is set by the stage's cost: the pair costs
0.03 to 0.16 s of CPU per period on the built-in case's lift-off states (about 0.6 s per
period for all of them), so a cap of 20 adds about 20 s to the stage and one of 40 about
45 s. Measured on the first 9 non-periodic states (2026-12-24): at a cap of 20 none converges
chaotic; at 40, 3 of 6 do, one of them at 61 1/s where a 160-period window gives 34 1/s: their
finite-time λ₁ is not settled within any window the stage can afford. A state read as chaotic
or quasi-periodic from λ₁ is reported only where its λ₁ clears the threshold by two standard
errors (``lyapunov_standard_error``) and a second estimate on the motion's continuation
(``lyapunov_check_exponent``) gives the same kind and an agreeing λ₁ (solvers.steady_state),
else not settled: which states' halves agree by chance follows round-off (on another host 3
of 18 kinds differed before). Measured on the built-in case (2026-12-24), every integration's
start moved by −1e-12 or −2e-12 or the load by +1e-12: before, 10 of the 54 perturbed states
changed kind (6 of the 18 states in some run); with these tests 5 of 54 (rows whose first
window passes by chance: 3 states, each chaotic in 1 of the 4 runs and not settled in the
others). Those motions' finite-time λ₁ over 10-20 periods scatters over 30-120 1/s: a window
the stage cannot afford would be needed to call them either way. Cost of the tests and of the
second window of the states not settled: 6 to 12 s of the stage's CPU (46.5-50.2 s against
56.7-58.4 s, paired with 40a5e57 side by side, 2 repetitions, load average 2.7-4.6)."""


@dataclass(frozen=True)
class LiftOffMotion:
    """The steady state of a collar lifting off the film's end, by time integration.

    Attributes
    ----------
    case : int
        Index into NonsmoothData.cases.
    arrangement : int
        Index into NonsmoothData.arrangements.
    flow_l_min, load_kN : float
        The point [l/min], [kN].
    result : thrustdyn.studies.collar_motion.CollarSteadyState
    origin : str
        ``ORIGINS[0]`` ("lift-off": started at rest on the film's end, a load inside the
        band edge's jump), ``ORIGINS[1]`` ("no HB response": a point where harmonic balance
        did not converge, started at rest at the static position on the film) or
        ``ORIGINS[2]`` ("HB not resolved": the response's worst point that does not balance
        between its AFT samples, started on that HB orbit at t = 0).
    """

    case: int
    arrangement: int
    flow_l_min: float
    load_kN: float
    result: object
    origin: str = "lift-off"

    def describe(self) -> str:
        """One line: kind, period, λ₁, amplitude, strongest lines."""
        r = self.result
        st = r.state
        kind = f"periodic of period {st.period}" if st.kind == "periodic" else st.kind
        window = (f" over {st.lyapunov_intervals} periods after a lead-in of "
                  f"{st.lyapunov_lead_in_intervals}" if st.lyapunov_intervals else "")
        lam = ("" if not np.isfinite(st.lyapunov_exponent) else
               f", largest Lyapunov exponent {st.lyapunov_exponent:.3g} 1/s{window}" +
               ("" if st.lyapunov_converged else
                f" (not converged: {st.lyapunov_halves[0]:.3g} and "
                f"{st.lyapunov_halves[1]:.3g} 1/s over the window's halves)"))
        if st.kind == "not settled" and st.reason:
            lam += f" (not settled: {st.reason})"
        lines = ", ".join(f"{ln.frequency_Hz:.1f} Hz ({ln.kind}, {m_to_um(ln.amplitude):.3g} µm)"
                          for ln in st.lines[:3])
        off = ("" if not np.isfinite(r.off_film_fraction) else
               f", {100 * r.off_film_fraction:.0f} % of the time off the loaded film")
        return (f"forcing at {r.frequency_Hz:g} Hz: {kind}{lam}; collar amplitude "
                f"{m_to_um(r.amplitude_m):.3g} µm (0-pk, half peak-to-peak) about "
                f"{m_to_um(r.mean_m):.4g} µm{off}; lines {lines}")


@dataclass(frozen=True)
class NonsmoothData:
    """The nonsmooth stage's result.

    Attributes
    ----------
    cases : tuple of str
        Table 4 case labels (study titles) of the forced responses and regimes.
    bearings : tuple of str
        "<case>: <bearing>" labels of the backbones and runout lines.
    flows_l_min, arrangements, loads_kN : tuple
        The grid (supply per bearing [l/min], oil-supply arrangement, static load [kN]).
    heights_um : tuple of float
        Backbone release heights above the static position [µm].
    frequency_Hz : numpy.ndarray
        Frequency grid of the forced responses [Hz].
    excitation_N : float
        A0 [N].
    runout_um : float
        e_r [µm].
    regime : numpy.ndarray
        (case, arrangement, flow, load) int, index into ``REGIMES``.
    stable_um, unstable_um : numpy.ndarray
        (case, arrangement, flow, load, frequency) largest zero-to-peak collar amplitude of
        the period-1 response's stable / unstable pieces at each grid frequency [µm] (NaN:
        none; solvers.branches.pieces_on_grid).
    peak_um, peak_frequency_Hz, min_film_um : numpy.ndarray
        (case, arrangement, flow, load) the response's largest amplitude [µm], where [Hz], the
        smallest film along it [µm].
    doubling_Hz, neimark_sacker_Hz : numpy.ndarray
        (case, arrangement, flow, load) excitation frequency of the first period doubling /
        Neimark-Sacker point located (NaN: none) [Hz].
    second_frequency_Hz : numpy.ndarray
        (case, arrangement, flow, load) that Neimark-Sacker point's second frequency, from
        the multipliers' angle (the line not locked to the forcing) [Hz].
    band_edge_load_kN : numpy.ndarray
        (bearing, arrangement, flow) the load at which the loaded film ends (the band's low
        edge; NaN without a band) [kN].
    backbone_frequency_Hz, backbone_amplitude_um : numpy.ndarray
        (bearing, arrangement, flow, load, height) [Hz], [µm].
    runout_force_N, runout_moment_Nm, runout_response_um : numpy.ndarray
        (bearing, arrangement, flow, load, line) zero-to-peak axial force [N], moment [N·m]
        and axial collar response [µm] at 1X and at the pad-passing frequency.
    runout_frequency_Hz : numpy.ndarray
        (bearing, line) [Hz].
    failures : tuple of str
    cpu_seconds : float
        Process CPU time of the stage [s].
    period2_stable_um, period2_unstable_um : numpy.ndarray or None
        (case, arrangement, flow, load, frequency) largest zero-to-peak collar amplitude of the
        period-2 branches (born at the period doublings, solvers.bifurcations.
        period_doubled_branches) on the grid, stable / unstable [µm] (NaN: none; None: not
        computed).
    lift_off : tuple of LiftOffMotion
        The steady states integrated in time through the law's jumps: the lift-off point
        per case, and every "no response" point of a one-bearing case (origin).
    runout_on_stop : numpy.ndarray or None
        (bearing, arrangement, flow, load) bool: the runout lines there are those of the
        collar at rest on the film's end (the load inside the jump of a directed band's
        edge: the film at its end, the collar held, its axial response 0 while the line's
        force stays inside the jump's margins W and W_end − W, NaN beyond).
    regimes : tuple of str
        The names of the regime codes (``REGIMES``).
    liouville_gap : numpy.ndarray or None
        (case, arrangement, flow, load) how far the response's Floquet multipliers are from
        Liouville's formula, the largest over its points [orders of magnitude]
        (liouville_gap; NaN: no response). Above ``LIOUVILLE_ORDERS`` the stability there,
        and the regime and bifurcations found from it, are not trustworthy (a warning says
        so).
    liouville_orders : float
        That threshold (``LIOUVILLE_ORDERS``) [orders of magnitude].
    aft_residual : numpy.ndarray or None
        (case, arrangement, flow, load) the largest HB residual along the response at
        2N + 1 AFT samples, its points' own H and N (solvers.adaptive_harmonics.
        dense_residual) [-] (NaN: no response).
    aft_unresolved : numpy.ndarray or None
        (case, arrangement, flow, load) the response's points that do not balance between
        their AFT samples (above AFT_CHECK_TOL after the refinement of H and N, or not
        refined: ``AFT_REFINED_PER_RESPONSE``) (-1: no response).
    regime_method : numpy.ndarray or None
        (case, arrangement, flow, load) int, index into ``REGIME_METHODS``: where each regime
        comes from.
    """

    cases: tuple
    bearings: tuple
    flows_l_min: tuple
    arrangements: tuple
    loads_kN: tuple
    heights_um: tuple
    frequency_Hz: np.ndarray
    excitation_N: float
    runout_um: float
    regime: np.ndarray
    stable_um: np.ndarray
    unstable_um: np.ndarray
    peak_um: np.ndarray
    peak_frequency_Hz: np.ndarray
    min_film_um: np.ndarray
    doubling_Hz: np.ndarray
    neimark_sacker_Hz: np.ndarray
    second_frequency_Hz: np.ndarray
    band_edge_load_kN: np.ndarray
    backbone_frequency_Hz: np.ndarray
    backbone_amplitude_um: np.ndarray
    runout_force_N: np.ndarray
    runout_moment_Nm: np.ndarray
    runout_response_um: np.ndarray
    runout_frequency_Hz: np.ndarray
    failures: tuple
    cpu_seconds: float
    period2_stable_um: np.ndarray | None = None
    period2_unstable_um: np.ndarray | None = None
    lift_off: tuple = ()
    runout_on_stop: np.ndarray | None = None
    regimes: tuple = REGIMES
    liouville_gap: np.ndarray | None = None
    liouville_orders: float = 1.0
    aft_residual: np.ndarray | None = None
    aft_unresolved: np.ndarray | None = None
    regime_method: np.ndarray | None = None

    def to_dataset(self) -> xr.Dataset:
        """The arrays with their coordinates and units."""
        grid = ("case", "arrangement", "flow", "load")
        bgrid = ("bearing", "arrangement", "flow", "load")
        return xr.Dataset(
            {
                "regime": (grid, self.regime, {"flag_values": list(range(len(REGIMES))),
                                               "flag_meanings": " ".join(
                                                   r.replace(" ", "_") for r in REGIMES)}),
                "amplitude_max_stable": (grid + ("frequency",), self.stable_um, {
                    "units": "um", "long_name": "largest stable 0-pk collar amplitude"}),
                "amplitude_unstable": (grid + ("frequency",), self.unstable_um, {
                    "units": "um", "long_name": "largest unstable 0-pk collar amplitude"}),
                "peak": (grid, self.peak_um, {"units": "um"}),
                "peak_frequency": (grid, self.peak_frequency_Hz, {"units": "Hz"}),
                "min_film": (grid, self.min_film_um, {"units": "um"}),
                "period_doubling_frequency": (grid, self.doubling_Hz, {"units": "Hz"}),
                "neimark_sacker_frequency": (grid, self.neimark_sacker_Hz, {"units": "Hz"}),
                "second_frequency": (grid, self.second_frequency_Hz, {
                    "units": "Hz", "long_name": "torus frequency at the Neimark-Sacker point"}),
                "band_edge_load": (bgrid[:3], self.band_edge_load_kN, {"units": "kN"}),
                "backbone_frequency": (bgrid + ("height",), self.backbone_frequency_Hz,
                                       {"units": "Hz"}),
                "backbone_amplitude": (bgrid + ("height",), self.backbone_amplitude_um,
                                       {"units": "um", "long_name": "half peak-to-peak"}),
                "runout_axial_force": (bgrid + ("line",), self.runout_force_N, {"units": "N"}),
                "runout_moment": (bgrid + ("line",), self.runout_moment_Nm, {"units": "N m"}),
                "runout_response": (bgrid + ("line",), self.runout_response_um,
                                    {"units": "um"}),
                "runout_frequency": (("bearing", "line"), self.runout_frequency_Hz,
                                     {"units": "Hz"}),
                **({} if self.liouville_gap is None else {
                    "liouville_gap": (grid, self.liouville_gap, {
                        "units": "1", "long_name": "largest |log10 prod(multipliers) - "
                        "log10 det(monodromy)| along the response, the determinant exact for "
                        "the monodromy's steps (Liouville's formula on them): 0 up to "
                        "round-off for right multipliers"})}),
                **({} if self.aft_residual is None else {
                    "aft_residual": (grid, self.aft_residual, {
                        "units": "1", "long_name": "largest relative HB residual along the "
                        "response at 2N+1 AFT samples (its own H, N)"}),
                    "aft_unresolved_points": (grid, self.aft_unresolved, {
                        "long_name": "points of the response not resolved in the AFT "
                        "(residual between the samples above the tolerance after raising H "
                        "and N), -1: no response", "tolerance": self._aft_tol()})}),
                **({} if self.regime_method is None else {
                    "regime_method": (grid, self.regime_method.astype(np.int8), {
                        "flag_values": list(range(len(REGIME_METHODS))),
                        "flag_meanings": " ".join(m.replace(", ", "_").replace(" ", "_")
                                                  for m in REGIME_METHODS),
                        "long_name": "how the regime was found: harmonic balance with "
                        "Floquet stability, or the steady state by event-located time "
                        "integration at the response's worst point not balanced between its "
                        "AFT samples (started on its HB orbit)"})}),
                **({} if self.runout_on_stop is None else {
                    "runout_on_stop": (bgrid, self.runout_on_stop.astype(np.int8), {
                        "long_name": "1: the collar rests on the film's end (inside the "
                        "band edge's jump)"})}),
                **({} if self.period2_stable_um is None else {
                    "period2_amplitude_max_stable": (grid + ("frequency",),
                                                     self.period2_stable_um, {
                        "units": "um", "long_name": "largest stable 0-pk collar amplitude of "
                        "the period-2 branches"}),
                    "period2_amplitude_unstable": (grid + ("frequency",),
                                                   self.period2_unstable_um, {
                        "units": "um", "long_name": "largest unstable 0-pk collar amplitude "
                        "of the period-2 branches"})}),
            },
            coords={"case": list(self.cases), "bearing": list(self.bearings),
                    "arrangement": list(self.arrangements),
                    "flow": ("flow", list(self.flows_l_min), {"units": "l/min"}),
                    "load": ("load", list(self.loads_kN), {"units": "kN"}),
                    "height": ("height", list(self.heights_um), {"units": "um"}),
                    "frequency": ("frequency", self.frequency_Hz, {"units": "Hz"}),
                    "line": list(LINES)},
            attrs={"excitation_N": self.excitation_N, "runout_um": self.runout_um,
                   "cpu_seconds": self.cpu_seconds},
        )

    @staticmethod
    def _aft_tol() -> float:
        from thrustdyn.solvers.adaptive_harmonics import AFT_CHECK_TOL

        return float(AFT_CHECK_TOL)

    def lift_off_dataset(self) -> xr.Dataset:
        """The lift-off motions (one row per integrated point and frequency)."""
        rows = self.lift_off
        dim = "lift_off_point"

        def col(values, attrs=None):
            return (dim, np.asarray(values), attrs or {})

        first = [r.result.state.lines[0] if r.result.state.lines else None for r in rows]
        return xr.Dataset(
            {"case": col([self.cases[r.case] for r in rows]),
             "arrangement": col([self.arrangements[r.arrangement] for r in rows]),
             "flow": col([r.flow_l_min for r in rows], {"units": "l/min"}),
             "load": col([r.load_kN for r in rows], {"units": "kN"}),
             "origin": col([r.origin for r in rows], {
                 "long_name": "lift-off: at rest on the film's end at the start; no HB "
                 "response: harmonic balance did not converge there, started at rest at the "
                 "static position; HB not resolved: the response's worst point not balanced "
                 "between its AFT samples, started on that orbit"}),
             "excitation_frequency": col([r.result.frequency_Hz for r in rows], {"units": "Hz"}),
             "kind": col([r.result.state.kind for r in rows]),
             "period": col([r.result.state.period for r in rows],
                           {"long_name": "period in forcing periods (0: not periodic)"}),
             "lyapunov_exponent": col([r.result.state.lyapunov_exponent for r in rows],
                                      {"units": "1/s", "long_name": "largest, nan: periodic"}),
             "lyapunov_first_half": col([r.result.state.lyapunov_halves[0] for r in rows],
                                        {"units": "1/s", "long_name": "largest, over the "
                                         "first half of its window"}),
             "lyapunov_second_half": col([r.result.state.lyapunov_halves[1] for r in rows],
                                         {"units": "1/s", "long_name": "largest, over the "
                                          "second half of its window"}),
             "lyapunov_converged": col([int(r.result.state.lyapunov_converged) for r in rows],
                                       {"units": "1", "long_name": "1: the halves agree "
                                        "(solvers.steady_state), or not estimated; 0: not "
                                        "converged, the state is not settled"}),
             "lyapunov_check_exponent": col(
                 [r.result.state.lyapunov_check for r in rows],
                 {"units": "1/s", "long_name": "largest, the confirming estimate over the "
                  "motion's continuation after the first pair (solvers.steady_state); nan: "
                  "not run (periodic, or the first estimate gave neither chaos nor a torus)"}),
             "lyapunov_standard_error": col(
                 [r.result.state.lyapunov_standard_error for r in rows],
                 {"units": "1/s", "long_name": "standard error of the largest over its window "
                  "(the periods' log-stretches as independent samples; nan: not estimated)"}),
             "not_settled_reason": col([r.result.state.reason for r in rows],
                                       {"long_name": "why a state is not settled (empty for "
                                        "the other kinds)"}),
             "lyapunov_periods": col([r.result.state.lyapunov_intervals for r in rows],
                                     {"units": "1", "long_name": "forcing periods of the "
                                      "largest Lyapunov exponent's window (0: not estimated)"}),
             "lyapunov_lead_in_periods": col(
                 [r.result.state.lyapunov_lead_in_intervals for r in rows],
                 {"units": "1", "long_name": "forcing periods the exponent's pair of "
                  "trajectories ran, after the section, before its window"}),
             "amplitude": col([m_to_um(r.result.amplitude_m) for r in rows],
                              {"units": "um", "long_name": "half peak-to-peak"}),
             "mean_position": col([m_to_um(r.result.mean_m) for r in rows], {"units": "um"}),
             "off_film_fraction": col([r.result.off_film_fraction for r in rows],
                                     {"units": "1", "long_name": "fraction of the time off "
                                      "the film (no side carrying)"}),
             "strongest_line": col([np.nan if ln is None else ln.frequency_Hz for ln in first],
                                   {"units": "Hz"}),
             "strongest_line_kind": col(["" if ln is None else ln.kind for ln in first])},
            attrs={"periods": " ".join(map(str, LIFT_OFF_PERIODS)),
                   "periods_meaning": "transient, section, Lyapunov",
                   "lyapunov_max_periods": LIFT_OFF_LYAPUNOV_MAX_PERIODS})

    def datasets(self) -> list[DataFile]:
        """nonsmooth.nc and, with lift-off points, nonsmooth_lift_off.nc."""
        files = [DataFile("nonsmooth.nc", self.to_dataset(), {})]
        if self.lift_off:
            files.append(DataFile("nonsmooth_lift_off.nc", self.lift_off_dataset(), {}))
        return files

    def windows(self) -> dict:
        """Per case and arrangement, the (load [kN], flow [l/min]) points of each regime
        other than period-1 and no curves."""
        out = {}
        for i, case in enumerate(self.cases):
            for j, arr in enumerate(self.arrangements):
                for code in (2, 3, 7, 8, 9, 10, 4, 5, 6):
                    pts = [[float(self.loads_kN[m]), float(self.flows_l_min[k])]
                           for k in range(len(self.flows_l_min))
                           for m in range(len(self.loads_kN)) if self.regime[i, j, k, m] == code]
                    if pts:
                        out.setdefault(case, {}).setdefault(arr, {})[REGIMES[code]] = pts
        return out

    def summary(self) -> dict:
        """The windows, the failures and the CPU time [s]."""
        return {"windows": self.windows(), "excitation_N": self.excitation_N,
                "runout_um": self.runout_um,
                "lift_off": [{"case": self.cases[r.case],
                              "arrangement": self.arrangements[r.arrangement],
                              "flow_l_min": r.flow_l_min, "load_kN": r.load_kN,
                              "excitation_frequency_Hz": r.result.frequency_Hz,
                              "kind": r.result.state.kind, "period": r.result.state.period,
                              "lyapunov_periods": int(r.result.state.lyapunov_intervals),
                              "lyapunov_converged": bool(r.result.state.lyapunov_converged),
                              "not_settled_reason": str(r.result.state.reason),
                              "amplitude_um": float(m_to_um(r.result.amplitude_m)),
                              "origin": r.origin}
                             for r in self.lift_off],
                "failures": list(self.failures),
                "cpu_seconds": self.cpu_seconds}

    def findings(self) -> list[dict]:
        """One finding per case and kind of prediction: the backbone's frequency range at the
        lowest load, the sub-harmonic and quasi-periodic windows, lift-off, the runout's
        strongest axial line."""
        out = []
        loads = np.asarray(self.loads_kN)
        for b, label in enumerate(self.bearings):
            case = label.split(": ")[0]
            f = self.backbone_frequency_Hz[b]
            pick = next(((j, k, m) for m in range(len(loads)) for j in range(len(self.arrangements))
                         for k in range(len(self.flows_l_min))
                         if np.isfinite(f[j, k, m]).sum() >= 2), None)
            if pick is not None:
                j, k, m = pick
                fb, a = f[j, k, m], self.backbone_amplitude_um[b, j, k, m]
                ok = np.isfinite(fb)
                out.append({"case": case, "line_Hz": float(fb[ok][-1]),
                            "mechanism": "dead-band rattling", "amplitude_um": float(a[ok][-1]),
                            "where": f"{label}, {self.arrangements[j]}, "
                                     f"{self.flows_l_min[k]:g} l/min, {loads[m]:g} kN",
                            "text": f"{label}: the free axial oscillation's frequency goes "
                                    f"from {fb[ok][0]:.0f} Hz at {a[ok][0]:.2g} µm to "
                                    f"{fb[ok][-1]:.0f} Hz at {a[ok][-1]:.3g} µm (the backbone "
                                    "at the grid's lowest load)."})
            moment = self.runout_moment_Nm[b, ..., 0]
            if np.isfinite(moment).any():
                idx = np.unravel_index(np.nanargmax(moment), moment.shape)
                axial = self.runout_response_um[b, ..., 1]
                pp = (f"at most {np.nanmax(axial):.2g} µm of axial response at the pad-passing "
                      f"frequency {self.runout_frequency_Hz[b, 1]:.0f} Hz"
                      if np.nanmax(axial) > 0 else "no axial line at the pad-passing "
                      "frequency above the pad sum's round-off")
                out.append({"case": case, "line_Hz": float(self.runout_frequency_Hz[b, 0]),
                            "mechanism": "collar runout", "amplitude_um": None,
                            "where": f"{label}, {self.arrangements[idx[0]]}, "
                                     f"{self.flows_l_min[idx[1]]:g} l/min, "
                                     f"{loads[idx[2]]:g} kN",
                            "text": f"{label}: a {self.runout_um:g} µm face runout gives a 1X "
                                    f"moment on the collar of up to {moment[idx]:.3g} N·m (a "
                                    "tilt excitation of the bending modes), no axial force at "
                                    f"1X, and {pp}."})
        for r in self.lift_off:
            st = r.result.state
            line = st.lines[0] if st.lines else None
            mech = {"periodic": "sub-harmonic response" if st.period > 1 else
                    "dead-band rattling", "quasi-periodic": "quasi-periodic response",
                    "not settled": "unsettled rattling"}.get(st.kind, "chaotic rattling")
            out.append({"case": self.cases[r.case],
                        "line_Hz": None if line is None else float(line.frequency_Hz),
                        "mechanism": mech, "amplitude_um": float(m_to_um(r.result.amplitude_m)),
                        "where": f"{self.arrangements[r.arrangement]} {r.flow_l_min:g} l/min "
                                 f"{r.load_kN:g} kN",
                        "text": f"{self.cases[r.case]}: " + {
                            ORIGINS[0]: "lifting off the film's end",
                            ORIGINS[1]: "where harmonic balance gives no response (started at "
                                        "the static position)",
                            ORIGINS[2]: "where the harmonic balance orbit does not balance "
                                        "between its AFT samples (started on it)"}[r.origin]
                                + " (time integration through the law's jumps), "
                                f"{r.describe()}."})
        for i, case in enumerate(self.cases):
            for code, mech, line in ((2, "sub-harmonic response", self.doubling_Hz),
                                     (3, "quasi-periodic response", self.neimark_sacker_Hz),
                                     (5, "dead-band rattling", None)):
                hit = np.argwhere(self.regime[i] == code)
                if hit.size == 0:
                    continue
                where = "; ".join(f"{self.arrangements[j]} {self.flows_l_min[k]:g} l/min "
                                  f"{loads[m]:g} kN" for j, k, m in hit)
                f0 = None if line is None else float(np.nanmin(line[i][self.regime[i] == code]))
                f2 = (float(np.nanmin(self.second_frequency_Hz[i][self.regime[i] == code]))
                      if code == 3 else None)
                if code == 2:
                    text = (f"period doubling located in the {self.frequency_Hz[0]:g}-"
                            f"{self.frequency_Hz[-1]:g} Hz responses: a line at half the "
                            f"forcing ({f0 / 2:.1f} Hz for forcing at {f0:.1f} Hz)")
                elif code == 3:
                    text = (f"a Neimark-Sacker point (forcing at {f0:.1f} Hz): a line at "
                            f"{f2:.1f} Hz not locked to the forcing (quasi-periodic)")
                    if abs(f2 - f0 / 2) < 0.01 * f0:  # a complex pair next to −1
                        text += ("; it lies within 1 % of half the forcing, next to a period "
                                 "doubling: a probe could not tell the two apart")
                else:
                    text = (f"the load is below the excitation's {self.excitation_N:g} N: the "
                            "collar leaves the film's end every cycle and impacts it")
                if code in (2, 3) and self.liouville_gap is not None:
                    off = self.liouville_gap[i][self.regime[i] == code] > self.liouville_orders
                    if off.any():
                        text += (f" ({int(off.sum())} of these {off.size} points rest on "
                                 "Floquet multipliers off Liouville's formula by more than "
                                 f"{self.liouville_orders:g} order of magnitude: not "
                                 "trustworthy there)")
                out.append({"case": case, "line_Hz": None if f0 is None else
                            (f0 / 2 if code == 2 else f2), "mechanism": mech,
                            "amplitude_um": None, "where": where,
                            "text": f"{case}: {text}."})
        return out


def _regime_of(bifurcations, all_stable: bool = True) -> tuple[int, float, float, float]:
    """Regime code, the first period-doubling / Neimark-Sacker excitation frequency [Hz] and
    that Neimark-Sacker point's second (torus) frequency [Hz]: "unstable
    period-1" for a branch with unstable points but no such crossing located (unstable from
    the band's start, or through folds only)."""
    pd = [b.excitation_frequency_rad_s for b in bifurcations if b.kind == "period-doubling"]
    ns = [b.excitation_frequency_rad_s for b in bifurcations if b.kind == "neimark-sacker"]
    code = 3 if ns else 2 if pd else 1 if all_stable else 7
    first_ns = min((b for b in bifurcations if b.kind == "neimark-sacker"),
                   key=lambda b: b.excitation_frequency_rad_s, default=None)
    second = np.nan if first_ns is None else float(first_ns.second_frequency_Hz)
    return (code, float(rad_s_to_hz(min(pd))) if pd else np.nan,
            float(rad_s_to_hz(min(ns))) if ns else np.nan, second)


def _lift_off_motion(regime, flows, loads, lift_laws, mass_kg, A0, frequencies_Hz, failures):
    """Per case, the lift-off point nearest the rig's supply (directed, lowest load) integrated
    through the law's jumps at each of ``frequencies_Hz`` (studies.collar_motion), started at
    rest on the film's end: a tuple of LiftOffMotion."""
    from thrustdyn.errors import ThrustdynError
    from thrustdyn.studies.collar_motion import collar_steady_state

    out = []
    for c in range(regime.shape[0]):
        hits = np.argwhere(regime[c] == 5)
        if hits.size == 0:
            continue
        j, k, m = min(hits, key=lambda h: (abs(flows[h[1]] - RIG_FLOW_L_MIN), loads[h[2]]))
        curves = lift_laws.get((c, int(j), int(k)))
        if curves is None or curves.dead_band_m is None:
            continue
        for f in frequencies_Hz:
            try:
                r = collar_steady_state(curves, mass_kg, kn_to_n(loads[m]), A0,
                                        float(hz_to_rad_s(f)), float(curves.dead_band_m[0]),
                                        transient_periods=LIFT_OFF_PERIODS[0],
                                        section_periods=LIFT_OFF_PERIODS[1],
                                        lyapunov_periods=LIFT_OFF_PERIODS[2],
                                        lyapunov_max_periods=LIFT_OFF_LYAPUNOV_MAX_PERIODS,
                                        rtol=1e-7)
            except ThrustdynError as error:
                failures.append(f"{TABLE4_TITLES[STUDIES[c]]}, lift-off at {loads[m]:g} kN, "
                                f"{flows[k]:g} l/min, {f:g} Hz: {_short(error)}")
                continue
            out.append(LiftOffMotion(c, int(j), float(flows[k]), float(loads[m]), r))
    return tuple(out)


def _no_response_motion(points, lift_laws, one_bearing, loads, flows, mass_kg, A0,
                        frequencies_Hz, failures):
    """The steady state by time integration at each point where harmonic balance gave no
    response (regime "no response"), at each of ``frequencies_Hz``: the rotor mass on the
    case's bearing law (studies.collar_motion, the one-mass model of a one-bearing case with
    the thrust on the shaft), started at rest at the static position on the film (at the
    film's end where the load has none). A case with two bearings and the loader is not one
    mass on one law: not integrated (a failure line says so).

    Returns
    -------
    tuple of LiftOffMotion
        With origin ``ORIGINS[1]``.
    """
    from thrustdyn.bearing import equilibrium_position
    from thrustdyn.errors import ThrustdynError
    from thrustdyn.studies.collar_motion import collar_steady_state

    out = []
    for c, j, k, m in points:
        where = (f"{TABLE4_TITLES[STUDIES[c]]}, no-response point {loads[m]:g} kN, "
                 f"{flows[k]:g} l/min")
        if not one_bearing[c]:
            failures.append(f"{where}: not integrated in time (two bearings and the loader: "
                            "not one mass on one law)")
            continue
        curves = lift_laws[(c, j, k)]
        W = kn_to_n(loads[m])
        try:
            start = equilibrium_position(curves, W).x_m
        except ThrustdynError:
            if curves.dead_band_m is None:
                failures.append(f"{where}: no static position to start from")
                continue
            start = float(curves.dead_band_m[0]) * (1 - 1e-12)
        for f in frequencies_Hz:
            try:
                r = collar_steady_state(curves, mass_kg, W, A0, float(hz_to_rad_s(f)), start,
                                        transient_periods=LIFT_OFF_PERIODS[0],
                                        section_periods=LIFT_OFF_PERIODS[1],
                                        lyapunov_periods=LIFT_OFF_PERIODS[2],
                                        lyapunov_max_periods=LIFT_OFF_LYAPUNOV_MAX_PERIODS,
                                        rtol=1e-7)
            except ThrustdynError as error:
                failures.append(f"{where}, {f:g} Hz: {_short(error)}")
                continue
            out.append(LiftOffMotion(c, int(j), float(flows[k]), float(loads[m]), r,
                                     ORIGINS[1]))
    return tuple(out)


def _unresolved_motion(points, lift_laws, one_bearing, loads, flows, mass_kg, A0, failures):
    """The steady state by time integration at the worst point of the responses that do not
    balance between their AFT samples (resolve_response; per case the
    ``UNRESOLVED_INTEGRATIONS_PER_CASE`` with the largest check residual, None: all), at that
    point's forcing frequency, started on its HB orbit at t = 0. A one-bearing case (the
    thrust on the shaft) integrates the rotor mass on the bearing's law in the law's
    coordinate (studies.collar_motion); a case with two bearings and the loader integrates
    its axial system with the declared jump surfaces as events
    (solvers.event_steady_state), the collar's position as the output.

    Returns
    -------
    tuple of LiftOffMotion
        With origin ``ORIGINS[2]``.
    """
    from thrustdyn.errors import ThrustdynError
    from thrustdyn.solvers.event_steady_state import event_steady_state
    from thrustdyn.solvers.fourier import FourierBasis
    from thrustdyn.studies.collar_motion import CollarSteadyState, collar_steady_state
    from thrustdyn.studies.rig.stages.flow import ARRANGEMENTS

    out = []
    rank = {}
    for p in sorted(points, key=lambda p: -p[-1]):  # the largest check residual first
        rank.setdefault(p[0], []).append(p)
    points = [p for c in sorted(rank) for p in rank[c][:UNRESOLVED_INTEGRATIONS_PER_CASE]]
    for c, j, k, m, system, w, C, n_samples, _ in points:
        f = float(rad_s_to_hz(w))
        where = (f"{TABLE4_TITLES[STUDIES[c]]}, {ARRANGEMENTS[j]}, {flows[k]:g} l/min, "
                 f"{loads[m]:g} kN, HB not resolved at {f:.4g} Hz")
        b = FourierBasis((C.shape[0] - 1) // 2, n_samples)
        u0, du0 = b.E[0] @ C, w * (b.E[0] @ (b.D @ C))
        try:
            if one_bearing[c]:
                x0 = float(system.collar_positions(u0)[0, 0])
                v0 = float(system.collar_positions(du0)[0, 0]
                           - system.collar_positions(0.0 * du0)[0, 0])
                r = collar_steady_state(lift_laws[(c, j, k)], mass_kg, kn_to_n(loads[m]), A0,
                                        w, x0, transient_periods=LIFT_OFF_PERIODS[0],
                                        section_periods=LIFT_OFF_PERIODS[1],
                                        lyapunov_periods=LIFT_OFF_PERIODS[2],
                                        lyapunov_max_periods=LIFT_OFF_LYAPUNOV_MAX_PERIODS,
                                        rtol=1e-7,
                                        start_velocity_m_s=v0)
            else:
                n = int(system.n_dof)
                base = float(system.collar_positions(np.zeros(n))[0, 0])
                collar = np.array([float(system.collar_positions(e)[0, 0]) - base
                                   for e in np.eye(n)])  # the affine map's coefficients
                st = event_steady_state(system, w, u0, du0, output=collar,
                                        transient_periods=LIFT_OFF_PERIODS[0],
                                        section_periods=LIFT_OFF_PERIODS[1],
                                        lyapunov_periods=LIFT_OFF_PERIODS[2],
                                        lyapunov_max_periods=LIFT_OFF_LYAPUNOV_MAX_PERIODS,
                                        rtol=1e-7)
                r = CollarSteadyState(f, st.state, st.amplitude_m, st.mean_m + base,
                                      float("nan"), st.crossings_per_period)
        except ThrustdynError as error:
            failures.append(f"{where}: {_short(error)}")
            continue
        out.append(LiftOffMotion(c, int(j), float(flows[k]), float(loads[m]), r, ORIGINS[2]))
    return tuple(out)


def regime_of_steady_state(state) -> int:
    """The ``REGIMES`` code of a steady state classified by time integration.

    Parameters
    ----------
    state : SteadyState
        solvers.steady_state's classification.

    Returns
    -------
    int
        "period-1", "period-k (time integration)" (k > 1), "quasi-periodic (time
        integration)", "chaotic (time integration)" or "not settled (time integration)".
    """
    if state.kind == "periodic":
        return 1 if int(state.period) == 1 else REGIMES.index("period-k (time integration)")
    return REGIMES.index(f"{state.kind} (time integration)")


def liouville_gap(system, response, n_samples: int = 256) -> float:
    """How far a response's Floquet multipliers are from Liouville's formula, the largest over
    its points, in orders of magnitude: for M·x'' + f(x, x') = f(t) the monodromy's
    determinant is ∏ρ = exp(−∮ tr(M⁻¹·∂f/∂x') dt) over the period (Liouville; e.g. Nayfeh &
    Balachandran, *Applied Nonlinear Dynamics*, §3.3; a saltation matrix has determinant 1).

    Where the response carries the monodromy's exact log-determinant
    (``log_monodromy_determinant``: Σ tr Ω_k of its Magnus steps, the three-point Gauss rule
    of that integral on each step) the check is |Σ ln|ρ| − ln det Φ|, with ln|ρ| from
    ``log_multiplier_moduli`` (finite where ρ overflows): round-off for multipliers that keep
    the steps' determinant, large where the eigen-solution lost some. Without it (a method
    without steps) ln det Φ is the integral on ``n_samples`` samples of the period.

    Parameters
    ----------
    system : MechanicalSystem
    response : FrequencyResponse
        Period-1, with stability.
    n_samples : int
        Samples of the period in the integral (where the response has no log-determinant).

    Returns
    -------
    float
        The largest gap [orders of magnitude] (inf for an overflowed multiplier without its
        logarithm; nan without multipliers).
    """
    Minv = np.linalg.inv(np.asarray(system.mass_matrix, float))
    tau = 2 * np.pi * np.arange(n_samples) / n_samples
    logmod = getattr(response, "log_multiplier_moduli", None)
    logdet = getattr(response, "log_monodromy_determinant", None)
    worst = np.nan
    for i, (w, C, mu) in enumerate(zip(response.omega_rad_s, response.coefficients_m,
                                       response.multipliers)):
        mu = np.asarray(mu)
        if np.any(np.isnan(mu)):
            continue
        if logdet is not None and np.isfinite(logdet[i]):
            expected = float(logdet[i])
        else:
            H = (C.shape[0] - 1) // 2
            k = np.arange(1, H + 1)[:, None]
            cos, sin = np.cos(k * tau), np.sin(k * tau)  # (H, N)
            X = C[0][:, None] + C[1::2].T @ cos + C[2::2].T @ sin
            V = w * (C[2::2].T @ (k * cos) - C[1::2].T @ (k * sin))
            _, _, Cv = system.internal_force(X, V)
            trace = np.einsum("ij,jin->n", Minv, np.asarray(Cv))
            expected = -np.mean(trace) * 2 * np.pi / w  # ln ∏μ
        with np.errstate(divide="ignore", over="ignore"):
            got = float(np.sum(logmod[i]) if logmod is not None
                        else np.sum(np.log(np.abs(mu))))
        gap = abs(got - expected) / np.log(10.0)
        worst = gap if not np.isfinite(worst) else max(worst, gap)
    return float(worst)


def _short(error, limit: int = 160) -> str:
    """The error's first line, cut at ``limit`` characters (an array in it can be long)."""
    text = str(error).splitlines()[0]
    return text if len(text) <= limit else text[:limit] + " ..."


def compute(sim) -> NonsmoothData:
    """The nonsmooth stage at the run's Table 4 nominal points.

    Parameters
    ----------
    sim : RigSimulation

    Returns
    -------
    NonsmoothData
    """
    from thrustdyn.bearing import equilibrium_position, zero_load_equilibrium
    from thrustdyn.bearing.collar_law import collar_law
    from thrustdyn.case import case_axial_system, case_bearings, case_with_flow, \
        cases_bearing_laws
    from thrustdyn.errors import ThrustdynError
    from thrustdyn.solvers.adaptive_harmonics import resolve_response
    from thrustdyn.solvers.bifurcations import period_doubled_branches, response_bifurcations
    from thrustdyn.solvers.branches import branch_pieces, pieces_on_grid
    from thrustdyn.solvers.continuation import frequency_response
    from thrustdyn.solvers.linear import receptance
    from thrustdyn.studies.collar_motion import law_jumps_m
    from thrustdyn.studies.collar_runout import runout_lines
    from thrustdyn.studies.rattling import rattling_backbone
    from thrustdyn.studies.rig.stages.flow import ARRANGEMENTS, FLOW_POSITIONS, FLOWS_L_MIN, \
        QUICK_FLOWS_L_MIN

    t0 = time.process_time()
    s = sim.settings.nonsmooth
    flows = QUICK_FLOWS_L_MIN if sim.quick else FLOWS_L_MIN
    loads = tuple(float(v) for v in s.load_kN)
    heights = tuple(float(v) for v in s.backbone_heights_um)
    mass = float(sim.case.rotor.mass_kg)
    cases, labels, specs, first = [], [], [], []
    for study in STUDIES:
        sc = sim.sweep_case(study)
        if len(sc.bearings) == 1:  # no second bearing to react a loader: the thrust on the shaft
            sc = sc.with_fields({"rotor.static_load_mode": "shaft"}, sc.name)
        cases.append(sc)
        first.append(len(labels))
        for spec in sc.bearings:
            labels.append(f"{TABLE4_TITLES[study]}: {spec.name}")
            specs.append((len(cases) - 1, spec))
    exc = cases[0].excitation
    A0 = float(exc.amplitude_N)
    band = (exc.frequency_min_Hz, exc.frequency_max_Hz)
    grid_Hz = np.linspace(band[0], band[1], s.n_frequencies)
    nc, nb, na, nf, nl = len(cases), len(labels), len(ARRANGEMENTS), len(flows), len(loads)
    regime = np.zeros((nc, na, nf, nl), int)
    env, env_u, env2, env2_u = (np.full((nc, na, nf, nl, grid_Hz.size), np.nan)
                                for _ in range(4))
    peak, peak_f, min_film, pd_f, ns_f, ns2, liou, aft_rho = (
        np.full((nc, na, nf, nl), np.nan) for _ in range(8))
    aft_un = np.full((nc, na, nf, nl), -1, int)
    unresolved = []
    edge_W = np.full((nb, na, nf), np.nan)
    bb_f, bb_a = (np.full((nb, na, nf, nl, len(heights)), np.nan) for _ in range(2))
    ro_F, ro_M, ro_x = (np.full((nb, na, nf, nl, 2), np.nan) for _ in range(3))
    ro_f = np.full((nb, 2), np.nan)
    on_stop = np.zeros((nb, na, nf, nl), bool)
    failures = []
    lift_laws = {}
    no_response = []
    for c, case0 in enumerate(cases):
        omega_shaft = float(rpm_to_rad_s(case0.operating.speed_rpm))
        for j, arrangement in enumerate(ARRANGEMENTS):
            for k, flow in enumerate(flows):
                case = case_with_flow(case0, flow, None, arrangement)
                where = f"{TABLE4_TITLES[STUDIES[c]]}, {arrangement}, {flow:g} l/min"
                try:
                    laws = cases_bearing_laws([case], n_positions=FLOW_POSITIONS,
                                              workers=sim.workers, cache_dir=sim.cache_dir,
                                              progress=sim.progress)[0]
                except ThrustdynError as error:
                    failures.append(f"{where}: {error}")
                    continue  # regime 0: no curves
                bearings = case_bearings(case)
                for b in (b for b, (cc, _) in enumerate(specs) if cc == c):
                    name = specs[b][1].name
                    curves = laws[name]
                    dead = curves.dead_band_m
                    if dead is not None:
                        edge_W[b, j, k] = n_to_kn(float(curves.force(dead[0])[0]))
                    lo = curves.x_min_m
                    try:
                        hi = (dead[0] * (1 - 1e-12) if dead is not None
                              else zero_load_equilibrium(curves).x_m)
                    except ThrustdynError as error:
                        failures.append(f"{where}, {name}: {error}")
                        continue
                    try:
                        law3 = collar_law(bearings[name], curves)
                    except ThrustdynError:  # its tables end at a dead band's edge
                        law3 = None
                    r_p = float(bearings[name].direct.pivot_radius_m)
                    for m, W in enumerate(loads):
                        for h, height in enumerate(heights):  # up to the table's end
                            try:
                                bb = rattling_backbone(
                                    lambda x: curves.force(x)[0], mass, kn_to_n(W),
                                    [um_to_m(height)], (lo, hi), dead_band_m=dead)
                            except (ThrustdynError, ValueError):
                                break  # beyond the table, or no static position in it
                            bb_f[b, j, k, m, h] = bb.frequency_Hz[0]
                            bb_a[b, j, k, m, h] = m_to_um(bb.amplitude_m[0])
                        if law3 is None:
                            continue
                        try:
                            eq = equilibrium_position(curves, kn_to_n(W))
                            x_run = eq.x_m
                        except ThrustdynError:  # no static position on the film
                            eq = None
                            if dead is None or not kn_to_n(W) < kn_to_n(edge_W[b, j, k]):
                                continue
                            x_run = dead[0] * (1 - 1e-12)  # at rest on the film's end
                        try:
                            lines = runout_lines(law3, x_run, um_to_m(s.runout_um), r_p,
                                                 omega_shaft)
                        except ThrustdynError:
                            continue
                        n = lines.n_pads
                        for ell, order in enumerate((1, n)):
                            ro_F[b, j, k, m, ell] = lines.axial_force_at(order)
                            ro_M[b, j, k, m, ell] = lines.moment_at(order)
                            if eq is None:
                                # on the stop: held (no axial motion) while the line stays
                                # inside the jump's margins W and W_end − W, else it lifts
                                # off (not linear: NaN)
                                margin = min(kn_to_n(W), kn_to_n(edge_W[b, j, k] - W))
                                on_stop[b, j, k, m] = True
                                ro_x[b, j, k, m, ell] = (0.0 if lines.axial_force_at(order)
                                                         < margin else np.nan)
                                continue
                            H = receptance([[mass]], [[eq.stiffness_N_m]], [[eq.damping_N_s_m]],
                                           order * omega_shaft)[0, 0, 0]
                            ro_x[b, j, k, m, ell] = m_to_um(abs(H) * lines.axial_force_at(order))
                            ro_f[b, ell] = order * lines.shaft_frequency_Hz
                lift_laws[(c, j, k)] = laws[specs[first[c]][1].name]
                for m, W in enumerate(loads):
                    try:
                        cs = case_axial_system(case, static_load_kN=W, laws=laws)
                    except ThrustdynError:  # inside a band edge's jump: the face is a stop
                        regime[c, j, k, m] = 4 if A0 < kn_to_n(W) else 5
                        continue
                    try:
                        r = frequency_response(cs.system, tuple(hz_to_rad_s(np.asarray(band))),
                                               harmonics=exc.harmonics, ds_max=0.1)
                        bifs = response_bifurcations(cs.system, r)
                    except ThrustdynError as error:  # not converged, or beyond the tables
                        regime[c, j, k, m] = 6
                        no_response.append((c, j, k, m))
                        jumps = law_jumps_m(lift_laws[(c, j, k)])
                        why = ("" if not jumps else " (the force law jumps at " + ", ".join(
                            f"{m_to_um(x):.1f}" for x in jumps) + " µm, a directed side's dry "
                            "end; an orbit that crosses it leaves harmonic balance without a "
                            "converging Newton: its residual jumps with the coefficients)")
                        failures.append(f"{where}, {W:g} kN response: "
                                        f"{_short(error)}{why}")
                        continue
                    res = resolve_response(cs.system, r.omega_rad_s, r.coefficients_m,
                                           r.n_samples, max_refined=AFT_REFINED_PER_RESPONSE)
                    aft_rho[c, j, k, m] = float(np.max(res.dense_residual))
                    aft_un[c, j, k, m] = int(res.unresolved.size)
                    if res.unresolved.size:
                        worst = int(res.unresolved[np.argmax(
                            res.dense_residual[res.unresolved])])
                        unresolved.append((c, j, k, m, cs.system, float(r.omega_rad_s[worst]),
                                           r.coefficients_m[worst], r.n_samples,
                                           float(res.dense_residual[worst])))
                        failures.append(
                            f"{where}, {W:g} kN response: {res.unresolved.size} of "
                            f"{len(r.omega_rad_s)} points do not balance between their AFT "
                            f"samples (residual up to {aft_rho[c, j, k, m]:.2g} at 2N+1 "
                            f"samples, tolerance {res.tol:g}, H raised to at most "
                            f"{int(res.harmonics.max())} and N to {int(res.n_samples.max())}): "
                            "the orbit crosses the law's jump; its amplitude and stability there "
                            "are not those of harmonic balance (its worst point is "
                            "integrated in time, which gives the response's regime)")
                    a = m_to_um(r.amplitude_m[:, 0])
                    fr = rad_s_to_hz(r.omega_rad_s)
                    (regime[c, j, k, m], pd_f[c, j, k, m], ns_f[c, j, k, m],
                     ns2[c, j, k, m]) = _regime_of(bifs, bool(np.all(r.stable)))
                    liou[c, j, k, m] = liouville_gap(cs.system, r)
                    if liou[c, j, k, m] > LIOUVILLE_ORDERS:
                        failures.append(
                            f"{where}, {W:g} kN response: its Floquet multipliers ("
                            f"{r.stability_method}) are {liou[c, j, k, m]:.3g} orders of "
                            "magnitude from Liouville's formula (their product against the "
                            "determinant of the monodromy's steps): its stability, and its regime "
                            f"({REGIMES[regime[c, j, k, m]]}), are not trustworthy")
                    if any(b.kind == "period-doubling" for b in bifs):
                        try:
                            branches, notes = period_doubled_branches(cs.system, r, bifs)
                        except ThrustdynError as error:
                            branches, notes = [], [_short(error)]
                        failures.extend(f"{where}, {W:g} kN {note}" for note in notes)
                        for _, br2 in branches:
                            p2 = branch_pieces(br2.excitation_frequency_rad_s,
                                               br2.amplitude_m[:, 0], br2.stable,
                                               np.zeros(len(br2.stable), bool))
                            s2, _, u2 = pieces_on_grid(p2, hz_to_rad_s(grid_Hz))
                            env2[c, j, k, m] = np.fmax(env2[c, j, k, m], m_to_um(s2))
                            env2_u[c, j, k, m] = np.fmax(env2_u[c, j, k, m], m_to_um(u2))
                    pieces = branch_pieces(r.omega_rad_s, r.amplitude_m[:, 0], r.stable,
                                           r.is_fold)
                    hi_s, _, hi_u = pieces_on_grid(pieces, hz_to_rad_s(grid_Hz))
                    env[c, j, k, m], env_u[c, j, k, m] = m_to_um(hi_s), m_to_um(hi_u)
                    i = int(np.argmax(a))
                    peak[c, j, k, m], peak_f[c, j, k, m] = a[i], fr[i]
                    min_film[c, j, k, m] = m_to_um(float(r.min_film_m.min()))
    lift = _lift_off_motion(regime, flows, loads, lift_laws, mass, A0,
                            tuple(float(f) for f in s.lift_off_frequencies_Hz), failures)
    lift += _no_response_motion(no_response, lift_laws, [len(sc.bearings) == 1 for sc in cases],
                                loads, flows, mass, A0,
                                tuple(float(f) for f in s.lift_off_frequencies_Hz), failures)
    integrated = _unresolved_motion(unresolved, lift_laws,
                                    [len(sc.bearings) == 1 for sc in cases], loads, flows, mass,
                                    A0, failures)
    lift += integrated
    method = np.zeros(regime.shape, int)  # REGIME_METHODS: harmonic balance
    for p in unresolved:
        method[p[:4]] = 2  # unresolved: harmonic balance unless integrated below
    for r in integrated:  # the regime of a response with unresolved points: the integration's
        at = (r.case, r.arrangement, flows.index(r.flow_l_min), list(loads).index(r.load_kN))
        regime[at] = regime_of_steady_state(r.result.state)
        method[at] = 1
    sim.add_warnings(failures)
    return NonsmoothData(
        cases=tuple(TABLE4_TITLES[st] for st in STUDIES), bearings=tuple(labels),
        flows_l_min=tuple(flows), arrangements=tuple(ARRANGEMENTS), loads_kN=loads,
        heights_um=heights, frequency_Hz=grid_Hz, excitation_N=A0, runout_um=float(s.runout_um),
        regime=regime, stable_um=env, unstable_um=env_u, peak_um=peak, peak_frequency_Hz=peak_f,
        min_film_um=min_film, doubling_Hz=pd_f, neimark_sacker_Hz=ns_f,
        second_frequency_Hz=ns2, band_edge_load_kN=edge_W,
        backbone_frequency_Hz=bb_f, backbone_amplitude_um=bb_a, runout_force_N=ro_F,
        runout_moment_Nm=ro_M, runout_response_um=ro_x, runout_frequency_Hz=ro_f,
        period2_stable_um=env2, period2_unstable_um=env2_u, lift_off=lift,
        runout_on_stop=on_stop, liouville_gap=liou, liouville_orders=LIOUVILLE_ORDERS,
        aft_residual=aft_rho, aft_unresolved=aft_un, regime_method=method,
        failures=tuple(failures),
        cpu_seconds=float(time.process_time() - t0))

