"""The schema of a case file: a whole study input (bearings, oil, operating point, rotor,
excitation, optional axial chain, study settings) in TOML, and its loading.

A case is loaded by path or by the name of a built-in case (:data:`BUILTIN_CASES`, the TOML
files of ``thrustdyn/case/builtin``). A malformed file raises InputError naming the offending
field and value, never a pydantic or TOML traceback.

The [chain] table (:class:`ChainSpec`) is either a preset (``preset = "decamillo-rig"``: shaft +
bearing #1 housing on the loader + bearing #2 housing on a support, parameter set
``thrustdyn.parameter_sets.rig_chain``, each value overridable) or an explicit list of masses
and links. The shaft node is always ``"shaft"`` (mass from [rotor]); ``"ground"`` is the fixed
node. Example::

    [chain]
    preset = "decamillo-rig"
    support_stiffness_N_m = 3e8

    # or explicitly:
    [[chain.masses]]
    name = "housing-1"
    mass_kg = 25.0
    [[chain.links]]
    kind = "film"
    bearing = "bearing-1"        # a [[bearings]] name
    pads = "housing-1"
    [[chain.links]]
    kind = "loader"
    node = "housing-1"
    stiffness_N_m = 0.0          # 0: constant force; inf: rigid
    [[chain.links]]
    kind = "film"
    bearing = "bearing-2"
    pads = "ground"
"""

from __future__ import annotations

import math
import tomllib
from importlib import resources
from pathlib import Path
from typing import Annotated, Any, Literal, Mapping, Union

from pydantic import (
    BaseModel, ConfigDict, Field, SerializeAsAny, ValidationError, WrapValidator, field_validator,
    model_validator,
)

from pydantic_core import PydanticCustomError

from thrustdyn.case.bearing_kinds import (
    BEARING_KINDS, TILTING_PAD, BearingKind, register_bearing_kind,
)
from thrustdyn.case.builders import pad_solver_options, tilting_pad_laws
from thrustdyn.errors import InputError, input_error_from_validation
from thrustdyn.limits import checked_magnitudes
from thrustdyn.models.assembly.elements import GROUND

BUILTIN_CASES = ("decamillo-rig", "decamillo-rig-chain")
"""Names of the built-in case files (``thrustdyn/case/builtin/<name>.toml``)."""

SHAFT = "shaft"
"""Name of the shaft node of a chain (its mass is the case's [rotor] mass_kg)."""


EQUAL_SPLIT = 0.5
"""The default flow split of a bearing: half of its supply to each side."""
SPLIT_WITHOUT_SUPPLY = ("splits an oil supply: give flow_l_min too (without it the pads are "
                        "flooded and the split has no effect)")
"""Why a flow split without a supply is refused (a case's bearing, the CLI's
``--flow-split-direct``)."""


class _Strict(BaseModel):
    """A table of the case or study file (thrustdyn.studies.study_file builds on it too): no
    unknown key, frozen, strict types (a boolean or a quoted number is not a number), and every
    number within the magnitudes the models compute with."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)

    @field_validator("*", mode="after")
    @classmethod
    def _representable(cls, value):
        """Every number (and every number of a list) within the magnitudes the models compute
        with (thrustdyn.limits.magnitude_excess)."""
        try:
            return checked_magnitudes(value)
        except ValueError as error:
            raise PydanticCustomError("magnitude", str(error)) from None


class _Finite(_Strict):
    """A table whose numbers must be finite (no inf or nan: an infinite speed or load is no
    operating point; tables where inf means rigid stay _Strict)."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


# -- [chain] -----------------------------------------------------------------------------------
def _checked_pivot(value):
    """A pivot table must build a pivot model (bearing/pivot.make_pivot)."""
    if value is not None:
        from thrustdyn.bearing.pivot import make_pivot

        try:
            make_pivot(value)
        except InputError as error:
            raise ValueError(str(error)) from None
    return value


