"""Configuration: schema, TOML reading, preset merging, validation and the resolved TOML text.

A configuration has the sections ``[bridge]``, ``[train]``, ``[motion]`` and ``[solver]``. Every key
has a default, so an empty configuration is the built-in default case (the 33.6 m steel-composite
span crossed by ten loaded 12-132 gondolas at 80 km/h). A section's ``preset`` (bridge) or
``wagon``/``name`` (train) fills values from data files; explicit keys override them.

Validation happens here, before anything is assembled: every error names the key, the value and
what is allowed (``ConfigError``), and an unknown key gets the closest valid one suggested.
"""
from __future__ import annotations

import copy
import math
import numbers
import os
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any, cast

import numpy as np

from bridgetrain.models.constants import G_STANDARD
from bridgetrain.models.supports import fixed_ends, line_letter

from .en1991 import DECK_TYPES
from .errors import ConfigError, closest
from .solver_settings import FREIGHT_OUTPUT_STEP, default_time_step
from .tbi_run import CROSSING_CASES, LOAD_CASES as TBI_LOAD_CASES
from .units import parse_speed


@dataclass(frozen=True)
class Key:
    """One configuration key: type, default, unit, allowed range and a one-line meaning."""

    name: str
    kind: str  # "float", "int", "str", "bool", "floats", "speed", "choice", "sections", "supports"
    default: Any
    unit: str = ""
    doc: str = ""
    low: float | None = None
    high: float | None = None
    low_open: bool = False  # True: value must be > low (not >=)
    choices: tuple = ()

    def allowed(self) -> str:
        """The allowed values in words, as error messages state them."""
        if self.kind == "choice":
            return "one of " + ", ".join(repr(c) for c in self.choices)
        if self.kind == "str":
            return "a string"
        if self.kind == "bool":
            return "true or false"
        if self.kind == "sections":
            return "a list of tables {from, to [m], section values}"
        if self.kind == "supports":
            return "a list of tables, one per bearing line {line, fixed, stiffness [N/m], friction [-]}"
        lo = "" if self.low is None else (f"> {self.low:g}" if self.low_open else f">= {self.low:g}")
        hi = "" if self.high is None else f"<= {self.high:g}"
        rng = " and ".join(p for p in (lo, hi) if p)
        what = {"int": "an integer", "float": "a number", "floats": "a list of numbers",
                "speed": "a speed (number in m/s or a string like '80 km/h')"}[self.kind]
        unit = f" [{self.unit}]" if self.unit else ""
        return f"{what}{unit}" + (f", {rng}" if rng else "")


def _k(*args, **kw) -> Key:
    return Key(*args, **kw)


# Physical compliances of the bearings (issue 25): the substructure's longitudinal stiffness
# per bearing line (Gazetas, G. (1991) Formulas and charts for impedances of surface and embedded
# foundations, J. Geotech. Eng. 117(9) 1363-1381, Table 1, horizontal K_y = 2GL/(2 - nu)
# (2 + 2.5 chi^0.85), chi = A_b/(4L^2): footing 2L x 2B = 10 m x 6 m (E), G = 50 MPa, nu = 0.3
# (E: medium-dense sand) -> 1.06e9 N/m; status D) and a sliding bearing's own stiffness while it
# sticks (PTFE sheet in shear G A / t = 0.17e9 x 0.03 / 2.5e-3 = 2.0e9 N/m; status D from E inputs)
PIER_STIFFNESS = 1.0e9
SLIDING_BEARING_STIFFNESS = 2.0e9

# bridge.segments = 0 (automatic): the segment span's SEGMENTS_DEFAULT; on the modal span under
# moving forces and HSLM trains SEGMENTS_MODAL (default_segments)
SEGMENTS_DEFAULT = 21
SEGMENTS_MODAL = 41

