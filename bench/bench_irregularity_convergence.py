"""Benchmark (issue 25, "Must show"): does the irregularity study's answer converge in the time
step? 3 loaded 12-132 wagons on the default 33.6 m span, ERRI-low tracks, every nonlinear element
on (the resonance study's "nonlinear" variant: friction wedges, centre plate, side bearers,
axle-box crowns, the sliding bearings' friction, clearances, S1002 profile), one speed in the
resonance zone (default: the highest predicted resonance speed n0 D / i within 40..120 km/h),
``--realisations`` track realisations (default 20; seeds track.irregularity_seed + k, the same
tracks at both steps), at the default step h and at h / 2: prints, of the EN 1990 deck
acceleration, the mean (with its Student 95 % interval), the empirical 95 % fractile (with its
distribution-free 95 % interval when there are >= 59 realisations), the normal fractile mean +
1.645 sd, their relative differences h/2 against h (the issue asks within 5 %), and the paired
per-realisation difference (the same track at both steps).

Each step is one irregularity study file (``--out DIR``, default a temporary folder): run the same
command again with the same --out to resume it.

Measured (issue 25, d139cc8, 20 realisations, 100.19 km/h): mean 0.9079 -> 0.8914 m/s2
(-1.83 %), empirical p95 1.1219 -> 1.0427 (-7.06 %), normal p95 1.1413 -> 1.0656 (-6.64 %);
paired per realisation mean -1.03 %, largest 17.0 % (r011; r006 -14.7 %). r006 without the
running gear's friction: 1.2592 -> 1.2485 (-0.85 %); with friction and the cone law: 1.0256 ->
0.8796 (-14.2 %): the step sensitivity on an irregular track is the dry friction's. At h/4 =
0.125 ms r006 gives 1.1759 (+13 % from h/2) and r011 0.8248 (+3 %): no monotone approach, the
single peak behaves like a random draw in h while the mean converges.

Measured (issue 25, 6984468, 60 realisations: seeds 1..20 above plus 21..60 with
``--set track.irregularity_seed=21 --realisations 40``, pooled with ``--pool``): mean 0.9655 ->
0.9531 m/s2 (-1.29 %), p95 1.2190 -> 1.2285 (+0.78 %; distribution-free 95 % intervals 1.12..1.52
and 1.14..1.62), normal p95 1.2342 -> 1.2373 (+0.25 %); seeds 21..60 alone: p95 +8.2 %, mean
-1.0 %; paired per realisation sd 8.7 %, largest 25 %; paired bootstrap 95 % interval of the
change: mean -3.5 .. +1.0 %, p95 -9.4 .. +11.9 %.

Run:  python bench/bench_irregularity_convergence.py [--realisations 20] [--speed KMH] [--workers N]
      [--end-time S] [--out DIR] [--set section.key=value ...] [--pool DIR ...]
      (smoke test: --realisations 2 --end-time 0.3)
"""
from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import h5py
import numpy as np

import bridgetrain as bt
from bridgetrain import studies

METRIC = "max_acceleration_en1990"
VARIANT = "nonlinear"       # every nonlinear element (studies/resonance.py VARIANTS)
SPECTRUM = "ERRI-low"


def _value(text: str):
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def base_case(wagons: int, end_time: float, extra: dict) -> bt.Case:
    raw = {"train": {"kind": "freight", "wagons": wagons, "wagon": "12-132-loaded"},
           "track": {"irregularity": SPECTRUM, "irregularity_seed": 1}, "solver": {"end_time": end_time}}
    for key, value in extra.items():
        section, name = key.split(".", 1)
        raw.setdefault(section, {})[name] = _value(value)
    return bt.Case.from_dict(raw)


def resonance_speed(case: bt.Case) -> float:
    """The highest predicted resonance speed [m s-1] within the resonance study's 40..120 km/h."""
    from bridgetrain import en1991
    from bridgetrain.studies.resonance import wagon_spacing
    predicted = en1991.resonance_speeds(case.span.vertical_frequency(1), wagon_spacing(case), 40 / 3.6, 120 / 3.6)
    if not predicted:
        raise SystemExit("no predicted resonance speed within 40..120 km/h: give --speed")
    return max(v for _, v in predicted)


