"""How the oil reaches the pads of the DeCamillo rig's bearings: the stated arrangement per
bearing (``[[bearings]] lubrication`` of the built-in cases), what the reference paper says, and
what is assumed where it is silent.

What the reference paper (Dassi, Chatterton & Pennacchi) says about the supply, quoted:

- section 2.2: "The thrust bearings tested in the test rig in [6] were conventional flooded
  designs Tilting Pad Thrust Bearing (TPTB)."; "Bearing 1 features a 6-pad TPTB with a 60 %
  offset pivot and LEG lubrication"; Table 3: "Lubrication type LEG LEG".
- section 3.1: "Given that the bearings under consideration are of the leading-edge-groove (LEG)
  type, each pad features a groove at the leading edge, introducing a flow of colder oil."; the
  model assumes "complete oil wedge filling" and ignores "the incomplete filling of the wedge".
- section 5.3: "both an increase in lubricant flow rate and a reduction in inlet oil temperature
  have similar effects"; "DeCamillo changed and measured the coolant flow rate in the thrust
  bearing rather than the inlet temperature".
- section 2.1: "oil flow capacities, up to 270 l/min"; section 5.2: SSV "for an oil flow rate of
  44gpm" (166.6 l/min).

R1: stated arrangement: both bearings run in a **flooded housing** (``"flooded-housing"``):
the paper calls them "conventional flooded designs", its films are full at every leading edge,
and it treats the flow as a coolant (more flow acts like colder oil), which is what a flooded
housing does (``thrustdyn.pad.housing``: the supply sets the bath temperature) and not what a
directed supply does (there, less flow starves the films). The leading-edge grooves are read as
the way the fresh oil enters the bath at each pad's leading edge, not as a directed supply into
a drained housing.

Assumed where the paper is silent:

- R2: drains and seals are not described: each side of a bearing is one well-mixed chamber fed
  its share of the bearing's supply (half: ``flow_split_direct`` 0.5) and drained at the bath
  temperature (``thrustdyn.pad.housing``).
- R3: the housings' heat loss is not given: insulated, ``housing_heat_loss_W`` = 0 (the bath
  is then as hot as the supply allows; any loss cools it).
- R4: the hot-oil carry-over is not given: κ = 0 (``PadSolverOptions.carry_over``), the
  reference model's inlet at the supply (bath) temperature; see ``thrustdyn.pad.supply``.
- R5: the supply per bearing is the experiment's control (``flow_l_min``, not in the case by
  default): without it the pads are flooded at the case's inlet temperature, the paper's model,
  whatever the arrangement.

- R6: the directed alternative's inlet layer (``[[bearings]] inlet_layer``,
  ``OilSupply.inlet_layer``): the paper does not describe a starved inlet (its model fills the
  wedge). Its LEG grooves run across each pad's radial width at the leading edge, so the oil a
  starved pad receives is laid across that width by the groove upstream of the film, not in
  proportion to the pad's own gap: ``"uniform-thickness"`` (a layer of uniform content, the
  flat gap the supply fills; ``thrustdyn.pad.supply`` "Inlet layer", with its sources). The
  groove's own distribution (its feed holes, centrifugal spreading) is not given, so no
  radially varying layer is assumed. The library's default is the same layer
  (``thrustdyn.pad.DEFAULT_INLET_LAYER``, for the same reason), so the rig's directed
  alternative, the commands that build a bearing by name and the main job's stages use one
  inlet. In the stated flooded housings (R1) there is no inlet layer and R6 has no effect.

Consequence: with no ``flow_l_min`` the arrangement has no effect (the main job's Table 4
results); with one (``--flow-l-min``, the flow sweep) the pads stay full and the supply sets the
bath temperature. The directed arrangement stays available (``lubrication = "directed"``) to
study the starved alternative.
"""

from __future__ import annotations

from typing import Mapping

from thrustdyn.parameter_sets._frozen import frozen

RIG_SUPPLY_SOURCE = ("Dassi, Chatterton & Pennacchi, section 2.2 ('conventional flooded designs', "
                     "LEG lubrication) and sections 3.1, 5.3; drains, seals, heat loss and "
                     "carry-over assumed (R2-R4); the directed alternative's inlet layer assumed (R6)")

RIG_LUBRICATION: Mapping[str, str] = frozen({
    "bearing-1": "flooded-housing",
    "bearing-2": "flooded-housing",
})
"""The rig's bearings (case names) -> their stated arrangement (R1)."""

RIG_INLET_LAYER: Mapping[str, str] = frozen({
    "bearing-1": "uniform-thickness",
    "bearing-2": "uniform-thickness",
})
"""The rig's bearings (case names) -> the inlet layer of their directed alternative (R6)."""
