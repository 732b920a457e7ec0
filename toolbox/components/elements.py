"""The gap and friction elements of the train spec as components: gaps (clearances with stops,
nonlinear/gap.py) and dry friction (bristle stick-slip, nonlinear/friction.py) whose limits follow
a rule of nonlinear/friction_rules.py. The elements come from the element families
(nonlinear/families.py), which declare their outputs; the coupler slack's are declared here."""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from bridgetrain.catalogue import series
from bridgetrain.components.base import Component, Context
from bridgetrain.components.friction_limits import StepLimits
from bridgetrain.declarations.components import elements as _declared  # noqa: F401 (this module's outputs and metrics)
from bridgetrain.nonlinear.families import check_declared, load_families
from bridgetrain.nonlinear.friction import FrictionSpec, add_friction
from bridgetrain.nonlinear.friction_rules import TAKES_ARRAYS, USES_CLOSING, rule_of
from bridgetrain.nonlinear.gap import add_gap

if TYPE_CHECKING:
    from bridgetrain.nonlinear.element_specs import FrictionElementSpec, GapElementSpec
    from bridgetrain.system import CoordinateElement

# the outputs of the wagons' elements are declared by their families (nonlinear/families.py);
# the coupler slack is built between vehicles (models/train_builder.py), its outputs declared in
# declarations/components/elements.py
load_families()
SLIP_AT = 1.0 - 5e-3    # a friction element slides while |F| >= SLIP_AT x its limit


def by_kind(elements) -> list:
    """[(kind, element indices, specs)] of elements with a ``spec.kind``, in first-seen order."""
    groups: dict[str, list[int]] = {}
    for k, e in enumerate(elements):
        groups.setdefault(e.spec.kind, []).append(k)
    return [(kind, idx, [elements[k].spec for k in idx]) for kind, idx in groups.items()]


@dataclass
class GapElement:
    """One gap element: its spec (models.vehicle.GapElementSpec) and system element."""

    spec: GapElementSpec
    element: CoordinateElement


class GapElements(Component):
    """Every gap element of the train spec (coupler slack, side-bearer clearance, axle-box
    pedestal gaps). Outputs per kind: the force on the second body along the element axis
    (from the reference law GapSpec.force of the recorded coordinate and rate) and the relative
    coordinate; the coupler gaps also give train/couplers/force."""

    name = "gaps"

    def build(self, system, ctx: Context) -> None:
        veh = ctx["vehicles"]
        self.vehicles = veh
        self.elements = []
        for g in veh.spec.gaps:
            check_declared(g)
            b0, b1, l0, l1 = veh.local_points(g.body0, g.body1, g.position)
            self.elements.append(GapElement(g, add_gap(system, b0, b1, l0, l1, g.axis, g.gap)))
        self.element_of = {e.spec.name: e.element for e in self.elements}
        ctx.parts["gaps"] = self

    def add_sensors(self, system) -> None:
        # coordinate and rate only: the force comes from the reference law (outputs)
        self.s_nl = [(system.object_sensor(e.element.connector, "Displacement"),
                      system.object_sensor(e.element.connector, "Velocity")) for e in self.elements]

    def outputs(self, system, t, earlier: dict) -> dict:
        ds = {}
        for kind, idx, specs in by_kind(self.elements):
            s_val = np.column_stack([system.history(self.s_nl[k][0])[1][:, 0] for k in idx])
            v_val = np.column_stack([system.history(self.s_nl[k][1])[1][:, 0] for k in idx])
            force = np.column_stack([np.vectorize(sp.gap.force)(s_val[:, j], v_val[:, j]) for j, sp in enumerate(specs)])
            attrs = {"names": [sp.name for sp in specs], "body1": [sp.body1 for sp in specs]}
            if kind == "coupler":
                ds["train/couplers/force"] = series("train/couplers/force", force, {"names": self.vehicles.coupler_names})
            ds[f"train/connections/{kind}_gap/force"] = series(f"train/connections/{kind}_gap/force", force, attrs)
            ds[f"train/connections/{kind}_gap/coordinate"] = series(f"train/connections/{kind}_gap/coordinate", s_val,
                                                                    attrs)
        return ds


