"""Stage stability: linear stability of the collar with every pad of the installed bearings per
Table 4 case (issue 13; beyond the paper's one-mass model), with maps of the least damped mode
over (static load, clearance) and (inlet temperature, speed). compute() returns
StabilityData; figures: thrustdyn.plots.rig_stages.stability_figures; report:
thrustdyn.studies.rig.sections.stability_sections.

The model (thrustdyn.models.pad_stability.shaft_pad_stability): the rotor's axial mass (the
case's [rotor] mass_kg) on every pad of both sides of each installed bearing, each pad a rigid
body with the parameter set's pitch and roll inertia on a rigid pivot; the static load is
carried by every installed bearing (the rig's loader); the cases' pad solver options.
Cases with the same installed bearings and fixed values share their maps (the clearance and
temperature studies: bearing #2 at 600 µm, 14000 rpm, 55 °C, 0 kN). The (load, clearance) map
starts the points of a clearance from the run's bearing curves there when the bearing_curves
stage draws them (``stability_map(row_curves=...)``; the same state within the Newton
tolerances, a third of the pad solves), else from the side tables the stage draws at another
clearance of the same bearing, on this float (a side's W(s) does not depend on the float),
when every load of the map has its equilibrium inside them; other rows start from their
neighbours. The first point of a row whose static state a nominal analysis already solved to
the same bits (the same bearing at zero load, one cold pad solve) takes that state
(``_nominal_states``).
"""

from __future__ import annotations

from dataclasses import dataclass

from thrustdyn.parameter_sets.table4 import TABLE4
from thrustdyn.studies.rig.findings import finding, supply_text
from thrustdyn.studies.rig.points import DataFile
from thrustdyn.studies.rig.settings import TABLE4_STUDIES
from thrustdyn.units import celsius_to_kelvin, kn_to_n, rpm_to_rad_s, um_to_m

ASSUMPTIONS = (
    ("pads", "each pad a rigid body on its pivot with the parameter set's pitch and roll "
     "inertia J_pad about the pivot (paper Table 3, both axes); its centre of mass on the "
     "pivot normal"),
    ("pivot", "rigid (the paper's): pitch and roll free, no pad translation; pivot friction "
     "not modelled (a sticking pivot is the frozen-tilt limit, a sliding one at most a "
     "viscous rotational damping, [studies.stability] tilt_damping_N_m_s_rad)"),
    ("film", "linearised THD pad solutions, frequency-independent, with the temperature field "
     "frozen at the static state (bounded by a test with the quasi-static thermal stiffness: "
     "frequency within 5 %, damping ratio within 0.03); no fluid inertia"),
    ("rotor", "a rigid rotor with one axial DOF, its mass at the collars; housings rigid; "
     "the collars' tilts are not DOFs (pad patterns with one wave are reported with the "
     "collar's tilt held)"),
    ("load", "the static load passes through every installed bearing (the rig's loader), "
     "each carrying all of it; orientation does not change the modes"),
    ("pads alike", "all pads of a side identical, equally spaced, equally loaded"),
)
"""The stated assumptions of the stage (thrustdyn.models.pad_stability.analysis A1-A5)."""


@dataclass(frozen=True)
class StabilityCase:
    """One Table 4 case of the stability stage.

    Attributes
    ----------
    study : str
        The Table 4 study key.
    title : str
        Its Table 4 title.
    installed : tuple of str
        The installed bearings (case names).
    clearance_um, speed_rpm, inlet_temperature_C, static_load_kN : float
        The nominal point [µm, rpm, °C, kN].
    nominal : thrustdyn.models.pad_stability.ShaftPadStabilityResult
        Every mode at the nominal point.
    load_map, temperature_map : str
        Keys (in StabilityData.maps) of its (load, clearance) and (temperature, speed) maps.
    supply : str
        Its oil supply in words (studies.rig.findings.supply_text).
    """

    study: str
    title: str
    installed: tuple[str, ...]
    clearance_um: float
    speed_rpm: float
    inlet_temperature_C: float
    static_load_kN: float
    nominal: object
    load_map: str
    temperature_map: str
    supply: str = ""


