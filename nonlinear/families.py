"""Element families: the only way the nonlinear elements of a wagon are built.

A family is one module (listed in ``RUNNING_GEAR_MODULES`` or ``FAMILY_MODULES``) with one
``@element_family(kind, keys, outputs)`` function ``f(site: ConnectionSite) -> [element spec]``
(or a ``SiteElements`` when it also changes or replaces the site's linear connection). It declares

- its **kind**: "gap" (GapElementSpec, components/elements.GapElements), "friction"
  (FrictionElementSpec, FrictionElements, its limit from a rule of nonlinear/friction_rules.py)
  or "damper" (DamperElementSpec, components/dampers.DamperElements);
- its **keys** (``Key``): the ``[nonlinear]`` keys of a wagon file it reads, with SI unit,
  allowed range and default (None: the key is required). The wagon schema
  (models/wagon_schema.py) takes the keys of the ``[nonlinear]`` table from the families: a key
  with a default is optional in a wagon file and checked when given;
- its **outputs** (``FamilyOutput``): every dataset its elements produce, with unit, dimensions
  and meaning; they go into the output catalogue (toolbox/catalogue.py), and ``site_elements``
  refuses, before anything is built, an element whose outputs the family has not declared with
  the element's own unit (``element_outputs``: a torque in N m, a force in N, ...);
- its **sign convention**: the function's docstring.

While a wagon is built (models/wagon.py) every connection is offered, as a ``ConnectionSite``,
to every family in module order (``site_elements``); the builder has no element branches.
"""
from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass, field

from bridgetrain.declarations import OUTPUTS, declare
from bridgetrain.errors import ParameterError
from bridgetrain.nonlinear.element_specs import DamperElementSpec, FrictionElementSpec, GapElementSpec

# the elements of the three-piece bogie's running gear, in build order (the order of the elements
# in the vehicle spec, and so of the outputs' columns, follows it)
RUNNING_GEAR_MODULES = (
    "bridgetrain.nonlinear.friction_wedges",
    "bridgetrain.nonlinear.centre_plate_rocking",
    "bridgetrain.nonlinear.centre_plate_friction",
    "bridgetrain.nonlinear.axle_box_pedestal",
    "bridgetrain.nonlinear.side_bearer_clearance",
)
# added families: one line per module (docs/extending.md)
FAMILY_MODULES = (
    "bridgetrain.nonlinear.side_bearer_friction",
    "bridgetrain.nonlinear.yaw_damper",
)
KINDS = {"gap": GapElementSpec, "friction": FrictionElementSpec, "damper": DamperElementSpec}
# the component that writes each kind's outputs (the catalogue's "written by")
WRITERS = {"gap": "GapElements", "friction": "FrictionElements", "damper": "DamperElements"}


@dataclass(frozen=True)
class Key:
    """A ``[nonlinear]`` key of a wagon file read by a family: name, SI unit, default (None:
    required in every wagon file), allowed range low .. high (None: any value >= 0; the open
    flags exclude the bound) and the range as error messages state it (``text``; default: the
    plausible-range wording of models/wagon_schema.py)."""

    name: str
    unit: str
    default: float | None = None
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    text: str | None = None
    doc: str = ""


@dataclass(frozen=True)
class FamilyOutput:
    """A dataset a family's elements produce: path (relative to the run group), SI unit,
    dimension names and meaning."""

    path: str
    unit: str
    dims: tuple
    doc: str


@dataclass(frozen=True)
class ElementFamily:
    """A registered family (module docstring): name, kind, keys, outputs, the function that
    returns its elements at a site, and the module that defines it."""

    name: str
    kind: str
    keys: tuple
    outputs: tuple
    elements: Callable
    module: str

    @property
    def convention(self) -> str:
        """The sign convention (the function's docstring)."""
        return self.elements.__doc__ or ""


