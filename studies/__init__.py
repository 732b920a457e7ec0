"""Named studies (resonance sweep, braking, accelerating).

Empty in this version: ``bridgetrain sweep`` (bridgetrain.sweep) already runs speed sweeps;
the studies issue adds the named studies here.
"""
