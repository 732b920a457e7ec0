"""Command line: ``bridgetrain run | modes | sweep | study | report | info | keys | check``.

Exit codes: 0 success, 1 a run failed (recorded in the file), 2 bad input (nothing written).
"""
from __future__ import annotations

import argparse
import json
import logging
import os
import sys
from pathlib import Path

from bridgetrain import export_cli, fatigue_cli
from bridgetrain.errors import ConfigError

log = logging.getLogger("bridgetrain")


def _parser() -> argparse.ArgumentParser:
    from bridgetrain._version import __version__, solver_version
    p = argparse.ArgumentParser(prog="bridgetrain", description="Railway bridge span and train crossing simulations (Exudyn).")
    p.add_argument("--version", action="version", version=f"bridgetrain {__version__} (Exudyn {solver_version()})")
    sub = p.add_subparsers(dest="command", required=True)

    def common(sp, output=True):
        sp.add_argument("config", nargs="?", help="TOML configuration (default: the built-in default case)")
        sp.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                        help="override a configuration key, e.g. --set motion.speed='\"90 km/h\"'")
        if output:
            sp.add_argument("-o", "--output", help="results file (.h5)")
            sp.add_argument("-q", "--quiet", action="store_true", help="no progress output")

    sp = sub.add_parser("run", help="simulate one crossing and write an HDF5 results file")
    common(sp)
    sp.add_argument("--from", dest="from_file", nargs=2, metavar=("FILE.h5", "RUN"),
                    help="rerun run RUN of a results file from its stored configuration (CONFIG and --set then apply on top)")
    sp = sub.add_parser("modes", help="natural frequencies and mode labels of the span")
    common(sp, output=False)
    sp.add_argument("--json", action="store_true", help="print JSON instead of a table")
    sp.add_argument("--count", type=int, default=10, help="number of modes (default 10)")
    sp = sub.add_parser("sweep", help="speed sweep in a process pool, one HDF5 file with every run")
    common(sp)
    sp.add_argument("--speeds", required=True, metavar="START:STOP:STEP", help="speeds in km/h, STOP included")
    sp.add_argument("--workers", type=int, default=None, help="worker processes (default: all cores)")
    sp.add_argument("--scheduler", default=None, metavar="ADDRESS", help="dask.distributed scheduler (optional extra)")
    from bridgetrain import studies
    sp = sub.add_parser("study", help="run a study (" + ", ".join(studies.names()) + ") into one resumable HDF5 file")
    sp.add_argument("name", help=" | ".join(studies.names()))
    common(sp)
    flags: dict = {}
    for name in studies.names():   # every study's options generate the flags (registry)
        for option in studies.get(name).options:
            flags.setdefault(option.flag, []).append((name, option))
    for flag, each in sorted(flags.items()):
        option, takers = each[0][1], [study for study, _ in each]
        unit = f" [{option.unit}]" if option.unit else ""
        text = option.help
        if len({o.help for _, o in each}) > 1:   # a flag the studies read differently: each study's own text
            text = "; ".join(f"{study}: {o.help}" + (f" [{o.unit}]" if o.unit else "") for study, o in each)
            unit, takers = "", []
        text = text.replace("%", "%%")    # argparse formats help with %
        if option.kind == "flag":       # --key / --no-key
            sp.add_argument(flag, dest=f"opt_{option.name}", default=None, action=argparse.BooleanOptionalAction,
                            help=f"{text} ({', '.join(takers)})")
            continue
        sp.add_argument(flag, dest=f"opt_{option.name}", default=None, metavar=option.kind.upper(),
                        help=f"{text}{unit}" + (f" ({', '.join(takers)})" if takers else ""))
    sp.add_argument("--workers", type=int, default=None, help="worker processes (default: all cores; 1 = in this process)")
    sp.add_argument("--scheduler", default=None, metavar="ADDRESS", help="dask.distributed scheduler (optional extra)")
    sp.add_argument("--histories", default=None, choices=("all", "governing", "governing-full"),
                    help="time histories kept: all (every history of every run), governing (of the governing runs "
                         "only - for every metric the run with its largest value, per label the largest governing "
                         "metric - the chosen ones: docs/studies.md 'Time histories'), governing-full (every history "
                         "of the governing runs); default all, governing for hslm and irregularity")
    sp = sub.add_parser("report", help="design-report PDF (and PNGs) of a results or study file")
    sp.add_argument("file", help="results or study file (.h5)")
    sp.add_argument("-o", "--output", default=None, help="report PDF (default: FILE with .pdf)")
    sp.add_argument("--png", default=None, metavar="DIR", help="also write every figure as PNG into DIR")
    sp.add_argument("--deck", default="ballasted", help="EN 1990 acceleration limit: ballasted (3.5 m/s2) or "
                    "'direct fastening' (5 m/s2)")
    sp = sub.add_parser("info", help="describe a results file and print its EN sign-off checks")
    sp.add_argument("file")
    sp.add_argument("--deck", choices=("ballasted", "direct fastening"), default="ballasted",
                    help="deck type of the acceleration limit (3.5 / 5 m/s2)")
    sp.add_argument("--json", action="store_true", help="print JSON: versions, runs with status and every summary metric")
    sub.add_parser("keys", help="list every configuration key with unit, range and meaning")
    sp = sub.add_parser("check", help="validate a configuration and print it resolved (writes nothing)")
    common(sp, output=False)
    fatigue_cli.add_parser(sub)
    export_cli.add_parser(sub)
    return p


