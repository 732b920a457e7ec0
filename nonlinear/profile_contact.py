"""Profile-based wheel-rail contact law: S1002 (or a user wheel profile) on UIC60, R65-like or
user rails, canted 1:40 or 1:20 (``[nonlinear] wheel_profile``, ``rail_profile``, ``rail_inclination``).

A table over the wheelset's lateral shift y relative to the track (rigid profiles, no roll;
nonlinear/contact_geometry.py) gives the rolling-radius difference dr(y) and the contact angle
of each wheel. At every lagged update (t = 0, then the first step at least the lagged-update
interval after the last, 2 ms: toolbox/solver_settings.py LAGGED_UPDATE_INTERVAL), from the
current state (lagged, like every profile-dependent quantity; the normal and creep springs
themselves stay implicit in C++):
- conicity: the creep connector's yaw-moment coupling K[5,1] = 2 f11 e0 gamma_s / r0 uses the
  secant gamma_s = dr(y) / (2 y) instead of the cone's constant gamma;
- tread contact angles: lateral force N_L tan(a_L) - N_R tan(a_R) (the gravitational stiffness)
  on the wheelset, and reversed on the rail under it;
- flange contact: beyond the flange clearance (contact angle > 60 deg) a lateral stop between
  wheelset and rail (unilateral C++ contact element, implicit) with the flange-rail stiffness;
- spin creepage (Kalker's linear theory, per wheel phi = psi'/V -+ sin(a)/r0 with the tread contact
  angle a): lateral force -f23 (phi_L + phi_R), yaw moment f23 xi_y; the psi' and y' parts are
  in the creep connector's damping, the contact-angle part is a lagged load with the tread force
  (module ``spin_lateral_force``); f23 = G (ab)^1.5 C23 (models/wheel_rail.py); the spin moment
  f33 is not included (C33 is not in the shipped Kalker table, and it is small on the tread);
- creep saturation (Shen, Hedrick, Elkins 1983): F = mu N (e - e^2/3 + e^3/27), e = F_lin/(mu N),
  for e < 3, else mu N; or Polach's (2000) law (``creep_law = "Polach"``): the creep matrices
  are scaled by F/F_lin.
- normal contact: Hertz N = K_h delta^1.5 with K_h from the local curvatures at the contact point
  (table), in series with the track spring: the contact element's stiffness is the tangent
  series stiffness 1/(1/k_H + 1/k_track), k_H = 1.5 K_h^(2/3) N^(1/3) at the current wheel load,
  rewritten each update (so the force follows Hertz's law through the load history).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np

from bridgetrain.nonlinear.contact_geometry import contact_table, equivalent_conicity
from bridgetrain.nonlinear.profiles import WheelProfile
from bridgetrain.nonlinear.rail_profiles import rail_profile, uic60_1_40

FLANGE_ANGLE = np.radians(60.0)     # contact angles above this are flange contact


def spin_lateral_force(angle_left, angle_right, f23, r0):
    """Lateral force [N] on the wheelset from the contact-angle part of the spin creepage.

    A wheel rolling at speed V with its contact plane tilted by a spins at phi = -+ sin(a)/r0
    about the contact normal (Kalker's linear theory, F_y = -f23 phi per wheel); summed over the
    two wheels (angles in each rail's frame, positive slope to the field side, as the table's):
        F_y = -f23 (sin a_L - sin a_R) / r0,
    the opposite sign of the gravitational force N (tan a_L - tan a_R): spin creep reduces the
    gravitational stiffness (Wickens 2003, Fundamentals of rail vehicle dynamics, ch. 2).
    f23 [N m] per wheel, r0 [m]; arrays broadcast."""
    return -np.asarray(f23) * (np.sin(angle_left) - np.sin(angle_right)) / np.asarray(r0)


@dataclass(frozen=True)
class ProfileContactTable:
    """Contact geometry over the lateral shift u [m] towards the left rail (u > 0)."""

    shifts: np.ndarray        # m
    dr: np.ndarray            # m, r_left - r_right
    angle_left: np.ndarray    # rad, contact angle of the left wheel (own frame, z down slope)
    flange_clearance: float   # m, first shift with flange contact
    kh_left: np.ndarray = None  # N/m^1.5, Hertz constant of the left wheel's contact (local curvatures)

    def hertz_constants(self, u):
        """Hertz constants K_h [N/m^1.5] of the left and right wheel contacts at shift(s) u [m]."""
        return np.interp(u, self.shifts, self.kh_left), np.interp(-np.asarray(u), self.shifts, self.kh_left)

    def secant_conicity(self, u):
        """dr(u) / (2 u) [-] (the tangent at 0.05 mm for smaller shifts); u [m], scalar or array."""
        uu = np.where(np.abs(u) > 5e-5, u, 5e-5)
        return np.interp(uu, self.shifts, self.dr) / (2 * uu)

    def tread_angles(self, u):
        """Contact angles of the left and right wheel [rad] at shift(s) u [m], limited to the
        tread (beyond FLANGE_ANGLE the flange stop element takes over)."""
        a_left = np.interp(u, self.shifts, self.angle_left)
        a_right = np.interp(-np.asarray(u), self.shifts, self.angle_left)
        return np.clip(a_left, -FLANGE_ANGLE, FLANGE_ANGLE), np.clip(a_right, -FLANGE_ANGLE, FLANGE_ANGLE)

    def equivalent_conicity(self, amplitude: float) -> float:
        """Equivalent conicity [-] by harmonic linearisation at amplitude [m]."""
        return equivalent_conicity(self.shifts, self.dr, amplitude)


@cache
def wheel_profile(name: str, path: str = "") -> WheelProfile:
    """"S1002" (analytic) or "file" (two columns s, F [mm], ``path``)."""
    return WheelProfile.s1002() if name == "S1002" else WheelProfile.from_file(path)


@cache
def profile_contact_table(gauge: float, back_to_back: float, tape_offset: float, wheel: str = "S1002",
                          rail: str = "UIC60", inclination: str = "1:40", wheel_file: str = "",
                          rail_file: str = "", raw_rail: bool = True,
                          wheel_radius: float = 0.475) -> ProfileContactTable:
    """Contact table for wheels (back-to-back and tape-circle offset [m]; ``wheel`` "S1002" or
    "file") on rails (``rail`` "UIC60", "R65", "UIC60-arcs" or "file", canted ``inclination``
    "1:40" or "1:20") at track gauge [m] (measured 14 mm below the rail top). UIC60 at 1:40 is
    the shipped profile as it is (``raw_rail``), so the benchmark geometry is not re-sampled.
    ``wheel_radius`` [m]: the nominal rolling radius r0 of the wheel (the Hertz constants'
    longitudinal curvature); 0.475 m (950 mm wheels) when not given."""
    profile = wheel_profile(wheel, wheel_file)
    if rail == "UIC60" and inclination == "1:40" and raw_rail:
        rail = uic60_1_40()
    else:
        rail = rail_profile(rail, inclination, rail_file)
    gauge_face = rail[rail[:, 0] < -20]
    y_gauge = float(np.interp(14.0, gauge_face[::-1, 1], gauge_face[::-1, 0]))
    tape_circle = (back_to_back / 2 + tape_offset) * 1e3 - (gauge / 2 * 1e3 - y_gauge)
    u = np.linspace(-15.0, 15.0, 601)
    dr, angle, y_contact = contact_table(rail, tape_circle, u, profile)
    flange = u[(u > 0) & (np.abs(angle) > FLANGE_ANGLE)]
    clearance = float(flange[0]) if flange.size else 15.0
    kh = hertz_constants_along(rail, tape_circle, u, y_contact, profile, wheel_radius)
    return ProfileContactTable(u * 1e-3, dr * 1e-3, angle, clearance * 1e-3, kh)


def hertz_constants_along(rail: np.ndarray, tape_circle: float, u, y_contact, wheel: WheelProfile,
                          r0: float) -> np.ndarray:
    """K_h [N/m^1.5] at each contact point (nonlinear/hertz.py) from the local curvatures:
    rolling radius r0 + F along x; across, the rail's curvature z_r'' (convex > 0) and the
    wheel's -F'' (the S1002 tread is concave), both from the profiles (z down). Where the
    profiles conform (relative curvature <= 0.5 1/m) the curvature is held at 0.5 1/m."""
    from bridgetrain.nonlinear.hertz import hertz

    out = []
    for shift, yc in zip(u, y_contact):
        s = yc - (tape_circle + shift)
        h = 0.05  # mm
        f = wheel([s - h, s, s + h])
        zr = np.interp([yc - h, yc, yc + h], rail[:, 0], rail[:, 1])
        k_wheel = -(f[0] - 2 * f[1] + f[2]) / h ** 2 * 1e3     # 1/m
        k_rail = (zr[0] - 2 * zr[1] + zr[2]) / h ** 2 * 1e3     # 1/m
        A = 0.5 / (r0 + f[1] * 1e-3)
        B = max(0.5 * (k_rail + k_wheel), 0.5)
        out.append(hertz(100e3, A, B).kh)
    return np.array(out)


def _saturation(f_linear, mu_n, law, small):
    """F_sat / F_lin for e = |F_lin| / (mu N) by the dimensionless ``law`` (F_sat / (mu N) as a
    function of e); ``small`` for e -> 0; 0 where mu N <= 0. Scalars or arrays."""
    f = np.abs(np.asarray(f_linear, dtype=float))
    m = np.asarray(mu_n, dtype=float)
    positive = m > 0
    e = f / np.where(positive, m, 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(e > 1e-9, law(e) / np.maximum(e, 1e-300), small)
    out = np.where(positive, out, 0.0)
    return float(out) if out.ndim == 0 else out


def she_saturation(f_linear, mu_n):
    """Shen-Hedrick-Elkins factor F_sat / F_lin [-] for a linear creep force F_lin [N] and
    friction limit mu N [N]: F_sat = mu N (e - e^2/3 + e^3/27) for e < 3, else mu N."""
    return _saturation(f_linear, mu_n, lambda e: np.where(e < 3, e - e * e / 3 + e ** 3 / 27, 1.0), 1.0)


def polach_saturation(f_linear, mu_n, k_a: float = 1.0, k_s: float = 1.0):
    """Polach (2000) factor F_sat / F_lin [-]: F = (2 mu N / pi) (k_A e / (1 + (k_A e)^2) +
    arctan(k_S e)) with the gradient e = pi F_lin / (4 mu N) (so that F -> F_lin for small creep
    when k_A = k_S = 1); k_A, k_S reduce the adhesion and slip areas (1 = Polach 1999 basic form)."""
    def law(e):
        eps = np.pi * e / 4
        return (2 / np.pi) * (k_a * eps / (1 + (k_a * eps) ** 2) + np.arctan(k_s * eps))
    return _saturation(f_linear, mu_n, law, 0.5 * (k_a + k_s))


SATURATION = {"SHE": she_saturation, "Polach": polach_saturation}


def table_from_config(config: dict) -> ProfileContactTable:
    """The profile law's contact table of a resolved configuration (gauge, the wagon's
    back-to-back and tape-circle offset, the [nonlinear] profile keys)."""
    from bridgetrain.inputs import local
    from bridgetrain.models.presets import wagon_preset

    nl = config["nonlinear"]
    bogie = wagon_preset(config["train"]["wagon"])["bogie"]
    # a profile file: the case's data of it (bridgetrain.inputs), a copy named by its content (the cache's key)
    files = [local(nl[f"{w}_profile_file"], f"nonlinear.{w}_profile_file") if nl[f"{w}_profile"] == "file"
             else nl[f"{w}_profile_file"] for w in ("wheel", "rail")]
    return profile_contact_table(config["track"]["gauge"], bogie["back_to_back"], bogie["tape_circle_offset"],
                                 nl["wheel_profile"], nl["rail_profile"], nl["rail_inclination"],
                                 *files, wheel_radius=bogie["wheel_radius"])
