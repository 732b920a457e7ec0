"""Element families: the nonlinear elements a wagon gets at each of its connections.

While a wagon is built (models/wagon.py) every connection is offered, as a ``ConnectionSite``,
to each registered family; a family returns the gap or friction element specs it adds there
(models/vehicle.py: GapElementSpec, FrictionElementSpec), usually depending on the kind of
connection and on the ``[nonlinear]`` switches. The components (toolbox/components/elements.py)
then put them into the system with the one gap / friction mechanism, and friction limits follow
the spec's rule (nonlinear/friction_rules.py). A new element family is one module with an
``@element_family`` function (and its rule), plus its line in ``FAMILY_MODULES``
(docs/extending.md).
"""
from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Callable

# one line per family module (imported when a wagon is first built)
FAMILY_MODULES = (
    "bridgetrain.nonlinear.side_bearer_friction",
)

ELEMENT_FAMILIES: list[Callable] = []


@dataclass(frozen=True)
class ConnectionSite:
    """A connection of the wagon being built: kind (spring_set, centre_plate, side_bearer,
    axle_box, ...), full name (also the name of its linear connection or of the gap replacing
    it: the normal-force source of a friction element), the two bodies, the global point [m]
    (top of rail z = 0), the wagon file's ``[nonlinear]`` and ``[bogie]`` tables, and the
    ``clearances`` / ``friction`` switches of the run."""

    kind: str
    name: str
    body0: str
    body1: str
    position: tuple
    nonlinear: dict
    bogie: dict
    clearances: bool
    friction: bool


def element_family(function: Callable) -> Callable:
    """Register ``function(site: ConnectionSite) -> [element spec]``."""
    if function not in ELEMENT_FAMILIES:
        ELEMENT_FAMILIES.append(function)
    return function


def extra_elements(site: ConnectionSite) -> list:
    """The element specs every registered family adds at ``site``."""
    for name in FAMILY_MODULES:
        importlib.import_module(name)
    return [spec for family in ELEMENT_FAMILIES for spec in family(site)]
