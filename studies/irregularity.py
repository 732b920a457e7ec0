"""Irregularity study (``bridgetrain study irregularity``): track realisations per speed, and how
sure their statistics are.

Every speed of ``speeds`` (default: the resonance study's 5 km/h grid over 40..120 km/h) runs
per variant (``variants``, default "linear" and "nonlinear" as in the resonance study) on track
realisations of one spectrum (``spectrum``; default the case's ``track.irregularity``, ERRI-low
when the case has none). Realisation k uses the seed ``track.irregularity_seed + k`` at every
speed and in every variant (common random numbers: the trend over speed and the
nonlinear/linear difference are not blurred by drawing new tracks), also when realisations are
added in rounds.

How many realisations (``realisations``):

* ``auto`` (the default): START_REALISATIONS (59) per speed and variant first, then rounds, each
  adding realisations k = n, n + 1, ... at every speed and in every variant (the study's
  ``refine`` hook: the runner runs it in rounds as it runs the speed studies' peak refinement,
  each round stored before the next is chosen, so a stopped study resumes through the same
  rounds), until at every speed and in every variant the 95 % confidence interval of the 95 %
  fractile of each of TOLERANCE_METRICS (the EN 1990 deck acceleration and the DAF of the
  deflection: the bridge's design values, the metrics the speed studies refine) has a
  half-width (high - low) / 2 within ``tolerance`` (default 10 %) of the fractile, or
  ``max_realisations`` (default 100) have run. A round goes from n to n (w / tolerance)^2
  realisations (w the widest relative half-width: it shrinks about as 1 / sqrt(n)), kept within
  1.5 n .. 2 n (the order statistics make it shrink in steps: the estimate is rough) and at most
  the maximum. 59 is the least n for which a
  two-sided distribution-free 95 % interval of the 95 % fractile exists (below: every auto study
  would need a second round). How many a tolerance takes depends on the scatter: on normal
  values the median relative half-width is 5.6 / 4.9 / 5.2 / 3.2 % at n = 59 / 72 / 100 / 150
  for a coefficient of variation of 0.10, 9.6 / 8.7 / 9.1 / 5.7 % for 0.20 and 12.8 / 11.7 /
  12.2 / 7.6 % for 0.30 (10 % then needs about 150: raise ``max_realisations``).
* a whole number N: N realisations, one round; the confidence intervals and whether the
  tolerance is met are stored and logged all the same.

Per variant and speed /study/irregularity/ gets, for each metric of METRICS, over the
realisations that finished (n, ``count``):

* ``mean``, ``sd`` (n - 1), ``p95`` (the empirical 95 % fractile, numpy's linear interpolation
  between order statistics) and ``p95_normal`` (mean + 1.645 sd: the plain normal fractile; EN
  1990 Annex D's characteristic value for an unknown variance would use the Student factor);
* ``sem`` = sd / sqrt(n) and ``mean_ci_low``, ``mean_ci_high`` = mean -/+ t(0.975, n - 1) sem,
  the Student 95 % confidence interval of the mean (exact for normal values, close for others by
  the central limit theorem; NaN for n < 2);
* ``p95_ci_low``, ``p95_ci_high``: the distribution-free 95 % confidence interval of the 95 %
  fractile x95 from order statistics X_(l) <= x95 <= X_(u) (``fractile_ranks``; for continuous
  values P(X_(l) <= x95 <= X_(u)) = P(l <= B <= u - 1), B ~ Bin(n, 0.95), whatever the
  distribution): equal-tailed, l the largest rank with P(B <= l - 1) <= 2.5 % and u the smallest
  with P(B >= u) <= 2.5 %, which needs 0.95^n <= 2.5 %, n >= 72; for 59 <= n <= 71 u = n (the
  largest value; it misses above with 0.95^n, 2.6 to 4.8 %) and l the largest rank with
  P(B <= l - 1) <= 5 % - 0.95^n; for n < 59 no two-sided distribution-free interval exists
  (1 - 0.95^n - 0.05^n < 0.95): NaN, and the dataset's description says so. The ranks and the
  exact coverage per speed are the datasets' attributes (rank, coverage);
* ``p95_ci_rel_half_width`` = (p95_ci_high - p95_ci_low) / 2 / |p95|;

and per variant ``tolerance_met`` (1 at a speed where every metric of TOLERANCE_METRICS that has
a finished value is within the tolerance, attributes tolerance, metrics, realisations,
max_realisations). ``seeds`` holds the seeds of every realisation run (auto: of every round). The
log says, per variant, where the tolerance is missed (a warning) or that it is met.

The study file keeps the chosen time histories of the governing runs only (``Study.histories``
"governing", as the HSLM study: an auto study is thousands of crossings; which ones:
bridgetrain.history_selection; ``--histories governing-full`` every one of the governing runs,
``--histories all`` every run's); every run keeps its summary and configuration.
"""
from __future__ import annotations

