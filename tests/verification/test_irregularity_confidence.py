"""Verification (issue 25, part 4): the irregularity study's confidence intervals against
independent results, and ``--realisations auto``'s rounds.

* The distribution-free interval of the 95 % fractile (``fractile_ranks``): its coverage against
  the exact binomial sum written out with math.comb (no scipy) and against the Beta law of an
  order statistic (P(X_(k) <= x_q) = I_q(k, n - k + 1)) to 1e-12; its ranks are the tightest
  equal-tailed ones for n >= 72 (either bound one rank inward breaks its 2.5 % side), u = n for
  59 <= n <= 71 and none below 59 (1 - 0.95^n - 0.05^n < 0.95, found here by brute force); and
  a seeded Monte Carlo on standard normal samples: over M = 4000 samples the share of intervals
  holding the true fractile 1.6449 is the exact coverage within 4 binomial standard deviations
  sqrt(c (1 - c) / M) (0.8 % at n = 100: a rank one off, coverage 0.9659 instead of 0.9826,
  fails it).
* The Student interval of the mean against the closed-form t quantiles of 1 and 2 degrees of
  freedom (t = tan(pi (p - 1/2)); t = (2p - 1) / sqrt(2 p (1 - p))) on hand samples, and its
  coverage on normal samples of 5 (within 4 binomial sd of 0.95).
* ``auto``: the rounds run through the runner's refinement hook with the simulation replaced by
  a stub whose value depends on the seed only (scaled per speed), so the study takes seconds
  (2 x 89 runs): every round adds the realisations k = n, n + 1, ... at every speed, seed
  track.irregularity_seed + k; it stops at the first round whose intervals (recomputed here
  independently) are within the tolerance, not earlier, not later. On a fake summary (the hook
  and post alone): no round when the first meets the tolerance, none at the maximum
  (tolerance_met 0, a warning), none for a fixed number of realisations, which runs once with
  NaN fractile intervals below 59 and the reason in the description.
"""
from __future__ import annotations

import logging
import math

import numpy as np
import pytest

import bridgetrain as bt
from bridgetrain import studies
from bridgetrain.hdf5io import open_results
from bridgetrain.result import Result
from bridgetrain.studies import irregularity as irr

Z95 = 1.6448536269514722        # the standard normal 95 % fractile


def binomial_cdf(k: int, n: int, q: float) -> float:
    """P(B <= k), B ~ Bin(n, q), summed exactly (math.comb, fractions of floats only at the end)."""
    return float(sum(math.comb(n, i) * q ** i * (1 - q) ** (n - i) for i in range(0, k + 1)))


def coverage(n: int, lo: int, up: int, q: float = 0.95) -> float:
    """P(X_(lo) <= x_q <= X_(up)) = P(lo <= B <= up - 1) for continuous values."""
    return binomial_cdf(up - 1, n, q) - binomial_cdf(lo - 1, n, q)


def brute_force_ranks(n: int, q: float = 0.95) -> tuple | None:
    """The equal-tailed ranks by enumeration (each side misses with <= 2.5 %), else u = n and
    the lower side takes the rest, else None (the rule of the study's docstring, by brute force)."""
    lows = [lo for lo in range(1, n + 1) if binomial_cdf(lo - 1, n, q) <= 0.025]
    ups = [u for u in range(1, n + 1) if 1 - binomial_cdf(u - 1, n, q) <= 0.025]
    if lows and ups:
        return max(lows), min(ups)
    rest = 0.05 - q ** n
    lows = [lo for lo in range(1, n) if binomial_cdf(lo - 1, n, q) <= rest]
    return (max(lows), n) if lows else None


