"""Section forces of the span: the forces and moments in the links (the seed's "forces and
moments of reaction in the links"), convention of models/section_forces.py."""
from __future__ import annotations

import numpy as np

from bridgetrain.catalogue import series
from bridgetrain.components.base import Component, Context
from bridgetrain.crossing import complete
from bridgetrain.declarations.components import links as _declared  # noqa: F401 (this module's outputs and metrics)
from bridgetrain.models.section_forces import point_load_correction, reference_point_moments
from bridgetrain.static_deflection import load_transfer


def _section(force_local: np.ndarray, torque_local: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The connector's force and torque on its first body (the left segment) -> the section
    forces of models/section_forces.py (only M_y changes sign: sagging positive)."""
    moment = np.array(torque_local, dtype=float, copy=True)
    moment[..., 1] *= -1.0
    return np.asarray(force_local, dtype=float), moment


class SpanLinks(Component):
    """Section forces in every link of the span, at every output time."""

    name = "span_links"

    def __init__(self, case):
        self.case = case

    def build(self, system, ctx: Context) -> None:
        self.span = ctx["span"]

    def add_sensors(self, system) -> None:
        links = self.span.handles.links
        self.s_force = [system.object_sensor(o, "ForceLocal") for o in links]
        self.s_torque = [system.object_sensor(o, "TorqueLocal") for o in links]

    def after_static(self, system) -> None:
        self.dead = _section(np.array([system.sensor_value(s) for s in self.s_force]),
                             np.array([system.sensor_value(s) for s in self.s_torque]))

    def outputs(self, system, t, earlier: dict) -> dict:
        from bridgetrain.design_check import design_envelope, factors
        from bridgetrain.static_deflection import link_transfer_correction, static_section_envelopes

        env = static_section_envelopes(self.case)
        force, moment = _section(np.stack([system.history(s)[1] for s in self.s_force], axis=1),
                                 np.stack([system.history(s)[1] for s in self.s_torque], axis=1))
        # moving forces: the exact statics at the cuts (rigid transfer) with the smooth transfer's
        # dynamics (models/moving_loads.py, static_deflection.link_transfer_correction)
        correction = link_transfer_correction(self.case, t)
        force, moment = force + correction[..., :3], moment + correction[..., 3:]
        geo = self.span.geometry
        f = factors(self.case)
        attrs = {"Phi": f["Phi"], "alpha": float(self.case.config["en1991"]["alpha"]), "c_phi2": f["c_phi2"]}
        design = {f"bridge/links/{k}": series(f"bridge/links/{k}", v, attrs)
                  for k, v in design_envelope(self.case, moment - self.dead[1][None], force - self.dead[0][None],
                                              env).items()}
        return {**design, "bridge/links/x": series("bridge/links/x", geo.cuts.copy()),
                "bridge/links/segments": series("bridge/links/segments", geo.pairs.copy()),
                "bridge/links/force": series("bridge/links/force", force - self.dead[0][None]),
                "bridge/links/moment": series("bridge/links/moment", moment - self.dead[1][None]),
                "bridge/links/dead_load_force": series("bridge/links/dead_load_force", self.dead[0]),
                "bridge/links/dead_load_moment": series("bridge/links/dead_load_moment", self.dead[1]),
                "bridge/links/static_moment_envelope": series("bridge/links/static_moment_envelope", env["moment_links"]),
                "bridge/links/static_shear_envelope": series("bridge/links/static_shear_envelope", env["shear_links"]),
                "bridge/segments/static_moment_envelope": series("bridge/segments/static_moment_envelope",
                                                                 env["moment_points"])}

    def summary(self, ds) -> dict:
        """max_moment [N m] (sagging), max_hogging_moment [N m], max_shear [N] (train-induced,
        models/section_forces.py; reference points on girder ends left out: their value is the
        link's moved there) and the ratios of the sagging moment and the shear to the static
        maxima of the same train (the stored static envelopes)."""
        force, moment = ds["bridge/links/force"].data, ds["bridge/links/moment"].data
        geo = self.span.geometry
        inner = geo.inner_points()
        at_points = reference_point_moments(geo.x_ref, force, moment, geo.cuts, geo.pairs)
        if load_transfer(self.case) == "smooth":     # moving forces: the exact statics at the points
            x_axles = self.case.motion.position(ds["time"].data)[:, None] - np.asarray(self.case.axle_positions)[None, :]
            at_points[..., 1] -= point_load_correction(geo, x_axles, self.case.axle_loads)
        at_points = at_points[:, inner, 1]
        peak_moment = float(max(moment[..., 1].max(initial=0.0), at_points.max(initial=0.0)))
        hogging = float(max(-moment[..., 1].min(initial=0.0), -at_points.min(initial=0.0)))
        peak_shear = float(np.abs(force[..., 2]).max(initial=0.0))
        static_moment = float(max(ds["bridge/links/static_moment_envelope"].data.max(initial=0.0),
                                  ds["bridge/segments/static_moment_envelope"].data[inner].max(initial=0.0)))
        static_shear = float(ds["bridge/links/static_shear_envelope"].data.max(initial=0.0))
        from bridgetrain.components.span import max_deflection
        from bridgetrain.design_check import governing
        from bridgetrain.static_deflection import static_midspan_deflection

        envelope = {k: ds[f"bridge/links/{k}"].data for k in ("design_moment", "design_hogging_moment", "design_shear",
                                                              "lm71_moment", "lm71_hogging_moment", "lm71_shear")}
        whole = complete(self.case, ds)      # the ratios need the whole crossing (toolbox/crossing.py)
        design = governing(self.case, envelope, max_deflection(ds), static_midspan_deflection(self.case))
        if not whole:
            design = {k: ("" if isinstance(v, str) else np.nan) if k.startswith(("design", "governs")) else v
                      for k, v in design.items()}
        return {"max_moment": peak_moment, "max_shear": peak_shear, "max_hogging_moment": hogging,
                "daf_moment": peak_moment / static_moment if static_moment > 0 and whole else np.nan,
                "daf_shear": peak_shear / static_shear if static_shear > 0 and whole else np.nan,
                **run_fatigue(self.case, moment[..., 1], ds["bridge/links/static_moment_envelope"].data, whole),
                **design}


def run_fatigue(case, my: np.ndarray, static_envelope: np.ndarray, whole: bool) -> dict:
    """A run's fatigue metrics (toolbox/fatigue.py) at the link with the largest range of the
    train-induced M_y [N m] (time x link): fatigue_dynamic_factor (largest rainflow range over
    the static envelope there, NaN unless ``whole``), and with fatigue.section_modulus W [m3] > 0
    max_stress_range [Pa] and fatigue_damage [-] (EN 1993-1-9 category fatigue.detail [MPa])."""
    from bridgetrain import fatigue

    nan = {"fatigue_dynamic_factor": np.nan, "max_stress_range": np.nan, "fatigue_damage": np.nan}
    if my.size == 0 or not np.all(np.isfinite(my)):
        return nan
    k = fatigue.governing_link(my)
    cycles = fatigue.rainflow(my[:, k])
    static = abs(float(static_envelope[k]))
    out = dict(nan)
    if whole and static > 0:
        out["fatigue_dynamic_factor"] = cycles.max_range / static
    w = float(case.config["fatigue"]["section_modulus"])
    if w > 0:
        curve = fatigue.SNCurve(fatigue.check_detail(case.config["fatigue"]["detail"], "fatigue.detail"))
        out["max_stress_range"] = cycles.max_range / w
        out["fatigue_damage"] = float(curve.damage(cycles.ranges / w, cycles.counts))
    return out