# Defaults of the bridge section come from the preset; the values here are those of the default
# preset and are overwritten by whichever preset is chosen.
SCHEMA: dict[str, dict[str, Key]] = {
    "bridge": {k.name: k for k in [
        _k("preset", "str", "steel-composite-33.6", doc="span parameter set (models/data/spans)"),
        _k("length", "float", 33.6, "m", "span length between bearings", 0.0, 300.0, True),
        _k("segments", "int", 0, "-", "number of rigid segments (ends are half segments); 0 = automatic: "
           f"{SEGMENTS_MODAL} on the modal span under moving forces and HSLM trains, else {SEGMENTS_DEFAULT}, at least "
           "what the spans and sections need (default_segments)", 0, 400),
        _k("model", "choice", "auto", doc="span model: 'segments' (rigid segments, Exudyn), 'modal' (the "
           "segment model's modes: exact modal integration for moving forces and HSLM, one reduced body in the Exudyn "
           "system under vehicles) or 'auto' (the default: 'modal' for moving forces and HSLM trains, where it is "
           "exact, unless the bearings have friction; 'segments' for vehicles with bodies)",
           choices=("auto", "segments", "modal")),
        _k("modes", "int", 0, "-", "modes of the modal span (0: every mode below the EN deck filter's stop "
           "frequency 1.5 max(30 Hz, 1.5 n0, n3) and below 2 max(1.5 n0, 30 Hz), at least 3 per family)", 0, 1000),
        _k("mass_per_length", "float", 10.0e3, "kg m-1", "mass per unit length", 0.0, 1e6, True),
        _k("torsional_inertia", "float", 2.5e4, "kg m", "mass moment of inertia about x per unit length [kg m2/m]", 0.0, 1e8, True),
        _k("EI_vertical", "float", 8.26e10, "N m2", "bending stiffness, vertical plane", 0.0, 1e14, True),
        _k("EI_lateral", "float", 3.3e11, "N m2", "bending stiffness, horizontal plane", 0.0, 1e15, True),
        _k("GJ", "float", 2.0e10, "N m2", "torsional stiffness", 0.0, 1e14, True),
        _k("EA", "float", 1.3e11, "N", "axial stiffness", 0.0, 1e14, True),
        _k("GA_shear", "float", 0.0, "N", "shear stiffness kappa*G*A, 0 = rigid in shear (Euler-Bernoulli)", 0.0, 1e14),
        _k("damping_ratio", "float", 0.005, "-", "damping ratio of the first vertical bending mode (with bridge.damping "
           "= 'EN1991-2' computed: leave it out)", 0.0, 0.2),
        _k("damping", "choice", "", doc="where the damping ratio comes from: '' (bridge.damping_ratio, given or the "
           "preset's) or 'EN1991-2' (the lower limit of EN 1991-2 Table 6.6 for bridge.deck_type and the span length, "
           "the smallest over the spans of several, plus Delta zeta of eq. 6.13 with en1991.delta_zeta; "
           "resolve_damping)", choices=("", "EN1991-2")),
        _k("deck_type", "choice", "", doc="bridge type of EN 1991-2 Table 6.6, needed by bridge.damping = 'EN1991-2' "
           "('' = not given)", choices=("", *DECK_TYPES)),
        _k("mass_factor", "float", 1.0, "-", "factor on the girder's mass and torsional inertia per length (sections "
           "too): a mass bound of EN 1991-2 6.4.6.3.2 (the resonance study's bounds set it per run)", 0.0, 10.0, True),
        _k("mass_bounds", "floats", None, "-", "EN 1991-2 6.4.6.3.2 [lower, upper] factors on the mass (e.g. ballast "
           "density and thickness -/+ 30 %): the resonance study runs every variant at both, the lower bound for the "
           "deck acceleration, the upper for the resonance speeds (or its --bounds)", 0.0, 10.0, True),
        _k("damping_upper_frequency", "float", 0.0, "Hz", "second Rayleigh anchor frequency, 0 = max(30 Hz, 9 n0)", 0.0, 1e4),
        _k("bearing_spacing", "float", 2.0, "m", "lateral distance between the left and right bearings", 0.0, 30.0, True),
        _k("bearing_height", "float", 0.0, "m", "distance of the bearing plane below the span axis (the presets: their "
           "section's bearing plane; 0 = on the axis)", 0.0, 10.0),
        _k("bearing_stiffness_vertical", "float", 0.0, "N m-1", "vertical stiffness of each bearing, 0 = rigid", 0.0, 1e14),
        _k("bearing_stiffness_lateral", "float", 0.0, "N m-1", "lateral stiffness of the guides, 0 = rigid", 0.0, 1e14),
        _k("bearing_stiffness_longitudinal", "float", 0.0, "N m-1", "longitudinal stiffness of the fixed bearing, 0 = rigid "
           "(in series with pier_stiffness)", 0.0, 1e14),
        _k("pier_stiffness", "float", PIER_STIFFNESS, "N m-1", "longitudinal stiffness of the substructure (pier or "
           "abutment with its foundation) at each bearing line, in series with the line's bearings, 0 = rigid (D: "
           "Gazetas 1991 horizontal stiffness of a 10 m x 6 m spread footing on medium-dense sand, G = 50 MPa (E): "
           "1.1e9 N/m)", 0.0, 1e14),
        _k("sliding_bearing_stiffness", "float", SLIDING_BEARING_STIFFNESS, "N m-1", "horizontal stiffness of one "
           "sliding bearing while its friction sticks: its PTFE sheet in shear, G A / t (D: G = 0.17 GPa (E: PTFE, "
           "E = 0.5 GPa, nu = 0.46), A = 0.03 m2 (EN 1337-2 PTFE pressure for a ~1.4 MN bearing), t = 2.5 mm free "
           "thickness (E))", 1e6, 1e14),
        _k("track_eccentricity", "float", 0.0, "m", "lateral offset of the track centre line from the span axis (y)", -10.0, 10.0),
        _k("rail_height", "float", 1.0, "m", "top of rail above the span axis (multibody trains)", 0.0, 10.0),
        _k("spans", "floats", None, "m", "lengths of several spans in a row (bearing lines at 0, L1, L1 + L2, ...); "
           "length is then their sum", 0.0, 300.0, True),
        _k("continuous", "bool", True, doc="with spans: one girder continuous over the intermediate bearings (true) "
           "or simply supported spans in a row, each with its own bearings (false)"),
        _k("sections", "sections", None, doc="pieces of the girder with their own section: a list of tables with "
           "from, to [m] and any of " + ", ".join(("mass_per_length", "EI_vertical", "EI_lateral", "GJ", "EA",
                                                   "torsional_inertia")) + " (SI units; the rest from the preset)"),
        _k("supports", "supports", None, doc="the bearing lines' substructure, one table per line in order (A at x = 0, "
           "B, ...): line (its letter, optional, checked), fixed (true: the longitudinal fixed point of the girder(s) "
           "there; where two simply supported girders meet also 'end' or 'start': only the girder ending or starting "
           "there; one fixed line per girder; default: line A, or each simply supported girder's first line), "
           "stiffness [N/m] (the pier or abutment with its foundation, in series with the line's bearings; 0 = rigid; "
           "default bridge.pier_stiffness), friction [-] (the line's sliding bearings with nonlinear.friction = true; "
           "default nonlinear.bearing_friction)"),
    ]},
    "train": {k.name: k for k in [
        _k("kind", "choice", "moving-forces", doc="train idealisation",
           choices=("moving-forces", "hslm", "sprung-mass", "freight", "wheelset")),
        _k("name", "str", "", doc="label; for kind='hslm' the HSLM train A1..A10"),
        _k("axle_positions", "floats", None, "m", "axle positions behind the first axle (first = 0, ascending)", 0.0, 1e5),
        _k("axle_loads", "floats", None, "N", "axle loads (one per axle)", 0.0, 2e6, True),
        _k("wagon", "str", "12-132-loaded", doc="wagon parameter set used when no axle_positions are given"),
        _k("wagons", "int", 10, "-", "number of wagons", 1, 500),
        _k("locomotive", "str", "none", doc="locomotive at the head of a freight train: 'none', a preset "
           "(models/data/locomotives: 2ES6) or a .toml file of that layout"),
        _k("locomotives", "int", 1, "-", "number of locomotives at the head (with train.locomotive)", 1, 2),
        _k("mass", "float", 5750.0, "kg", "sprung mass (kind = 'sprung-mass')", 0.0, 1e6, True),
        _k("stiffness", "float", 1.595e6, "N m-1", "suspension stiffness (kind = 'sprung-mass')", 0.0, 1e10, True),
        _k("damping", "float", 0.0, "N s m-1", "suspension damping (kind = 'sprung-mass')", 0.0, 1e9),
        _k("wheel_mass", "float", 0.0, "kg", "unsprung wheel mass, 0 = massless wheel (kind = 'sprung-mass')", 0.0, 1e5),
        _k("contact_stiffness", "float", 2.0e9, "N m-1", "wheel-rail contact stiffness when wheel_mass > 0", 0.0, 1e12, True),
        _k("initial_lateral_shift", "float", 0.0, "m", "initial lateral displacement of the wheelset (kind = 'wheelset')", -0.02, 0.02),
    ]},
    "nonlinear": {k.name: k for k in [
        _k("friction", "bool", False, doc="dry friction: free-end bearings, friction wedges, centre-plate yaw, axle-box crowns"),
        _k("bearing_friction", "float", 0.03, "-", "friction coefficient of the free-end bearings "
           "(E: PTFE sliding bearing ~0.03, roller ~0.005)", 0.0, 1.0),
        _k("bearing_sticking_stiffness", "float", None, "N m-1", "longitudinal stiffness of a sliding bearing while "
           "it sticks; default (unset): the physical compliances in series, bridge.sliding_bearing_stiffness and the "
           "bearing's share of its line's bridge.pier_stiffness (models/supports.py sticking_stiffness)", 1e6, 1e14),
        _k("clearances", "bool", False, doc="gap elements: coupler slack, side-bearer clearance, axle-box pedestal gaps"),
        _k("coupler_slack", "float", 0.020, "m", "total slack per coupled pair (E: 10-50 mm)", 0.0, 0.2),
        _k("wheel_profile", "choice", "cone-1:20", doc="wheel-rail contact law: 1:20 cone (linear), S1002, "
           "or a user wheel profile (wheel_profile_file), on the rail of rail_profile", choices=("cone-1:20", "S1002", "file")),
        _k("wheel_profile_file", "str", "", doc="two columns s [mm] (from the tape circle, + to the field side), "
           "F [mm] (radius increase) when wheel_profile = 'file'"),
        _k("rail_profile", "choice", "UIC60", doc="rail head for the profile law: UIC60 (shipped profile), R65 "
           "(parameterised head, GOST R 51685 radii, status L), or rail_profile_file", choices=("UIC60", "R65", "file")),
        _k("rail_profile_file", "str", "", doc="two columns y [mm] (+ to the field side), z [mm] (down from the top), "
           "uncanted rail, or a SIMPACK .prr, when rail_profile = 'file'"),
        _k("rail_inclination", "choice", "1:40", doc="rail cant towards the track centre (profile law)",
           choices=("1:40", "1:20")),
        _k("wheel_rail_friction", "float", 0.30, "-", "wheel-rail friction coefficient for creep saturation (S1002 law)", 0.0, 1.0),
        _k("creep_law", "choice", "SHE", doc="creep saturation of the S1002 law: Shen-Hedrick-Elkins or Polach",
           choices=("SHE", "Polach")),
        _k("spin_creep", "bool", True, doc="spin creepage in the profile law (Kalker f23: yaw-rate and contact-angle spin)"),
        _k("flange_stiffness", "float", 4.0e7, "N m-1", "lateral stiffness of flange contact (E: rail + fastening + Hertz)", 0.0, 1e10, True),
    ]},
    "track": {k.name: k for k in [
        _k("gauge", "float", 1.520, "m", "track gauge, 14 mm below the rail top (C: 1520 mm network)", 1.0, 1.7),
        _k("profile_x", "floats", None, "m", "x of the vertical rail profile points (ascending, global)", -1e5, 1e5),
        _k("profile_z", "floats", None, "m", "vertical rail profile (irregularity) at profile_x, up positive", -0.1, 0.1),
        _k("irregularity", "choice", "none", doc="track irregularities of both rails over approach, span and exit: "
           "a spectrum (FRA-1..6, ERRI-low/high; models/irregularities.py) or 'file' (irregularity_file)",
           choices=("none", "FRA-1", "FRA-2", "FRA-3", "FRA-4", "FRA-5", "FRA-6", "ERRI-low", "ERRI-high", "file")),
        _k("irregularity_seed", "int", 1, "-", "seed of the generated irregularities (same seed, same track)", 0, 2 ** 31 - 1),
        _k("irregularity_wavelengths", "floats", [1.0, 120.0], "m", "[shortest, longest] wavelength of the generated "
           "irregularities", 0.1, 1000.0, True),
        _k("irregularity_file", "str", "", doc="CSV with the header 'x, z_left, z_right, y_left, y_right' [m] when "
           "irregularity = 'file'"),
        _k("rail_line", "choice", "smooth", doc="rail line under the wheels: 'smooth' (a continuous rail on an elastic "
           "bed over deck and approach, models/rail_line.py) or 'segments' (each segment's straight line, kinks at the links)",
           choices=("smooth", "segments")),
        _k("bed_modulus_vertical", "float", 1.07e8, "N m-2", "vertical modulus of the rail's bed per metre of rail (E: with "
           "a UIC60 rail its point stiffness 2k/beta is 1.5e8 N/m, the wagon files' track stiffness)", 0.0, 1e11, True),
        _k("bed_modulus_lateral", "float", 4.0e7, "N m-2", "lateral modulus of the rail's bed per metre of rail (E: 0.4 x "
           "vertical)", 0.0, 1e11, True),
        _k("rail_section", "choice", "UIC60", doc="rail section of the rail line's bending stiffness (UIC60: C, EN 13674-1; "
           "R65: L, GOST R 51685)", choices=("UIC60", "R65")),
        _k("rail_temperature_change", "float", 0.0, "K", "temperature change of the rails in the track-bridge "
           "interaction analysis (tbi.load_case; models/track_bridge.py): continuous welded rail without expansion "
           "devices takes it without additional stress", -100.0, 100.0),
        _k("rail_coupling", "bool", False, doc="the continuous welded rail as a longitudinal member of the crossings "
           "(segment span): the wheels' longitudinal forces go into the rail, which passes them to the deck and the "
           "embankments through the track's bilinear resistance (tbi.track_resistance, tbi.embankment_length, "
           "track.rail_section; toolbox/components/rail_track.py); false: they act on the span directly and the "
           "bearings carry them all"),
    ]},
    "motion": {k.name: k for k in [
        _k("speed", "speed", 80 / 3.6, "m s-1", "initial speed of the train", 0.0, 150.0, True),
        _k("acceleration", "float", 0.0, "m s-2", "constant acceleration, negative = braking", -20.0, 20.0),
        _k("start_position", "float", None, "m", "x of the first axle at t = 0; default 0 (entering the span), for "
           "freight trains -10 m: a run-in, so that setting the train in motion from its static equilibrium is over "
           "before its first axle loads the deck", -1e4, 1e4),
        _k("driving", "choice", "prescribed", doc="longitudinal motion: 'prescribed' (speed profile of speed/acceleration) "
           "or 'forces' (multibody trains: free longitudinal dynamics under [braking] and [traction])",
           choices=("prescribed", "forces")),
    ]},
    "braking": {k.name: k for k in [
        _k("enabled", "bool", False, doc="apply the brakes (motion.driving = 'forces')"),
        _k("start_position", "float", 0.0, "m", "x of the first axle when the brake is applied (< 0: before the span)", -1e4, 1e4),
        _k("shoe_force_per_axle", "float", None, "N", "total shoe pressing force per axle (default: the wagon's "
           "design value, C: 8.5 tf loaded / 3.5 tf empty, composite shoes)", 0.0, 5e5),
        _k("shoe", "choice", "composite", doc="shoe friction phi(v): composite or cast-iron (Russian traction rules), or constant",
           choices=("composite", "cast-iron", "constant")),
        _k("shoe_friction", "float", 0.3, "-", "phi when shoe = 'constant'", 0.0, 1.0),
        _k("wave_speed", "float", 280.0, "m s-1", "brake (air) wave speed along the train (L: 250-300 m/s)", 1.0, 1e5),
        _k("filling_time", "float", 10.0, "s", "brake cylinder filling time, linear rise (E: 4-30 s by mode)", 0.0, 120.0),
    ]},
    "traction": {k.name: k for k in [
        _k("force", "float", 0.0, "N", "maximum tractive force at the head of the train, 0 = none "
           "(motion.driving = 'forces')", 0.0, 2e6),
        _k("power", "float", 0.0, "W", "tractive power limit, F = min(force, power/v); 0 = no limit", 0.0, 2e7),
    ]},
    "solver": {k.name: k for k in [
        _k("time_step", "float", None, "s", "integration time step; default 1e-3 s for moving forces, "
           "5e-4 s on the modal span (exact integration: the step only samples the moving load), both at most "
           "1/(100 n0), for vehicles "
           "with bodies the largest of 1.5, 1.25, 1, 0.75, 0.5 ... ms within 1/(8 f_contact) and 1/(100 n0), "
           "at most 1.5 ms for freight trains on a smooth track (the built-in wagons and locomotive: 1.5 ms), 1 ms for "
           "the sprung mass, 0.5 ms on an excited track (irregularities, a rail profile) and for the wheelset "
           "(bench/bench_step.py)", 1.0e-6, 1.0e-2),
        _k("end_time", "float", 0.0, "s", "simulated time, 0 = until the last axle has left plus after_time", 0.0, 3600.0),
        _k("after_time", "float", 0.5, "s", "free vibration after the last axle has left", 0.0, 600.0),
        _k("spectral_radius", "float", 0.6, "-", "generalized-alpha spectral radius at infinite frequency", 0.0, 1.0),
        _k("output_step", "float", 0.0, "s", "sampling interval of the outputs, taken to the nearest whole number of time steps; 0 = automatic (every step; for freight trains every k-th step, k the most steps within "
           f"{1e3 * FREIGHT_OUTPUT_STEP:g} ms)", 0.0, 10.0),
        _k("gravity", "float", G_STANDARD, "m s-2", "gravitational acceleration (dead load; default standard "
           "gravity, the value that converts the wagon masses to axle loads)", 0.0, 100.0),
    ]},
    "en1991": {k.name: k for k in [
        _k("alpha", "float", 1.0, "-", "EN 1991-2 6.3.2(3) load classification factor alpha of LM71 (0.75 ... 1.46; "
           "1.33 recommended for international lines by some National Annexes)", 0.75, 1.46),
        _k("phi", "choice", "phi2", doc="EN 1991-2 6.4.5.2 dynamic factor of LM71 in the design envelope: 'phi2' "
           "(carefully maintained track; with phi''/2 on the run's train) or 'phi3' (standard maintenance; with "
           "phi'')", choices=("phi2", "phi3")),
        _k("delta_zeta", "bool", False, doc="with bridge.damping = 'EN1991-2': add the additional damping Delta zeta "
           "of EN 1991-2 6.4.6.3.1(3), eq. 6.13 (spans < 30 m) to the Table 6.6 value; EN offers it instead of a "
           "vehicle-bridge interaction analysis, so only for moving forces and HSLM trains"),
    ]},
    "tbi": {k.name: k for k in [
        _k("load_case", "choice", "", doc="'' (the dynamic crossing) or a quasi-static longitudinal track-bridge "
           "interaction analysis (UIC 774-3 / EN 1991-2 6.5.4, models/track_bridge.py; bridgetrain study tbi): "
           "'temperature' (deck), 'braking', 'traction', 'temperature+braking', 'temperature+traction' (the "
           "temperature first, then the train's force with the loaded resistance under it), or 'crossing' / "
           "'temperature+crossing': the dynamic crossing, then its train's own wheel forces (braking, traction, the "
           "prescribed drive) stepped through that model at every output instant (toolbox/tbi_crossing.py)",
           choices=("", *TBI_LOAD_CASES, *CROSSING_CASES)),
        _k("deck_temperature_change", "float", 35.0, "K", "uniform temperature change Delta T_N of the deck (EN "
           "1991-2 6.5.4.3(2) with EN 1991-1-5; 35 K: the UIC 774-3 1.5 value for the deck, L)", -100.0, 100.0),
        _k("deck_expansion", "float", 1.0e-5, "K-1", "thermal expansion coefficient of the deck (L: 1.0e-5 concrete "
           "and composite, 1.2e-5 steel; EN 1991-1-5 Annex C)", 0.0, 5.0e-5),
        _k("track_resistance", "choice", "ballasted", doc="longitudinal resistance law of the track (EN 1991-2 "
           "6.5.4.4 Fig. 6.20): 'ballasted' (20 / 60 kN/m unloaded / loaded, u0 2 mm) or 'direct-fastening' "
           "(40 / 60 kN/m, u0 0.5 mm)", choices=("ballasted", "direct-fastening")),
        _k("embankment_length", "float", 100.0, "m", "modelled track beyond each end of the bridge (the rail is "
           "anchored at its far ends)", 10.0, 2000.0),
        _k("loaded_length", "float", 0.0, "m", "length of the braking or traction force, from the bridge start "
           "(EN 1991-2 6.5.3: 20 kN/m up to 6000 kN braking, 33 kN/m up to 1000 kN traction); 0 = the bridge's "
           "length", 0.0, 1.0e4),
        _k("expansion_devices", "bool", False, doc="rail expansion devices at the bridge ends: the deck-end "
           "displacement limit of EN 1991-2 6.5.4.5.2(1) is then 30 mm instead of 5 mm"),
    ]},
    "fatigue": {k.name: k for k in [
        _k("section_modulus", "float", 0.0, "m3", "elastic section modulus W of the girder for the stress "
           "M_y / W in every run's fatigue metrics (max_stress_range, fatigue_damage; toolbox/fatigue.py); "
           "0 = not given: the moment's rainflow only (fatigue_dynamic_factor)", 0.0, 100.0),
        _k("detail", "float", 71.0, "MPa", "EN 1993-1-9 detail category Delta sigma_C of fatigue_damage (one of "
           "36, 40, 45, 50, 56, 63, 71, 80, 90, 100, 112, 125, 140, 160)", 36.0, 160.0),
    ]},
}