@dataclass(frozen=True)
class StabilityData:
    """The stability stage's result.

    Attributes
    ----------
    cases : tuple of StabilityCase
        One per Table 4 study (TABLE4_STUDIES order).
    maps : dict of str to thrustdyn.models.pad_stability.StabilityMap
        The distinct maps by key (``load_clearance_<study>``, ``temperature_speed_<study>``,
        named after the first case using them).
    rotor_mass_kg : float
        Axial rotor mass [kg].
    settings : thrustdyn.studies.rig.settings.StabilitySettings
        The grids.
    """

    cases: tuple[StabilityCase, ...]
    maps: dict
    rotor_mass_kg: float
    settings: object

    def datasets(self) -> list[DataFile]:
        """modes_<study>.nc (every mode at the nominal point) and <map key>.nc per map."""
        files = [DataFile(f"modes_{c.study}.nc", c.nominal.to_dataset(),
                          {"table4_case": c.title, "installed": ", ".join(c.installed)})
                 for c in self.cases]
        for key, m in self.maps.items():
            files.append(DataFile(f"{key}.nc", m.to_dataset(), {"verdict": m.verdict()}))
        return files

    def findings(self) -> list[dict]:
        """Per Table 4 case: an unstable mode at the nominal point, and each of its maps with
        unstable points (the least damped point's frequency, the ζ = 0 crossings); or the
        conclusion that none was found (no line), with the least damping ratio."""
        from thrustdyn.models.pad_stability.maps import DISPLAY_NAMES

        out = []
        for c in self.cases:
            supply = f", {c.supply}" if c.supply else ""
            nominal = (f"{c.static_load_kN:g} kN{supply}, {c.speed_rpm:g} rpm, "
                       f"{c.inlet_temperature_C:g} °C, clearance {c.clearance_um:g} µm")
            ld = c.nominal.least_damped
            found = []
            if not c.nominal.stable:
                found.append(finding(
                    c.study, ld.damped_frequency_Hz, "pad instability", None, nominal,
                    f"Unstable {ld.kind} mode ({ld.side}, {ld.pattern}) at "
                    f"{ld.damped_frequency_Hz:.1f} Hz, ζ = {ld.damping_ratio:.3g}, at the "
                    "nominal point."))
            least = [float(ld.damping_ratio)]
            for key in (c.load_map, c.temperature_map):
                m = self.maps[key]
                if not m.solved.any():
                    continue
                i, j = m.least_damped_point()
                least.append(float(m.damping_ratio[i, j]))
                if not bool(m.stable[m.solved].all()):
                    found.append(finding(
                        c.study, m.frequency_Hz[i, j], "pad instability", None,
                        f"map over {DISPLAY_NAMES.get(m.first, m.first)} × "
                        f"{DISPLAY_NAMES.get(m.second, m.second)}{supply}",
                        f"Unstable over part of the map: {m.verdict()}."))
            if not found:
                found.append(finding(
                    c.study, None, "pad instability", None,
                    f"{nominal}; and its (load, clearance) and (temperature, speed) maps",
                    f"None found: every pad and collar mode decays (least ζ = "
                    f"{min(least):.3g}; at the nominal point {ld.kind}, "
                    f"{ld.damped_frequency_Hz:.1f} Hz)."))
            out += found
        return out

    def summary(self) -> dict:
        """Per case: the least damped mode at the nominal point (natural and damped frequency
        [Hz], ζ, kind,
        side, pattern), stable, and each map's verdict and ζ = 0 crossings (SI values)."""
        cases = []
        for c in self.cases:
            ld = c.nominal.least_damped
            cases.append({
                "study": c.study, "case": c.title, "installed": list(c.installed),
                "stable": bool(c.nominal.stable),
                "least_damped": {"natural_frequency_Hz": ld.natural_frequency_Hz,
                                 "damped_frequency_Hz": ld.damped_frequency_Hz,
                                 "damping_ratio": ld.damping_ratio, "kind": ld.kind,
                                 "side": ld.side, "pattern": ld.pattern},
                "load_map": c.load_map, "temperature_map": c.temperature_map})
        maps = {key: {"verdict": m.verdict(), "thresholds": m.thresholds(),
                      "stable_everywhere": bool(m.stable[m.solved].all()),
                      "least_damping_ratio": float(m.damping_ratio[m.least_damped_point()])}
                for key, m in self.maps.items()}
        return {"rotor_mass_kg": self.rotor_mass_kg, "cases": cases, "maps": maps}


def _drawn_curves(sim) -> dict:
    """The bearing_curves stage's curve variants indexed by bearing, for :func:`_run_curves`:
    ``drawn`` (every input of a bearing as text -> (variant index, variant, bearing name)),
    ``other_floats`` (the same with the clearance set to 1 m -> such entries) and ``laws``
    (variant index -> its laws, filled as they are read). One index serves every map of the
    stage: the variants, their keys and each variant's laws are made once."""
    import json

    from thrustdyn.bearing.cache import canonical
    from thrustdyn.case import case_bearings
    from thrustdyn.studies.rig.stages.bearing_curves import curve_variants

    drawn, other_floats = {}, {}
    for k, variant in enumerate(curve_variants(sim)):
        for name, b in case_bearings(variant).items():
            drawn.setdefault(json.dumps(canonical(b), sort_keys=True), (k, variant, name))
            other_floats.setdefault(_float_key(b, 1.0), []).append((k, variant, name))
    return {"drawn": drawn, "other_floats": other_floats, "laws": {}}


