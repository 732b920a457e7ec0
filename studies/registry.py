"""The study registry: ``Study``, ``StudyOption``, ``register_study`` and ``run`` (the
package docstring of ``bridgetrain.studies`` describes a study). It lives in its own module so
that the built-in studies import it without importing their own package half-initialised
(``bridgetrain.studies`` re-exports every name and imports the built-in studies, which register
themselves here).
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

ENTRY_POINT_GROUP = "bridgetrain.studies"


@dataclass(frozen=True)
class StudyOption:
    """One option of a study: its key in ``options`` and flag ``--key`` (dashes for
    underscores), how the flag's text is read ("speeds": START:STOP:STEP in km/h -> m/s;
    "floats": comma-separated numbers in the unit; "float"/"int": one number / whole number;
    "kmh": one speed in km/h -> m/s; "speed": one speed, a number in m/s or with its unit
    ("40 km/h") -> m/s; "count": a whole number or ``auto`` (the study chooses it);
    "names": comma-separated words; "flag": on/off, the flags ``--key`` and ``--no-key``), the unit
    and a help line."""

    name: str
    kind: str
    help: str
    unit: str = ""

    @property
    def flag(self) -> str:
        """The command-line flag: ``--`` and the name with dashes for underscores."""
        return "--" + self.name.replace("_", "-")

    def parse(self, text: str):
        """The option value of a flag's text (ConfigError naming the flag)."""
        import math

        from bridgetrain.errors import ConfigError
        from bridgetrain.units import finite_floats

        if self.kind == "speeds":
            from bridgetrain.sweep import parse_speeds_kmh
            return [float(v) for v in parse_speeds_kmh(text)]
        if self.kind == "floats":
            return finite_floats(text, self.flag)
        if self.kind == "float":
            values = finite_floats(text, self.flag)
            if len(values) != 1:
                raise ConfigError(self.flag, text, "one finite number")
            return values[0]
        if self.kind == "speed":       # a number in m/s, or with its unit ("40 km/h")
            from bridgetrain.units import parse_speed
            word = str(text).strip()
            try:
                value = float(word) if _is_number(word) else parse_speed(word)
            except ValueError:
                raise ConfigError(self.flag, text, _allowed(self)) from None
            if not math.isfinite(value):
                raise ConfigError(self.flag, text, _allowed(self))
            return value
        if self.kind == "kmh":
            values = finite_floats(text, self.flag)
            if len(values) != 1:
                raise ConfigError(self.flag, text, "one speed in km/h")
            return values[0] / 3.6
        if self.kind == "count":
            word = str(text).strip().lower()
            if word == "auto":
                return "auto"
            try:
                value = float(word)
            except ValueError:
                raise ConfigError(self.flag, text, "a whole number or auto") from None
            if not math.isfinite(value) or value != int(value):
                raise ConfigError(self.flag, text, "a whole number or auto")
            return int(value)
        if self.kind == "int":
            values = finite_floats(text, self.flag)
            if len(values) != 1 or values[0] != int(values[0]):
                raise ConfigError(self.flag, text, "one whole number")
            return int(values[0])
        if self.kind == "flag":
            if isinstance(text, bool):
                return text
            word = str(text).strip().lower()
            if word not in ("true", "false", "1", "0", "yes", "no", "on", "off"):
                raise ConfigError(self.flag, text, "on or off")
            return word in ("true", "1", "yes", "on")
        if self.kind == "names":
            names = [v.strip() for v in text.split(",") if v.strip()]
            if not names:
                raise ConfigError(self.flag, text, "comma-separated names")
            return names
        raise ValueError(f"unknown option kind {self.kind!r}")


@dataclass(frozen=True)
class Study:
    """A registered study (see the module docstring)."""

    name: str
    description: str
    plan: Callable
    post: Callable | None = None
    options: tuple = ()
    governing_metric: str = "max_acceleration_en1990"
    figures: tuple = ("daf_vs_speed", "section_daf_vs_speed", "acceleration_vs_speed", "wheel_unloading_vs_speed")
    reference_force: tuple | None = None   # (dataset under /study/ [N], legend label)
    base: tuple = ()    # ("section.key", value) pairs every run of the study has, set before the CLI checks the case
    histories: str = "all"   # default of what the file keeps of the runs' time histories: "all" | "governing" | "governing-full"
    refine: Callable | None = None      # (case, parameters, summary) -> [RunSpec], called in rounds

    def option(self, name: str) -> StudyOption | None:
        """The study's option ``name``, or None if it takes none of that name."""
        return next((o for o in self.options if o.name == name), None)