MULTIBODY_KINDS = ("sprung-mass", "freight", "wheelset")
# m, default start of a freight train before the span. Set in motion from its static equilibrium at
# rest, the train gets a start shock that, with the first axle at the span entry, rings the deck
# for the whole crossing (R1 at 40 km/h: EN acceleration +35 % starting at 0, the same within 0.2 %
# from -5, -10 and -20 m; 2 wagons at 80 km/h +8 % and time-step dependent; bench/bench_r1.py)
FREIGHT_RUN_IN = -10.0


def is_integer(value) -> bool:
    """An integer of Python or numpy (np.int64, ...), not a bool."""
    return isinstance(value, numbers.Integral) and not isinstance(value, (bool, np.bool_))


def is_number(value) -> bool:
    """A real number of Python or numpy (np.float32, np.int64, ...), not a bool."""
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def _plain_number(value):
    """A numpy scalar as the Python int or float of its value (other values as they are)."""
    if is_integer(value):
        return int(value)
    if is_number(value):
        return float(value)
    return value


def _check_string(name: str, value: str) -> None:
    lone = next((ch for ch in value if 0xD800 <= ord(ch) <= 0xDFFF), None)
    if lone is not None:
        raise ConfigError(name, value, f"a string of Unicode characters (this one has the lone surrogate "
                          f"U+{ord(lone):04X}, half of a UTF-16 pair, which no file can store)")


