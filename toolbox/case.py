"""A Case: one fully resolved and validated configuration, the input of every run."""
from __future__ import annotations

import copy
import hashlib
import os
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from bridgetrain import config as cfg
from bridgetrain.errors import ConfigError
from bridgetrain.solver_settings import SolverSettings

MAX_STEPS = 100_000_000   # time steps of one run


@dataclass(frozen=True)
class Case:
    """A validated configuration (every key resolved to SI values) plus typed views of it.

    Build with ``Case.default()``, ``Case.from_toml(path)``, ``Case.from_dict(raw)`` or
    ``case.with_changes({"motion.speed": "90 km/h"})``; invalid input raises ``ConfigError``.
    ``config`` is the resolved dictionary; ``user`` what was written (presets and defaults not
    filled in), from which every change is resolved anew, so explicit keys survive a change of
    preset and derived keys follow it.
    """

    config: dict
    user: dict = field(default_factory=dict, compare=False)
    # {parameter: (path, bytes)} of the input files the configuration reads (bridgetrain.inputs):
    # read once when the case is made, then used by every reader of the case and stored with its
    # results; ``refused`` {path: (parameter, origin)}: paths a stored configuration names without
    # stored data (Case.from_stored: never opened)
    inputs: dict = field(default_factory=dict, compare=False, repr=False)
    refused: dict = field(default_factory=dict, compare=False, repr=False)

    # --- constructors ----------------------------------------------------------------
    @classmethod
    def from_dict(cls, raw: dict | None = None, inputs: dict | None = None, refused: dict | None = None) -> Case:
        """The case of configuration ``raw`` (as written). ``inputs`` {parameter: (path, bytes)}:
        input files' data to use instead of reading the paths (another case's, or stored in a
        results file); ``refused``: paths never to open (Case.from_stored)."""
        from bridgetrain import inputs as files
        with files.using({path: data for path, data in (inputs or {}).values()}, refused):
            config = cfg.resolve(raw or {})
            snapshot = files.snapshot(config)
        case = cls(config, copy.deepcopy(raw or {}), snapshot, dict(refused or {}))
        case.check_run_length()
        return case

    @classmethod
    def from_stored(cls, text: str, inputs: dict, origin: str, config: dict | None = None,
                    changes: dict | None = None) -> Case:
        """The case of a configuration stored in a results file (``text``, resolved TOML) with the
        input files stored with it (``inputs`` {parameter: (path, bytes)}, bridgetrain.inputs.stored):
        their data is used and a path the stored configuration names without stored data is
        refused, never opened (``origin`` names the file in messages).

        ``config`` (a configuration as written, e.g. ``run CONFIG --from FILE RUN``) and
        ``changes`` ({"section.key": value}, --set) apply on top as ``with_changes`` would on
        the configuration as written: every key whose stored value is the one the rest of the
        configuration gives it anyway (the preset's span values, the automatic segments, span
        model, time step, start position, the train's generated axles and name) counts as
        derived and follows the change (stored_as_written), so the configuration stored with the
        new run is the one it computes (issue 30 family 14: a new preset or train kind on top of
        a stored configuration kept the old span's values and the old train's axles). The input
        files CONFIG or --set name are read from disk."""
        from bridgetrain import inputs as files
        stored = cfg.parse_toml_text(text, origin)
        layers = [layer for layer in (config, _overrides_to_dict(changes)) if layer]
        fresh = {path for layer in layers for path in files.paths(layer).values()}
        data, refused = files.overlay_of(stored, inputs, origin, fresh)
        kept = {p: (path, data[path]) for p, path in files.paths(stored).items() if path in data}
        if not layers:
            return cls.from_dict(stored, kept, refused)
        with files.using(data, refused):
            written = stored_as_written(stored)
        raw = written
        for layer in layers:
            raw = cfg.merge(raw, layer)
        return cls.from_dict(raw, kept, refused)

    def check_run_length(self) -> None:
        """At most MAX_STEPS time steps (the solver counts them in a 32-bit integer, and every
        output sample is kept in memory): ConfigError naming the keys otherwise."""
        s = self.solver
        steps = s.end_time / s.time_step
        if not np.isfinite(steps) or steps > MAX_STEPS:
            raise ConfigError("solver.time_step", s.time_step,
                              f"a step that gives at most {MAX_STEPS:.0e} steps over the run "
                              f"(solver.end_time or the crossing: {s.end_time:g} s; here {steps:.3g} steps)")

    @classmethod
    def default(cls) -> Case:
        """The built-in default case (models/data/cases/default.toml): ten loaded 12-132
        gondolas as rigid-body vehicles with every nonlinear element, 80 km/h, 33.6 m span."""
        return cls.from_dict(default_case_raw())

    @classmethod
    def from_toml(cls, path: str | os.PathLike | None = None, overrides: list[str] | dict | None = None) -> Case:
        """Read a TOML file (None = the built-in default case) and apply ``section.key=value``
        overrides. A file starts from the schema defaults, not from the default case."""
        raw = cfg.read_toml(path) if path is not None else default_case_raw()
        return cls.from_dict(cfg.merge(raw, _overrides_to_dict(overrides)))

    @classmethod
    def from_toml_text(cls, text: str, inputs: dict | None = None) -> Case:
        """A case from the text of a TOML configuration (``inputs``: the input files' data, as ``from_dict``)."""
        return cls.from_dict(cfg.parse_toml_text(text), inputs)

    def with_changes(self, changes: dict) -> Case:
        """A new case with ``{"section.key": value}`` changes on top of what the user wrote,
        resolved and validated anew (a new bridge preset fills the keys the user did not set).
        The input files keep this case's data (a path the changes name anew is read)."""
        return Case.from_dict(cfg.merge(copy.deepcopy(self.user), _overrides_to_dict(changes)), self.inputs,
                              self.refused)

    def without_friction(self) -> Case:
        """This case with every friction element off (nonlinear.friction = false) on the same span:
        its model and segments stay those resolved here (friction in the sliding bearings is what
        makes the automatic span model the segment span, so turning it off must not change the
        span an influence line or a linear analysis is made of)."""
        b = self.config["bridge"]
        return self.with_changes({"nonlinear.friction": False, "bridge.model": b["model"],
                                  "bridge.segments": b["segments"]})

    # --- views -------------------------------------------------------------------------
    @cached_property
    def solver(self) -> SolverSettings:
        """The solver settings (toolbox/solver_settings.py): time step, output step, lagged-update
        interval, spectral radius, discontinuous iteration, simulated time, gravity; resolved once."""
        return SolverSettings.from_config(self.config, self.end_time())

    @property
    def toml(self) -> str:
        """The resolved configuration as TOML text (reruns exactly)."""
        return cfg.to_toml(self.config)

    @property
    def config_hash(self) -> str:
        """Short SHA-256 of the resolved configuration text."""
        return hashlib.sha256(self.toml.encode()).hexdigest()[:12]

    @property
    def span(self):
        """The span parameters (models/span.SpanParameters) of ``[bridge]``."""
        from bridgetrain.models.span import SpanParameters
        return SpanParameters.from_config(self.config["bridge"])

    @property
    def motion(self):
        """The speed profile (speed [m s-1], acceleration [m s-2], start position [m]) of ``[motion]``."""
        from bridgetrain.models.motion import SpeedProfile
        m = self.config["motion"]
        return SpeedProfile(m["speed"], m["acceleration"], m["start_position"])

    @property
    def axle_positions(self) -> np.ndarray:
        """Axle positions behind the first axle [m]."""
        return np.asarray(self.config["train"]["axle_positions"], dtype=float)

    @property
    def axle_loads(self) -> np.ndarray:
        """Static axle loads [N]."""
        return np.asarray(self.config["train"]["axle_loads"], dtype=float)

    @property
    def speed(self) -> float:
        """Initial speed [m s-1]."""
        return self.config["motion"]["speed"]

    def end_time(self) -> float:
        """Simulated time [s]: solver.end_time, or until the last axle has left plus after_time."""
        s = self.config["solver"]
        if s["end_time"] > 0:
            return s["end_time"]
        if self.config["motion"]["driving"] == "forces":
            from bridgetrain.models.longitudinal import nominal_motion
            t, _, _ = nominal_motion(self.config, self.span.length + self.axle_positions[-1])
            return float(t[-1] + s["after_time"])
        t_exit = self.motion.time_to_reach(self.span.length + self.axle_positions[-1])
        if not np.isfinite(t_exit):  # the train stops on or before the span
            t_exit = self.motion.stop_time
        return float(t_exit + s["after_time"])