@dataclass(frozen=True)
class ConnectionSite:
    """A connection of the wagon being built: kind (spring_set, centre_plate, side_bearer,
    axle_box, cargo), full name (also the name of its linear connection or of the gap replacing
    it: the normal-force source of a friction element), the two bodies, the global point [m]
    (top of rail z = 0), the wagon file's ``[nonlinear]`` and ``[bogie]`` tables, the
    ``clearances`` / ``friction`` switches of the run, and the linear connection's stiffness
    (kx, ky, kz [N/m], krx, kry, krz [N m/rad]) and damping ([N s/m], [N m s/rad])."""

    kind: str
    name: str
    body0: str
    body1: str
    position: tuple
    nonlinear: dict
    bogie: dict
    clearances: bool
    friction: bool
    stiffness: tuple = ()
    damping: tuple = ()

    def value(self, key: Key):
        """The site's value of ``key``: the wagon file's, else the key's default."""
        if key.default is None:
            return self.nonlinear[key.name]
        return self.nonlinear.get(key.name, key.default)


@dataclass
class SiteElements:
    """What the families give at one site: element specs, new entries of the linear
    connection's stiffness and damping (axis index 0..5 -> value), the axes of its stiffness
    used only for the static solution (released after it), and whether an element replaces the
    linear connection."""

    elements: list = field(default_factory=list)
    stiffness: dict = field(default_factory=dict)
    damping: dict = field(default_factory=dict)
    static_support: tuple = ()
    replaces_connection: bool = False

    def add(self, other: SiteElements) -> None:
        """Merge ``other`` (another family's part at the same site) into this one."""
        self.elements += other.elements
        self.stiffness.update(other.stiffness)
        self.damping.update(other.damping)
        self.static_support += tuple(other.static_support)
        self.replaces_connection = self.replaces_connection or other.replaces_connection


ELEMENT_FAMILIES: dict[str, ElementFamily] = {}


def element_family(kind: str, keys: tuple = (), outputs: tuple = (), name: str | None = None) -> Callable:
    """Register ``function(site) -> [element spec] | SiteElements`` as a family of ``kind``
    with its keys (Key) and outputs (FamilyOutput), which go into the output catalogue."""
    if kind not in KINDS:
        raise ParameterError("element family kind", kind, "one of " + ", ".join(KINDS))

    def register(function: Callable) -> Callable:
        family = ElementFamily(name or function.__name__, kind, tuple(keys), tuple(outputs), function,
                               function.__module__)
        ELEMENT_FAMILIES[family.name] = family
        for out in family.outputs:
            declare(WRITERS[kind], out.path, out.unit, out.dims, out.doc)
        return function
    return register


def load_families() -> list[ElementFamily]:
    """The families of the listed modules, in module order (RUNNING_GEAR_MODULES, then
    FAMILY_MODULES; within a module, as defined)."""
    modules = RUNNING_GEAR_MODULES + FAMILY_MODULES
    for module in modules:
        importlib.import_module(module)
    order = {m: k for k, m in enumerate(modules)}
    return sorted((f for f in ELEMENT_FAMILIES.values() if f.module in order), key=lambda f: order[f.module])


def family_keys() -> dict[str, Key]:
    """The ``[nonlinear]`` keys of every family by name."""
    keys = {}
    for family in load_families():
        for key in family.keys:
            if keys.get(key.name, key) != key:
                raise ValueError(f"[nonlinear] {key.name} declared differently by two families ({family.name})")
            keys[key.name] = key
    return keys


def element_outputs(spec) -> dict[str, str]:
    """{dataset path: unit} that the component of ``spec``'s kind writes for it."""
    if isinstance(spec, GapElementSpec):
        group = f"train/connections/{spec.kind}_gap"
        return {f"{group}/force": "N", f"{group}/coordinate": "m"}
    if isinstance(spec, FrictionElementSpec):
        group, unit = f"train/connections/{spec.kind}", "N m" if spec.rotational else "N"
        return {f"{group}/force": unit, f"{group}/limit": unit, f"{group}/slip": "-"}
    if isinstance(spec, DamperElementSpec):
        group = f"train/connections/{spec.kind}"
        return {f"{group}/force": "N", f"{group}/velocity": "m s-1"}
    raise ParameterError("element spec", type(spec).__name__, "a gap, friction or damper element spec")


