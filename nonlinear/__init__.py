"""Nonlinear extension modules (wheel profile contact, clearances, dry friction).

Empty in this version: the nonlinear issue adds them behind the interfaces of the span and the
wagon. Nothing in bridgetrain imports from here yet.
"""