# --- the 95 % fractile's interval ---------------------------------------------------------
@pytest.mark.parametrize("n", [59, 60, 65, 71, 72, 73, 80, 100, 101, 150, 200, 400])
def test_fractile_ranks_and_coverage_against_the_exact_binomial(n):
    from scipy.stats import beta
    lo, up, cov = irr.fractile_ranks(n)
    assert (lo, up) == brute_force_ranks(n)
    assert cov == pytest.approx(coverage(n, lo, up), abs=1e-12)
    # the same through the Beta law of an order statistic: P(X_(k) <= x_q) = I_q(k, n - k + 1)
    assert cov == pytest.approx(beta.cdf(0.95, lo, n - lo + 1) - beta.cdf(0.95, up, n - up + 1), abs=1e-12)
    assert cov >= 0.95
    if n >= 72:     # equal-tailed and tightest: one rank inward breaks its 2.5 % side
        assert binomial_cdf(lo - 1, n, 0.95) <= 0.025 < binomial_cdf(lo, n, 0.95)
        assert 1 - binomial_cdf(up - 1, n, 0.95) <= 0.025 < 1 - binomial_cdf(up - 2, n, 0.95)
    else:
        assert up == n and 0.025 < 0.95 ** n <= 0.05


def test_no_two_sided_interval_below_59_realisations():
    # brute force over every pair of ranks: the best two-sided coverage is (1, n): 1 - 0.95^n - 0.05^n
    for n in (5, 20, 40, 58):
        assert max(coverage(n, lo, up) for lo in range(1, n) for up in range(lo + 1, n + 1)) < 0.95
        assert irr.fractile_ranks(n)[:2] == (0, 0)
        st = irr.statistics(np.random.default_rng(n).normal(size=n))
        assert np.isnan(st["p95_ci_low"]) and np.isnan(st["p95_ci_high"]) and np.isnan(st["p95_ci_rel_half_width"])
    assert coverage(59, 1, 59) >= 0.95 and irr.fractile_ranks(59)[0] > 0
    assert 0.95 ** 71 > 0.025 >= 0.95 ** 72       # equal tails from 72 on


@pytest.mark.parametrize("n", [60, 100, 150])
def test_fractile_interval_coverage_on_normal_samples(n):
    lo, up, cov = irr.fractile_ranks(n)
    m = 4000
    x = np.sort(np.random.default_rng(20250 + n).standard_normal((m, n)), axis=1)
    hit = np.mean((x[:, lo - 1] <= Z95) & (Z95 <= x[:, up - 1]))
    assert abs(hit - cov) <= 4 * math.sqrt(cov * (1 - cov) / m), (hit, cov)
    # the study's statistics take these order statistics of the sample
    st = irr.statistics(x[0][::-1].copy())
    assert st["p95_ci_low"] == x[0, lo - 1] and st["p95_ci_high"] == x[0, up - 1]
    assert (st["p95_rank_low"], st["p95_rank_high"]) == (lo, up)
    assert st["p95_ci_rel_half_width"] == pytest.approx((x[0, up - 1] - x[0, lo - 1]) / 2 / abs(st["p95"]))
    assert st["p95_ci_low"] <= st["p95"] <= st["p95_ci_high"]


# --- the mean's interval ----------------------------------------------------------------------
def test_student_interval_against_closed_form_t_quantiles():
    p = 0.975
    t1 = math.tan(math.pi * (p - 0.5))                  # 1 degree of freedom (Cauchy): 12.706
    t2 = (2 * p - 1) / math.sqrt(2 * p * (1 - p))       # 2 degrees of freedom: 4.303
    st = irr.statistics(np.array([1.0, 2.0]))
    assert st["sem"] == pytest.approx(0.5)                              # sd 1/sqrt(2) over sqrt(2)
    assert (st["mean_ci_low"], st["mean_ci_high"]) == pytest.approx((1.5 - 0.5 * t1, 1.5 + 0.5 * t1), rel=1e-12)
    st = irr.statistics(np.array([1.0, 2.0, 6.0, np.nan]))               # NaN: a failed run, left out
    sem = math.sqrt(7.0) / math.sqrt(3.0)                               # sd^2 = (4 + 1 + 9) / 2 = 7
    assert st["count"] == 3 and st["sem"] == pytest.approx(sem, rel=1e-12)
    assert (st["mean_ci_low"], st["mean_ci_high"]) == pytest.approx((3.0 - t2 * sem, 3.0 + t2 * sem), rel=1e-12)
    one = irr.statistics(np.array([2.0]))
    assert one["sd"] == 0.0 and np.isnan(one["sem"]) and np.isnan(one["mean_ci_low"])
    # the existing statistics keep their meaning
    st = irr.statistics(np.array([1.0, 2.0, 3.0, 4.0, 5.0]))
    assert st["p95"] == pytest.approx(4.8) and st["p95_normal"] == pytest.approx(3.0 + 1.6449 * math.sqrt(2.5))