class ChainMassSpec(_Strict):
    """A housing or carrier mass of the [chain] table (name, mass_kg [kg]).

    Attributes
    ----------
    name : str
        Node name (used by the links).
    mass_kg : float
        Mass [kg], > 0.
    """

    name: str
    mass_kg: float = Field(gt=0)


class FilmLinkSpec(_Strict):
    """A case bearing between its pads' node and the collar's node.

    Attributes
    ----------
    kind : {"film"}
        Link type tag.
    bearing : str
        Name of a [[bearings]] entry.
    name : str or None
        Link name (None: the bearing's name).
    pads : str
        Node carrying the pads (default ground).
    collar : str
        Node carrying the collar (default the shaft).
    orientation : {1, -1} or None
        s = +1 when the direct pads face +x, else −1 (x = x_ref + s·(u_collar − u_pads));
        None: the default of ``case_axial_chain``.
    x_ref_um : float or None
        Collar position at u = 0 [µm], > 0 (None: the law's zero-load position).
    pivot : dict or None
        Pad pivot model table (bearing/pivot.make_pivot); rigid if None.
    """

    kind: Literal["film"] = "film"
    bearing: str = Field(description="Name of a [[bearings]] entry")
    name: str | None = None
    pads: str = GROUND
    collar: str = SHAFT
    orientation: Literal[1, -1] | None = None
    x_ref_um: float | None = Field(None, gt=0, description="Collar position at u = 0 [µm]")
    pivot: dict | None = Field(None, description="Pad pivot model (bearing/pivot.py); rigid if None")

    @field_validator("pivot")
    @classmethod
    def _valid_pivot(cls, value):
        return _checked_pivot(value)


class SpringLinkSpec(_Strict):
    """A linear spring and dashpot (support, base).

    Attributes
    ----------
    kind : {"spring"}
        Link type tag.
    name : str
        Link name.
    a, b : str
        The two nodes joined (b defaults to ground).
    stiffness_N_m : float
        Stiffness k >= 0 [N/m].
    damping_N_s_m : float
        Viscous damping c >= 0 [N·s/m].
    """

    kind: Literal["spring"] = "spring"
    name: str
    a: str
    b: str = GROUND
    stiffness_N_m: float = Field(ge=0)
    damping_N_s_m: float = Field(0.0, ge=0)


class LoaderLinkSpec(_Strict):
    """The static-load source (its load is the case's static load in loader mode).

    Attributes
    ----------
    kind : {"loader"}
        Link type tag.
    name : str
        Link name.
    node : str
        Node pushed.
    reference : str
        Node taking the reaction (default ground).
    stiffness_N_m : float
        Loader stiffness >= 0 [N/m]: 0 a constant force, inf rigid.
    direction : {1, -1}
        Sign of the static load on ``node`` (+1: along +x).
    """

    kind: Literal["loader"] = "loader"
    name: str = "loader"
    node: str
    reference: str = GROUND
    stiffness_N_m: float = Field(0.0, ge=0, description="0: constant force, inf: rigid")
    direction: Literal[1, -1] = 1


ChainLinkSpec = Annotated[Union[FilmLinkSpec, SpringLinkSpec, LoaderLinkSpec],
                          Field(discriminator="kind")]


