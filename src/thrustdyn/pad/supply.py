"""Oil supply of a pad: the flow the groove delivers, shared over the pads it feeds.

How the oil reaches the pads (``OilSupply.lubrication``, the user states it):

- "directed" (leading-edge grooves or spray bars, drained housing): each pad gets its share
  of the supply plus the carry-over; the film starves where that is below what the wedge
  draws (below).
- "flooded-housing" (the pads in a bath behind a throttled drain): every leading edge is full
  whatever the supply; the supply sets the bath temperature the pads draw from
  (``pad/housing.py``, the housing's steady energy balance).

A flooded pad takes at its leading edge the flow its wedge draws (the flooded demand). A real
bearing is fed a finite flow: when the oil reaching a pad's leading edge is less than that
demand, the inlet is starved and the film starts at a meniscus downstream of the leading edge
(``pad/cavitation.py``). The oil reaching the leading edge is the fresh supply per pad plus
the hot oil carried over from the previous pad.

Assumption on the carry-over (stated, and the same one the flooded model makes): the hot oil
carried over is the fraction κ = ``PadSolverOptions.carry_over`` of the oil entering the film,
both flooded and starved, in both arrangements. Its default is κ = 0 for both: the inlet
condition of the reference model (Dassi, Chatterton & Pennacchi take the film's inlet at the
supply temperature); in a flooded housing κ is the share of a pad's hot outflow entering the
next film before it mixes with the bath, with a directed supply the share of the film's inflow
that is hot oil carried past the groove. Real pads carry hot oil over (Ettles' carry-over
model, Proc. IMechE 184, 1969-70, measures it; leading-edge grooves are designed to lower it):
give κ when it is known (``--carry-over``). The oil available at a starved leading edge is then
Q_avail = Q_supply/(1 − κ) (supply plus carry-over κ·Q_avail), and its energy balance
ρc_p Q_avail T_LE = ρc_p (Q_supply T_supply + κ Q_avail T_trailing) gives the flooded model's
T_LE = T_supply + κ (T_trailing − T_supply) in both regimes (no jump at the onset of
starvation). The supply temperature is the solve's ``inlet_temperature_K``.

Inlet layer (``OilSupply.inlet_layer``): the radial distribution of the oil a directed supply
brings to a starved leading edge. The supply sets the flow Q_avail reaching a pad; how that oil
is spread over the pad's radial width is a separate physical statement:

- "uniform-thickness" (the default, ``DEFAULT_INLET_LAYER``): the collar carries a layer of
  uniform content across the pad's width,
  the flat gap the oil fills, h_in = h_sat = 2Q_avail/(Ω r_m B). Each radius of the leading
  edge takes at most that layer (``pad/cavitation.py``): where the pad's gap is wider the row
  starves and its film starts at a meniscus, where it is narrower the row is full and rejects
  the rest. The layer is laid by the groove or spray bar upstream of the pad, so it does not
  depend on the pad's own gap; this is the inlet layer of the starvation literature (a layer
  of given thickness ahead of the film: Chevalier, Lubrecht, Cann, Colin & Dalmaz, "Film
  thickness in starved EHL point contacts", J. Tribol. 120 (1998) 126-133; Damiens, Venner,
  Cann & Lubrecht, "Starved lubrication of elliptical EHD contacts", J. Tribol. 126 (2004)
  105-111, for layers that vary across the track). A directed supply's radial location
  changes a pad's load capacity markedly (J. Lubr. Technol. 103 (1981) 355, a flat sector pad
  with free wetted boundaries): the layer's distribution is part of the model, not a detail.
- "film-fraction" (the model before the layer was built): one fill fraction θ_in
  of the local leading-edge gap at every radius, i.e. a layer proportional to the pad's own gap
  there. No supply knows the pad's gap, so this is a modelling convenience; it coincides with
  the uniform layer where the leading-edge gap is uniform in r and the meniscus lies inside the
  pad (tests/pad/test_inlet_layer.py). With a mid-radius pivot it ends the starved branch at a
  fold at a finite load (README "Oil supply"); the uniform layer's branch runs to zero load at
  h_sat.

Assumption of the default (stated): a directed supply lays a uniform-thickness layer. A
directed supply (leading-edge groove, spray bar) delivers its oil upstream of the film,
from a groove that runs across the pad's radial width; the collar carries that oil to the
leading edge before the pad's gap can act on it, so the layer's content does not follow the
pad's own leading-edge gap (which the film-fraction inlet assumes). With the groove's own
radial distribution unknown (feed holes, centrifugal spreading), the uniform layer is the
one that assumes nothing more: the starvation literature's layer of given thickness ahead of
the film (Chevalier et al. 1998; Damiens et al. 2004, above). The rig case states the same
choice for its directed alternative (``parameter_sets.rig_supply`` R6). Every path that builds
a directed supply without naming a layer (``OilSupply``, ``case.build_bearing``, a case's
``[[bearings]]``, the CLI's ``--inlet-layer``, the rig stages) takes this default, so the
commands that take a bearing by name, the case commands and the main job's stages use one
inlet. "film-fraction" stays available for comparison.

A flooded housing has no inlet layer (every leading edge full): the choice does not apply there
and its results do not depend on it. The fill lag (``pad.dynamics.pad_fill_lag``) is built for
both layers: the film-fraction inlet's void lags (``FillLag``); a uniform layer arriving from a
steady supply does not change with the pad's motion, and what lags there is the oil crossing
the starved inlet strip to the meniscus (``InletStripLag``).

Carry-over per arrangement (a documented input, ``PadSolverOptions.carry_over``, not a default
taken from a correlation):

=================  =====  ==============================================================
arrangement        κ      source
=================  =====  ==============================================================
flooded-housing    0      reference model (film inlet at the bath/supply temperature);
                          measured κ > 0: Ettles, "Hot oil carry-over in thrust bearings",
                          Proc. IMechE 184 (3L), 1969-70; Heshmat & Pinkus, "Mixing inlet
                          temperatures in hydrodynamic bearings", J. Tribol. 108 (1986)
                          231-248 (measured groove mixing, empirical thrust-bearing
                          correlation); Vohr, "Prediction of the operating temperature of
                          thrust bearings", J. Lubr. Technol. 103 (1981) 97-106
directed           0      reference model (LEG grooves "introducing a flow of colder oil",
                          paper section 3.1); leading-edge grooves and spray bars lower the
                          carry-over against a flooded bath (Mikula & Gregory, "A comparison
                          of tilting pad thrust bearing lubricant supply methods", J. Lubr.
                          Technol. 105 (1983) 39-47; Bielec & Leopard, "Tilting pad thrust
                          bearings: factors affecting performance and improvements with
                          directed lubrication", Proc. IMechE 184 (3L), 1969-70)
=================  =====  ==============================================================

κ = 0 keeps the paper's model (and every result computed with it); the literature's κ depends
on the groove, speed and flows through its correlations, so a user who has one for their
bearing gives it. Both effects of a large κ on a starved pad (tests/pad/test_carry_over.py,
README "Oil supply"): more oil reaches the leading edge, Q_avail = Q/(1 − κ), so the film comes
back towards the flooded one; and the inlet is hotter, T_LE = T_s + κ (T_te − T_s), so the
viscosity falls and the film thins. Bearing #2, 135 l/min to a side, 40 kN on it, 14000 rpm,
55 °C (11 × 15 grid): isothermal pivot film 55.3 / 77.1 / 122.5 µm at κ = 0 / 0.3 / 0.6 (the
first effect alone; flooded 138.9 µm).
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from thrustdyn.errors import InputError
from thrustdyn.lubricant.oil import _Validated


STARVED_END_RTOL = 1e-2
"""The end of a starved branch followed down in the load is located to this relative load:
between the last load with a starved equilibrium and the first without one, a geometric
bisection in load until their ratio is below 1 + STARVED_END_RTOL (the pad command's "ends at"
load and the bearing tables' end node, ``bearing.side_curve``). Without it the end would be
wherever the load sequence stopped, up to one load step short of it. (Defined here, beside the
supply, not in the solver: a cached command on a directed supply reads it for its tables'
cache key without importing the solver and scipy.)"""

INLET_LAYERS = ("film-fraction", "uniform-thickness")
"""The radial distributions of a directed supply's oil at a starved leading edge
(``OilSupply.inlet_layer``)."""

DEFAULT_INLET_LAYER = "uniform-thickness"
"""The inlet layer a directed supply takes unless told otherwise (the library's, the CLI's and a
case's ``[[bearings]] inlet_layer`` default; module docstring "Inlet layer": the assumption it
states)."""

LUBRICATIONS = ("directed", "flooded-housing")
"""The arrangements by which the oil reaches the pads (``OilSupply.lubrication``)."""


class OilSupply(_Validated):
    """Fresh oil fed to the pads of one bearing side.

    Parameters
    ----------
    flow_m3_s : float
        Supply flow [m³/s], >= 0 and finite (``thrustdyn.units.l_min_to_m3_s`` converts from
        l/min). Its temperature is the solve's ``inlet_temperature_K``.
    per : {"pad", "side"}
        "pad": the flow of each pad; "side": the flow of the bearing side, shared equally over
        its ``n_pads`` pads (a double-sided bearing gives each side its own OilSupply, or
        splits the bearing's flow between them).
    lubrication : {"directed", "flooded-housing"}
        How the oil reaches the pads (module docstring); default "directed".
    housing_heat_loss_W : float
        Heat a flooded housing loses to its surroundings [W], >= 0 (default 0).
    inlet_layer : {"film-fraction", "uniform-thickness"}
        Radial distribution of the oil reaching a starved leading edge (directed supply
        only; module docstring "Inlet layer"): "uniform-thickness" (default,
        ``DEFAULT_INLET_LAYER``), a layer of uniform content across the pad's radial width (the
        flat gap the oil fills, h_sat), or "film-fraction", one film fraction of the local
        leading-edge gap at every radius.
    """

    flow_m3_s: float = Field(..., ge=0.0, allow_inf_nan=False,
                             description="Supply flow [m³/s] of a pad or of a bearing side")
    per: Literal["pad", "side"] = Field("pad", description="What flow_m3_s feeds")
    lubrication: Literal["directed", "flooded-housing"] = Field(
        "directed", description="How the oil reaches the pads: 'directed' (each pad its share "
        "plus the carry-over; starved below the demand) or 'flooded-housing' (every leading "
        "edge full; the supply sets the bath temperature, pad/housing.py)")
    housing_heat_loss_W: float = Field(
        0.0, ge=0.0, allow_inf_nan=False, description="Heat the flooded housing loses to its "
        "surroundings [W] (0: insulated); only with lubrication='flooded-housing'")

    inlet_layer: Literal["film-fraction", "uniform-thickness"] = Field(
        DEFAULT_INLET_LAYER, description="Radial distribution of the oil reaching a starved "
        "leading edge: 'film-fraction' (one fill fraction of the local gap at every radius) or "
        "'uniform-thickness' (a layer of uniform content, the flat gap h_sat the oil fills); "
        "only with lubrication='directed'")

    @property
    def directed(self) -> bool:
        """True when the pads take only their share (they may starve); False in a flooded
        housing (always full)."""
        return self.lubrication == "directed"

    def flow_per_pad_m3_s(self, n_pads: int) -> float:
        """Fresh oil flow of one pad [m³/s]: flow_m3_s, or flow_m3_s/n_pads for a side."""
        return self.flow_m3_s if self.per == "pad" else self.flow_m3_s / n_pads

    def available_per_pad_m3_s(self, n_pads: int, carry_over: float) -> float:
        """Oil reaching one pad's leading edge [m³/s]: Q_supply/(1 − κ) (module docstring)."""
        return self.flow_per_pad_m3_s(n_pads) / (1.0 - carry_over)


def as_supply(value) -> OilSupply | None:
    """The supply argument of the pad solves as an OilSupply (or None, flooded).

    Parameters
    ----------
    value : None, OilSupply or dict
        None (flooded), an OilSupply, or a dict of its fields.

    Returns
    -------
    OilSupply or None

    Raises
    ------
    InputError
        For any other type, or bad fields.
    """
    if value is None or isinstance(value, OilSupply):
        return value
    if isinstance(value, dict):
        return OilSupply(**value)
    raise InputError("supply", type(value).__name__, "must be None (flooded) or an OilSupply")