def _convert(section: str, key: Key, value):
    """Convert one raw value to its kind and check its range; raise ConfigError if it is bad.
    Numbers may be Python or numpy scalars (np.int64(31), np.float32(0.5)): they become Python
    int/float. None is "automatic" only for the keys whose default is None."""
    name = f"{section}.{key.name}"
    if value is None:
        if key.default is None:
            return None
        default = "the preset's value" if section == "bridge" else repr(key.default)
        raise ConfigError(name, None, key.allowed(), f"None is not a value of this key: leave the key out for "
                          f"its default, {default}")
    if isinstance(value, np.ndarray) and value.ndim == 1 and key.kind == "floats":
        value = value.tolist()
    value = _plain_number(value)
    bad = lambda: ConfigError(name, value, key.allowed())  # noqa: E731
    if key.kind == "str" or key.kind == "choice":
        if not isinstance(value, str):
            raise bad()
        _check_string(name, value)
        if key.kind == "choice" and value not in key.choices:
            raise ConfigError(name, value, key.allowed(), closest(value, key.choices))
        return value
    if key.kind == "bool":
        if not isinstance(value, (bool, np.bool_)):
            raise bad()
        return bool(value)
    if key.kind == "speed":
        try:
            value_si = parse_speed(value)
        except ValueError:
            raise bad() from None
        if not math.isfinite(value_si):
            raise bad()
        _check_range(name, key, value_si, value)
        return value_si
    if key.kind == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            raise bad()
        _check_range(name, key, value, value)
        return value
    if key.kind == "float":
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise bad()
        _check_range(name, key, float(value), value)
        return float(value)
    if key.kind == "sections":
        return _convert_sections(name, value)
    if key.kind == "supports":
        return _convert_supports(name, value)
    if key.kind == "floats":
        if value is None:
            return None
        if not isinstance(value, (list, tuple)) or not value:
            raise bad()
        out = []
        for v in value:
            if not is_number(v) or not math.isfinite(v):
                raise bad()
            _check_range(name, key, float(v), value)
            out.append(float(v))
        return out
    raise AssertionError(key.kind)


SECTION_VALUE_KEYS = ("mass_per_length", "torsional_inertia", "EI_vertical", "EI_lateral", "GJ", "EA")
# sections of one girder: k sections edge to edge need k + 1 reference points, bridge.segments <= 400
MAX_SECTIONS = 399


def _convert_sections(name: str, value) -> list | None:
    """``[bridge] sections``: a list of tables {from, to [m], section values} -> list of dicts of
    floats, each value range-checked as the bridge key of the same name."""
    if value is None:
        return None
    if not isinstance(value, (list, tuple)) or not all(isinstance(t, dict) for t in value):
        raise ConfigError(name, value, "a list of tables {from = x0, to = x1, EI_vertical = ..., ...}")
    if len(value) > MAX_SECTIONS:   # refused before any work on them (each needs reference points)
        raise ConfigError(name, f"{len(value)} tables", f"at most {MAX_SECTIONS} sections: a section needs a "
                          f"reference point at each end, and bridge.segments <= {SCHEMA['bridge']['segments'].high:g}")
    out = []
    for k, table in enumerate(value):
        where = f"{name}[{k}]"
        for key in table:
            if key not in ("from", "to", *SECTION_VALUE_KEYS):
                raise ConfigError(f"{where}.{key}", table[key], "unknown key of a section",
                                  closest(str(key), ("from", "to", *SECTION_VALUE_KEYS)))
        for key in ("from", "to"):
            if key not in table:
                raise ConfigError(f"{where}.{key}", None, "the section's start and end [m] along the girder")
        entry = {}
        for key, v in table.items():
            if not is_number(v) or not math.isfinite(v):
                raise ConfigError(f"{where}.{key}", v, "a number" + (" [m]" if key in ("from", "to") else ""))
            if key in SECTION_VALUE_KEYS:
                _check_range(f"{where}.{key}", SCHEMA["bridge"][key], float(v), v)
            entry[key] = float(v)
        if not entry["from"] >= 0.0:
            raise ConfigError(f"{where}.from", table["from"], "a position >= 0 m along the girder (0: its start)")
        if not entry["from"] < entry["to"]:
            raise ConfigError(f"{where}.to", table["to"], f"> from = {entry['from']:g} m")
        out.append(entry)
    return out