class ChainSpec(_Strict):
    """The [chain] table: a preset with overrides, or explicit masses and links.

    The overrides only apply with a preset; without one, links are required; a preset cannot
    be combined with explicit masses or links.

    Attributes
    ----------
    preset : {"decamillo-rig"} or None
        Chain preset (``thrustdyn.parameter_sets.rig_chain``).
    housing_1_mass_kg : float or None
        Override: bearing #1 carrier + piston mass [kg].
    loader_stiffness_N_m : float or None
        Override: loader stiffness [N/m] (0 constant force, inf rigid).
    housing_2_mass_kg : float or None
        Override: bearing #2 carrier mass [kg].
    support_stiffness_N_m : float or None
        Override: bearing #2 support stiffness [N/m].
    support_damping_N_s_m : float or None
        Override: support damping [N·s/m].
    pivot : dict or None
        Pad pivot model of every bearing (preset).
    masses : list of ChainMassSpec
        Explicit masses (besides the shaft).
    links : list of FilmLinkSpec, SpringLinkSpec or LoaderLinkSpec
        Explicit links (discriminated by ``kind``).
    excitation_node : str
        Node of the harmonic excitation (default the shaft).
    """

    preset: Literal["decamillo-rig"] | None = None
    housing_1_mass_kg: float | None = Field(None, gt=0)
    loader_stiffness_N_m: float | None = Field(None, ge=0)
    housing_2_mass_kg: float | None = Field(None, gt=0)
    support_stiffness_N_m: float | None = Field(None, gt=0)
    support_damping_N_s_m: float | None = Field(None, ge=0)
    pivot: dict | None = Field(None, description="Pad pivot model of every bearing (preset)")

    @field_validator("pivot")
    @classmethod
    def _valid_pivot(cls, value):
        return _checked_pivot(value)
    masses: list[ChainMassSpec] = Field(default_factory=list)
    links: list[ChainLinkSpec] = Field(default_factory=list)
    excitation_node: str = SHAFT

    @model_validator(mode="after")
    def _preset_or_links(self):
        overrides = ("housing_1_mass_kg", "loader_stiffness_N_m", "housing_2_mass_kg",
                     "support_stiffness_N_m", "support_damping_N_s_m")
        if self.preset is None:
            used = [k for k in overrides if getattr(self, k) is not None]
            if used:
                raise ValueError(f"{used[0]} only applies with a preset")
            if not self.links:
                raise ValueError("give a preset or a list of links")
        elif self.masses or self.links:
            raise ValueError("a preset cannot be combined with explicit masses/links")
        return self


def parse_chain_spec(data: dict | ChainSpec | None, source: str = "chain") -> ChainSpec | None:
    """Validate a [chain] table.

    Parameters
    ----------
    data : dict, ChainSpec or None
        The table as read from TOML (a ChainSpec or None is returned as is).
    source : str
        Prefix of the field named in errors.

    Returns
    -------
    ChainSpec or None

    Raises
    ------
    InputError
        Naming ``<source>.<field>`` and the value.
    """
    if data is None or isinstance(data, ChainSpec):
        return data
    try:
        return ChainSpec.model_validate(data)
    except ValidationError as error:
        raise input_error_from_validation(error, source) from None


class RigChainParameters(_Strict):
    """Structural parameters of the rig's axial chain (SI; parameter set
    ``thrustdyn.parameter_sets.rig_chain``, assumptions C1-C6).

    Attributes
    ----------
    housing_1_mass_kg : float
        C1: bearing #1 carrier + piston [kg].
    loader_stiffness_N_m : float
        C2: loader stiffness [N/m] (0 constant force, inf rigid).
    housing_2_mass_kg : float
        C3: bearing #2 carrier [kg].
    support_stiffness_N_m : float
        C4: bearing #2 support stiffness [N/m] (inf rigid).
    support_damping_N_s_m : float
        C5: support damping [N·s/m].
    pivot : dict
        C6: pad pivots (bearing/pivot.make_pivot table).
    """

    housing_1_mass_kg: float = Field(gt=0, description="C1: bearing #1 carrier + piston [kg]")
    loader_stiffness_N_m: float = Field(ge=0, description="C2: 0 constant force, inf rigid [N/m]")
    housing_2_mass_kg: float = Field(gt=0, description="C3: bearing #2 carrier [kg]")
    support_stiffness_N_m: float = Field(gt=0, description="C4: bearing #2 support (inf rigid) [N/m]")
    support_damping_N_s_m: float = Field(ge=0, description="C5: support damping [N·s/m]")
    pivot: dict = Field(description="C6: pad pivots (bearing/pivot.make_pivot table)")

    @property
    def rigid_support(self) -> bool:
        """True when bearing #2's support is rigid (infinite stiffness)."""
        return math.isinf(self.support_stiffness_N_m)

    @property
    def rigid_loader(self) -> bool:
        """True when the loader is rigid (infinite stiffness: the one-mass model)."""
        return math.isinf(self.loader_stiffness_N_m)