REFINE_OPTION = StudyOption(
    "refine", "flag", "refine each local peak of the EN deck acceleration and the DAF per label (bisection / "
    "golden section between its grid neighbours down to 0.5 km/h or a peak moving < 0.5 %; at most 8 runs a "
    "peak, max(16, grid runs) in all); default: on with the study's own speed grid, off with --speeds and for "
    "sweep")


def refine_choice(options: dict, default: bool) -> bool:
    """The options' ``refine`` (True/False), else ``default``."""
    value = options.get("refine")
    return default if value is None else bool(value)


def refinement(study: Study, case, parameters: dict):
    """The runner's refinement hook of a planned study (summary -> [RunSpec]), or None (the
    study has none, or its parameters say ``refine`` off)."""
    if study.refine is None or not parameters.get("refine"):
        return None
    return lambda summary: study.refine(case, parameters, summary)


STUDIES: dict[str, Study] = {}
_entry_points_loaded = False


def register_study(study: Study) -> Study:
    """Add ``study`` to the registry (replacing one of the same name)."""
    if not isinstance(study, Study):
        raise TypeError(f"register_study takes a Study, not {type(study).__name__}")
    STUDIES[study.name] = study
    return study


def _load_entry_points() -> None:
    global _entry_points_loaded
    if _entry_points_loaded:
        return
    _entry_points_loaded = True
    from importlib.metadata import entry_points

    for ep in entry_points(group=ENTRY_POINT_GROUP):
        obj = ep.load()
        register_study(obj if isinstance(obj, Study) else obj())


def names() -> list[str]:
    """Names of every registered study (entry points included)."""
    _load_entry_points()
    return sorted(STUDIES)


def get(name: str) -> Study:
    """The registered study ``name`` (ConfigError with the closest name if unknown)."""
    from bridgetrain.errors import ConfigError, closest

    _load_entry_points()
    if name not in STUDIES:
        raise ConfigError("study", name, "one of " + ", ".join(names()), closest(name, STUDIES))
    return STUDIES[name]


def find(name: str) -> Study | None:
    """The registered study ``name``, or None (e.g. a file written by a study not installed here)."""
    _load_entry_points()
    return STUDIES.get(name)


def python_options(study: Study, options: dict) -> dict:
    """Options given from Python in the quantities of the CLI and the TOML (issue 28, item 7):
    a number is SI (speeds in m s-1, as motion.speed), a string is read as the flag's text, with
    an optional unit: ``"200 km/h"`` or ``"55 m/s"`` for a speed, ``"144:240:5 km/h"`` (or
    ``"40:60:1 m/s"``; without a unit km/h, as ``--speeds``) for a speed grid, ``"A1,A4"`` or a
    list for names, ``"0.9, 1.3"`` for numbers. Bad values: ConfigError naming
    ``options['key']`` (what the caller wrote), never a bare ValueError."""
    from bridgetrain.errors import ConfigError

    out = {}
    for key, value in options.items():
        opt = study.option(key)
        name = f"options[{key!r}]"
        if opt is None or value is None:
            out[key] = value
            continue
        try:
            out[key] = _python_value(opt, value)
        except ConfigError as exc:
            raise ConfigError(name, value, exc.allowed) from None
        except (TypeError, ValueError):
            raise ConfigError(name, value, _allowed(opt)) from None
    return out


