"""What Table 1 of seed 001 leaves out, derived from the string, the hole and the mud (SI).

Bodies: 1 = drill string between the neutral point A and the stabilizer on top of the BHA,
2 = the BHA (length l2) down to the bit B. Each is lumped into one mass point.

Derivations (each used in :mod:`drillstring.lumped.equations`):

* Buoyancy factor ``beta = 1 - rho_f/rho``; buoyed weight per metre ``w_i = rho A_i g beta``.
* Neutral point from the WOB: below A the axial force is compressive and zero at A, so the
  axial buoyed weight of what lies below A carries the bit: ``WOB = (w1 l1 + w2 l2) cos(alpha)``,
  hence ``l1 = (WOB - w2 l2 cos alpha) / (w1 cos alpha)``. The same balance holds in the
  equations: the static bit force equals the WOB.
* Masses ``m_i = rho A_i l_i``; lateral inertia adds the mud in the bore, ``rho_f pi d_i^2/4 l_i``,
  and the potential-flow added mass of the annulus, ``C_a rho_f pi D_i^2/4 l_i`` (a cylinder
  moving sideways in fluid). Axial and torsional inertia get no fluid mass.
* Polar mass moments ``J_i = rho I_p,i l_i`` (``I_p = pi (D^4 - d^4)/32``). The string above A
  is the paper's massless torsional spring; its inertia is not lost but lumped onto body 1 by
  Rayleigh's rule for a uniform shaft fixed at the top drive: ``+ rho I_p,1 L_up / 3``.
* Torsional springs: the mass point of body 1 lies a fraction ``eps1 = ld2/l1`` of l1 below A,
  so ``k_t = G I_p,1 / (L_up + eps1 l1)`` (top drive to body 1) and
  ``k_r1 = G I_p,1 / ((1 - eps1) l1)`` (body 1 to the torsionally rigid BHA), ``L_up`` being
  ``bit_depth - l2 - l1``. Axial spring ``k_z = E A_1 / ((1 - eps1) l1)``.
* Lateral springs of eqs. 7/8: a simply supported span of length l with a point load a from one
  end and b = l - a from the other has stiffness ``3 E I l / (a^2 b^2)`` (48 EI/l^3 at mid span):
  body 1 spans A-stabilizer, body 2 spans bit-stabilizer. Axial compression would soften them;
  they are orders of magnitude below the lateral weight anyway (see the example README).
* Fluid drag (Morison): ``F = -1/2 rho_f C_d D_i l_i |v| v``; ``c_drag,i = 1/2 rho_f C_d D_i l_i``
  (N s^2/m^2). This replaces the paper's linear ``c_l1, c_l2`` of eq. 10, which Table 1 never gives.
* Contact radii (lever arm of wall friction): the hole radius is the bit radius R, so body i
  touches the wall with radius ``R - s_i``.
* Torsional damping: Table 1's ``c = 0.0378 N s/rad`` has the unit of a torsional damping per
  metre of string (N m s/rad per m); the paper's dampers of eq. 10 are taken as that times the
  length they stand for: ``c_t = c L_up``, ``c_td = c l1``. (Read literally as N m s/rad the
  dampers would be ~1e-4 of critical and no torsional transient would ever settle.)
* Damping not in Table 1, as ratios of critical: wall contact ``c_w = 2 zeta_w sqrt(k_w M_i)``;
  axial ``c_z = 2 zeta_z sqrt(k_z m1)`` (the spring k_z carries body 1, the
  heavy one, on the bit: this is the damping of the first axial mode).
"""
from __future__ import annotations

import dataclasses
import logging
import math

from .params import LumpedParameters

__all__ = ["Derived", "derive"]

log = logging.getLogger(__name__)


@dataclasses.dataclass(frozen=True)
class Derived:
    """Lumped constants of the two bodies (SI). Suffix 1: string below the neutral point; 2: BHA."""

    buoyancy: float          # 1 - rho_f/rho (-)
    l1: float                # length of string between neutral point and BHA (m)
    l2: float                # BHA length (m)
    upper_length: float      # string above the neutral point (m)
    m1: float                # structural mass (kg)
    m2: float
    lateral_mass1: float     # m + bore mud + added mass (kg)
    lateral_mass2: float
    J1: float                # polar mass moment incl. Rayleigh share of the upper string (kg m^2)
    J2: float
    k_t: float               # top drive - body 1 torsional stiffness (N m/rad)
    k_r1: float              # body 1 - BHA torsional stiffness (N m/rad)
    k_z: float               # axial stiffness body 1 - body 2 (N/m)
    c_z: float               # axial damping (N s/m)
    c_t: float               # top drive - body 1 torsional damping (N m s/rad)
    c_td: float              # body 1 - BHA torsional damping (N m s/rad)
    k_l1: float              # lateral stiffness of body 1 span (N/m)
    k_l2: float              # lateral stiffness of body 2 span (N/m)
    c_drag1: float           # Morison drag constant (N s^2/m^2)
    c_drag2: float
    c_wall1: float           # wall contact damping (N s/m)
    c_wall2: float
    contact_radius1: float   # R - s1 (m)
    contact_radius2: float   # R - s2 (m)
    weight_axial: float      # buoyed axial weight below A = static WOB (N)

    def as_dict(self) -> dict[str, float]:
        return dataclasses.asdict(self)