def rig_chain_parameters(preset: str = "decamillo-rig", **overrides) -> RigChainParameters:
    """A chain preset's parameters with some fields replaced (None values are ignored).

    Parameters
    ----------
    preset : str
        A key of ``thrustdyn.parameter_sets.rig_chain.CHAIN_PRESETS``.
    **overrides
        Fields of :class:`RigChainParameters` (SI).

    Returns
    -------
    RigChainParameters

    Raises
    ------
    InputError
        Unknown preset (field ``chain.preset``) or invalid value (``chain.<field>``).
    """
    from thrustdyn.parameter_sets.rig_chain import CHAIN_PRESETS

    if preset not in CHAIN_PRESETS:
        raise InputError("chain.preset", preset, f"must be one of {sorted(CHAIN_PRESETS)}")
    data = {k: (dict(v) if k == "pivot" else v) for k, v in CHAIN_PRESETS[preset].items()
            if k != "source"}
    data.update({k: v for k, v in overrides.items() if v is not None})
    try:
        return RigChainParameters.model_validate(data)
    except ValidationError as error:
        raise input_error_from_validation(error, "chain") from None


# -- the case file ------------------------------------------------------------------------------
class OperatingSpec(_Finite):
    """The [operating] table: the operating point shared by every bearing of the case.

    Attributes
    ----------
    speed_rpm : float
        Shaft speed [rpm], > 0.
    inlet_temperature_C : float
        Oil inlet temperature [°C], in (−40, 250).
    static_load_kN : float
        Static axial load [kN], >= 0.
    """

    speed_rpm: float = Field(gt=0, description="Shaft speed [rpm]")
    inlet_temperature_C: float = Field(gt=-40, lt=250, description="Oil inlet temperature [°C]")
    static_load_kN: float = Field(0.0, ge=0, description="Static axial load [kN]")


class BearingEntry(_Finite):
    """The fields every [[bearings]] entry has, whatever its kind; each bearing kind
    (:data:`thrustdyn.case.bearing_kinds.BEARING_KINDS`) declares its entry as a subclass with
    ``kind: Literal["<its name>"]`` and its own fields.

    Attributes
    ----------
    name : str
        Bearing name (referenced by chain links), unique in a case.
    kind : str
        The bearing kind (default :data:`TILTING_PAD`).
    """

    name: str
    kind: str = TILTING_PAD


def _bearing_entry(value: Any, handler):
    """A [[bearings]] table validated by the entry model of its kind (unknown kind: an error at
    ``bearings.<i>.kind`` naming it)."""
    if not isinstance(value, dict):
        return handler(value)
    kind = value.get("kind", TILTING_PAD)
    if not (isinstance(kind, str) and kind in BEARING_KINDS):
        raise ValidationError.from_exception_data("BearingEntry", [{
            "type": PydanticCustomError("bearing_kind", "unknown bearing kind: must be one of "
                                        "{kinds}", {"kinds": sorted(BEARING_KINDS)}),
            "loc": ("kind",), "input": kind}])
    return BEARING_KINDS[kind].entry.model_validate(value)


