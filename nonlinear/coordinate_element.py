"""One scalar connector mechanism along an axis between two bodies, for gaps and friction.

Both nonlinear elements act on the relative translation s of two body points along an axis of
body 0 (Exudyn MarkerBodiesRelativeTranslationCoordinate) through Exudyn's
ObjectConnectorCoordinateSpringDamperExt (C++): limit stops for clearances, the bristle
stick-slip model for dry friction. Nothing here runs Python inside the Newton loop.
"""
from __future__ import annotations

from dataclasses import dataclass

import exudyn.itemInterface as ei


@dataclass
class CoordinateElement:
    """Exudyn indices of one scalar element: the relative-coordinate marker and the connector."""

    marker: int
    connector: int
    data_node: int


def add_coordinate_element(mbs, body0: int, body1: int, local0, local1, axis, rotation: bool = False,
                           **connector) -> CoordinateElement:
    """Add a CoordinateSpringDamperExt on s = (p1 - p0) . axis (axis in body 0 axes), or with
    ``rotation`` on the relative rotation of the two bodies about that axis (then the element's
    force is a torque [N m] and its stiffness is per radian).

    ``connector`` holds the Exudyn parameters (stiffness, damping, limit stops, friction)."""
    ground_node = mbs.AddNode(ei.NodePointGround())
    ground = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=ground_node, coordinate=0))
    marker = ei.MarkerBodiesRelativeRotationCoordinate if rotation else ei.MarkerBodiesRelativeTranslationCoordinate
    rel = mbs.AddMarker(marker(
        bodyNumbers=[int(body0), int(body1)], localPosition0=[float(v) for v in local0],
        localPosition1=[float(v) for v in local1], axis0=[float(v) for v in axis]))
    data = mbs.AddNode(ei.NodeGenericData(initialCoordinates=[0.0, 0.0, 0.0], numberOfDataCoordinates=3))
    obj = mbs.AddObject(ei.ObjectConnectorCoordinateSpringDamperExt(markerNumbers=[ground, rel], nodeNumber=data, **connector))
    return CoordinateElement(rel, obj, data)
