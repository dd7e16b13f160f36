"""Sector pad and bearing-side geometry as validated data."""

from __future__ import annotations

from pydantic import Field, model_validator

from thrustdyn.lubricant.oil import _Validated
from thrustdyn.units import deg_to_rad, mm_to_m


class PadGeometry(_Validated):
    """One side of a tilting-pad thrust bearing: n_pads equal sector pads.

    θ runs from the leading edge (0) to the trailing edge (β = pad angle) in the direction of
    collar rotation; the pivot sits at θ_p = pivot_offset·β and r_p = R_i + f_r·(R_o − R_i).

    Parameters
    ----------
    name : str
        Name of the pad set.
    n_pads : int
        Number of pads N (1 to 64), N·β < 360°.
    inner_radius_m, outer_radius_m : float
        R_i < R_o [m].
    pad_angle_deg : float
        Pad angle β [°].
    pivot_offset : float
        θ_p/β [-], from the leading edge (default 0.6).
    pivot_radial_fraction : float
        (r_p − R_i)/(R_o − R_i) [-] (default 0.5, mid-radius).
    pad_inertia_kg_m2 : float, optional
        Pad rotary inertia J about the pivot [kg·m²] (needed for ω > 0 in the reduced
        coefficients).
    lubrication : str
        Feeding: LEG (leading-edge groove) or flooded.
    source : str
        Where the data come from.

    Raises
    ------
    InputError
        On a value out of range, R_i >= R_o, or pads that do not fit on the circle.
    """

    name: str = "pad"
    n_pads: int = Field(ge=1, le=64)
    inner_radius_m: float = Field(gt=0.0)
    outer_radius_m: float = Field(gt=0.0)
    pad_angle_deg: float = Field(gt=0.0, lt=360.0)
    pivot_offset: float = Field(0.6, gt=0.0, lt=1.0, description="θ_p/β, from the leading edge")
    pivot_radial_fraction: float = Field(
        0.5, gt=0.0, lt=1.0, description="(r_p − R_i)/(R_o − R_i); 0.5 = mid-radius"
    )
    pad_inertia_kg_m2: float | None = Field(None, gt=0.0, description="J_pad about the pivot")
    lubrication: str = Field("LEG", description="Feeding: LEG (leading-edge groove) or flooded")
    source: str = ""

    @model_validator(mode="after")
    def _check(self):
        if self.inner_radius_m >= self.outer_radius_m:
            raise ValueError(
                f"inner_radius_m = {self.inner_radius_m} must be below "
                f"outer_radius_m = {self.outer_radius_m}"
            )
        if self.n_pads * self.pad_angle_deg >= 360.0:
            raise ValueError(
                f"{self.n_pads} pads of {self.pad_angle_deg}° do not fit on a circle "
                f"({self.n_pads * self.pad_angle_deg:.2f}° >= 360°)"
            )
        return self

    @classmethod
    def from_diameters_mm(cls, *, outer_diameter_mm: float, inner_diameter_mm: float, **kw):
        """Build from outer and inner diameters in mm (catalogue form).

        Parameters
        ----------
        outer_diameter_mm, inner_diameter_mm : float
            Pad outer and inner diameters [mm].
        **kw
            The other fields of :class:`PadGeometry`.

        Returns
        -------
        PadGeometry
        """
        return cls(inner_radius_m=0.5 * mm_to_m(inner_diameter_mm),
                   outer_radius_m=0.5 * mm_to_m(outer_diameter_mm), **kw)

    @property
    def pad_angle_rad(self) -> float:
        """Pad angle β [rad]."""
        return deg_to_rad(self.pad_angle_deg)

    @property
    def pivot_theta_rad(self) -> float:
        """Pivot angle θ_p = pivot_offset·β [rad] from the leading edge."""
        return self.pivot_offset * self.pad_angle_rad

    @property
    def pivot_radius_m(self) -> float:
        """Pivot radius r_p = R_i + f_r·(R_o − R_i) [m]."""
        return self.inner_radius_m + self.pivot_radial_fraction * self.radial_width_m

    @property
    def radial_width_m(self) -> float:
        """Radial width R_o − R_i [m]."""
        return self.outer_radius_m - self.inner_radius_m

    @property
    def mean_radius_m(self) -> float:
        """Mean radius (R_o + R_i)/2 [m]."""
        return 0.5 * (self.outer_radius_m + self.inner_radius_m)

    @property
    def pad_area_m2(self) -> float:
        """Pad area A = β(R_o² − R_i²)/2 [m²]."""
        return 0.5 * self.pad_angle_rad * (self.outer_radius_m**2 - self.inner_radius_m**2)

    @property
    def pad_size_m(self) -> float:
        """Reference length of a pad, max(R_o − R_i, r_mean·β) [m] (scales the tilt unknowns)."""
        return max(self.radial_width_m, self.mean_radius_m * self.pad_angle_rad)