def test_student_interval_coverage_on_normal_samples():
    m, n = 4000, 5
    x = np.random.default_rng(7).normal(10.0, 2.0, (m, n))
    hits = 0
    for row in x:
        st = irr.statistics(row)
        hits += st["mean_ci_low"] <= 10.0 <= st["mean_ci_high"]
    assert abs(hits / m - 0.95) <= 4 * math.sqrt(0.95 * 0.05 / m)


# --- auto: rounds through the runner's refinement hook, the simulation a stub ----------------
SEED0 = 14       # with cov 0.10 the widths at 59 and 89 realisations are 4.5 % and 3.3 % (tolerance 4 %)
SPEEDS = [20.0, 25.0]       # m/s


def _z(seed: int) -> float:
    return float(np.random.default_rng(seed).standard_normal())


def _value(seed: int, speed: float, cov: float) -> float:
    """The stub's EN deck acceleration: a function of the track (seed) alone, scaled per speed."""
    return (speed / 10.0) * (1.0 + cov * _z(seed))


@pytest.fixture
def stub(monkeypatch):
    """Replace the runs' simulation (bridgetrain.runner.execute) by ``_value``; the calls in order."""
    from bridgetrain import runner
    calls, settings = [], {"cov": 0.1}

    def execute(spec):
        base, run_spec = spec[0], spec[1]
        case = bt.Case.from_toml_text(base).with_changes(run_spec.changes)
        seed = int(case.config["track"]["irregularity_seed"])
        calls.append((run_spec.label, case.speed, seed))
        return Result(run_spec.name, case.toml, case.speed,
                      summary={"max_acceleration_en1990": _value(seed, case.speed, settings["cov"]),
                               "daf": 1.0 + 0.001 * _z(seed)})
    monkeypatch.setattr(runner, "execute", execute)
    return calls, settings


def _case():
    return bt.Case.from_dict({"train": {"kind": "sprung-mass"}, "track": {"irregularity_seed": SEED0},
                              "solver": {"end_time": 0.1}})


def _run(tmp_path, **options):
    out = tmp_path / "irr.h5"
    studies.run("irregularity", _case(), out, {"speeds": SPEEDS, "variants": ["linear"], **options},
                workers=1, progress=False)
    return out


def independent_width(values: np.ndarray) -> float:
    """The fractile interval's relative half-width computed here: brute-force ranks, sorted values."""
    ranks = brute_force_ranks(values.size)
    if ranks is None:
        return np.inf
    v = np.sort(values)
    return (v[ranks[1] - 1] - v[ranks[0] - 1]) / 2 / abs(np.quantile(v, 0.95))


def _rounds(calls) -> list[int]:
    """The realisation counts at which the study's rounds began: the first realisation of each
    block of runs (the runs come per label and speed, realisation after realisation)."""
    starts = set()
    for i, (label, speed, seed) in enumerate(calls):
        before = calls[i - 1] if i else None
        if before is None or before[:2] != (label, speed) or seed != before[2] + 1:
            starts.add(seed - SEED0)
    return sorted(starts)