class BearingSpec(BearingEntry):
    """One installed double-sided tilting-pad bearing (kind :data:`TILTING_PAD`): a named pad
    set and its axial clearance.

    Attributes
    ----------
    name : str
        Bearing name (referenced by chain links).
    kind : {"tilting-pad"}
        The bearing kind.
    parameter_set : str
        Named bearing geometry, e.g. 'decamillo-1'.
    reverse_parameter_set : str or None
        Reverse side geometry if different.
    clearance_um : float
        Total axial float cl [µm], > 0.
    flow_l_min : float or None
        Oil supply of the bearing [l/min], >= 0 (None: flooded pads).
    flow_split_direct : float
        Share of ``flow_l_min`` fed to the direct side (the side a positive static thrust
        loads: the active side), in (0, 1); the reverse side gets the rest. 0.5: equal split.
    lubrication : {"directed", "flooded-housing"}
        How the supply reaches the pads (``thrustdyn.pad.supply``): "directed" (each pad its
        share, starved below the demand; default) or "flooded-housing" (every leading edge
        full, the supply setting the bath temperature). Used only with ``flow_l_min``.
    inlet_layer : {"film-fraction", "uniform-thickness"}
        Radial distribution of a directed supply's oil at a starved leading edge
        (``thrustdyn.pad.supply``, ``OilSupply.inlet_layer``): "uniform-thickness" (a layer
        of uniform content across the pad's width; default, the library's
        ``DEFAULT_INLET_LAYER``) or "film-fraction" (one fill fraction of the local gap at
        every radius). Used only with a directed ``flow_l_min``.
    """

    kind: Literal["tilting-pad"] = TILTING_PAD
    parameter_set: str = Field(description="Named bearing geometry, e.g. 'decamillo-1'")
    reverse_parameter_set: str | None = Field(None, description="Reverse side geometry if different")
    clearance_um: float = Field(gt=0, title="Axial clearance",
                                description="Total axial float cl [µm]")
    flow_l_min: float | None = Field(
        None, ge=0, allow_inf_nan=False, title="Oil supply",
        description="Oil supply of the bearing [l/min], split between its two sides by "
        "flow_split_direct and shared equally over each side's pads, at the [operating] inlet "
        "temperature; omitted: flooded pads")
    flow_split_direct: float = Field(
        EQUAL_SPLIT, gt=0, lt=1, title="Share of the oil supply to the direct side",
        description="Share of flow_l_min fed to the direct (active, thrust-loaded) side; the "
        "reverse side gets 1 − flow_split_direct (0.5: equal split)")
    lubrication: Literal["directed", "flooded-housing"] = Field(
        "directed", title="How the oil reaches the pads",
        description="'directed' (each pad its share of flow_l_min, starved below the demand) "
        "or 'flooded-housing' (every leading edge full, flow_l_min setting the bath "
        "temperature); used only with flow_l_min")
    inlet_layer: Literal["film-fraction", "uniform-thickness"] = Field(
        "uniform-thickness", title="Radial distribution of the oil at a starved leading edge",
        description="'film-fraction' (one fill fraction of the local leading-edge gap at every "
        "radius) or 'uniform-thickness' (a layer of uniform content across the pad's radial "
        "width, the flat gap the oil fills); used only with a directed flow_l_min")

    @field_validator("flow_split_direct")
    @classmethod
    def _split_needs_a_supply(cls, value, info):
        # a split of no supply has no effect; the equal split stays valid without one, as the
        # default every flooded bearing's data holds (Case.model_dump, with_fields)
        if value != EQUAL_SPLIT and "flow_l_min" in info.data and info.data["flow_l_min"] is None:
            raise ValueError(SPLIT_WITHOUT_SUPPLY)
        return value


register_bearing_kind(BearingKind(TILTING_PAD, BearingSpec, tilting_pad_laws))