def _float_key(bearing, clearance_m) -> str:
    """Every input of ``bearing`` on the float ``clearance_m`` as text."""
    import json

    from thrustdyn.bearing.cache import canonical

    return json.dumps(canonical(bearing.with_changes(clearance_m=clearance_m)), sort_keys=True)


def _run_curves(sim, bearings: dict, first, loads_N, index: dict | None = None) -> list:
    """Per clearance of a (load, clearance) map, start curves of the installed bearings there
    ({name: BearingCurves}), else None; chosen by the run's settings, never by what the cache
    holds.

    A bearing's start is the bearing_curves stage's curves of the same bearing (pads,
    clearance, speed, inlet temperature, options) when that stage draws them; else its side
    tables at another clearance the stage draws, on this float (:func:`_refloated`: a side's
    W(s) does not depend on the float), when every load of the map has an equilibrium inside
    them. A start only: the points converge to the same states within the Newton tolerances
    of ``solve_operating_point``. ``index``: :func:`_drawn_curves` of the run (made here if
    None; one index shared by the stage's maps reads each variant's laws once)."""
    from thrustdyn.bearing import BearingCurves
    from thrustdyn.case import case_bearing_laws

    index = index if index is not None else _drawn_curves(sim)
    drawn, other_floats, laws = index["drawn"], index["other_floats"], index["laws"]
    key = _float_key

    def law_of(hit):
        k, variant, law_name = hit
        if k not in laws:  # the bearing_curves stage's curves (from the cache): its design
            # checks are that stage's, not carried here
            laws[k] = case_bearing_laws(variant, n_positions=sim.n_positions,
                                        workers=sim.workers, cache_dir=sim.cache_dir,
                                        progress=sim.progress)
        law = laws[k][law_name]
        return law if isinstance(law, BearingCurves) else None  # e.g. a compliant pivot's law

    def start(b, clearance_m):
        hit = drawn.get(key(b, clearance_m))
        if hit is not None:
            return law_of(hit)
        for other in other_floats.get(key(b, 1.0), []):
            law = law_of(other)
            refloated = None if law is None else _refloated(law, clearance_m, loads_N)
            if refloated is not None:
                return refloated
        return None

    rows = []
    for clearance_m in first[1]:
        found = {}
        for name, b in bearings.items():
            law = start(b, clearance_m)
            if law is None:
                break
            found[name] = law
        rows.append(found if len(found) == len(bearings) else None)
    return rows


def _refloated(curves, clearance_m: float, loads_N):
    """The force law of the same side tables on another float, F(x) = W_dir(x) −
    W_rev(cl − x) with cl = ``clearance_m``, or None unless every load of ``loads_N`` has an
    equilibrium position inside the tables (a start of the map's Newton, never a result)."""
    import dataclasses

    from thrustdyn.bearing import BearingCurves, equilibrium_position
    from thrustdyn.errors import ThrustdynError

    law = BearingCurves(clearance_m=float(clearance_m), direct=curves.direct,
                        reverse=curves.reverse, position_m=curves.position_m,
                        tilt_mode=curves.tilt_mode,
                        inputs={**curves.inputs, "clearance_m": float(clearance_m)})
    if not law.x_max_m > law.x_min_m:
        return None
    inside = (curves.position_m >= law.x_min_m) & (curves.position_m <= law.x_max_m)
    law = dataclasses.replace(law, position_m=curves.position_m[inside])
    try:
        for load in loads_N:
            equilibrium_position(law, float(load))
    except ThrustdynError:
        return None
    return law


