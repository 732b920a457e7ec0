"""Nonlinear extension modules: clearances (gap), dry friction, wheel profiles.

In this version: the gap element (``gap``), the stick-slip friction element (``friction``) on
one shared coordinate mechanism (``coordinate_element``), and the S1002 wheel profile
(``profiles``), each verified in tests/verification. Their use inside the wagon and the
bearings, switched by the ``[nonlinear]`` configuration section, is the next step of the
nonlinear issue.
"""
