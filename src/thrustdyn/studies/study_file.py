"""The study file (TOML): a case, the outputs to compute, and a grid or Monte Carlo samples
over case fields named by their dotted names.

Example (a grid)::

    case = "decamillo-rig"            # a built-in case, or a case file (relative to this file)
    outputs = ["natural_frequency_Hz", "damping_ratio"]
    [fixed]                           # optional: case fields set at every point
    "pad_solver.thermal" = false
    [grid]                            # one dimension per field, in file order
    "operating.inlet_temperature_C" = [50.0, 60.0]
    "bearings.clearance_um" = [500.0, 600.0]     # a field of every [[bearings]] entry
    [settings]
    n_positions = 41

or Monte Carlo samples (one draw per sample and input, reproducible from the seed)::

    [monte_carlo]
    samples = 64
    seed = 2024
    [monte_carlo.inputs]
    "bearings.bearing-1.clearance_um" = { distribution = "tolerance", plus_minus = 20.0 }
    "operating.inlet_temperature_C" = { distribution = "uniform", low = 50.0, high = 60.0 }
    "rotor.journal_stiffness_factor" = { distribution = "normal", mean = 1.0, std = 0.1 }
    "rotor.journal_calibration" = { distribution = "choice", values = ["whirl-pair", "two-modes"] }

Dotted names walk the case tables (:class:`thrustdyn.case.Case`): ``operating.speed_rpm``,
``rotor.collar_inset_mm``, ``excitation.amplitude_N``, ``pad_solver.n_r``; a field of
[[bearings]] is ``bearings.<field>`` (every entry), ``bearings.<index>.<field>`` or
``bearings.<name>.<field>`` (one entry). Each point's case is validated by the case schema
(:meth:`thrustdyn.case.Case.with_fields`) when the study is read, so an unknown field, a value of
the wrong type or out of range fails before any work starts, naming the case field.

Distributions: ``normal`` (mean, std; mean defaults to the case's value), ``uniform`` (low,
high), ``tolerance`` (nominal ± plus_minus or ± plus_minus_percent of it, nominal defaulting to
the case's value; uniform over the band, or ``shape = "normal"`` with the band as ±3σ) and
``choice`` (equally likely values). Each input has its own random stream seeded by the seed and
the input's name, so a larger ``samples`` extends a smaller study's samples (they are reused)
and adding an input leaves the others' draws unchanged.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import tomllib
from collections.abc import Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Annotated, Any, Literal, Union

import numpy as np
from pydantic import Field, ValidationError, model_validator

from thrustdyn.case import BUILTIN_CASES, Case, load_case
from thrustdyn.case.fields import field_locations
from thrustdyn.case.schema import _Strict  # the case tables' strict base: one for both schemas
from thrustdyn.errors import InputError, input_error_from_validation
from thrustdyn.limits import STUDY_POINTS

BUILTIN_STUDIES = ("rig-tolerances",)
"""Names of the built-in study files (``thrustdyn/studies/builtin/<name>.toml``)."""


class NormalSpec(_Strict):
    """Normal distribution N(mean, std²) (mean None: the case's value).

    Attributes
    ----------
    distribution : {"normal"}
        Tag.
    mean : float or None
        Mean, in the case field's unit.
    std : float
        Standard deviation (> 0), in the case field's unit.
    """

    distribution: Literal["normal"]
    mean: float | None = None
    std: float = Field(gt=0)


class UniformSpec(_Strict):
    """Uniform distribution over [low, high].

    Attributes
    ----------
    distribution : {"uniform"}
        Tag.
    low, high : float
        Bounds (high > low), in the case field's unit.
    """

    distribution: Literal["uniform"]
    low: float
    high: float

    @model_validator(mode="after")
    def _ordered(self):
        if not self.high > self.low:
            raise ValueError(f"high = {self.high} must exceed low = {self.low}")
        return self


class ToleranceSpec(_Strict):
    """nominal ± plus_minus (or ± plus_minus_percent of nominal); uniform over the band, or
    normal with the band as ±3σ.

    Attributes
    ----------
    distribution : {"tolerance"}
        Tag.
    nominal : float or None
        Nominal value, in the case field's unit (None: the case's value).
    plus_minus : float or None
        Half-width of the band (> 0), in the case field's unit.
    plus_minus_percent : float or None
        Half-width as a percentage of nominal [%], in (0, 100); exactly one of the two.
    shape : {"uniform", "normal"}
        Distribution over the band.
    """

    distribution: Literal["tolerance"]
    nominal: float | None = None
    plus_minus: float | None = Field(None, gt=0)
    plus_minus_percent: float | None = Field(None, gt=0, lt=100)
    shape: Literal["uniform", "normal"] = "uniform"

    @model_validator(mode="after")
    def _one_band(self):
        if (self.plus_minus is None) == (self.plus_minus_percent is None):
            raise ValueError("give exactly one of plus_minus, plus_minus_percent")
        return self


class ChoiceSpec(_Strict):
    """Equally likely values (numbers or names).

    Attributes
    ----------
    distribution : {"choice"}
        Tag.
    values : list of float, str or bool
        The values (at least one), in the case field's unit.
    """

    distribution: Literal["choice"]
    values: list[Union[float, str, bool]] = Field(min_length=1)


Distribution = Annotated[Union[NormalSpec, UniformSpec, ToleranceSpec, ChoiceSpec],
                         Field(discriminator="distribution")]


class MonteCarloSpec(_Strict):
    """The [monte_carlo] table: sample count, seed, and a distribution per case field.

    Attributes
    ----------
    samples : int
        Number of samples, 1 to 1 000 000.
    seed : int
        Random seed (>= 0).
    inputs : dict
        Dotted case field -> NormalSpec, UniformSpec, ToleranceSpec or ChoiceSpec.
    """

    samples: int = Field(ge=1, le=STUDY_POINTS.limit)
    seed: int = Field(ge=0)
    inputs: dict[str, Distribution] = Field(min_length=1)


class StudySettings(_Strict):
    """The [settings] table: how each point is computed.

    Attributes
    ----------
    n_positions : int
        Collar positions per bearing curve, 5 to 401.
    n_bending_modes : int
        Rig bending modes kept, 1 to 20.
    near_bending_fraction : float
        axial_near_bending when |f_axial/f_bending − 1| <= this [-], in (0, 1).
    batch_points : int or None
        Largest number of points per task (None: points / (16 · workers), rounded up).
    table_temperatures : int
        0: every point's bearing curves from its own pad solves. n >= 2: from side tables
        shared by the points (:mod:`thrustdyn.bearing.node_tables`), each pad set solved once
        at n equally spaced inlet temperatures over the points' range and ``table_films``
        log-spaced films over their floats, interpolated to each point's films and
        temperature (stated accuracy ``node_tables.STATED_RTOL``).
    table_films : int
        Films of a shared side table, 8 to 201.
    tilting_stiffness : {"tilted pads", "first order"}
        How ``tilting_stiffness_Nm_rad`` is computed: each side's pads solved under a ±tilt of
        the collar (centred difference, ``bearing.collar_tilting_stiffness``), or its
        first-order limit from the curves' side stiffness, K = (k_side/N)·Σ_k y_k²
        (``bearing.tilting.pad_set_tilting_stiffness``; within 1e-4 of the former on the
        rig's THD pads, checked by the tests).
    """

    n_positions: int = Field(41, ge=5, le=401, description="Collar positions per bearing curve")
    n_bending_modes: int = Field(4, ge=1, le=20, description="Rig bending modes kept")
    near_bending_fraction: float = Field(
        0.10, gt=0, lt=1, description="axial_near_bending: |f_axial/f_bending − 1| <= this")
    batch_points: int | None = Field(
        None, ge=1, description="Largest number of points per task (default: points / "
        "(16 · workers), rounded up)")
    table_temperatures: int = Field(
        0, ge=0, le=21, description="0: each point's own pad solves; n >= 2: side tables shared "
        "by the points at n inlet temperatures, interpolated")
    table_films: int = Field(33, ge=8, le=201, description="Films of a shared side table")
    tilting_stiffness: Literal["tilted pads", "first order"] = Field(
        "tilted pads", description="tilting_stiffness_Nm_rad from pads solved under a tilt, or "
        "its first-order limit from the side stiffness")

    @model_validator(mode="after")
    def _table_nodes(self):
        if self.table_temperatures == 1:
            raise ValueError("table_temperatures: 0 (off) or at least 2 nodes")
        return self


class StudyFile(_Strict):
    """The content of a study file.

    Exactly one of ``grid`` and ``monte_carlo``; every grid field has values.

    Attributes
    ----------
    name : str or None
        Study name.
    description : str
        Free text.
    case : str
        Built-in case name or case file (relative to the study file).
    outputs : list of str
        Output names (keys of figures_of_merit.OUTPUTS).
    fixed : dict
        Dotted case field -> value set at every point.
    grid : dict or None
        Dotted case field -> values (one dimension per field, in file order).
    monte_carlo : MonteCarloSpec or None
        The samples.
    settings : StudySettings
        How each point is computed.
    """

    name: str | None = None
    description: str = ""
    case: str = Field(description="Built-in case name or case file (relative to the study file)")
    outputs: list[str] = Field(min_length=1)
    fixed: dict[str, Any] = Field(default_factory=dict)
    grid: dict[str, list[Any]] | None = None
    monte_carlo: MonteCarloSpec | None = None
    settings: StudySettings = StudySettings()

    @model_validator(mode="after")
    def _grid_or_samples(self):
        if (self.grid is None) == (self.monte_carlo is None):
            raise ValueError("give exactly one of [grid] and [monte_carlo]")
        if self.grid is not None:
            if not self.grid:
                raise ValueError("[grid] needs at least one field")
            for field, values in self.grid.items():
                if not values:
                    raise ValueError(f"grid field {field!r} has no values")
        return self


RECORD_VERSION = 1


# -- a point's keys -------------------------------------------------------------------------
def point_settings(settings) -> dict:
    """The settings that change a point's result (the batch size does not).

    Parameters
    ----------
    settings : StudySettings
        The study's settings.

    Returns
    -------
    dict
        ``settings.model_dump()`` without ``batch_points``.
    """
    return settings.model_dump(exclude={"batch_points"})


def record_key(case, settings, node_grids: dict | None = None) -> str:
    """Key of a point: hash of its case, the result-changing settings and the code.

    Parameters
    ----------
    case : Case
        The point's validated case.
    settings : StudySettings
        The study's [settings].
    node_grids : dict, optional
        The study's shared side tables' node grids (``Study.node_grids``): a point's curves
        are interpolated on them, so they are part of its key.

    Returns
    -------
    str
        24 hex digits of SHA-256.
    """
    from thrustdyn.bearing.cache import canonical
    from thrustdyn.fingerprint import code_fingerprint

    payload = {"case": canonical(case), "settings": canonical(point_settings(settings)),
               "code": code_fingerprint(), "version": RECORD_VERSION}
    if node_grids is not None:
        payload["node_grids"] = canonical({k: [g.films_m, g.temperatures_K]
                                           for k, g in sorted(node_grids.items())})
    text = json.dumps(payload, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def bearing_group(case) -> str:
    """Hash of the case fields that reach its bearing curves (points with equal ones share
    their curves).

    Parameters
    ----------
    case : Case
        A point's case (lubricant, speed, inlet temperature, bearings, pad solver, chain are
        hashed).

    Returns
    -------
    str
        The first 16 hex digits of the SHA-256 of their canonical JSON.
    """
    from thrustdyn.bearing.cache import canonical

    data = case.model_dump()
    inputs = {"lubricant": data["lubricant"],
              "speed_rpm": data["operating"]["speed_rpm"],
              "inlet_temperature_C": data["operating"]["inlet_temperature_C"],
              "bearings": data["bearings"], "pad_solver": data["pad_solver"],
              "chain": data["chain"]}
    text = json.dumps(canonical(inputs), sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]



class StudyCases(Sequence):
    """Every point's validated case, built on access from the base case and the point's
    inputs (never all held at once: a point's case takes about 10 kB, a million samples
    would take 10 GB).

    Parameters
    ----------
    base : Case
        The base case (the [fixed] fields applied).
    inputs : tuple of dict
        Per point, dotted field -> value.
    source : str
        The study file (named by errors).
    """

    def __init__(self, base: Case, inputs: tuple, source: str):
        self.base, self.inputs, self.source = base, inputs, source

    def __len__(self) -> int:
        return len(self.inputs)

    def __getitem__(self, i):
        if isinstance(i, slice):
            return [self[k] for k in range(*i.indices(len(self)))]
        i = range(len(self))[i]
        return point_case(self.base, self.inputs[i], i, self.source)


def point_case(base: Case, point: dict, index: int, source: str) -> Case:
    """The validated case of one point: the base case with the point's fields set
    (``Case.with_fields``).

    Parameters
    ----------
    base : Case
        The base case.
    point : dict
        Dotted field -> value.
    index : int
        The point's index (named by errors).
    source : str
        The study file (named by errors).

    Returns
    -------
    Case

    Raises
    ------
    InputError
        Naming the point, its inputs and the case field (the case schema's check).
    """
    described = ", ".join(f"{k} = {v!r}" for k, v in point.items())
    return base.with_fields(point, f"{source} (point {index}: {described})")


@dataclass(frozen=True)
class Study:
    """A study read and checked: every point's case is valid.

    Parameters
    ----------
    name : str
        The study's name (file stem unless given).
    source : str
        The file (or built-in name) read.
    spec : StudyFile
        The file's content.
    case : Case
        The base case, with the [fixed] fields applied.
    kind : str
        'grid' or 'monte_carlo'.
    dims : tuple of str
        Grid: the dotted field names in file order; Monte Carlo: ('sample',).
    coords : dict
        Grid: field -> its values; Monte Carlo: {'sample': 0..n−1}.
    inputs : tuple of dict
        Per point, dotted field -> value, in point order (grid: row-major over dims).
    cases : StudyCases
        Per point, the validated case (each checked when the study was read, built again on
        access).
    keys : tuple of str
        Per point, its record key (:func:`record_key`), taken when the case was checked.
    groups : tuple of str
        Per point, the hash of the fields that reach its bearing curves
        (:func:`bearing_group`).
    node_grids : dict or None
        With ``[settings] table_temperatures``: the node grid of every flooded pad set of the
        points (:func:`thrustdyn.bearing.node_tables.node_grids`), part of every key; else None.
    """

    name: str
    source: str
    spec: StudyFile
    case: Case
    kind: str
    dims: tuple[str, ...]
    coords: dict[str, list]
    inputs: tuple[dict[str, Any], ...]
    cases: StudyCases
    keys: tuple[str, ...]
    groups: tuple[str, ...]
    node_grids: dict | None = None

    @property
    def n_points(self) -> int:
        """Number of points."""
        return len(self.inputs)

    @property
    def input_names(self) -> tuple[str, ...]:
        """The dotted case fields the study varies."""
        return tuple(self.spec.grid) if self.kind == "grid" else tuple(self.spec.monte_carlo.inputs)


# -- dotted fields ------------------------------------------------------------------------------
def _grid_value_key(value: Any) -> tuple:
    """What makes two grid values the same point: a number by its value (50 and 50.0 alike),
    a switch or a name by itself (true is not 1)."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return ("number", float(value))
    return (type(value).__name__, repr(value))


def _words_of(info, name: str) -> str:
    """A case field's quantity in words: its schema title, else the head of its description
    (before a unit bracket or a clause), else its name without the unit suffix."""
    import re

    from thrustdyn.units import split_unit_suffix

    text = info.title if info is not None and info.title else None
    if text is None and info is not None and info.description:
        text = re.split(r" \[|, |; |: | \(", info.description, maxsplit=1)[0].strip()
    if not text:
        text = split_unit_suffix(name)[0].replace("_", " ").strip()
    return text[:1].upper() + text[1:]


def _model_in(annotation):
    """The pydantic model inside an annotation (``list[BearingSpec]``, ``ChainSpec | None``),
    and whether it is a list's entries."""
    import typing

    from pydantic import BaseModel

    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation, False
    for arg in typing.get_args(annotation):
        model, _ = _model_in(arg)
        if model is not None:
            return model, typing.get_origin(annotation) is list
    return None, False


def field_label(path: str) -> tuple[str, str]:
    """A dotted case field in words and its unit, from the case schema (each field's title or
    description) and the unit in its name (:func:`thrustdyn.units.split_unit_suffix`).

    Parameters
    ----------
    path : str
        Dotted case field (``bearings.clearance_um``, ``bearings.bearing-2.clearance_um``,
        ``bearings.1.clearance_um``, ``operating.inlet_temperature_C``,
        ``pad_solver.thermal``).

    Returns
    -------
    tuple of (str, str)
        Words (``Axial clearance of every bearing``, ``... of bearing-2``, ``... of bearing
        #2`` for the entry of index 1, ``Oil inlet temperature``, ``Pad solver options:
        thermal``) and the printed unit (``µm``; "" for none).
    """
    from thrustdyn.case import BEARING_KINDS, TILTING_PAD, BearingEntry, Case
    from thrustdyn.units import split_unit_suffix

    parts = str(path).split(".")
    model, info, qualifier, i = Case, None, "", 0
    while i < len(parts) and model is not None and parts[i] in model.model_fields:
        key = parts[i]
        info = model.model_fields[key]
        sub, is_list = _model_in(info.annotation)
        if sub is BearingEntry:  # the fields of the default kind's entries (tilting pads)
            sub = BEARING_KINDS[TILTING_PAD].entry
        i += 1
        if sub is not None and is_list:
            entry = key[:-1] if key.endswith("s") else key
            if i < len(parts) and parts[i] not in sub.model_fields:
                qualifier = (f" of {entry} #{int(parts[i]) + 1}" if parts[i].isdigit()
                             else f" of {parts[i]}")
                i += 1
            else:
                qualifier = f" of every {entry}"
        model = sub
    if i == 0:  # not a case field: its name
        words = _words_of(None, parts[-1])
    elif i < len(parts):  # inside a free table (pad_solver options)
        words = f"{_words_of(info, parts[i - 1])}: {'.'.join(parts[i:])}"
    else:
        words = _words_of(info, parts[-1])
    return words + qualifier, split_unit_suffix(parts[-1])[1]


def field_value(data: dict, path: str, where: str) -> Any:
    """The value of a dotted case field (the same at every place it addresses).

    Parameters
    ----------
    data : dict
        A case's data (``Case.model_dump()``).
    path : str
        Dotted case field name (e.g. ``bearings.clearance_um``).
    where : str
        Name of the study-file entry, reported by InputError.

    Returns
    -------
    Any
        The field's value, in the case field's unit.

    Raises
    ------
    InputError
        Unknown field, or different values at its places (e.g. bearings.clearance_um with
        bearings of different clearances).
    """
    values = [node.get(key) for node, key in field_locations(data, path, where)]
    if any(v != values[0] for v in values[1:]):
        raise InputError(f"{where}: {path}", values, "differs between entries: give a nominal "
                         "value, or name one entry (bearings.<name>.<field>)")
    return values[0]


# -- samples --------------------------------------------------------------------------------------
def _stream(seed: int, name: str) -> np.random.Generator:
    tag = int(hashlib.sha256(name.encode()).hexdigest()[:8], 16)
    return np.random.default_rng([int(seed), tag])


def draw(spec, n: int, seed: int, name: str, base: dict, where: str) -> list:
    """n draws of one input (its own stream: seed and name).

    Parameters
    ----------
    spec : NormalSpec, UniformSpec, ToleranceSpec or ChoiceSpec
        The distribution.
    n : int
        Number of samples.
    seed : int
        The study's seed.
    name : str
        The dotted case field (names the stream and the nominal value).
    base : dict
        The base case's data (nominal values).
    where : str
        Field prefix of errors.

    Returns
    -------
    list
        The values (floats, or the choice values).
    """
    rng = _stream(seed, name)
    if isinstance(spec, ChoiceSpec):
        return [spec.values[int(k)] for k in rng.integers(0, len(spec.values), size=n)]

    def nominal(value):
        if value is not None:
            if not math.isfinite(value):  # a band or a spread about it would not be numbers
                raise InputError(f"{where}: {name}", value, "the nominal value must be finite")
            return float(value)
        v = field_value(base, name, where)
        if not (isinstance(v, (int, float)) and not isinstance(v, bool)):
            raise InputError(f"{where}: {name}", v, "no numeric nominal value in the case: "
                             "give one")
        return float(v)

    def finite(sample):
        """The draws as floats, refused in one line when the distribution's numbers are beyond
        what a draw can represent (a range or a spread overflowing double precision)."""
        try:
            values = [float(v) for v in sample()]
        except OverflowError:
            values = [math.inf]
        if not all(map(math.isfinite, values)):
            raise InputError(f"{where}: {name}", spec.model_dump(), "the distribution's "
                             "numbers are too large to draw from (its range overflows)")
        return values

    if isinstance(spec, NormalSpec):
        return finite(lambda: rng.normal(nominal(spec.mean), spec.std, size=n))
    if isinstance(spec, UniformSpec):
        return finite(lambda: rng.uniform(spec.low, spec.high, size=n))
    mid = nominal(spec.nominal)
    band = spec.plus_minus if spec.plus_minus is not None else abs(mid) * spec.plus_minus_percent / 100
    if spec.shape == "normal":
        return finite(lambda: rng.normal(mid, band / 3.0, size=n))
    return finite(lambda: rng.uniform(mid - band, mid + band, size=n))


# -- reading --------------------------------------------------------------------------------------
def _read_text(path_or_name: str | Path) -> tuple[str, str, Path | None]:
    name = str(path_or_name)
    if name in BUILTIN_STUDIES:
        text = resources.files("thrustdyn.studies").joinpath("builtin", f"{name}.toml").read_text()
        return text, name, None
    path = Path(name)
    if not path.is_file():
        raise InputError("study", name,
                         f"no such file, and not a built-in study {list(BUILTIN_STUDIES)}")
    try:
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError as error:
        raise InputError("study", name, f"not UTF-8 text (byte {error.start}: "
                         f"{error.reason})") from None
    except OSError as error:
        raise InputError("study", name, f"cannot be read: {error.strerror}") from None
    return text, str(path), path.parent


def load_study(path_or_name: str | Path) -> Study:
    """Read a study file (or a built-in study by name) and check every point.

    Parameters
    ----------
    path_or_name : str or Path
        A TOML study file, or one of :data:`BUILTIN_STUDIES`.

    Returns
    -------
    Study

    Raises
    ------
    InputError
        One line naming ``<file>: <field>``: a malformed file, an unknown output or case
        field, a value of the wrong type or out of range (the case schema's check of the point
        that has it).
    """
    text, source, folder = _read_text(path_or_name)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise InputError("study", source, f"not valid TOML: {error}") from None
    return parse_study(data, source, folder)


def parse_study(data: dict, source: str = "study", folder: Path | None = None) -> Study:
    """Validate a study from its tables (see :func:`load_study`).

    Parameters
    ----------
    data : dict
        The study file's tables.
    source : str
        Its name in errors.
    folder : Path, optional
        Folder a relative case file is read from (None: the working directory).

    Returns
    -------
    Study
    """
    from thrustdyn.studies.figures_of_merit import check_outputs

    try:
        spec = StudyFile.model_validate(data)
    except ValidationError as error:
        raise input_error_from_validation(error, source) from None
    check_outputs(spec.outputs, f"{source}: outputs")
    case_ref = spec.case
    if case_ref not in BUILTIN_CASES and folder is not None and not Path(case_ref).is_absolute():
        case_ref = str(folder / case_ref)
    try:
        base_case = load_case(case_ref)
    except InputError as error:
        raise InputError(f"{source}: {error.field}", error.value, error.reason) from None
    base_case = base_case.with_fields(spec.fixed, f"{source}: fixed")
    base = base_case.model_dump()
    if spec.grid is not None:
        STUDY_POINTS.check(f"{source}: grid", math.prod(len(v) for v in spec.grid.values()),
                           per_item_factor=len(base_case.bearings) / 2)
        dims = tuple(spec.grid)
        for field in dims:
            field_locations(base, field, f"{source}: grid")
            values = spec.grid[field]
            if len(set(map(_grid_value_key, values))) != len(values):
                raise InputError(f"{source}: grid.{field}", values, "values must be distinct "
                                 "(50 and 50.0 are the same value)")
        coords = {f: list(spec.grid[f]) for f in dims}
        inputs = [dict(zip(dims, combo)) for combo in itertools.product(*coords.values())]
        kind = "grid"
    else:
        mc = spec.monte_carlo
        STUDY_POINTS.check(f"{source}: monte_carlo.samples", mc.samples,
                           per_item_factor=len(base_case.bearings) / 2)
        columns = {}
        for field, dist in mc.inputs.items():
            field_locations(base, field, f"{source}: monte_carlo.inputs")
            columns[field] = draw(dist, mc.samples, mc.seed, field, base,
                                  f"{source}: monte_carlo.inputs")
        dims, coords = ("sample",), {"sample": list(range(mc.samples))}
        inputs = [{f: columns[f][i] for f in columns} for i in range(mc.samples)]
        kind = "monte_carlo"
    inputs = tuple(inputs)
    cases = StudyCases(base_case, inputs, source)
    shared = spec.settings.table_temperatures > 0
    if shared:
        from thrustdyn.studies.figures_of_merit import point_bearings
    keys, groups, bearings = [], [], []
    for i in range(len(cases)):  # every point checked now; only its key and curve group kept
        case = cases[i]
        groups.append(bearing_group(case))
        if shared:  # the keys need the node grids of every point's bearings: a second pass
            bearings += point_bearings(case).values()
        else:
            keys.append(record_key(case, spec.settings))
    grids = None
    if shared:
        from thrustdyn.bearing.node_tables import node_grids

        grids = node_grids(bearings, n_films=spec.settings.table_films,
                           n_temperatures=spec.settings.table_temperatures)
        keys = [record_key(cases[i], spec.settings, grids) for i in range(len(cases))]
    from thrustdyn.studies.figures_of_merit import check_case_outputs

    check_case_outputs(spec.outputs, base_case, f"{source}: outputs")
    name = spec.name or (Path(source).stem if source not in BUILTIN_STUDIES else source)
    return Study(name=name, source=source, spec=spec, case=base_case, kind=kind, dims=dims,
                 coords=coords, inputs=inputs, cases=cases, keys=tuple(keys), groups=tuple(groups),
                 node_grids=grids)

