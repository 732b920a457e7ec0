"""Nonlinear extension modules: clearances (gap), dry friction, wheel profiles and contact.

- ``coordinate_element``: one scalar C++ connector along (or about) an axis between two bodies,
  shared by the gap and friction elements;
- ``gap``: clearance with stiff, damped stops (coupler slack, side-bearer clearance);
- ``friction``: stick-slip (bristle) friction with a per-step limit (wedges, centre plate,
  free-end bridge bearings);
- ``profiles``: the S1002 wheel profile and profile files; ``hertz``: Hertz contact from
  curvatures; ``contact_geometry``: contact point, rolling-radius difference, contact angle and
  equivalent conicity over the lateral shift.
Switched from the ``[nonlinear]`` configuration section; the profile-based contact law
(``wheel_profile = "S1002"``) is not wired into the train yet.
"""