import logging
import re
from functools import cache

import numpy as np

from bridgetrain.catalogue import series
from bridgetrain.declarations.studies.irregularity import METRICS
from bridgetrain.errors import ConfigError
from bridgetrain.runner import RunSpec
from bridgetrain.studies.registry import Study, StudyOption, register_study
from bridgetrain.studies.resonance import VARIANTS, VARIANTS_OPTION, variants_of

log = logging.getLogger("bridgetrain")

DEFAULT_SPECTRUM = "ERRI-low"
NORMAL_95 = 1.6449   # one-sided 95 % quantile of the standard normal distribution
FRACTILE = 0.95      # the fractile whose confidence interval is given
CONFIDENCE = 0.95    # of the confidence intervals (mean and fractile)
DEFAULT_REALISATIONS = "auto"
START_REALISATIONS = 59         # auto's first round: the least n with a two-sided distribution-free interval
DEFAULT_MAX_REALISATIONS = 100  # auto: realisations per speed and variant at most
DEFAULT_TOLERANCE = 0.10        # -, relative half-width of the fractile's interval auto aims at
TOLERANCE_METRICS = ("max_acceleration_en1990", "daf")     # the metrics the tolerance is judged on
GROWTH = 1.5                    # auto: a round multiplies the realisations by this at least,
MAX_GROWTH = 2.0                # ... and by this at most
STATS = ("mean", "sd", "p95", "p95_normal", "sem", "mean_ci_low", "mean_ci_high", "p95_ci_low", "p95_ci_high",
         "p95_ci_rel_half_width")


def _spectrum(case, options: dict) -> str:
    from bridgetrain.models.irregularities import SPECTRA
    given = options.get("spectrum")
    name = given[0] if given else case.config["track"]["irregularity"]
    if given and len(given) != 1:
        raise ConfigError("--spectrum", ",".join(given), "one spectrum name: " + ", ".join(SPECTRA))
    if name == "none" and not given:     # the case's smooth track: the default spectrum
        return DEFAULT_SPECTRUM
    if name not in SPECTRA:
        raise ConfigError("--spectrum" if given else "track.irregularity", name,
                          "a spectrum for random tracks: " + ", ".join(SPECTRA)
                          + (" (a file is one track: run it with bridgetrain run)" if name == "file" else "")
                          + (" ('none' is the smooth track: study resonance runs it)" if name == "none" else ""))
    return name


def _settings(options: dict) -> dict:
    """realisations ("auto" or n), the first round's n, max_realisations and tolerance of the
    options (ConfigError naming the flag)."""
    given = options.get("realisations", DEFAULT_REALISATIONS)
    tolerance = float(options.get("tolerance", DEFAULT_TOLERANCE))
    if not 0 < tolerance <= 1:
        raise ConfigError("--tolerance", tolerance, "a relative half-width > 0 and <= 1 (0.10: 10 %)")
    if given == "auto":
        most = int(options.get("max_realisations", DEFAULT_MAX_REALISATIONS))
        if not START_REALISATIONS <= most <= 1000:
            raise ConfigError("--max-realisations", most, f"an integer from {START_REALISATIONS} to 1000 (a two-sided "
                              "distribution-free 95 % interval of the 95 % fractile needs 59 realisations)")
        return {"realisations": "auto", "first": START_REALISATIONS, "max_realisations": most, "tolerance": tolerance}
    if options.get("max_realisations") is not None:
        raise ConfigError("--max-realisations", options["max_realisations"], "only with --realisations auto")
    if isinstance(given, bool) or not isinstance(given, (int, np.integer)) or not 1 <= given <= 1000:
        raise ConfigError("--realisations", given, "an integer from 1 to 1000, or auto")
    n = int(given)
    return {"realisations": n, "first": n, "max_realisations": n, "tolerance": tolerance}