def test_auto_adds_rounds_with_the_same_seeds_until_the_tolerance_is_met(tmp_path, stub):
    calls, settings = stub
    settings["cov"] = 0.10
    tolerance = 0.04
    out = _run(tmp_path, realisations="auto", tolerance=tolerance, max_realisations=300)     # 2 x 89 runs
    with open_results(out) as f:
        s = f["summary"]
        runs = [r.decode() if isinstance(r, bytes) else str(r) for r in s["run"][()]]
        n = int(f["study/irregularity/linear/count"][0])
        assert list(f["study/irregularity/linear/count"][()]) == [n, n]
        assert list(f["study/irregularity/seeds"][()]) == list(range(SEED0, SEED0 + n))
        met = f["study/irregularity/linear/tolerance_met"]
        assert list(met[()]) == [1, 1] and met.attrs["tolerance"] == tolerance
        assert list(met.attrs["metrics"]) == ["max_acceleration_en1990", "daf"]
        width = f["study/irregularity/linear/max_acceleration_en1990/p95_ci_rel_half_width"][()]
        acc, speed = s["max_acceleration_en1990"][()], s["speed"][()]
    rounds = _rounds(calls)
    assert rounds[0] == 0 and len(rounds) >= 2 and 59 < n < 300     # at least one round was added
    assert len(runs) == len(calls) == 2 * n                          # every run once, none twice
    # common random numbers: realisation k has seed SEED0 + k at both speeds (the same track)
    by_speed = {v: sorted(seed for _, sv, seed in calls if sv == v) for v in SPEEDS}
    assert by_speed[SPEEDS[0]] == by_speed[SPEEDS[1]] == list(range(SEED0, SEED0 + n))
    for v in SPEEDS:
        stored = np.sort(acc[np.isclose(speed, v)])
        np.testing.assert_allclose(stored, np.sort([_value(SEED0 + k, v, 0.10) for k in range(n)]), rtol=1e-12)
    # it stops at the first round that meets the tolerance: each earlier round's count misses it
    values = {v: np.array([_value(SEED0 + k, v, 0.10) for k in range(n)]) for v in SPEEDS}
    np.testing.assert_allclose(width, [independent_width(values[v]) for v in SPEEDS], rtol=1e-12)
    assert all(independent_width(values[v]) <= tolerance for v in SPEEDS)
    for start in rounds[1:]:
        assert max(independent_width(values[v][:start]) for v in SPEEDS) > tolerance, start
    # each round's size is the documented rule: n (w / tolerance)^2 kept within 1.5 n .. 2 n
    for start, end in zip(rounds, rounds[1:] + [n]):
        if start == 0:
            continue
        w = max(independent_width(values[v][:start]) for v in SPEEDS)
        assert end == math.ceil(min(max(start * (w / tolerance) ** 2, 1.5 * start), 2 * start)), (start, end)


def _fake_summary(params, n, cov):
    """A summary of realisations 0 .. n - 1 of the plan ``params`` with the stub's values (every run ok)."""
    rows = [(s.name, s.label, s.changes["motion.speed"], s.changes["track.irregularity_seed"])
            for s in irr._specs(params, SEED0, range(n))]
    return {"run": [r[0] for r in rows], "label": [r[1] for r in rows], "status": ["ok"] * len(rows),
            "speed": np.array([r[2] for r in rows]),
            "max_acceleration_en1990": np.array([_value(r[3], r[2], cov) for r in rows]),
            "daf": np.ones(len(rows))}