SUPPORT_KEYS = ("line", "fixed", "stiffness", "friction")
SUPPORT_STIFFNESS_MAX = 1e14    # N/m, as bridge.pier_stiffness
def _convert_supports(name: str, value) -> list | None:
    """``[bridge] supports``: a list of tables {line, fixed, stiffness, friction} -> list of
    dicts, each value checked on its own (the count and the fixed lines against the spans in
    _check_supports)."""
    if value is None:
        return None
    if not isinstance(value, (list, tuple)) or not value or not all(isinstance(t, dict) for t in value):
        raise ConfigError(name, value, "a list of tables, one per bearing line: [[bridge.supports]] fixed = true, "
                          "stiffness = 1e9, friction = 0.03")
    if len(value) > MAX_SECTIONS + 2:
        raise ConfigError(name, f"{len(value)} tables", "one table per bearing line")
    out = []
    for k, table in enumerate(value):
        where = f"{name}[{k}]"
        entry: dict[str, Any] = {}
        for key, v in table.items():
            if key not in SUPPORT_KEYS:
                raise ConfigError(f"{where}.{key}", v, "unknown key of a bearing line", closest(str(key), SUPPORT_KEYS))
            if key == "line":
                if not isinstance(v, str) or v != line_letter(k):
                    raise ConfigError(f"{where}.line", v, f"{line_letter(k)!r}: table {k + 1} is bearing line "
                                      f"{line_letter(k)} (one table per line, in order from x = 0)")
                entry[key] = v
            elif key == "fixed":
                if not (isinstance(v, bool) or v in ("start", "end")):
                    raise ConfigError(f"{where}.fixed", v, "true, false, 'end' or 'start' (the last two where two "
                                      "simply supported girders meet)")
                entry[key] = v
            else:
                high = SUPPORT_STIFFNESS_MAX if key == "stiffness" else 1.0
                unit = " [N/m]" if key == "stiffness" else " [-]"
                if not is_number(v) or not math.isfinite(v) or not 0.0 <= v <= high:
                    raise ConfigError(f"{where}.{key}", v, f"a number{unit}, >= 0 and <= {high:g}")
                entry[key] = float(v)
        out.append(entry)
    return out


def _check_supports(bridge: dict) -> None:
    """One ``bridge.supports`` table per bearing line; 'end'/'start' only where two simply
    supported girders meet; one fixed line per girder (models/supports.py fixed_ends)."""
    tables = bridge.get("supports")
    if not tables:
        return
    spans = bridge["spans"] or [bridge["length"]]
    lines = len(spans) + 1
    if len(tables) != lines:
        raise ConfigError("bridge.supports", f"{len(tables)} tables", f"{lines} tables, one per bearing line "
                          f"({', '.join(line_letter(i) for i in range(lines))}) of these {len(spans)} span(s)")
    shared = len(spans) > 1 and not bridge["continuous"]
    for k, t in enumerate(tables):
        if t.get("fixed") in ("start", "end") and not (shared and 0 < k < lines - 1):
            raise ConfigError(f"bridge.supports[{k}].fixed", t["fixed"], "true or false: 'end' and 'start' name one of "
                              "two simply supported girders meeting on a line (bridge.continuous = false, an inner line)")
    girders = 1 if not shared else len(spans)
    ends = fixed_ends(tables, len(spans), bridge["continuous"])
    for g in range(girders):
        mine = sorted(line for line, girder in ends if girder == g)
        if len(mine) != 1:
            what = ("the girder" if girders == 1 else f"girder {g + 1} (lines {line_letter(g)}-{line_letter(g + 1)})")
            found = ", ".join(line_letter(i) for i in mine) or "none"
            raise ConfigError("bridge.supports", f"fixed lines {found}", f"exactly one fixed bearing line for {what}: "
                              "set fixed = true on one line (where two girders meet: 'end' or 'start' for one of them)")


def _check_girder(bridge: dict, given: dict) -> None:
    """spans -> length = their sum (a length given as well must agree); sections inside the
    girder and not overlapping; as many reference points as the spans and sections need, within
    the segments' bound; no piece between bearing lines and section boundaries too short for
    the segment chain (_check_girder_pieces). Every bound is checked before any model work (the
    frequency of a girder of many pieces is a transfer-matrix product over them)."""
    max_segments = int(cast(float, SCHEMA["bridge"]["segments"].high))
    if bridge["spans"] and len(bridge["spans"]) > (max_segments - 1) // 2:
        raise ConfigError("bridge.spans", f"{len(bridge['spans'])} spans", f"at most {(max_segments - 1) // 2} spans: "
                          f"each holds at least 2 intervals between reference points, and bridge.segments <= "
                          f"{max_segments}")
    if bridge["spans"]:
        total = float(sum(bridge["spans"]))
        if "length" in given and not math.isclose(bridge["length"], total, rel_tol=1e-9):
            raise ConfigError("bridge.length", given["length"],
                              f"the sum of bridge.spans ({total:g} m), or left out")
        bridge["length"] = total
    _check_supports(bridge)
    sections = sorted(bridge["sections"] or [], key=lambda t: t["from"])
    for k, sec in enumerate(sections):
        if sec["to"] > bridge["length"] + 1e-9:
            raise ConfigError(f"bridge.sections[{k}].to", sec["to"], f"<= the girder length {bridge['length']:g} m")
        if k and sec["from"] < sections[k - 1]["to"] - 1e-9:
            raise ConfigError(f"bridge.sections[{k}].from", sec["from"],
                              f">= {sections[k - 1]['to']:g} m, the end of the section before it (sections must not overlap)")
    from bridgetrain.models.span import SpanParameters, segments_needed
    automatic = bridge["segments"] == 0          # resolved later (default_segments): check with the fewest it takes
    params = SpanParameters.from_config({**bridge, "segments": SEGMENTS_DEFAULT} if automatic else bridge)
    need = segments_needed(params)
    what = " and ".join(w for w in (f"{len(params.span_lengths())} span(s)" if params.spans else "",
                                    f"{len(sections)} section(s)" if sections else "") if w)
    if need > max_segments:
        key = "bridge.sections" if sections else "bridge.spans"
        raise ConfigError(key, f"{len(sections)} sections" if sections else bridge["spans"],
                          f"fewer sections or spans: these {what} need bridge.segments >= {need}, and bridge.segments "
                          f"<= {max_segments} (a reference point on every bearing line and section boundary)")
    if automatic:
        _check_girder_pieces({**bridge, "segments": max(SEGMENTS_DEFAULT, need)}, params)
        return
    if bridge["segments"] < need:
        raise ConfigError("bridge.segments", bridge["segments"], f"an integer >= {need} (and <= {max_segments}) for "
                          f"{what}: a reference point on every bearing line and section boundary, at least one "
                          "interval between them and two in every span")
    _check_girder_pieces(bridge, params)


# the shortest interval between reference points of the segment chain, as a share of their mean
# spacing d = L/(N - 1): a link's stiffness goes with 1/length, and the chain's static solution
# failed for links 1/2700 of d long (spans = [1e-3, 27], N = 21) and held down to 1/900 of d;
# 1/20 keeps a 45-fold margin and every link within a stiffness ratio of 20 of the mean
MIN_INTERVAL_SHARE = 0.05


def _check_girder_pieces(bridge: dict, params) -> None:
    """Every piece of the girder between bearing lines and section boundaries at least
    MIN_INTERVAL_SHARE x the mean reference spacing per interval it needs (two in a span
    without an inner boundary, else one): a span of 1e-9 m or a section ending a millimetre
    before a bearing would be a link a million times stiffer than the others."""
    from bridgetrain.models.span import girder_pieces

    n = bridge["segments"]
    d = params.length / (n - 1)
    shortest = MIN_INTERVAL_SHARE * d
    why = (f"with bridge.segments = {n}: no interval between reference points shorter than {MIN_INTERVAL_SHARE:g} of "
           f"their mean spacing L/(N - 1) = {d:.4g} m, a link that much stiffer than the others fails the solution; "
           "more segments allow shorter pieces")
    spans = params.span_lengths()
    for j, length in enumerate(spans):
        if length < 2 * shortest:
            raise ConfigError("bridge.spans", bridge["spans"], f"every span >= {2 * shortest:.4g} m (span {j + 1} is "
                              f"{length:g} m) {why}")
    sections = bridge["sections"] or []
    for a, b, _, whole in girder_pieces(params):
        if whole or b - a >= shortest:
            continue
        for k, sec in enumerate(sections):
            for end in ("from", "to"):
                if math.isclose(sec[end], a, abs_tol=1e-9) or math.isclose(sec[end], b, abs_tol=1e-9):
                    raise ConfigError(f"bridge.sections[{k}].{end}", sec[end], f"at least {shortest:.4g} m from "
                                      f"every bearing line and other section boundary, or on it (the piece "
                                      f"{a:g} ... {b:g} m is {b - a:.3g} m long) {why}")