class RotorSpec(_Finite):
    """Axial rotor: lumped mass and where the static load is applied; the lateral rig rotor's
    unpublished assumptions (``thrustdyn.parameter_sets.rig_rotor``, A4 and A6), whose
    defaults are the parameter set's values.

    Attributes
    ----------
    mass_kg : float
        Axial rotor mass [kg], > 0.
    static_load_mode : {"loader", "shaft"}
        'loader': offset of bearing #1 housing transmits the load through both bearings (the
        rig); 'shaft': thrust applied on the shaft (machines in service).
    journal_calibration : {"whirl-pair", "two-modes"}
        A6 reading of the paper's Table 6: backward/forward whirl of the first bending mode,
        or the first and second bending pairs.
    journal_stiffness_factor : float
        Journal stiffness / its calibrated value (A6) [-], in (0, 100].
    collar_inset_mm : float or None
        Collar centres from each shaft end [mm], in (0, 850) (None: A4).
    """

    mass_kg: float = Field(gt=0, title="Axial rotor mass")
    static_load_mode: Literal["loader", "shaft"] = Field(
        "loader",
        description="'loader': offset of bearing #1 housing transmits the load through both "
        "bearings (the rig); 'shaft': thrust applied on the shaft (machines in service)",
    )
    journal_calibration: Literal["whirl-pair", "two-modes"] = Field(
        "whirl-pair", title="Journal stiffness calibration",
        description="A6 reading of the paper's Table 6: 'whirl-pair' (backward/forward whirl "
        "of the first bending mode) or 'two-modes' (first and second bending pairs)",
    )
    journal_stiffness_factor: float = Field(
        1.0, gt=0, le=100, title="Journal stiffness factor",
        description="Journal stiffness / its calibrated value (A6) [-]")
    collar_inset_mm: float | None = Field(
        None, gt=0, lt=850, title="Collar inset from the shaft ends",
        description="Collar centres from each shaft end [mm] (None: A4)")


class ExcitationSpec(_Finite):
    """Harmonic excitation A0·sin(ωt) on the shaft and the swept frequency band.

    Attributes
    ----------
    amplitude_N : float
        Force amplitude A0 [N], > 0.
    frequency_min_Hz, frequency_max_Hz : float
        Swept excitation frequency band [Hz], > 0.
    harmonics : int
        Harmonic order H of the harmonic balance, 1 to 40.
    """

    amplitude_N: float = Field(gt=0, title="Excitation amplitude")
    frequency_min_Hz: float = Field(gt=0, title="Lowest excitation frequency")
    frequency_max_Hz: float = Field(gt=0, title="Highest excitation frequency")
    harmonics: int = Field(7, ge=1, le=40, description="Harmonic order H")


class Case(_Strict):
    """The content of a case file (the one meaning of "case" in thrustdyn).

    Attributes
    ----------
    name : str
        Case name.
    description : str
        Free text.
    lubricant : str
        Named lubricant (default "ISO VG32").
    operating : OperatingSpec
        The [operating] table.
    bearings : list of BearingEntry
        The [[bearings]] entries (at least one; each validated by the entry model of its
        ``kind``, :class:`BearingSpec` for tilting pads).
    rotor : RotorSpec
        The [rotor] table.
    excitation : ExcitationSpec
        The [excitation] table.
    pad_solver : dict
        Pad solver options.
    chain : ChainSpec or None
        Axial chain (housings, supports, loader); None: no [chain] table.
    studies : dict
        Named study settings.
    """

    name: str
    description: str = ""
    lubricant: str = Field("ISO VG32", description="Named lubricant")
    operating: OperatingSpec
    bearings: list[SerializeAsAny[Annotated[BearingEntry, WrapValidator(_bearing_entry)]]] = Field(
        min_length=1)
    rotor: RotorSpec
    excitation: ExcitationSpec
    pad_solver: dict[str, Any] = Field(default_factory=dict, description="Pad solver options")
    chain: ChainSpec | None = Field(None, description="Axial chain (housings, supports, loader)")
    studies: dict[str, Any] = Field(default_factory=dict, description="Named study settings")

    def with_fields(self, changes: Mapping[str, Any], source: str | None = None) -> Case:
        """The case with some fields set, validated once, exactly as a case file (a value the
        case file refuses is refused here with the same reason).

        Parameters
        ----------
        changes : mapping
            Dotted case field name -> value, applied in order (names as in study files,
            :mod:`thrustdyn.case.fields`): ``{"operating.inlet_temperature_C": 60.0,
            "bearings.bearing-2.clearance_um": 600.0}``; ``bearings.<field>`` sets the field of
            every bearing, ``bearings.<index or name>.<field>`` that of one. None sets a field
            to None (e.g. ``bearings.flow_l_min``: flooded pads).
        source : str, optional
            Where the changes come from: the prefix of the field of errors (default
            ``"<name> (changed <fields>)"``).

        Returns
        -------
        Case
            A new case (this one when ``changes`` is empty).

        Raises
        ------
        InputError
            An unknown field (naming it), a value of the wrong type or refused by the schema
            (naming ``<source>: <field>`` and the value).

        Examples
        --------
        >>> case = load_case("decamillo-rig").with_fields(
        ...     {"operating.inlet_temperature_C": 60.0, "bearings.bearing-2.clearance_um": 600.0})
        >>> case.operating.inlet_temperature_C, [b.clearance_um for b in case.bearings]
        (60.0, [260.0, 600.0])
        """
        from thrustdyn.case.fields import set_fields

        if not changes:
            return self
        label = f"{self.name} (changed {', '.join(changes)})" if source is None else source
        return parse_case(set_fields(self.model_dump(), dict(changes), label), label)