def _span_stiffness(E: float, inertia: float, length: float, frac: float) -> float:
    """Simply supported span, point load at ``frac * length`` from one end: 3 E I l/(a^2 b^2) (N/m)."""
    a = frac * length
    b = length - a
    return 3.0 * E * inertia * length / (a * a * b * b)


def derive(p: LumpedParameters) -> Derived:
    """Derive the lumped constants of :class:`Derived` from ``p`` (see the module docstring)."""
    p.check_neutral_point()
    beta = 1.0 - p.mud_density / p.steel_density
    a1 = math.pi / 4 * (p.string_od**2 - p.string_id**2)
    a2 = math.pi / 4 * (p.bha_od**2 - p.bha_id**2)
    ip1 = math.pi / 32 * (p.string_od**4 - p.string_id**4)
    ip2 = math.pi / 32 * (p.bha_od**4 - p.bha_id**4)
    i1, i2 = ip1 / 2, ip2 / 2
    ca = math.cos(p.inclination)
    w1 = p.steel_density * a1 * p.gravity * beta
    w2 = p.steel_density * a2 * p.gravity * beta
    l2 = p.bha_length
    l1 = (p.wob - w2 * l2 * ca) / (w1 * ca)
    upper = p.bit_depth - l1 - l2
    m1 = p.steel_density * a1 * l1
    m2 = p.steel_density * a2 * l2

    def fluid_mass(od: float, bore: float, length: float) -> float:
        return p.mud_density * math.pi / 4 * (p.added_mass_coefficient * od**2 + bore**2) * length

    lm1 = m1 + fluid_mass(p.string_od, p.string_id, l1)
    lm2 = m2 + fluid_mass(p.bha_od, p.bha_id, l2)
    eps1 = p.string_mass_point
    J1 = p.steel_density * ip1 * (l1 + upper / 3.0)
    J2 = p.steel_density * ip2 * l2
    k_t = p.shear_modulus * ip1 / (upper + eps1 * l1)
    k_r1 = p.shear_modulus * ip1 / ((1.0 - eps1) * l1)
    k_z = p.youngs_modulus * a1 / ((1.0 - eps1) * l1)
    c_z = 2.0 * p.axial_damping_ratio * math.sqrt(k_z * m1)
    # a mass point at 0 (neutral point / bit) would make the span formula singular: keep it inside
    k_l1 = _span_stiffness(p.youngs_modulus, i1, l1, max(eps1, 1e-3))
    k_l2 = _span_stiffness(p.youngs_modulus, i2, l2, max(p.bha_mass_point, 1e-3))
    d = Derived(
        buoyancy=beta, l1=l1, l2=l2, upper_length=upper, m1=m1, m2=m2,
        lateral_mass1=lm1, lateral_mass2=lm2, J1=J1, J2=J2, k_t=k_t, k_r1=k_r1, k_z=k_z, c_z=c_z,
        c_t=p.torsional_damping * upper, c_td=p.torsional_damping * l1,
        k_l1=k_l1, k_l2=k_l2,
        c_drag1=0.5 * p.mud_density * p.drag_coefficient * p.string_od * l1,
        c_drag2=0.5 * p.mud_density * p.drag_coefficient * p.bha_od * l2,
        c_wall1=2.0 * p.wall_damping_ratio * math.sqrt(p.wall_stiffness * lm1),
        c_wall2=2.0 * p.wall_damping_ratio * math.sqrt(p.wall_stiffness * lm2),
        contact_radius1=p.bit_radius - p.clearance_string,
        contact_radius2=p.bit_radius - p.clearance_bha,
        weight_axial=(m1 + m2) * p.gravity * beta * ca,
    )
    log.info("lumped model: l1 = %.1f m below the neutral point, m1 = %.0f kg, m2 = %.0f kg, "
             "k_t = %.1f N m/rad", l1, m1, m2, k_t)
    return d