def test_auto_stops_at_the_maximum_and_says_the_tolerance_is_not_met(caplog):
    case = _case()
    params, _ = irr.plan(case, {"speeds": SPEEDS, "variants": ["linear"], "tolerance": 0.01, "max_realisations": 70})
    new = irr.refine(case, params, _fake_summary(params, 59, 0.3))
    assert sorted({s.changes["track.irregularity_seed"] - SEED0 for s in new}) == list(range(59, 70))   # up to 70
    summary = _fake_summary(params, 70, 0.3)
    assert irr.refine(case, params, summary) == []
    with caplog.at_level(logging.WARNING, logger="bridgetrain"):
        out = irr.post(case, params, summary)
    met = out["irregularity/linear/tolerance_met"]
    assert list(met.data) == [0, 0] and met.attrs["realisations"] == "auto" and met.attrs["realisations_run"] == 70
    assert "not within" in caplog.text
    g = {k: out[f"irregularity/linear/max_acceleration_en1990/{k}"] for k in ("p95_ci_low", "p95_ci_high")}
    assert list(g["p95_ci_low"].attrs["rank"]) == [62, 62] and list(g["p95_ci_high"].attrs["rank"]) == [70, 70]
    assert list(out["irregularity/seeds"].data) == list(range(SEED0, SEED0 + 70))


def test_a_fixed_number_runs_once_and_states_why_the_fractile_has_no_interval(tmp_path, stub):
    calls, _ = stub
    out = _run(tmp_path, realisations=6)
    assert len(calls) == 12 and _rounds(calls) == [0]
    with open_results(out) as f:
        g = f["study/irregularity/linear/max_acceleration_en1990"]
        assert np.all(np.isnan(g["p95_ci_low"][()])) and np.all(np.isnan(g["p95_ci_high"][()]))
        assert "fewer than 59" in g["p95_ci_high"].attrs["description"]
        assert np.all(np.isfinite(g["sem"][()])) and np.all(g["mean_ci_low"][()] < g["mean"][()])
        assert list(f["study/irregularity/linear/tolerance_met"][()]) == [0, 0]


def test_refine_hook_on_a_fake_summary():
    """The hook alone: the next round's runs keep the seeds per realisation at every speed and
    variant; none when the tolerance is met or the maximum is reached; none for a fixed number."""
    case = _case()
    params, specs = irr.plan(case, {"speeds": SPEEDS, "realisations": "auto", "tolerance": 0.05})
    assert params["refine"] and len(specs) == 2 * 2 * 59

    new = irr.refine(case, params, _fake_summary(params, 59, 0.2))
    ks = sorted({s.changes["track.irregularity_seed"] - SEED0 for s in new})
    assert ks[0] == 59 and ks == list(range(59, ks[-1] + 1)) and ks[-1] + 1 >= math.ceil(1.5 * 59)
    assert {(s.label, s.changes["motion.speed"]) for s in new} == {(lab, v) for lab in ("linear", "nonlinear")
                                                                   for v in SPEEDS}
    assert len(new) == 4 * len(ks)
    assert {s.name for s in new}.isdisjoint(s.name for s in specs)
    assert irr.refine(case, params, _fake_summary(params, 59, 0.001)) == []                      # met
    assert irr.refine(case, {**params, "max_realisations": 59}, _fake_summary(params, 59, 0.2)) == []   # the maximum
    fixed, _ = irr.plan(case, {"speeds": SPEEDS, "realisations": 5})
    assert not fixed["refine"] and irr.refine(case, fixed, _fake_summary(fixed, 5, 0.2)) == []


@pytest.mark.parametrize("options, flag", [
    ({"realisations": "auto", "max_realisations": 58}, "--max-realisations"),
    ({"realisations": 5, "max_realisations": 80}, "--max-realisations"),
    ({"realisations": "auto", "tolerance": 0.0}, "--tolerance"),
    ({"realisations": "several"}, "--realisations"),
])
def test_bad_auto_options_are_refused(options, flag):
    from bridgetrain.errors import ConfigError
    with pytest.raises(ConfigError, match=flag):
        irr.plan(_case(), {"speeds": SPEEDS, **options})


def test_the_default_is_auto():
    params, specs = irr.plan(_case(), {"speeds": SPEEDS})
    assert params["realisations"] == "auto" and params["refine"] and len(specs) == 2 * 2 * 59
    option = studies.get("irregularity").option("realisations")
    assert option.parse("auto") == "auto" and option.parse("12") == 12