def _check_range(name: str, key: Key, v: float, raw) -> None:
    if key.low is not None and (v < key.low or (key.low_open and v <= key.low)):
        raise ConfigError(name, raw, key.allowed())
    if key.high is not None and v > key.high:
        raise ConfigError(name, raw, key.allowed())


def read_toml(path: str | os.PathLike) -> dict:
    """Read a TOML configuration file; an unreadable or malformed file is a ConfigError."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError("config", str(p), "a readable TOML file", exc.strerror or str(exc)) from None
    except UnicodeDecodeError as exc:
        raise ConfigError("config", str(p), "a TOML file in UTF-8", f"byte {exc.start} is not UTF-8") from None
    return parse_toml_text(text, str(p))


def parse_toml_text(text: str, origin: str = "<text>") -> dict:
    """Parse TOML text; malformed text is a ConfigError naming the origin."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError("config", origin, "valid TOML", str(exc)) from None


def check_known_keys(raw: dict) -> None:
    """Reject unknown sections and keys, suggesting the closest valid name."""
    if not isinstance(raw, dict):
        raise ConfigError("config", raw, "a table of sections")
    for section, table in raw.items():
        if not isinstance(section, str):
            raise ConfigError("config", raw, f"section names that are strings (not {section!r} of type "
                              f"{type(section).__name__})", "valid: " + ", ".join(SCHEMA))
        if section not in SCHEMA:
            raise ConfigError(section, "[section]", "unknown section", closest(section, SCHEMA))
        if not isinstance(table, dict):
            raise ConfigError(section, table, "a table [section] of keys")
        for key in table:
            if not isinstance(key, str):
                raise ConfigError(f"{section}.{key!r}", table[key], f"key names that are strings (not of type "
                                  f"{type(key).__name__})", closest(str(key), SCHEMA[section]))
            if key not in SCHEMA[section]:
                raise ConfigError(f"{section}.{key}", table[key], "unknown key",
                                  closest(key, SCHEMA[section]))