def main(argv=None) -> int:
    """The ``bridgetrain`` command: run the subcommand of ``argv`` (default: sys.argv); its exit status."""
    args = _parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO if not getattr(args, "quiet", False) else logging.WARNING,
                        format="%(message)s")
    try:
        return {"run": _cmd_run, "modes": _cmd_modes, "sweep": _cmd_sweep, "info": _cmd_info,
                "keys": _cmd_keys, "check": _cmd_check, "study": _cmd_study, "report": _cmd_report,
                "fatigue": fatigue_cli.run, "export": export_cli.run}[args.command](args)
    except ConfigError as exc:
        print(f"bridgetrain: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:   # the reader of our output has gone (e.g. `| head`): stop quietly
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except KeyboardInterrupt:
        out = getattr(args, "output", None)
        where = f"; finished runs are kept in {out}: run the same command again to resume" \
            if args.command in ("study", "sweep") and out else ""
        print(f"bridgetrain: interrupted{where}", file=sys.stderr)
        return 130


def _cmd_check(args) -> int:
    """Validate CONFIG (and --set) with the parameter layer only, print the resolved TOML and,
    as TOML comments after it (the output stays a configuration file), the span's EN 1991-2
    inputs and the values it takes from its preset (_check_lines)."""
    case = _case(args)
    print(case.toml, end="")
    print("\n".join(_check_lines(case)))
    return 0


def _check_lines(case) -> list[str]:
    """``# name  value  unit  source`` lines, aligned: n0 and its EN 1991-2 Fig. 6.10 limits and
    verdict, L_phi, Phi2, Phi3, the damping ratio and how it was obtained, then every [bridge]
    value the span inherits from its preset (not written in the configuration)."""
    from bridgetrain import en1991
    from bridgetrain.config import SCHEMA
    from bridgetrain.models import presets

    b, span = case.config["bridge"], case.span
    n0, length = span.vertical_frequency(1), span.determinant_length()
    lower, upper = en1991.frequency_limits(length)
    verdict = en1991.frequency_verdict(n0, length)
    lower_eq = "80 / L (4 <= L <= 20 m)" if length <= 20.0 else "23.58 L^-0.592 (20 < L <= 100 m)"
    rows = [
        ("n0", f"{n0:.4g}", "Hz", "first vertical bending frequency, Euler-Bernoulli girder with bearings on the axis "
         "(SpanParameters.vertical_frequency; `bridgetrain modes` for the model's)"),
        ("n0 lower limit", f"{lower:.4g}", "Hz", f"EN 1991-2 6.4.4 Fig. 6.10: {lower_eq}, L = L_phi"),
        ("n0 upper limit", f"{upper:.4g}", "Hz", "EN 1991-2 6.4.4 Fig. 6.10: 94.76 L^-0.748, L = L_phi"),
        ("n0 in Fig. 6.10", verdict, "", {"within": "lower <= n0 <= upper", "below": "n0 below the lower limit: "
         "dynamic analysis required (Fig. 6.9)", "above": "n0 above the upper limit: dynamic analysis required "
         "(Fig. 6.9)", "outside": "L outside 4 ... 100 m, the figure has no limits"}[verdict]),
        ("L_phi", f"{length:.4g}", "m", "EN 1991-2 6.4.5.3 determinant length (Table 6.2; SpanParameters."
         "determinant_length)"),
        ("Phi2", f"{en1991.phi2(length):.4g}", "-", "EN 1991-2 6.4.5.2, carefully maintained track"),
        ("Phi3", f"{en1991.phi3(length):.4g}", "-", "EN 1991-2 6.4.5.2, standard maintenance"),
        ("damping_ratio", f"{b['damping_ratio']:.6g}", "-", _damping_source(case)),
    ]
    preset = b["preset"]
    written = case.user.get("bridge", {}) if isinstance(case.user.get("bridge"), dict) else {}
    computed = {"damping_ratio"}                                          # its own row above
    if b["spans"]:
        computed.add("length")                                              # the sum of the spans
    inherited = [k for k in presets.span_preset(preset) if k in b and k not in written and k not in computed]
    keys = SCHEMA["bridge"]
    for k in inherited:
        v = b[k]
        text = f"{v:.6g}" if isinstance(v, float) else str(v)
        rows.append((k, text, keys[k].unit if k in keys else "", f"preset {preset}"))
    wn = max(len(r[0]) for r in rows)
    wv = max(len(r[1]) for r in rows)
    wu = max(len(r[2]) for r in rows)
    title = presets.span_meta(preset).get("title", "")
    out = ["", "# EN 1991-2 inputs of the span and the values of its preset (bridgetrain check)",
           f"# {'name':<{wn}}  {'value':>{wv}}  {'unit':<{wu}}  source"]
    en_rows = len(rows) - len(inherited)
    for k, (name, value, unit, source) in enumerate(rows):
        if k == en_rows:
            out.append(f"# inherited from preset {preset}" + (f" ({title})" if title else "") + ":")
        out.append(f"# {name:<{wn}}  {value:>{wv}}  {unit:<{wu}}  {source}".rstrip())
    if not inherited:
        out.append(f"# nothing inherited from preset {preset}: every value it has is written")
    return out


def _damping_source(case) -> str:
    """How the span's damping ratio was obtained (config.resolve_damping)."""
    b = case.config["bridge"]
    if b["damping"] == "EN1991-2":
        from bridgetrain import en1991
        got = en1991.girder_damping(b["deck_type"], b["spans"] or [b["length"]], case.config["en1991"]["delta_zeta"])
        text = f"EN 1991-2 Table 6.6, {b['deck_type']}, L = {got['length']:g} m: {got['table'] * 100:.3f} %"
        if case.config["en1991"]["delta_zeta"]:
            text += f" + Delta zeta eq. 6.13: {got['delta'] * 100:.3f} %"
        return text + (" (the smallest over the spans)" if b["spans"] and len(b["spans"]) > 1 else "")
    written = case.user.get("bridge", {}) if isinstance(case.user.get("bridge"), dict) else {}
    if "damping_ratio" in written:
        return "given ([bridge] damping_ratio)"
    from bridgetrain.models import presets
    if "damping_ratio" in presets.span_preset(b["preset"]):
        return f"given by preset {b['preset']} (bridge.damping = 'EN1991-2' computes it)"
    return "schema default"


def _case(args):
    from bridgetrain.case import Case
    if getattr(args, "from_file", None):
        import h5py

        from bridgetrain import inputs
        from bridgetrain.config import read_toml
        from bridgetrain.hdf5io import damaged_file_guard, open_results
        path, run = args.from_file
        with damaged_file_guard(path), open_results(path) as f:
            runs = f["runs"]
            if "/" in run or run not in runs or not isinstance(runs[run], h5py.Group):
                raise ConfigError("--from", f"{path} {run}", "a run of the file: " + ", ".join(list(runs)[:20]))
            text = runs[run]["config"][()]
            stored = inputs.stored(runs[run], f"{path}:{run}")     # its input files: never read from their paths
        # CONFIG and --set on top as on the configuration as written: derived keys follow (Case.from_stored)
        return Case.from_stored(text.decode() if isinstance(text, bytes) else str(text), stored, f"{path}:{run}",
                                read_toml(args.config) if args.config else None, _overrides(args.set))
    return Case.from_toml(args.config, args.set)


def _overrides(texts):
    from bridgetrain.config import parse_override
    out = {}
    for text in texts:
        section, key, value = parse_override(text)
        out[f"{section}.{key}"] = value
    return out


def _output(args, default_stem: str):
    from bridgetrain.hdf5io import check_writable
    stem = Path(args.config).stem if args.config else default_stem
    return check_writable(args.output or f"{stem}.h5")


def _run_output(args, out):
    """The output of ``run`` (writable, an existing file only if it is a results file: _output),
    taken (its lock): not the file ``--from`` reads, and a results file of one run
    (hdf5io.check_run_target)."""
    from bridgetrain.hdf5io import check_run_target
    check_run_target(out, source=args.from_file[0] if getattr(args, "from_file", None) else None)


def _cmd_run(args) -> int:
    from bridgetrain.hdf5io import write_results
    from bridgetrain.simulation import run

    case = _case(args)
    out = _output(args, "bridgetrain-default")
    from bridgetrain import interrupt
    from bridgetrain.output_lock import OutputLock
    with OutputLock(out, "run"):          # one writer per file: a study or run writing it refuses this one
        _run_output(args, out)
        progress, close = (None, None)
        from bridgetrain.tbi_run import CROSSING_CASES
        load_case = case.config["tbi"]["load_case"]
        tbi = bool(load_case)       # a track-bridge interaction load case: quasi-static, or after a crossing
        if not args.quiet and not (tbi and load_case not in CROSSING_CASES):
            from bridgetrain.progress import time_bar
            progress, close = time_bar(case.end_time())
        try:
            with interrupt.deferred():        # Ctrl-C stops the run at its next step: nothing is written
                result = run(case, name="run", progress=progress)
        finally:
            if close:
                close()
        write_results(out, [result], case.toml)
    if result.ok and tbi:
        s = result.summary
        log.info("%s: track-bridge interaction %s: rail stress %.1f MPa compression, %.1f MPa tension, deck end %.2f mm, "
                 "fixed bearings %.0f kN -> %s", result.name, case.config["tbi"]["load_case"],
                 s["max_rail_stress_compression"] / 1e6, s["max_rail_stress_tension"] / 1e6,
                 s["max_deck_end_displacement"] * 1e3, sum(float(f) for f in result.datasets["bridge/supports/tbi_force"].data) / 1e3,
                 out)
        return 0
    if result.ok:
        s = result.summary
        log.info("%s: max deflection %.3f mm, max acceleration %.3f m/s2, wall time %.1f s -> %s",
                 result.name, s["max_deflection"] * 1e3, s["max_acceleration"], result.wall_time, out)
        return 0
    print(f"bridgetrain: run failed: {result.message} (recorded in {out})", file=sys.stderr)
    return 1


def _cmd_study(args) -> int:
    from bridgetrain import studies

    study = studies.get(args.name)  # unknown names: exit 2 before anything
    options = {}
    for key, text in vars(args).items():
        if not key.startswith("opt_") or text is None:
            continue
        option = study.option(key[4:])
        if option is None:
            flag = "--" + ("" if text is not False else "no-") + key[4:].replace("_", "-")
            text = "given" if isinstance(text, bool) else text     # an on/off flag (--refine, --no-refine)
            taken = ", ".join(o.flag for o in study.options) or "none"
            raise ConfigError(flag, text, f"an option of study {args.name!r} (it takes: {taken})")
        options[option.name] = option.parse(text)
    if study.base:      # what every run of the study has, so that the case is checked as it will run
        from bridgetrain.case import Case
        case = Case.from_toml(args.config, {**_overrides(args.set), **dict(study.base)})
    else:
        case = _case(args)
    out = _output(args, f"bridgetrain-{args.name}")
    args.output = str(out)      # named in the resume hint on Ctrl-C
    results = studies.run(args.name, case, out, options, workers=args.workers, scheduler=args.scheduler, flags=True,
                          progress=not args.quiet, histories=args.histories)
    failed = [r for r in results.values() if not r.ok]
    log.info("study %s: %d runs done now (%d failed) -> %s", args.name, len(results), len(failed), out)
    if not args.quiet:
        _print_study_result(out)
    return 1 if failed else 0


def _print_study_result(path) -> None:
    """The study's governing results at its end: the sign-off checks over every run of the file
    (EN 1990 limit for a ballasted deck; ``bridgetrain info FILE --deck`` for another)."""
    import argparse

    from bridgetrain.hdf5io import open_results

    with open_results(path) as f:
        if "summary" in f:
            _print_signoff(argparse.Namespace(file=str(path), deck="ballasted"), f, f["summary"])
            print(f"(the runs: bridgetrain info {path}; direct fastening: --deck \"direct fastening\")")


def _cmd_report(args) -> int:
    from bridgetrain.report import build_report
    out = build_report(args.file, args.output, args.png, args.deck)
    log.info("report: %d pages -> %s", out["pages"], out["pdf"])
    return 0


def _cmd_modes(args) -> int:
    from bridgetrain.modes import compute_modes

    if args.count < 1:
        raise ConfigError("--count", args.count, "an integer >= 1")
    case = _case(args)
    modes = compute_modes(case, args.count)
    if args.json:
        print(json.dumps([{"frequency": m["frequency"], "label": m["label"], "shares": m["shares"]} for m in modes], indent=2))
    else:
        print(f"{'mode':>4}  {'f [Hz]':>10}  label")
        for k, m in enumerate(modes, 1):
            print(f"{k:>4}  {m['frequency']:>10.4f}  {m['label']}")
    return 0


def _cmd_sweep(args) -> int:
    from bridgetrain.sweep import parse_speeds_kmh, sweep

    case = _case(args)
    speeds = parse_speeds_kmh(args.speeds)
    out = _output(args, "bridgetrain-sweep")
    args.output = str(out)      # named in the resume hint on Ctrl-C
    results = sweep(case, speeds, out, workers=args.workers, progress=not args.quiet, scheduler=args.scheduler)
    failed = [r for r in results if not r.ok]
    for r in results:
        if r.ok:
            log.info("%8.1f km/h  max deflection %8.3f mm  max acceleration %7.3f m/s2",
                     r.speed * 3.6, r.summary["max_deflection"] * 1e3, r.summary["max_acceleration"])
        else:
            log.warning("%8.1f km/h  FAILED: %s", r.speed * 3.6, r.message)
    log.info("%d runs -> %s", len(results), out)
    return 1 if failed else 0


def _cmd_info(args) -> int:
    from bridgetrain.hdf5io import damaged_file_guard, open_results

    with damaged_file_guard(args.file), open_results(args.file) as f:
        a = f.attrs
        if args.json:
            print(json.dumps(_info_json(f), indent=2))
            return 0
        print(f"{args.file}: {a['format']} v{a['format_version']}, bridgetrain {a['bridgetrain_version']}, "
              f"exudyn {a['exudyn_version']}, created {a['created']}, complete={bool(a.get('complete', True))}")
        s = f["summary"] if "summary" in f else None
        if s is None:
            print("no summary (file not finished)")
            return 0
        names = [v.decode() for v in s["run"][()]]
        w = max([14] + [len(n) for n in names])
        print(f"{'run':<{w}} {'status':<7} {'v [km/h]':>9} {'max defl [mm]':>14} {'max acc [m/s2]':>15} {'EN 1990 [m/s2]':>15}")
        for k in range(s["run"].shape[0]):
            print(f"{names[k]:<{w}} {s['status'][k].decode():<7} {s['speed'][k] * 3.6:>9.1f} "
                  f"{s['max_deflection'][k] * 1e3:>14.3f} {s['max_acceleration'][k]:>15.3f} "
                  f"{s['max_acceleration_en1990'][k]:>15.3f}")
        from bridgetrain.crossing import COMPLETE

        if "crossing" in s:     # a run that ended before the train had crossed: why ratios are NaN
            for k, text in enumerate(s["crossing"][()]):
                text = text.decode() if isinstance(text, bytes) else str(text)
                if text and text != COMPLETE:
                    print(f"{names[k]}: crossing {text}")
        _print_signoff(args, f, s)
    return 0


def _print_signoff(args, f, s) -> None:
    """The EN sign-off checks of the file (toolbox/signoff.py), when its configuration resolves."""
    from bridgetrain import signoff
    from bridgetrain.report import _case

    try:
        case = _case(f, args.file)
    except (ConfigError, KeyError, ValueError, OSError) as exc:   # an older or foreign file: no case
        print(f"sign-off checks not available: {exc}")
        return
    print("\nEN sign-off checks (value over the runs that governs; utilisation value/limit, <= 1 passes):")
    for line in signoff.format_rows(signoff.checks(s, case, args.deck)):
        print("  " + line)


def _info_json(f) -> dict:
    """The file's root attributes and its summary table, JSON-ready (NaN -> null)."""
    import math

    def plain(v):
        if isinstance(v, bytes):
            return v.decode(errors="replace")
        if hasattr(v, "item"):
            v = v.item()
        if isinstance(v, float) and not math.isfinite(v):
            return None
        return v

    out: dict = {"attributes": {k: plain(v) for k, v in f.attrs.items() if k != "study_parameters"}, "runs": []}
    if "summary" in f:
        s = f["summary"]
        keys = [k for k in s if k != "run"]
        units = {k: plain(s[k].attrs.get("units", "")) for k in keys}
        for i, name in enumerate(s["run"].asstr()[()]):
            out["runs"].append({"run": name, **{k: plain(s[k][i]) for k in keys}})
        out["units"] = units
    return out


def _cmd_keys(_args) -> int:
    from bridgetrain.config import describe_keys
    print(describe_keys())
    return 0


if __name__ == "__main__":
    sys.exit(main())