def _allowed(opt: StudyOption) -> str:
    return {"speeds": "speeds [m s-1] (numbers) or a grid 'START:STOP:STEP km/h' (or m/s)",
            "kmh": "a speed: a number [m s-1] or a string like '200 km/h'",
            "speed": "a speed: a number [m s-1] or with its unit, e.g. '40 km/h'",
            "names": "a name, comma-separated names or a list of names",
            "floats": f"numbers [{opt.unit}] (a list, or comma-separated in a string)",
            "float": f"a number [{opt.unit}]", "int": "a whole number", "count": "a whole number or 'auto'",
            "flag": "true or false"}.get(opt.kind, opt.help)


def _python_value(opt: StudyOption, value):
    """One option's value from Python (python_options)."""
    import numpy as np

    from bridgetrain.units import parse_speed

    if isinstance(value, str):
        text = value.strip()
        if opt.kind == "speeds":
            factor = 1.0
            for unit, f in (("km/h", 1.0), ("m/s", 3.6)):
                if text.endswith(unit):
                    text, factor = text[: -len(unit)].strip(), f
            if factor != 1.0:        # m/s: the grid's numbers in km/h for the flag's parser
                text = ":".join(f"{float(v) * factor!r}" for v in text.split(":"))
            return opt.parse(text)
        if opt.kind == "kmh":
            return parse_speed(text) if not _is_number(text) else opt.parse(text)
        if opt.kind == "speed":
            return opt.parse(text)
        if opt.kind in ("float", "floats") and opt.unit and text.endswith(opt.unit):
            text = text[: -len(opt.unit)].strip()
        return opt.parse(text)
    if opt.kind == "names":
        names = list(value) if isinstance(value, (list, tuple)) else None
        if not names or not all(isinstance(v, str) and v.strip() for v in names):
            raise ValueError(value)
        return [v.strip() for v in names]
    if opt.kind in ("speeds", "floats"):
        values = np.atleast_1d(np.asarray(value, dtype=float))
        if values.ndim != 1 or not values.size or not np.all(np.isfinite(values)):
            raise ValueError(value)
        return [float(v) for v in values]
    if opt.kind in ("float", "kmh", "speed"):
        v = float(value)
        if not np.isfinite(v) or isinstance(value, bool):
            raise ValueError(value)
        return v
    return value


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def run(name: str, case, path, options: dict | None = None, workers=None, scheduler=None, progress=True,
        histories: str | None = None, flags: bool = False):
    """Plan, run (resuming), refine (a speed study: its peaks, option ``refine``) and
    post-process study ``name`` of ``case`` into ``path``.
    ``histories``: "all" keeps every run's time histories, "governing" the chosen ones of the
    governing runs only (for every metric the run with its largest value, per label the run with
    the largest governing metric; which histories: bridgetrain.history_selection),
    "governing-full" every one of the governing runs; the others keep summary, configuration
    and attributes; default:
    the study's (``Study.histories``). ``flags``: the options came from the command line (its
    errors name the flags, ``--line-speed``); from Python they name ``options['line_speed']``."""
    from bridgetrain.errors import ConfigError
    from bridgetrain.runner import run_study

    study = get(name)
    options = {k: v for k, v in dict(options or {}).items() if v is not None}
    for key in options:
        if study.option(key) is None:
            taken = ", ".join(o.name for o in study.options) or "none"
            raise ConfigError(f"option {key}", options[key], f"an option of study {name!r} (it takes: {taken})")
    options = python_options(study, options)
    from bridgetrain.study_store import check_histories
    histories = check_histories(histories or study.histories)     # before planning: nothing runs
    from bridgetrain.inputs import using_case
    with using_case(case):      # a plan that reads the case's input files reads its data of them
        try:
            parameters, specs = study.plan(case, options)
        except ConfigError as exc:
            option = next((o for o in study.options if o.flag == exc.key), None)
            if flags or option is None:
                raise
            raise ConfigError(f"options[{option.name!r}]", exc.value, exc.allowed) from None
    if histories != "all":     # part of the study's fingerprint: a file is resumed with the same choice
        parameters = {**parameters, "histories": histories}
    post = None if study.post is None else (lambda summary: study.post(case, parameters, summary))
    return run_study(name, parameters, case, specs, path, workers=workers, scheduler=scheduler,
                     progress=progress, post=post, histories=histories, governing_metric=study.governing_metric,
                     refine=refinement(study, case, parameters))