def run_study(case: bt.Case, speed: float, n: int, path: Path, workers, quiet: bool) -> dict:
    options = {"speeds": [speed], "realisations": n, "variants": [VARIANT], "spectrum": [SPECTRUM]}
    t0 = time.perf_counter()
    studies.run("irregularity", case, path, options, workers=workers, progress=not quiet)
    wall = time.perf_counter() - t0
    with h5py.File(path, "r") as f:
        g = f[f"study/irregularity/{VARIANT}/{METRIC}"]
        out = {k: float(g[k][0]) for k in ("mean", "sd", "p95", "p95_normal", "mean_ci_low", "mean_ci_high",
                                          "p95_ci_low", "p95_ci_high")}
        s = f["summary"]
        runs = s["run"].asstr()[()]
        ok = s["status"].asstr()[()] == "ok"
        out["values"] = {r[-4:]: float(a) for r, a, good in zip(runs, s[METRIC][()], ok) if good}
        out["count"] = int(f[f"study/irregularity/{VARIANT}/count"][0])
    out["wall"] = wall
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--realisations", type=int, default=20, help="track realisations (default 20)")
    parser.add_argument("--speed", type=float, default=None, help="speed in km/h (default: a resonance speed)")
    parser.add_argument("--wagons", type=int, default=3)
    parser.add_argument("--workers", type=int, default=None, help="worker processes (default: every core)")
    parser.add_argument("--end-time", type=float, default=0.0, help="simulated time [s], 0: the whole crossing")
    parser.add_argument("--out", default=None, help="folder of the two study files (kept: rerun to resume)")
    parser.add_argument("--set", action="append", default=[], help="section.key=value on the base case")
    parser.add_argument("--pool", action="append", default=[], metavar="DIR",
                        help="only pool: the study files of --out and of each DIR (other seeds: --set "
                        "track.irregularity_seed=...) as one set of realisations, without running")
    parser.add_argument("-q", "--quiet", action="store_true")
    args = parser.parse_args()
    if args.pool:
        pooled([Path(args.out)] + [Path(d) for d in args.pool])
        return
    case = base_case(args.wagons, args.end_time, dict(item.split("=", 1) for item in args.set))
    speed = args.speed / 3.6 if args.speed else resonance_speed(case)
    h = float(case.solver.time_step)
    folder = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="bench_irregularity_"))
    folder.mkdir(parents=True, exist_ok=True)
    print(f"{args.wagons} x 12-132-loaded, {SPECTRUM}, variant {VARIANT} (every nonlinear element), "
          f"{speed * 3.6:.2f} km/h, {args.realisations} realisations, h = {h * 1e3:g} ms and h/2; files in {folder}",
          flush=True)
    rows = {}
    for label, step in (("h", h), ("h/2", h / 2)):
        tag = f"{step * 1e6:.0f}us"
        rows[label] = run_study(case.with_changes({"solver.time_step": step}), speed, args.realisations,
                                folder / f"irregularity_{tag}.h5", args.workers, args.quiet)
        r = rows[label]
        print(f"{label:>4} ({step * 1e3:g} ms, {r['count']} finished, {r['wall']:.0f} s): "
              f"mean {r['mean']:.4f} m/s2 [95 % CI {r['mean_ci_low']:.4f} .. {r['mean_ci_high']:.4f}], "
              f"p95 {r['p95']:.4f} "
              + ("[no distribution-free 95 % CI with n < 59]" if np.isnan(r["p95_ci_low"]) else
                 f"[95 % CI {r['p95_ci_low']:.4f} .. {r['p95_ci_high']:.4f}]")
              + f", p95_normal {r['p95_normal']:.4f}", flush=True)
    a, b = rows["h"], rows["h/2"]
    print("\nh/2 against h (the issue asks within 5 %):")
    for key in ("mean", "p95", "p95_normal"):
        change = b[key] / a[key] - 1 if a[key] else np.nan
        print(f"  {key:<10} {a[key]:.4f} -> {b[key]:.4f}  {change:+.2%}" + ("  OK" if abs(change) <= 0.05 else "  > 5 %"))
    common = sorted(set(a["values"]) & set(b["values"]))
    if common:
        d = np.array([b["values"][k] / a["values"][k] - 1 for k in common if a["values"][k]])
        print(f"  paired, the same track at both steps ({d.size} realisations): mean {d.mean():+.2%}, "
              f"largest |change| {np.abs(d).max():.2%}")