# keys a resolved configuration fills itself when they are not written (besides the span preset's)
DERIVED = (("bridge", "length"), ("bridge", "segments"), ("bridge", "model"), ("train", "name"),
           ("train", "axle_positions"), ("train", "axle_loads"), ("motion", "start_position"), ("solver", "time_step"))


def stored_as_written(resolved: dict) -> dict:
    """The configuration as written that a stored resolved configuration is: ``resolved`` without
    the keys whose values the rest of it gives anyway (every [bridge] key but the preset: the
    preset's or the schema's value; and DERIVED), so that a change on top of it (a new preset, a
    new train kind) is resolved as Case.with_changes resolves one: the derived keys follow it.
    It resolves to ``resolved`` again, key by key (the keys without which it would not are kept;
    if none is found, ``resolved`` itself). With ``bridge.damping = "EN1991-2"`` the damping ratio
    is computed from bridge.deck_type and the spans (config.resolve_damping): those two choices
    stay written and the ratio is left out (in every answer), so that it follows a change of the spans."""
    whole = copy.deepcopy(resolved)
    bridge = resolved.get("bridge", {})
    kept = ("damping", "deck_type") if bridge.get("damping") == "EN1991-2" else ()
    if kept:
        whole["bridge"].pop("damping_ratio", None)
    candidates = [("bridge", k) for k in whole.get("bridge", {}) if k != "preset" and k not in kept]
    candidates += [key for key in DERIVED if key[1] in resolved.get(key[0], {}) and key not in candidates]
    removed = set(candidates)
    for _ in range(len(candidates) + 1):
        written = copy.deepcopy(whole)
        for section, key in removed:
            written[section].pop(key, None)
        try:
            got = cfg.resolve(written)
        except ConfigError as exc:
            section, _, key = str(exc.key).partition(".")
            if (section, key) not in removed:
                return whole
            removed.discard((section, key))
            continue
        differ = {(s, k) for (s, k) in removed if got[s].get(k) != whole[s].get(k)}
        if not differ:
            same = all(got[s].get(k) == resolved.get(s, {}).get(k) for s in got for k in got[s])
            return written if same else whole
        # the written keys first: a DERIVED key may differ only because one of them is missing
        removed -= (differ - set(DERIVED)) or differ
    return whole


def default_case_raw() -> dict:
    """The built-in default case as written (models/data/cases/default.toml)."""
    from importlib import resources

    text = resources.files("bridgetrain.models").joinpath("data", "cases", "default.toml").read_text(encoding="utf-8")
    return cfg.parse_toml_text(text, "built-in default case")


def _overrides_to_dict(overrides) -> dict:
    """``{"section.key": value}`` or ``["section.key=value", ...]`` -> ``{section: {key: value}}``."""
    if not overrides:
        return {}
    if isinstance(overrides, dict):
        triples = []
        for dotted, value in overrides.items():
            if not isinstance(dotted, str) or "." not in dotted:
                raise ConfigError(str(dotted), value, "a 'section.key' name (a string, e.g. \"motion.speed\")")
            triples.append((*dotted.split(".", 1), value))
    elif isinstance(overrides, str) or not all(isinstance(text, str) for text in overrides):
        raise ConfigError("overrides", overrides, "a dict {\"section.key\": value} or a list of "
                          "\"section.key=value\" strings")
    else:
        triples = [cfg.parse_override(text) for text in overrides]
    out: dict[str, dict] = {}
    for section, key, value in triples:
        out.setdefault(section, {})[key] = value
    return out