def parse_override(text: str) -> tuple[str, str, Any]:
    """Parse ``section.key=value`` from the command line; the value is read as TOML, else as a string."""
    if "=" not in text or "." not in text.split("=", 1)[0]:
        raise ConfigError("--set", text, "section.key=value, e.g. motion.speed=\"90 km/h\"")
    lhs, rhs = text.split("=", 1)
    section, key = lhs.strip().split(".", 1)
    try:
        value = tomllib.loads(f"v = {rhs.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        value = rhs.strip()
    return section, key, value


def merge(base: dict, overrides: dict) -> dict:
    """Return ``base`` with the sections/keys of ``overrides`` replacing its own (deep copy)."""
    out = copy.deepcopy(base)
    for section, table in overrides.items():
        out.setdefault(section, {})
        out[section].update(copy.deepcopy(table))
    return out


def resolve(raw: dict) -> dict:
    """Validate a raw configuration and return the fully resolved one (every key, SI values).

    Order: unknown keys are rejected; the bridge preset and the train generator fill the keys the
    user left out; every value is converted and range-checked; cross-key checks run last.
    """
    from bridgetrain.models import presets, trains  # late import: models depend on nothing here

    check_known_keys(raw)
    raw = copy.deepcopy(raw)
    resolved: dict[str, dict] = {}
    for section, keys in SCHEMA.items():
        table = raw.get(section, {})
        if section == "bridge":
            preset_name = table.get("preset", keys["preset"].default)
            if not isinstance(preset_name, str):
                raise ConfigError("bridge.preset", preset_name, "a preset name",
                                  "valid: " + ", ".join(presets.span_names()))
            base = presets.span_preset(preset_name)  # raises ConfigError with suggestions
            table = {**base, **table}
        out = {}
        for name, key in keys.items():
            value = table.get(name, key.default)
            out[name] = _convert(section, key, value)   # None: the key's automatic value, if it has one
        resolved[section] = out
        if section == "bridge":
            if out["segments"] == 1:
                raise ConfigError("bridge.segments", 1, "0 (automatic) or an integer >= 2 and <= 400")
            _check_girder(out, raw.get("bridge", {}))
    resolve_damping(resolved, raw.get("bridge", {}))
    check_mass_bounds(resolved["bridge"].get("mass_bounds"), "bridge.mass_bounds")
    trains.resolve_axles(resolved["train"])  # fills axle_positions/axle_loads, checks consistency
    if resolved["bridge"]["model"] == "auto":
        resolved["bridge"]["model"] = default_span_model(resolved)
    if resolved["bridge"]["segments"] == 0:
        resolved["bridge"]["segments"] = default_segments(resolved)
        _check_girder(resolved["bridge"], raw.get("bridge", {}))
    if resolved["motion"]["start_position"] is None:
        resolved["motion"]["start_position"] = FREIGHT_RUN_IN if resolved["train"]["kind"] == "freight" else 0.0
    _check_profile(resolved["track"])
    _check_profile_files(resolved["nonlinear"])
    spec = None
    if resolved["train"]["kind"] in MULTIBODY_KINDS:
        from bridgetrain.models.train_builder import vehicle_spec
        spec = vehicle_spec(resolved)[0]
    if resolved["solver"]["time_step"] is None:
        resolved["solver"]["time_step"] = default_time_step(resolved, spec)
    _cross_checks(resolved)
    if spec is not None:
        from bridgetrain.models.train_builder import check_vehicle
        check_vehicle(resolved, spec)
    return resolved


def check_mass_bounds(bounds, name: str) -> None:
    """Mass bounds (EN 1991-2 6.4.6.3.2): None, or [lower, upper] factors with 0 < lower <= upper
    (ConfigError naming ``name``)."""
    if bounds is None:
        return
    values = list(bounds)
    if len(values) != 2 or not 0.0 < values[0] <= values[1]:
        raise ConfigError(name, values, "two factors [lower, upper] on the mass with 0 < lower <= upper, e.g. [0.9, 1.3]")


def resolve_damping(cfg: dict, written: dict) -> None:
    """The span's damping ratio, in one place: ``bridge.damping = ""`` keeps bridge.damping_ratio
    (given, or the preset's); ``"EN1991-2"`` sets it to the lower limit of EN 1991-2 Table 6.6 for
    bridge.deck_type and the span length (several spans: the smallest over them), plus Delta zeta
    of eq. 6.13 with en1991.delta_zeta (en1991.girder_damping). ``written``: the [bridge] keys as
    written; a damping_ratio written there must then be left out or be that value (a stored
    resolved configuration carries it). Every reader of the ratio (SpanParameters.damping_ratio:
    the Rayleigh damping of the segment span, the modal span's modal damping) gets the resolved
    value from ``cfg``."""
    from bridgetrain import en1991

    b = cfg["bridge"]
    delta = cfg["en1991"]["delta_zeta"]
    if b["damping"] != "EN1991-2":
        if delta:
            raise ConfigError("en1991.delta_zeta", True, "false unless bridge.damping = 'EN1991-2' (Delta zeta is "
                              "added to the Table 6.6 value; with a given bridge.damping_ratio write the total)")
        return
    if not b["deck_type"]:
        raise ConfigError("bridge.deck_type", b["deck_type"], "one of " + ", ".join(repr(t) for t in DECK_TYPES)
                          + " with bridge.damping = 'EN1991-2' (the bridge type of EN 1991-2 Table 6.6)")
    kind = cfg["train"]["kind"]
    if delta and kind in MULTIBODY_KINDS:
        raise ConfigError("en1991.delta_zeta", True, f"false with train.kind = {kind!r}: EN 1991-2 6.4.6.3.1(3) "
                          "offers Delta zeta instead of a vehicle-bridge interaction analysis, and vehicles with "
                          "bodies are one (for moving forces and HSLM trains only)")
    got = en1991.girder_damping(b["deck_type"], b["spans"] or [b["length"]], delta)
    if "damping_ratio" in written and not math.isclose(b["damping_ratio"], got["ratio"], rel_tol=1e-9, abs_tol=1e-15):
        raise ConfigError("bridge.damping_ratio", written["damping_ratio"], f"left out with bridge.damping = "
                          f"'EN1991-2', which gives {got['ratio']:.6g} (or bridge.damping = '' to use the value given)")
    b["damping_ratio"] = got["ratio"]


MODAL_BY_DEFAULT = ("moving-forces", "hslm")   # train kinds that run on the modal span unless told otherwise


def default_span_model(cfg: dict) -> str:
    """The span model of ``bridge.model = "auto"``: "modal" for moving forces and HSLM trains
    (exact modal integration of the segment model's modes: the same peaks within 1 % at ~1/100
    of the time, tests/verification/test_modal_span.py), unless the sliding bearings have
    friction (the modal span's bearings are linear); "segments" for every other train (vehicles
    stay on the segment span until the modal span carries all it does)."""
    modal = cfg["train"]["kind"] in MODAL_BY_DEFAULT and not bearing_friction_on(cfg) and not cfg["track"]["rail_coupling"]
    return "modal" if modal else "segments"


def _line_frictions(cfg: dict) -> list:
    """The friction coefficient each ``bridge.supports`` table gives its line (None: not given)."""
    return [t.get("friction") for t in (cfg["bridge"].get("supports") or ())]


def bearing_friction_on(cfg: dict) -> bool:
    """True when sliding bearings have friction: nonlinear.friction and a coefficient > 0 on a
    line (bridge.supports' friction, else nonlinear.bearing_friction)."""
    nl = cfg["nonlinear"]
    values = [nl["bearing_friction"] if f is None else f for f in _line_frictions(cfg)] or [nl["bearing_friction"]]
    return bool(nl["friction"]) and max(values) > 0


def default_segments(cfg: dict) -> int:
    """bridge.segments = 0: SEGMENTS_MODAL (41) on the modal span under moving forces and HSLM
    trains, else SEGMENTS_DEFAULT (21); at least what the spans and sections need. Why 41 there:
    a rigid segment of length l adds (j pi l / L)^2 / 12 to mode j's modal mass (its rotary
    inertia m l^2 / 12), so the third mode's deck acceleration, inside the EN 1990 range, comes
    out 1.9 % low at 21 segments and 0.5 % at 41 (HSLM on the 15 m benchmark against the
    continuous beam, tests/verification/test_deck_acceleration_envelope.py); on the modal span
    the segments cost only the model's set-up. The segment span keeps 21 (its Exudyn cost grows
    with them; f1..f3 within 1e-3 of Euler-Bernoulli, tests/verification/test_span_frequencies.py)."""
    from bridgetrain.models.span import SpanParameters, segments_needed
    b = cfg["bridge"]
    wanted = SEGMENTS_MODAL if b["model"] == "modal" and cfg["train"]["kind"] in MODAL_BY_DEFAULT else SEGMENTS_DEFAULT
    need = segments_needed(SpanParameters.from_config({**b, "segments": SEGMENTS_DEFAULT}))
    return int(min(max(wanted, need), cast(float, SCHEMA["bridge"]["segments"].high)))


def _check_profile(track: dict) -> None:
    x, z = track["profile_x"], track["profile_z"]
    if (x is None) != (z is None):
        raise ConfigError("track.profile_z" if z is None else "track.profile_x", None,
                          "given together with " + ("track.profile_x" if z is None else "track.profile_z"))
    if x is not None:
        if len(x) != len(z) or len(x) < 2:
            raise ConfigError("track.profile_z", f"{len(z)} values", f"one height per profile_x point ({len(x)}), at least 2")
        if any(b <= a for a, b in zip(x, x[1:])):
            raise ConfigError("track.profile_x", x, "strictly ascending positions")


PROFILE_LIMIT = 200.0   # mm, |coordinates| of a wheel or rail profile point
FLANGE_SPAN = 5.0       # mm, least range of heights of a wheel profile (tread to flange tip ~28 mm)
GAUGE_DEPTH = 14.0      # mm below the rail top, where the gauge is measured (EN 13848-1)


def _check_profile_files(nl: dict) -> None:
    """A wheel/rail profile file given where the choice asks for one, readable, with its content
    checked before any run: >= 10 finite points of two columns in a plausible range (|v| <=
    PROFILE_LIMIT mm), a wheel with distinct s and a flange (heights spanning >= FLANGE_SPAN mm),
    a rail with a gauge face reaching GAUGE_DEPTH mm below its top on the gauge side."""
    from bridgetrain.inputs import exists, read_with
    from bridgetrain.nonlinear.profiles import read_two_column

    for what in ("wheel", "rail"):
        name = f"nonlinear.{what}_profile_file"
        path = nl[f"{what}_profile_file"]
        if nl[f"{what}_profile"] != "file":
            continue
        if not path:
            raise ConfigError(name, path, f"a profile file path when nonlinear.{what}_profile = 'file'")
        if not exists(path, name):       # the case's data of the file (bridgetrain.inputs)
            raise ConfigError(name, path, "an existing file")
        try:
            points = read_with(read_two_column, path, name)
        except (OSError, ValueError) as e:
            raise ConfigError(name, path, f"a readable profile file of two numeric columns ({e})") from None
        if points.shape[0] < 10 or np.unique(points[:, 0]).size != points.shape[0]:
            raise ConfigError(name, path, "at least 10 points of two numeric columns with distinct first values")
        if not np.all(np.isfinite(points)):
            raise ConfigError(name, path, "finite numbers only (the file has NaN or inf)")
        if np.abs(points).max() > PROFILE_LIMIT:
            raise ConfigError(name, path, f"coordinates in mm within +-{PROFILE_LIMIT:g} (is the file in m?)")
        if what == "wheel":
            if np.ptp(points[:, 1]) < FLANGE_SPAN:
                raise ConfigError(name, path, f"a wheel profile with a flange (heights spanning >= {FLANGE_SPAN:g} mm; "
                                  f"this one spans {np.ptp(points[:, 1]) * 1e3:.3g} um)")
        else:
            from bridgetrain.nonlinear.rail_profiles import rail_profile
            rail = read_with(lambda p: rail_profile("file", nl["rail_inclination"], p), path, name)
            gauge = rail[rail[:, 0] < -20.0]
            if gauge.size == 0 or gauge[:, 1].max() < GAUGE_DEPTH:
                raise ConfigError(name, path, f"a rail head with a gauge face (points at y < -20 mm reaching "
                                  f"{GAUGE_DEPTH:g} mm below the top; y to the field side, z down)")


def _check_irregularity(cfg: dict) -> None:
    """Irregularities need a vehicle with bodies (they act at the wheel-rail contacts); a file is
    read and checked here; the wavelengths must be [shortest, longest]."""
    track = cfg["track"]
    name = track["irregularity"]
    if name == "none":
        return
    kind = cfg["train"]["kind"]
    if kind not in MULTIBODY_KINDS:
        raise ConfigError("track.irregularity", name, f"'none' with train.kind = {kind!r}: moving forces have no mass "
                          "under them to ride over a track (use kind 'sprung-mass', 'wheelset' or 'freight')")
    w = track["irregularity_wavelengths"]
    if len(w) != 2 or not w[0] < w[1]:
        raise ConfigError("track.irregularity_wavelengths", w, "[shortest, longest] wavelength [m], shortest < longest")
    if name == "file":
        from bridgetrain.inputs import exists, read_with
        from bridgetrain.models.irregularities import read_file
        path = track["irregularity_file"]
        if not path or not exists(path, "track.irregularity_file"):     # the case's data (bridgetrain.inputs)
            raise ConfigError("track.irregularity_file", path, "an existing CSV file when track.irregularity = 'file'")
        try:
            track_file = read_with(read_file, path, "track.irregularity_file")
        except (OSError, ValueError, UnicodeDecodeError) as e:
            raise ConfigError("track.irregularity_file", path, f"a track file: {e}") from None
        (x0, x1), t_end = wheel_travel(cfg)
        covered = float(track_file.x[0]), float(track_file.x[-1])
        if covered[0] > x0 + 1e-6 or covered[1] < x1 - 1e-6:
            raise ConfigError("track.irregularity_file", path,
                              f"a track file covering x = {x0:.6g} .. {x1:.6g} m, the rails under the wheels during "
                              f"the run (the last axle at t = 0 to the first axle at the end, t = {t_end:.6g} s); "
                              f"the file covers x = {covered[0]:.6g} .. {covered[1]:.6g} m (outside it the track "
                              "would be smooth)")


def wheel_travel(cfg: dict) -> tuple[tuple[float, float], float]:
    """((x_min, x_max) [m], end time [s]) of a resolved configuration: the track the wheels
    travel over during the run, from the last axle at t = 0 to the first axle at the end time
    (for motion.driving = "forces" from the rigid-train estimate of the motion that sizes the run,
    at its last speed beyond it)."""
    from bridgetrain.case import Case

    case = Case(cfg)
    t_end = case.end_time()
    if cfg["motion"]["driving"] == "forces":
        from bridgetrain.models.longitudinal import nominal_motion
        t, x, v = nominal_motion(cfg, case.span.length + case.axle_positions[-1])
        x_end = float(np.interp(t_end, t, x)) if t_end <= t[-1] else float(x[-1] + max(v[-1], 0.0) * (t_end - t[-1]))
    else:
        x_end = float(case.motion.position(t_end))
    start = float(cfg["motion"]["start_position"])
    return (start - float(case.axle_positions[-1]), max(x_end, start)), t_end


def _check_driving(cfg: dict) -> None:
    m = cfg["motion"]
    if m["driving"] == "forces":
        if cfg["train"]["kind"] not in ("freight",):
            raise ConfigError("motion.driving", "forces", "'prescribed' unless train.kind = 'freight'")
        if m["acceleration"] != 0.0:
            raise ConfigError("motion.acceleration", m["acceleration"],
                              "0 with motion.driving = 'forces' (braking and traction come from [braking], [traction])")
    else:
        if cfg["braking"]["enabled"]:
            raise ConfigError("braking.enabled", True, "false unless motion.driving = 'forces'")
        if cfg["traction"]["force"] > 0:
            raise ConfigError("traction.force", cfg["traction"]["force"], "0 unless motion.driving = 'forces'")


def _check_span_model(cfg: dict) -> None:
    if cfg["bridge"]["model"] != "modal":
        return
    if bearing_friction_on(cfg):
        own = _line_frictions(cfg)
        key, value = (("bridge.supports", f"friction {max(f for f in own if f is not None):g} on a line")
                      if any(f is not None and f > 0 for f in own) else
                      ("nonlinear.bearing_friction", cfg["nonlinear"]["bearing_friction"]))
        raise ConfigError(key, value,
                          "0 with bridge.model = 'modal' and nonlinear.friction = true: the modal span's bearings are "
                          "linear (the sliding bearings' friction needs bridge.model = 'segments')")


def modal_mode_count(params, geometry) -> int:
    """The number of modes of the segment model (the modal span's modes come from it): 6
    coordinates per segment (rigid body, Tait-Bryan rotations) minus one per rigidly restrained
    bearing axis (algebraic constraints, projected out; elastic bearings add none)."""
    from bridgetrain.models.supports import default_bearings

    rigid = sum(1 for br in default_bearings(params, geometry) for k in br.axes if k == 0.0)
    return 6 * geometry.x_ref.size - rigid


def _check_modes(bridge: dict, params, geometry) -> None:
    """``bridge.modes`` at most the modes the modal span has (modal_mode_count)."""
    if bridge["model"] != "modal" or bridge["modes"] <= 0:
        return
    available = modal_mode_count(params, geometry)
    if bridge["modes"] > available:
        raise ConfigError("bridge.modes", bridge["modes"], f"0 (the automatic set) or an integer <= {available}, the "
                          f"number of modes of this span with bridge.segments = {bridge['segments']} (6 per segment "
                          "minus the rigid bearing axes); more segments give more modes")


def _check_locomotive(cfg: dict) -> None:
    name = cfg["train"]["locomotive"]
    if name != "none" and cfg["train"]["kind"] != "freight":
        raise ConfigError("train.locomotive", name, f"'none' with train.kind = {cfg['train']['kind']!r} "
                          "(a locomotive heads a freight train)")


def _check_tbi(cfg: dict) -> None:
    """The crossing load cases need wheels that carry longitudinal forces (a multibody train);
    the rail coupling the segment span."""
    if cfg["track"]["rail_coupling"] and cfg["bridge"]["model"] != "segments":
        raise ConfigError("track.rail_coupling", True, f"false with bridge.model = {cfg['bridge']['model']!r}: the rail "
                          "is coupled to the segment span (bridge.model = 'segments')")
    load_case, kind = cfg["tbi"]["load_case"], cfg["train"]["kind"]
    if load_case in CROSSING_CASES and kind not in MULTIBODY_KINDS:
        raise ConfigError("tbi.load_case", load_case, f"one of the EN load cases with train.kind = {kind!r}: "
                          f"'{load_case}' takes the wheel forces of a multibody train ("
                          + ", ".join(repr(k) for k in MULTIBODY_KINDS) + ")")


def _cross_checks(cfg: dict) -> None:
    from bridgetrain.fatigue import check_detail
    check_detail(cfg["fatigue"]["detail"], "fatigue.detail")
    _check_tbi(cfg)
    _check_locomotive(cfg)
    _check_span_model(cfg)
    _check_driving(cfg)
    _check_irregularity(cfg)
    b, s = cfg["bridge"], cfg["solver"]
    from bridgetrain.models.span import SpanParameters, span_geometry
    params = SpanParameters.from_config(b)
    geometry = span_geometry(params)   # a girder that cannot be cut as asked is refused here (ParameterError)
    _check_modes(b, params, geometry)
    kind = cfg["train"]["kind"]
    if kind in MULTIBODY_KINDS and not s["gravity"] > 0:
        raise ConfigError("solver.gravity", s["gravity"], f"> 0 m s-2 with train.kind = {kind!r}: the vehicles stand "
                          "on unilateral wheel-rail contacts, and their static equilibrium and static wheel loads Q0 "
                          "come from their weight (0 is for moving forces and HSLM trains, whose loads are given)")
    n0 = params.vertical_frequency(1)
    h_max = 1.0 / (100.0 * n0)
    if s["time_step"] > h_max:
        raise ConfigError("solver.time_step", s["time_step"],
                          f"at most {h_max:.3g} s = 1/(100 n0) to resolve the first vertical mode "
                          f"(n0 = {n0:.3g} Hz)")
    if s["output_step"] and s["output_step"] < s["time_step"]:
        raise ConfigError("solver.output_step", s["output_step"],
                          f"0 (every step) or >= solver.time_step = {s['time_step']:g} s")


def to_toml(cfg: dict) -> str:
    """Write a resolved configuration as TOML text (exact floats, so a rerun is identical)."""
    lines = ["# bridgetrain resolved configuration (SI units)"]
    for section, table in cfg.items():
        lines.append(f"\n[{section}]")
        for key, value in table.items():
            if value is None:
                continue
            lines.append(f"{key} = {_toml_value(value)}")
    return "\n".join(lines) + "\n"


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, str):
        return toml_string(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(type(v))


# the characters a TOML basic string must escape: ", \\, and the control characters U+0000-U+001F, U+007F
_TOML_ESCAPES = {'"': '\\"', "\\": "\\\\", "\b": "\\b", "\t": "\\t", "\n": "\\n", "\f": "\\f", "\r": "\\r"}


def toml_string(text: str) -> str:
    """``text`` as a TOML basic string: every Unicode scalar value written as itself (UTF-8 in the
    file), only ", \\ and the control characters escaped (json.dumps would write a character
    outside the BMP as a UTF-16 surrogate pair, which TOML does not allow)."""
    out = []
    for ch in text:
        if ch in _TOML_ESCAPES:
            out.append(_TOML_ESCAPES[ch])
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append(f"\\u{ord(ch):04X}")
        elif 0xD800 <= ord(ch) <= 0xDFFF:
            raise ValueError(f"a lone surrogate U+{ord(ch):04X} is not a Unicode character (it cannot be stored)")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def describe_keys() -> str:
    """A table of all configuration keys with unit, default and allowed values (for --help)."""
    from bridgetrain.config_docs import default_text  # [bridge]: the default preset's values
    rows = []
    for section, keys in SCHEMA.items():
        for key in keys.values():
            rows.append(f"{section}.{key.name:<32} {default_text(section, key):<24} {key.unit or '-':<8} "
                        f"{key.allowed():<60} {key.doc}")
    return "\n".join(rows)