@dataclass(frozen=True)
class NormalForceSource:
    """Where a friction element reads its normal force N [N]: the vertical (local z) force of a
    linear connection (``component`` 2 of ForceLocal), or the force of a gap element
    (``component`` None); ``closing`` is the source's vertical rate > 0 (the spring set closes)."""

    obj: int
    force: str
    component: int | None
    rate: str

    def normal(self, system) -> float:
        """The source's current normal force |N| [N]."""
        value = system.output(self.obj, self.force)
        return abs(float(value[self.component] if self.component is not None else value))

    def closing(self, system) -> bool:
        """Whether the source is closing now (its rate > 0)."""
        value = system.output(self.obj, self.rate)
        return float(value[self.component] if self.component is not None else value) > 0.0


@dataclass
class RuleGroup:
    """The friction elements of one rule evaluated together: their indices, their sources'
    indices, and either the rule's parameters as arrays (a rule that takes arrays: one call) or
    None (the rule is called per element)."""

    rule: Callable
    uses_closing: bool
    elements: np.ndarray
    sources: np.ndarray
    params: dict | None


@dataclass
class FrictionElement:
    """One friction element: its spec, system element, normal-force source (index into the
    component's unique sources) and limit rule."""

    spec: FrictionElementSpec
    element: CoordinateElement
    source: int
    rule: Callable       # nonlinear.friction_rules function
    uses_closing: bool