def parse_case(data: dict[str, Any], source: str = "case") -> Case:
    """Validate a case from a dictionary (as read from TOML).

    Named oil and bearing sets must exist and [pad_solver] must be valid when the case is
    read (not at the first solve).

    Parameters
    ----------
    data : dict
        The case tables.
    source : str
        The file or built-in name, the prefix of the field in errors (``"<source>: <field>"``).

    Returns
    -------
    Case

    Raises
    ------
    InputError
        Naming ``<source>: <field>`` and the value (also two [[bearings]] entries of one name,
        field ``bearings.<i>.name``).
    """
    try:
        case = Case.model_validate(data)
    except ValidationError as error:
        bad = input_error_from_validation(error)
        raise InputError(f"{source}: {bad.field}", bad.value, bad.reason) from None
    if case.excitation.frequency_max_Hz <= case.excitation.frequency_min_Hz:
        raise InputError(
            f"{source}: excitation.frequency_max_Hz",
            case.excitation.frequency_max_Hz,
            f"must exceed frequency_min_Hz = {case.excitation.frequency_min_Hz}",
        )
    names = [b.name for b in case.bearings]
    for i, name in enumerate(names):
        if name in names[:i]:
            raise InputError(f"{source}: bearings.{i}.name", name,
                             f"duplicate bearing name (bearings.{names.index(name)} has it): "
                             "each [[bearings]] entry needs its own name")
    _check_names_and_pad_options(case, source)
    return case


def _check_names_and_pad_options(case: Case, source: str) -> None:
    from thrustdyn.parameter_sets import bearing_parameters, lubricant_parameters

    def named(field, fn, value):
        try:
            fn(value)
        except InputError as error:
            raise InputError(f"{source}: {field}", value, error.reason) from None

    named("lubricant", lubricant_parameters, case.lubricant)
    for i, b in enumerate(case.bearings):
        if not isinstance(b, BearingSpec):
            continue
        named(f"bearings.{i}.parameter_set", bearing_parameters, b.parameter_set)
        if b.reverse_parameter_set is not None:
            named(f"bearings.{i}.reverse_parameter_set", bearing_parameters,
                  b.reverse_parameter_set)
    try:
        pad_solver_options(case)
    except InputError as error:
        raise InputError(f"{source}: {error.field}", error.value, error.reason) from None