def _seeded_values(path: Path) -> dict:
    """{seed: metric value} of the finished runs of one study file (seed = the run's
    track.irregularity_seed, from its stored configuration)."""
    import tomllib
    out = {}
    with h5py.File(path, "r") as f:
        s = f["summary"]
        for name, status, value in zip(s["run"].asstr()[()], s["status"].asstr()[()], s[METRIC][()]):
            if status == "ok":
                config = tomllib.loads(f["runs"][name]["config"][()].decode())
                out[int(config["track"]["irregularity_seed"])] = float(value)
    return out


def pooled(folders: list, resamples: int = 20000) -> None:
    """The study files of ``folders`` pooled per step (distinct seeds: the same realisation in
    two folders is refused): statistics (studies/irregularity.py ``statistics``) at h and h/2,
    their relative differences, and the paired bootstrap 95 % interval of p95(h/2) / p95(h) - 1
    and of mean(h/2) / mean(h) - 1 (the realisations resampled with replacement, the same ones at
    both steps: the common-random-number pairing kept)."""
    from bridgetrain.studies.irregularity import statistics
    files = {}
    for folder in folders:
        for path in sorted(folder.glob("irregularity_*us.h5")):
            files.setdefault(path.name, []).append(path)
    steps = sorted(files, key=lambda n: -int(n.split("_")[1][:-5]))
    if len(steps) != 2:
        raise SystemExit(f"two steps needed, found {steps}")
    values = []
    for name in steps:
        merged = {}
        for path in files[name]:
            got = _seeded_values(path)
            if set(got) & set(merged):
                raise SystemExit(f"{path}: seeds {sorted(set(got) & set(merged))[:5]} are in another folder too")
            merged.update(got)
        values.append(merged)
    common = sorted(set(values[0]) & set(values[1]))
    a = np.array([values[0][k] for k in common])
    b = np.array([values[1][k] for k in common])
    sa, sb = statistics(a), statistics(b)
    print(f"pooled {len(common)} realisations (seeds {common[0]}..{common[-1]}) of {', '.join(map(str, folders))}")
    for label, st in (("h", sa), ("h/2", sb)):
        print(f"{label:>4}: mean {st['mean']:.4f} [{st['mean_ci_low']:.4f} .. {st['mean_ci_high']:.4f}], "
              f"p95 {st['p95']:.4f} [{st['p95_ci_low']:.4f} .. {st['p95_ci_high']:.4f}], sd {st['sd']:.4f}, "
              f"p95_normal {st['p95_normal']:.4f}")
    rng = np.random.default_rng(1)
    idx = rng.integers(0, a.size, size=(resamples, a.size))
    p95 = np.quantile(b[idx], 0.95, axis=1) / np.quantile(a[idx], 0.95, axis=1) - 1
    mean = b[idx].mean(axis=1) / a[idx].mean(axis=1) - 1
    print("\nh/2 against h (the issue asks within 5 %):")
    for key in ("mean", "p95", "p95_normal"):
        change = sb[key] / sa[key] - 1
        print(f"  {key:<10} {sa[key]:.4f} -> {sb[key]:.4f}  {change:+.2%}" + ("  OK" if abs(change) <= 0.05 else "  > 5 %"))
    for key, d in (("mean", mean), ("p95", p95)):
        lo, hi = np.quantile(d, [0.025, 0.975])
        print(f"  paired bootstrap 95 % interval of the {key}'s change: {lo:+.2%} .. {hi:+.2%}")
    d = b / a - 1
    print(f"  paired per realisation: mean {d.mean():+.2%}, sd {d.std(ddof=1):.2%}, largest |change| {np.abs(d).max():.2%}")


if __name__ == "__main__":
    main()
