"""Plain speed sweep (``bridgetrain sweep CONFIG --speeds A:B:S``): the case at every speed,
nothing else changed; no study-level results."""
from __future__ import annotations

from bridgetrain.runner import RunSpec
from bridgetrain.studies import Study, StudyOption, register_study


def run_name(speed: float) -> str:
    """Run name for a speed [m s-1], e.g. ``v080.0kmh``."""
    return f"v{speed * 3.6:05.1f}kmh"


def plan(case, options: dict):
    from bridgetrain.errors import ConfigError

    if not options.get("speeds"):
        raise ConfigError("--speeds", None, "START:STOP:STEP in km/h (the sweep needs speeds)")
    speeds = [float(v) for v in options["speeds"]]
    return {"speeds": speeds}, [RunSpec(run_name(v), "", {"motion.speed": v}) for v in speeds]


STUDY = register_study(Study(
    "sweep", "the case at every speed of --speeds", plan,
    options=(StudyOption("speeds", "speeds", "speeds in km/h START:STOP:STEP, STOP included", "km/h"),)))