def check_outputs(family: ElementFamily, spec) -> None:
    """ParameterError unless ``family`` is of ``spec``'s kind and declares every output of
    ``spec`` with the element's unit (before the run, not when its results are written)."""
    if not isinstance(spec, KINDS[family.kind]):
        raise ParameterError(f"element family {family.name}", type(spec).__name__,
                             f"elements of its kind {family.kind!r} ({KINDS[family.kind].__name__})")
    declared = {out.path: out.unit for out in family.outputs}
    for path, unit in element_outputs(spec).items():
        if declared.get(path) != unit:
            raise ParameterError(f"element family {family.name}", spec.name,
                                 f"its output {path} declared by the family with unit {unit!r} "
                                 f"(declared: {declared.get(path, 'nothing')!r})")


def check_declared(spec) -> None:
    """ParameterError unless every output of ``spec`` is in the output catalogue under its
    exact path with the element's unit (the components call it when they build an element,
    for specs made outside a family too, e.g. the coupler slack)."""
    for path, unit in element_outputs(spec).items():
        declared = OUTPUTS.get(path)
        if declared is None or declared.unit != unit:
            raise ParameterError(f"element {spec.name}", path, f"an output declared with unit {unit!r} "
                                 f"(declared: {declared.unit if declared else 'nothing'!r})")


def _of(family: ElementFamily, site: ConnectionSite) -> SiteElements:
    given = family.elements(site)
    added = given if isinstance(given, SiteElements) else SiteElements(list(given))
    for spec in added.elements:
        check_outputs(family, spec)
    return added


def site_elements(site: ConnectionSite) -> SiteElements:
    """What every family gives at ``site``, in module order (SiteElements)."""
    out = SiteElements()
    for family in load_families():
        out.add(_of(family, site))
    return out


def extra_elements(site: ConnectionSite) -> list:
    """The element specs the added families (FAMILY_MODULES) give at ``site``."""
    return [spec for family in load_families() if family.module in FAMILY_MODULES
            for spec in _of(family, site).elements]


# --- declarations shared by the families --------------------------------------------------
FRICTION_RANGE = dict(low=0.0, high=1.0, high_open=True, text="[-], >= 0 and < 1")   # a friction coefficient


def plausible(low: float, high: float) -> dict:
    """A plausible range low .. high, both included (wagon_schema's plausible-range wording)."""
    return dict(low=low, high=high)


def friction_outputs(kind: str, unit: str, what: str) -> tuple:
    """The force, limit and slip outputs of the friction elements of ``kind`` (unit of force
    and limit: N, or N m for a rotational element); ``what`` the element in words."""
    group = f"train/connections/{kind}"
    return (FamilyOutput(f"{group}/force", unit, ("time", "element"),
                         f"{what}: friction force (torque) of the element"),
            FamilyOutput(f"{group}/limit", unit, ("time", "element"),
                         f"{what}: friction limit, its rule at the normal force of the same step"),
            FamilyOutput(f"{group}/slip", "-", ("time", "element"),
                         f"{what}: 1 while the element slides (|F| >= (1 - 5e-3) limit), 0 while it sticks"))


def gap_outputs(kind: str, what: str) -> tuple:
    """The force and coordinate outputs of the gap elements of ``kind``."""
    group = f"train/connections/{kind}_gap"
    return (FamilyOutput(f"{group}/force", "N", ("time", "element"),
                         f"{what}: gap element force on its second body (attr body1) along the element axis"),
            FamilyOutput(f"{group}/coordinate", "m", ("time", "element"),
                         f"{what}: relative coordinate of the gap element"))