def compute(sim) -> StabilityData:
    """The nominal-point modes and the two maps of every Table 4 case.

    Parameters
    ----------
    sim : RigSimulation
        The run (its case, [studies.stability] settings and workers).

    Returns
    -------
    StabilityData
    """
    from thrustdyn.case import case_bearings
    from thrustdyn.models.pad_stability import shaft_pad_stability

    s = sim.settings.stability
    mass = float(sim.case.rotor.mass_kg)
    options = {"rotor_mass_kg": mass, "tilt_damping_N_m_s_rad": s.tilt_damping_N_m_s_rad}
    keys: dict = {}
    specs: dict = {}  # map key -> (bearings, first, second, extra, fixed tag)
    nominals: dict = {}  # (bearings, load) -> the nominal point's result
    solved = []  # (bearings, result) of each nominal analysis
    cases = []
    for study in TABLE4_STUDIES:
        sc = sim.sweep_case(study)
        op = sc.operating
        bearings = case_bearings(sc)
        installed = tuple(bearings)
        sim.log(f"[stability] {TABLE4[study].title}: {', '.join(installed)}")
        # two studies at the same nominal point (same bearings, load): one analysis
        point = (tuple((name, _key(b)) for name, b in bearings.items()), op.static_load_kN)
        if point not in nominals:
            nominals[point] = shaft_pad_stability(bearings, load_N=kn_to_n(op.static_load_kN),
                                                  **options)
            solved.append((bearings, nominals[point]))
        nominal = nominals[point]
        clearance = sc.bearings[0].clearance_um
        grids = {
            "load_clearance": (
                (installed, op.speed_rpm, op.inlet_temperature_C),
                ("clearance_m", [um_to_m(v) for v in s.clearance_um]),
                ("load_N", [kn_to_n(v) for v in s.load_kN]), {}),
            "temperature_speed": (
                (installed, clearance, op.static_load_kN),
                ("inlet_temperature_K", [celsius_to_kelvin(v) for v in s.inlet_temperature_C]),
                ("speed_rad_s", [rpm_to_rad_s(v) for v in s.speed_rpm]),
                {"load_N": kn_to_n(op.static_load_kN)}),
        }
        names = {}
        for kind, (fixed, first, second, extra) in grids.items():
            tag = (kind, fixed)
            if tag not in keys:
                keys[tag] = f"{kind}_{study}"
                specs[keys[tag]] = (bearings, first, second, extra, tag)
            names[kind] = keys[tag]
        cases.append(StabilityCase(study, TABLE4[study].title, installed, clearance,
                                   op.speed_rpm, op.inlet_temperature_C, op.static_load_kN,
                                   nominal, names["load_clearance"],
                                   names["temperature_speed"], supply_text(sc)))
    maps = _maps(sim, specs, options, solved)
    return StabilityData(tuple(cases), {key: maps[key] for key in specs}, mass, s)


def _key(bearing) -> str:
    """Every input of a bearing (pads, clearance, oil, operating point, options) as text."""
    import json

    from thrustdyn.bearing.cache import canonical

    return json.dumps(canonical(bearing), sort_keys=True)


def _same(a, b) -> bool:
    """The same bearing (every input: pads, clearance, oil, operating point, options)."""
    return _key(a) == _key(b)


def _on_grid(bearing, first, second):
    """The bearing with the map's swept bearing fields (clearance, speed, inlet temperature
    among the two axes) set to their first grid values: what a point of the map solves
    whatever the case's own value of a swept field."""
    from thrustdyn.models.pad_stability.maps import BEARING_PARAMETERS

    changes = {name: float(values[0]) for name, values in (first, second)
               if name in BEARING_PARAMETERS}
    return bearing.with_changes(**changes) if changes else bearing


def _shared_states(specs, key) -> list[str]:
    """The maps of one bearing each whose static states a map of several bearings takes as
    they are: the same grid, fixed values and bearing at every point of the grid (a swept
    field's value in the case does not matter: a bearing carries the whole thrust whatever
    else is installed, so its static states on its own are its states there)."""
    bearings, first, second, extra, (kind, fixed) = specs[key]
    if len(bearings) < 2:
        return []
    out = []
    for other, (b, f, sec, ext, (k, fx)) in specs.items():
        if (other != key and len(b) == 1 and k == kind and fx[1:] == fixed[1:]
                and f == first and sec == second and ext == extra):
            name = next(iter(b))
            if name in bearings and _same(_on_grid(b[name], first, second),
                                          _on_grid(bearings[name], first, second)):
                out.append(other)
    return out


def _symmetric_cold(bearing, load_N: float, pivot=None) -> bool:
    """Whether a static state of ``bearing`` at ``load_N`` solved without a start is one cold
    pad solve at h = cl/2 (identical sides at zero thrust on rigid pivots, ``pivot`` the
    analysis' override or None: ``solve_operating_point``): the state a map's first point of
    a row also solves cold, whatever its row's curves (their films are not used there), to
    the same bits."""
    from thrustdyn.models.pad_stability.operating_point import RigidPivot, effective_pivot

    return (load_N == 0.0 and bearing.identical_sides
            and isinstance(effective_pivot(bearing, pivot), RigidPivot))