def run_spec(variant: str, speed: float, k: int, spectrum: str, seed0: int) -> RunSpec:
    """Realisation ``k`` (from 0) of ``variant`` at ``speed`` [m s-1]: seed ``seed0 + k``, e.g.
    ``linear_v080.0kmh_r001``."""
    return RunSpec(f"{variant}_v{speed * 3.6:05.1f}kmh_r{k + 1:03d}", variant,
                   {**VARIANTS[variant], "motion.speed": float(speed), "track.irregularity": spectrum,
                    "track.irregularity_seed": seed0 + k})


def _specs(parameters: dict, seed0: int, realisations) -> list:
    return [run_spec(variant, v, k, parameters["spectrum"], seed0) for variant in parameters["variants"]
            for v in parameters["speeds"] for k in realisations]


def plan(case, options: dict):
    """(parameters, [RunSpec]): per speed [m s-1] (default: the resonance study's) and variant, runs over
    the first track realisations of the spectrum (more in rounds with ``--realisations auto``)."""
    from bridgetrain.studies.resonance import plan as resonance_plan
    if case.config["train"]["kind"] in ("moving-forces", "hslm"):
        raise ConfigError("train.kind", case.config["train"]["kind"],
                          "a train with bodies (freight, sprung-mass, wheelset): moving forces have no mass "
                          "under them for an irregularity to act on")
    name = _spectrum(case, options)
    settings = _settings(options)
    n = settings["first"]
    if options.get("speeds") is not None:
        speeds = np.asarray(options["speeds"], dtype=float)
    else:
        speeds = np.asarray(resonance_plan(case, {"variants": ["linear"]})[0]["speeds"])
    seed0 = int(case.config["track"]["irregularity_seed"])
    variants = variants_of(options, list(VARIANTS))
    parameters = {"speeds": [float(v) for v in speeds], "variants": variants, "spectrum": name,
                  "realisations": settings["realisations"], "first_realisations": n,
                  "max_realisations": settings["max_realisations"], "tolerance": settings["tolerance"],
                  "tolerance_metrics": list(TOLERANCE_METRICS), "seeds": [seed0 + k for k in range(n)],
                  "refine": settings["realisations"] == "auto"}     # the runner's rounds (studies.refinement)
    specs = _specs(parameters, seed0, range(n))
    parameters["runs"] = [s.name for s in specs]
    if parameters["refine"]:
        log.info("irregularity: --realisations auto: %d realisations per speed and variant first (%d runs), then "
                 "more in rounds until the 95 %% fractile's 95 %% interval of %s is within +-%g %% at every speed, at "
                 "most %d realisations (%d runs)", n, len(specs), " and ".join(TOLERANCE_METRICS),
                 100 * settings["tolerance"], settings["max_realisations"],
                 len(specs) // n * settings["max_realisations"])
    return parameters, specs


@cache
def fractile_ranks(n: int, q: float = FRACTILE, confidence: float = CONFIDENCE) -> tuple:
    """(l, u, coverage): the ranks (from 1) of the order statistics X_(l) <= X_(u) of n values
    that bracket the q fractile with probability ``coverage`` >= ``confidence`` whatever the
    (continuous) distribution, P(l <= B <= u - 1) with B ~ Bin(n, q): equal-tailed (each side
    misses with at most (1 - confidence) / 2) when it can be; when one side cannot (u would
    exceed n, or l fall below 1) that side is the extreme value and the other side takes what
    its miss leaves of 1 - confidence (module docstring); (0, 0, nan) when no two-sided
    interval exists (for q = 0.95 and 95 %: n < 59)."""
    from scipy.stats import binom
    none = (0, 0, float("nan"))
    if n < 2:
        return none
    alpha = 1.0 - confidence
    k = np.arange(n)
    below = binom.cdf(k, n, q)      # [l - 1]: P(B <= l - 1), X_(l) above the fractile
    above = binom.sf(k, n, q)       # [u - 1]: P(B >= u), X_(u) below the fractile

    def lower(allow):
        ok = np.flatnonzero(below <= allow)
        return int(ok[-1]) + 1 if ok.size else 0

    def upper(allow):
        ok = np.flatnonzero(above <= allow)
        return int(ok[0]) + 1 if ok.size else 0

    lo, up = lower(alpha / 2), upper(alpha / 2)
    if not up and lo:
        up = n
        lo = lower(alpha - above[n - 1])
    elif not lo and up:
        lo = 1
        up = upper(alpha - below[0])
    if not lo or not up or lo >= up:
        return none
    return lo, up, float(binom.cdf(up - 1, n, q) - binom.cdf(lo - 1, n, q))


@cache
def _student(n: int) -> float:
    from scipy.stats import t
    return float(t.ppf(0.5 + CONFIDENCE / 2, n - 1))


def statistics(values: np.ndarray) -> dict:
    """Over the finite values (n, ``count``): mean, sd (n - 1; 0 for one value), p95 (empirical),
    p95_normal (mean + 1.645 sd), sem (sd / sqrt(n)), the Student 95 % interval of the mean
    (mean_ci_low, mean_ci_high), the distribution-free 95 % interval of the 95 % fractile
    (p95_ci_low, p95_ci_high: order statistics of ranks p95_rank_low, p95_rank_high, exact
    coverage p95_coverage; ``fractile_ranks``) and its half-width relative to p95
    (p95_ci_rel_half_width); NaN for what the values cannot give (none: everything; n < 2: sem and
    the mean's interval; n < 59: the fractile's interval)."""
    v = np.asarray(values, dtype=float)
    v = np.sort(v[np.isfinite(v)])
    out = {key: np.nan for key in STATS}
    out.update(count=int(v.size), p95_rank_low=0, p95_rank_high=0, p95_coverage=np.nan)
    if v.size == 0:
        return out
    n = v.size
    sd = float(v.std(ddof=1)) if n > 1 else 0.0
    mean = float(v.mean())
    p95 = float(np.quantile(v, FRACTILE))
    out.update(mean=mean, sd=sd, p95=p95, p95_normal=mean + NORMAL_95 * sd)
    if n > 1:
        sem = float(sd / np.sqrt(n))
        half = _student(n) * sem
        out.update(sem=sem, mean_ci_low=mean - half, mean_ci_high=mean + half)
    lo, up, coverage = fractile_ranks(n)
    if lo:
        low, high = float(v[lo - 1]), float(v[up - 1])
        half = (high - low) / 2
        rel = half / abs(p95) if p95 != 0 else (0.0 if half == 0 else np.inf)
        out.update(p95_ci_low=low, p95_ci_high=high, p95_ci_rel_half_width=rel, p95_rank_low=lo, p95_rank_high=up,
                   p95_coverage=coverage)
    return out


def _realisation(run: str) -> int:
    """The realisation (from 0) of a run name ``..._rNNN`` (-1 if it has none)."""
    found = re.search(r"_r(\d+)$", str(run))
    return int(found.group(1)) - 1 if found else -1


def realisations_run(summary: dict) -> int:
    """How many realisations the study's runs so far have (the highest realisation + 1)."""
    return max([_realisation(r) for r in summary.get("run", [])] + [-1]) + 1


def _table(parameters: dict, summary: dict) -> dict:
    """{variant: {"count": per speed, metric: [statistics per speed]}} of the runs so far."""
    labels, status = np.asarray(summary["label"]), np.asarray(summary["status"])
    speed = np.asarray(summary["speed"], dtype=float)
    table = {}
    for variant in parameters["variants"]:
        rows = {"count": np.zeros(len(parameters["speeds"]), dtype=int)}
        for j, v in enumerate(parameters["speeds"]):
            sel = (labels == variant) & (status == "ok") & np.isclose(speed, v, rtol=0, atol=1e-6)
            rows["count"][j] = int(sel.sum())
            for m in METRICS:
                if m in summary:
                    rows.setdefault(m, []).append(statistics(np.asarray(summary[m], dtype=float)[sel]))
        table[variant] = rows
    return table


def tolerance_check(parameters: dict, table: dict) -> dict:
    """{variant: (met, width)} per speed: ``width`` the largest relative half-width of the 95 %
    fractile's interval over the tolerance metrics with a finished value there (inf where such a
    metric has too few values for an interval, NaN where none has any: not judged), ``met``
    width <= the tolerance (False where not judged)."""
    tolerance = float(parameters.get("tolerance", DEFAULT_TOLERANCE))
    out = {}
    for variant, rows in table.items():
        width = np.full(len(parameters["speeds"]), np.nan)
        for m in parameters.get("tolerance_metrics", TOLERANCE_METRICS):
            for j, st in enumerate(rows.get(m, [])):
                if st["count"] == 0:
                    continue
                w = st["p95_ci_rel_half_width"]
                w = np.inf if not np.isfinite(w) and st["p95_rank_low"] == 0 else w
                width[j] = w if np.isnan(width[j]) else max(width[j], w)
        out[variant] = (np.isfinite(width) & (width <= tolerance + 1e-12), width)
    return out


def next_realisations(n: int, width: float, tolerance: float, most: int) -> int:
    """The realisations of auto's next round after ``n``: n (width / tolerance)^2 (the half-width
    shrinks about as 1 / sqrt(n); width: the widest relative half-width, inf when an interval is
    missing) within [GROWTH n, MAX_GROWTH n] (the order statistics make the width shrink in steps:
    the estimate is rough, a round neither crawls nor overshoots by more than a factor 2), at
    least START_REALISATIONS and n + 1, at most ``most``."""
    want = n * (width / tolerance) ** 2 if np.isfinite(width) else np.inf
    want = min(max(want, GROWTH * n), MAX_GROWTH * n)
    return int(min(most, max(n + 1, START_REALISATIONS, int(np.ceil(want - 1e-9)))))


def refine(case, parameters: dict, summary: dict) -> list:
    """Auto's next round (the runner calls it until it returns none): the realisations
    n .. next_realisations - 1 at every speed and in every variant, seeds
    ``track.irregularity_seed + k``, while a speed of a variant misses the tolerance and fewer
    than ``max_realisations`` have run; [] then (and with a fixed number of realisations). A pure
    function of the runs so far (a resumed study goes through the same rounds)."""
    if parameters.get("realisations") != "auto":
        return []
    n = realisations_run(summary)
    most = int(parameters["max_realisations"])
    if n >= most:
        return []
    widths = [w for met, width in tolerance_check(parameters, _table(parameters, summary)).values()
              for w, ok in zip(width, met) if not ok and not np.isnan(w)]
    if not widths:
        return []
    target = next_realisations(n, max(widths), float(parameters["tolerance"]), most)
    log.info("irregularity: the 95 %% fractile's interval is +-%.1f %% at worst with %d realisations (tolerance %g %%): "
             "%d more at every speed and variant", 100 * max(widths), n, 100 * float(parameters["tolerance"]),
             target - n)
    return _specs(parameters, int(case.config["track"]["irregularity_seed"]), range(n, target))


def _nan_note(counts: np.ndarray) -> str:
    short = int(np.sum((counts > 0) & (counts < START_REALISATIONS)))
    return (f"; NaN here at {short} speed(s) with fewer than {START_REALISATIONS} finished realisations: no two-sided "
            "distribution-free 95 % interval of the 95 % fractile exists (1 - 0.95^n - 0.05^n < 0.95)") if short else ""


def _missed(speeds, width, met) -> list[str]:
    """The speeds that miss the tolerance, with their widths or why they have none, for the log."""
    out, why = [], {}
    for v, w, ok in zip(speeds, width, met):
        if ok:
            continue
        if np.isfinite(w):
            out.append(f"{v * 3.6:.1f} km/h (+-{100 * w:.1f} %)")
        else:
            reason = "not judged: no finished run" if np.isnan(w) else \
                f"no interval: fewer than {START_REALISATIONS} finished realisations"
            why.setdefault(reason, []).append(f"{v * 3.6:.1f}")
    for reason, where in why.items():
        out.append(("every speed" if len(where) == len(speeds) else f"{', '.join(where)} km/h") + f" ({reason})")
    return out


def post(case, parameters: dict, summary: dict) -> dict:
    """Per variant, speed and metric: statistics over the realisations, their confidence
    intervals, and per variant and speed whether the tolerance is met."""
    from bridgetrain.catalogue import lookup
    speeds = np.asarray(parameters["speeds"])
    from bridgetrain.studies.resonance import en1991_factors
    seed0 = int(case.config["track"]["irregularity_seed"])
    n_run = realisations_run(summary)
    out = {**en1991_factors(case, speeds), "irregularity/speeds": series("study/irregularity/speeds", speeds),
           "irregularity/seeds": series("study/irregularity/seeds", seed0 + np.arange(n_run))}
    table = _table(parameters, summary)
    checks = tolerance_check(parameters, table)
    tolerance = float(parameters.get("tolerance", DEFAULT_TOLERANCE))
    metrics = list(parameters.get("tolerance_metrics", TOLERANCE_METRICS))
    for variant, rows in table.items():
        count = rows["count"]
        out[f"irregularity/{variant}/count"] = series(f"study/irregularity/{variant}/count", count)
        met, width = checks[variant]
        out[f"irregularity/{variant}/tolerance_met"] = series(
            f"study/irregularity/{variant}/tolerance_met", met.astype(np.int8),
            attrs={"tolerance": tolerance, "metrics": metrics, "realisations": str(parameters.get("realisations")),
                   "realisations_run": n_run, "max_realisations": int(parameters.get("max_realisations", n_run))})
        missed = _missed(speeds, width, met)
        if missed:
            log.warning("irregularity %s: with %d realisations the 95 %% fractile's 95 %% interval of %s is not within "
                        "+-%g %% at %s%s", variant, n_run, " / ".join(metrics), 100 * tolerance, ", ".join(missed),
                        "" if parameters.get("realisations") == "auto" else " (--realisations auto adds realisations)")
        else:
            log.info("irregularity %s: with %d realisations the 95 %% fractile's 95 %% interval of %s is within +-%g %% "
                     "at every speed (+-%.1f %% at worst)", variant, n_run, " / ".join(metrics), 100 * tolerance,
                     100 * float(np.nanmax(width)) if np.isfinite(width).any() else 0.0)
        for m in METRICS:
            if m not in rows:
                continue
            stats = rows[m]
            for key in STATS:
                path = f"study/irregularity/{variant}/{m}/{key}"
                values = np.array([st[key] for st in stats], dtype=float)
                attrs, description = {}, None
                if key in ("p95_ci_low", "p95_ci_high", "p95_ci_rel_half_width"):
                    description = lookup(path).description + _nan_note(count) if _nan_note(count) else None
                if key in ("p95_ci_low", "p95_ci_high"):
                    rank = "p95_rank_low" if key == "p95_ci_low" else "p95_rank_high"
                    attrs = {"rank": np.array([st[rank] for st in stats], dtype=int),
                             "coverage": np.array([st["p95_coverage"] for st in stats], dtype=float)}
                out[f"irregularity/{variant}/{m}/{key}"] = series(path, values, attrs=attrs, description=description)
    return out


STUDY = register_study(Study(
    "irregularity", "random track realisations per speed: mean, sd and 95 % fractile of the design values, with "
    "their confidence intervals",
    plan, post,
    options=(StudyOption("speeds", "speeds", "speeds in km/h START:STOP:STEP (default: the resonance study's)", "km/h"),
             StudyOption("realisations", "count", "track realisations per speed and variant: a whole number, or auto "
                         f"(default): {START_REALISATIONS} first, then more in rounds (the same seeds at every speed) "
                         "until the 95 % fractile's 95 % confidence interval of the EN deck acceleration and the DAF "
                         "is within --tolerance at every speed, at most --max-realisations"),
             StudyOption("tolerance", "float", "relative half-width of the 95 % fractile's 95 % confidence interval "
                         f"that auto aims at and that is reported met or not (default {DEFAULT_TOLERANCE:g})", "-"),
             StudyOption("max_realisations", "int", "most realisations per speed and variant with --realisations auto "
                         f"(default {DEFAULT_MAX_REALISATIONS})"),
             StudyOption("spectrum", "names", "irregularity spectrum (default: the case's track.irregularity, "
                         f"{DEFAULT_SPECTRUM} if none)"),
             VARIANTS_OPTION),
    figures=("irregularity_band_vs_speed", "irregularity_daf_band_vs_speed", "irregularity_wheel_band_vs_speed"),
    histories="governing",      # thousands of crossings with auto: the governing ones keep their time histories
    refine=refine))