def load_case(path_or_name: str | Path) -> Case:
    """Read a case from a TOML file, or a built-in case by name.

    Parameters
    ----------
    path_or_name : str or Path
        A TOML file, or one of :data:`BUILTIN_CASES`.

    Returns
    -------
    Case

    Raises
    ------
    InputError
        No such file, a file that cannot be read or is not UTF-8 text (field ``case``),
        invalid TOML, or an invalid table (see parse_case).
    """
    name = str(path_or_name)
    if name in BUILTIN_CASES:
        text = resources.files("thrustdyn.case").joinpath("builtin", f"{name}.toml").read_text()
        source = name
    else:
        path = Path(name)
        if not path.is_file():
            raise InputError(
                "case", name, f"no such file, and not a built-in case {list(BUILTIN_CASES)}"
            )
        try:
            text = path.read_bytes().decode("utf-8")
        except UnicodeDecodeError as error:
            raise InputError("case", name, f"not UTF-8 text (byte {error.start}: "
                             f"{error.reason})") from None
        except OSError as error:
            raise InputError("case", name, f"cannot be read: {error.strerror}") from None
        source = str(path)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise InputError("case", source, f"not valid TOML: {error}") from None
    return parse_case(data, source)


def case_with_flow(case: Case, flow_l_min: float | None,
                   flow_split_direct: float | None = None,
                   lubrication: str | None = None, inlet_layer: str | None = None) -> Case:
    """The case with every bearing's oil supply (its split, its arrangement, its inlet layer)
    set (the CLI's ``--flow-l-min``, ``--flow-split-direct``, ``--lubrication``,
    ``--inlet-layer``).

    Parameters
    ----------
    case : Case
        A case.
    flow_l_min : float or None
        Oil supply of each bearing [l/min] (>= 0, finite; split between its sides by its
        ``flow_split_direct``); None: the case's.
    flow_split_direct : float or None
        Share of each bearing's flow fed to its direct side, in (0, 1); None: the case's.
    lubrication : {"directed", "flooded-housing"} or None
        How every bearing's supply reaches its pads; None: the case's.
    inlet_layer : {"uniform-thickness", "film-fraction"} or None
        Every bearing's inlet layer of a directed supply (``thrustdyn.pad.supply``); None:
        the case's.

    Returns
    -------
    Case

    Raises
    ------
    InputError
        A negative or non-finite flow (field ``bearings.<i>.flow_l_min``), a split outside
        (0, 1) (``bearings.<i>.flow_split_direct``), a split without a supply (neither
        ``flow_l_min`` nor the bearing's: ``--flow-split-direct``), an unknown arrangement
        (``--lubrication``) or inlet layer (``--inlet-layer``).
    """
    from thrustdyn.pad.supply import INLET_LAYERS, LUBRICATIONS

    if lubrication is not None and lubrication not in LUBRICATIONS:
        raise InputError("--lubrication", lubrication, f"unknown arrangement; one of {LUBRICATIONS}")
    if inlet_layer is not None and inlet_layer not in INLET_LAYERS:
        raise InputError("--inlet-layer", inlet_layer, f"unknown inlet layer; one of {INLET_LAYERS}")
    changes = {"bearings.flow_l_min": flow_l_min, "bearings.flow_split_direct": flow_split_direct,
               "bearings.lubrication": lubrication, "bearings.inlet_layer": inlet_layer}
    changes = {field: value for field, value in changes.items() if value is not None}
    label = [] if flow_l_min is None else [f"{flow_l_min:g} l/min per bearing"]
    label += [] if flow_split_direct is None else [f"{flow_split_direct:g} of it to the direct side"]
    label += [] if lubrication is None else [lubrication]
    label += [] if inlet_layer is None else [f"{inlet_layer} inlet layer"]
    flooded = [b.name for b in case.bearings if getattr(b, "flow_l_min", None) is None]
    if flow_split_direct is not None and flow_l_min is None and flooded:
        raise InputError("--flow-split-direct", flow_split_direct,
                         SPLIT_WITHOUT_SUPPLY.replace("flow_l_min", "--flow-l-min")
                         + f" ({', '.join(flooded)} of {case.name} have no supply)")
    return case.with_fields(changes, f"{case.name} at {', '.join(label)}")