def _nominal_states(bearings, first, second, extra, nominals, options=None) -> dict:
    """{(i, 0): {name: OperatingPoint}}: the static states of the nominal analyses that the
    first point of a map's row would solve again to the same bits.

    ``nominals``: (bearings by name, ShaftPadStabilityResult) of each nominal analysis, made
    with the map's ``options`` (``shaft_pad_stability`` keywords). A map's bearing at the
    first point of row i (j = 0: no neighbour's start) takes the static state of a nominal
    bearing whose every input is its own (pads, clearance, oil, operating point, options:
    :func:`_key`) at the same load, when that state is the symmetric one both solve cold
    (:func:`_symmetric_cold`)."""
    from thrustdyn.models.pad_stability.maps import BEARING_PARAMETERS

    def fields(b):
        return (b.clearance_m, b.speed_rad_s, b.inlet_temperature_K)

    options = options or {}
    pivot, thermal = options.get("pivot"), bool(options.get("thermal_perturbation", False))
    candidates = [(fields(solved[name]), op.load_N, solved[name], op)
                  for solved, result in nominals
                  for name, op in result.operating_points.items()
                  if op.thermal_perturbation == thermal
                  and _symmetric_cold(solved[name], op.load_N, pivot)]
    if not candidates:
        return {}
    (n1, v1), (n2, v2) = first, second
    found = {}
    for i, a in enumerate(v1):
        values = {n1: float(a), n2: float(v2[0])}
        load = values.get("load_N", float(extra.get("load_N", 0.0)))
        changes = {k: v for k, v in values.items() if k in BEARING_PARAMETERS}
        for name, bearing in bearings.items():
            point = bearing.with_changes(**changes) if changes else bearing
            for at, op_load, nominal, op in candidates:
                # the floats first: the inputs' text only for a bearing at the same point
                if at == fields(point) and op_load == load and _same(point, nominal):
                    found.setdefault((i, 0), {})[name] = op
                    break
    return found


def _maps(sim, specs, options, nominals=()) -> dict:
    """Every map of ``specs`` (key -> (bearings, first, second, extra, tag)): the maps of one
    bearing first, those whose bearing is installed in a map of several keeping their static
    states; a map of several bearings then takes those states as they are
    (``stability_map(static_states=...)``) and solves only the bearings no map of their own
    has: the same states as solving them there (a third of the rig's pad solves of the
    (load, clearance) maps). A point whose static state a nominal analysis (``nominals``)
    already solved to the same bits takes it too (:func:`_nominal_states`)."""
    from thrustdyn.bearing.parallel import parallel_scope
    from thrustdyn.models.pad_stability import stability_map
    from thrustdyn.processes import open_pool

    shared = {key: _shared_states(specs, key) for key in specs}
    donors = {other for others in shared.values() for other in others}
    order = sorted(specs, key=lambda key: bool(shared[key]))  # the maps of several last
    maps = {}
    # the bearing_curves stage's variants, indexed once for every (load, clearance) map
    index = (_drawn_curves(sim) if any(spec[4][0] == "load_clearance" for spec in specs.values())
             else None)
    # one pool for every map's rows: its workers start once, not once per map
    with open_pool(sim.workers) as pool, parallel_scope(pool):
        for key in order:
            maps[key] = _map(sim, specs, key, shared, donors, maps, options, stability_map,
                             nominals, index)
    return maps


def _map(sim, specs, key, shared, donors, maps, options, stability_map, nominals=(),
         index=None):
    """The map ``key`` of :func:`_maps`, taking its static states from the maps of ``maps``
    that ``shared[key]`` names and from the nominal analyses (:func:`_nominal_states`),
    keeping its own when ``donors`` holds it; ``index``: :func:`_drawn_curves` of the run."""
    bearings, first, second, extra, (kind, _) = specs[key]
    rows = (_run_curves(sim, bearings, first, second[1], index) if kind == "load_clearance"
            else None)
    known = _nominal_states(bearings, first, second, extra, nominals, options)
    states = None
    if shared[key] or known:
        states = [[{**{name: op for other in shared[key]
                       for name, op in (maps[other].operating_points[i][j] or {}).items()},
                    **known.get((i, j), {})}
                   or None for j in range(len(second[1]))] for i in range(len(first[1]))]
    return stability_map(bearings, first, second, workers=sim.workers,
                         progress=sim.progress, row_curves=rows, static_states=states,
                         keep_operating_points=key in donors, **options, **extra)
