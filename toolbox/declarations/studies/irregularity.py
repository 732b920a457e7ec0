"""The outputs and metrics that ``bridgetrain.studies.irregularity`` writes (its declarations, importing no code).

METRICS: the summary metrics the study gives statistics of."""
from bridgetrain.declarations import declare

# the summary metrics the study gives statistics of, with their units (as the catalogue declares them)
METRICS = {"daf": "-", "daf_moment": "-", "max_acceleration_en1990": "m s-2", "max_wheel_unloading": "-",
           "max_Y_over_Q": "-", "max_deflection": "m", "max_moment": "N m"}

declare("irregularity study", "study/irregularity/speeds", "m s-1", ("speed",), "speeds of the study")
declare("irregularity study", "study/irregularity/seeds", "-", ("realisation",),
        "track.irregularity_seed of each realisation (the same at every speed and variant; auto: every round's)")
declare("irregularity study", "study/irregularity/{variant}/count", "-", ("speed",),
        "realisations that finished at each speed")
declare("irregularity study", "study/irregularity/{variant}/tolerance_met", "-", ("speed",),
        "1 where the 95 % confidence interval of the 95 % fractile of every tolerance metric (attribute metrics) "
        "has a half-width within the tolerance (attribute tolerance) of the fractile, 0 where not or not judged "
        "(no finished value); attributes realisations (auto or the number asked), realisations_run, max_realisations")
_NO_INTERVAL = ("NaN for n < 59: no two-sided distribution-free 95 % interval of the 95 % fractile exists "
                "(1 - 0.95^n - 0.05^n < 0.95)")
for _m, _unit in METRICS.items():
    for _s, _d, _u in (
            ("mean", "mean over the realisations", _unit),
            ("sd", "standard deviation over the realisations (n - 1)", _unit),
            ("p95", "empirical 95 % fractile over the realisations (linear interpolation)", _unit),
            ("p95_normal", "normal 95 % fractile mean + 1.645 sd", _unit),
            ("sem", "standard error of the mean sd / sqrt(n) (NaN for n < 2)", _unit),
            ("mean_ci_low", "lower bound of the Student 95 % confidence interval of the mean, mean - t(0.975, n - 1) "
                            "sem (NaN for n < 2)", _unit),
            ("mean_ci_high", "upper bound of the Student 95 % confidence interval of the mean, mean + t(0.975, n - 1) "
                             "sem (NaN for n < 2)", _unit),
            ("p95_ci_low", "lower bound of the distribution-free 95 % confidence interval of the 95 % fractile, the "
                           "order statistic X_(l) (attributes rank: l, coverage: the exact binomial coverage, per "
                           "speed; equal-tailed for n >= 72); " + _NO_INTERVAL, _unit),
            ("p95_ci_high", "upper bound of the distribution-free 95 % confidence interval of the 95 % fractile, the "
                            "order statistic X_(u) (attributes rank: u, coverage; u = n, the largest value, for "
                            "59 <= n <= 71); " + _NO_INTERVAL, _unit),
            ("p95_ci_rel_half_width", "half-width of the 95 % fractile's confidence interval relative to the "
                                      "fractile, (p95_ci_high - p95_ci_low) / 2 / abs(p95); " + _NO_INTERVAL, "-")):
        declare("irregularity study", f"study/irregularity/{{variant}}/{_m}/{_s}", _u, ("speed",),
                f"{_m}: {_d}, per speed")