class FrictionElements(Component):
    """Every dry-friction element of the train spec (wedges, centre-plate yaw and rocking,
    axle-box crowns, side bearers). Inactive for the static solution (the linear stiffness of
    their source holds the body meanwhile); after it they act, sticking at the static state,
    with limits from their rule at the normal force of the state they act in
    (components/friction_limits.py). Each source is read once per evaluation."""

    name = "frictions"
    updates_before_static = True

    def build(self, system, ctx: Context) -> None:
        veh = ctx["vehicles"]
        gaps = ctx.get("gaps")
        self.elements: list[FrictionElement] = []
        self.sources: list[NormalForceSource] = []    # unique, read once per update
        for f in veh.spec.frictions:
            check_declared(f)
            b0, b1, l0, l1 = veh.local_points(f.body0, f.body1, f.position)
            el = add_friction(system, b0, b1, l0, l1, f.axis,
                              FrictionSpec(limit=1.0, sticking_stiffness=f.sticking_stiffness,
                                           sticking_damping=1e-3 * f.sticking_stiffness),
                              rotation=f.rotational, stops=f.stops)
            if f.stops is None:  # pure friction is off for the static solution: inactive until released
                system.set_active(el.connector, False)
            source = self.source(veh, gaps, f.source)
            if source not in self.sources:
                self.sources.append(source)
            self.elements.append(FrictionElement(f, el, self.sources.index(source), rule_of(f.rule),
                                                 f.rule in USES_CLOSING))
        self._read_plan: dict[str, list] = {}
        self.groups = self.rule_groups()
        self.limits = StepLimits([e.element for e in self.elements], self.compute_limits)

    def rule_groups(self) -> list[RuleGroup]:
        """The elements grouped by rule, in first-seen order (RuleGroup)."""
        by_rule: dict[str, list[int]] = {}
        for k, e in enumerate(self.elements):
            by_rule.setdefault(e.spec.rule, []).append(k)
        groups = []
        for name, idx in by_rule.items():
            first = self.elements[idx[0]]
            params = None
            if name in TAKES_ARRAYS and all(self.elements[k].spec.params.keys() == first.spec.params.keys() for k in idx):
                params = {key: np.array([self.elements[k].spec.params[key] for k in idx])
                          for key in first.spec.params}
            groups.append(RuleGroup(first.rule, first.uses_closing, np.array(idx, dtype=int),
                                    np.array([self.elements[k].source for k in idx], dtype=int), params))
        return groups

    @staticmethod
    def source(veh, gaps, name: str) -> NormalForceSource:
        """The normal-force source ``name``: a linear connection of the vehicles, else a gap element."""
        if name in veh.connection_of:
            return NormalForceSource(veh.connection_of[name], "ForceLocal", 2, "VelocityLocal")
        if gaps is not None and name in gaps.element_of:
            return NormalForceSource(gaps.element_of[name].connector, "Force", None, "Velocity")
        raise KeyError(f"friction source {name!r} is neither a connection nor a gap element")

    def add_sensors(self, system) -> None:
        self.s_fr = [system.object_sensor(e.element.connector, "Force") for e in self.elements]

    def compute_limits(self, system) -> np.ndarray:
        """Each element's limit from its rule at its source's current normal force [N] (N m)."""
        normal = self.read(system, "force")
        closing = self.read(system, "rate", signed=True) > 0.0 \
            if any(e.uses_closing for e in self.elements) else None
        new = np.empty(len(self.elements))
        for g in self.groups:
            n = normal[g.sources]
            c = closing[g.sources] if g.uses_closing and closing is not None else np.zeros(n.size, dtype=bool)
            if g.params is not None:
                new[g.elements] = g.rule(g.params, n, c)
            else:
                new[g.elements] = [g.rule(self.elements[k].spec.params, float(nk), bool(ck))
                                   for k, nk, ck in zip(g.elements, n, c)]
        return new

    def _groups(self, which: str, wanted) -> list:
        """[(variable, component, [source index], [object])] of the wanted sources by output."""
        groups: dict[tuple, list[int]] = {}
        for i in wanted:
            src = self.sources[i]
            groups.setdefault((getattr(src, which), src.component), []).append(i)
        return [(var, comp, idx, [self.sources[i].obj for i in idx]) for (var, comp), idx in groups.items()]

    def read(self, system, which: str, signed: bool = False) -> np.ndarray:
        """The sources' current normal forces (|.|) or vertical rates (only the sources of rules
        that use them), one per unique source, read one output type at a time."""
        if which not in self._read_plan:
            wanted = range(len(self.sources)) if which == "force" else \
                sorted({e.source for e in self.elements if e.uses_closing})
            self._read_plan[which] = self._groups(which, wanted)
        out = np.zeros(len(self.sources))
        for variable, component, idx, objects in self._read_plan[which]:
            values = system.outputs(objects, variable)
            out[idx] = [float(v[component] if component is not None else v) for v in values]
        return out if signed else np.abs(out)

    def update(self, system, step) -> None:
        self.limits.predict(system)

    def correct(self, system) -> float:
        return self.limits.correct(system)

    def after_static(self, system) -> None:
        for e in self.elements:
            system.set_active(e.element.connector, True)
        system.start_sticking([e.element for e in self.elements])
        self.limits.start(system)

    def outputs(self, system, t, earlier: dict) -> dict:
        """Per kind: the friction force (torque) of the element, its limit and its state by the
        force: slip = 1 while the force is at the limit (|F| >= SLIP_AT limit), 0 while it
        sticks (below it)."""
        ds = {}
        limits = self.limits.limits_at(t)
        for kind, idx, specs in by_kind(self.elements):
            force = np.column_stack([system.history(self.s_fr[k])[1][:, 0] for k in idx])
            limit = limits[:, idx]
            attrs = {"names": [sp.name for sp in specs]}
            ds[f"train/connections/{kind}/force"] = series(f"train/connections/{kind}/force", force, attrs)
            ds[f"train/connections/{kind}/limit"] = series(f"train/connections/{kind}/limit", limit, attrs)
            with np.errstate(invalid="ignore"):
                slip = (limit > 0) & (np.abs(force) >= SLIP_AT * limit)
            ds[f"train/connections/{kind}/slip"] = series(f"train/connections/{kind}/slip", slip.astype(np.int8), attrs)
        return ds

    def summary(self, ds) -> dict:
        """wedge_slip_share [-]: the mean over the wedges of the share of the time at the limit."""
        slip = ds.get("train/connections/wedge/slip")
        return {"wedge_slip_share": float(slip.data.mean()) if slip is not None and slip.data.size else np.nan}
