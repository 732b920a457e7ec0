"""The design-report PDF of a results or study file (``bridgetrain report FILE.h5``).

Every page is A4 portrait (8.27 x 11.69 in) with the file and study in its footer and "page k
of N"; every figure page has one figure and its numbered caption ("Figure N: what it shows.
Run "<name>": train, speed in km/h" or "<Kind> study <file>, n runs"). Pages (matplotlib
PdfPages, metadata Title/Author/Subject/CreationDate set):
1. title page: the case (span, train: an HSLM study's trains as "HSLM A1-A10", speeds),
   software versions (of the run and of this report), the configuration hash (SHA-256 of the
   stored resolved configuration), the contents; long lines are wrapped;
2. input data from the stored configuration: span length(s), model, segments, mass per length,
   EI, GJ, EA, n0, damping ratio and where it comes from (EN 1991-2 Table 6.6, the preset,
   given), bearings; train kind, names, vehicles, axles, speeds; modes used, time step, output
   step, the EN 1991-2 options and the study's parameters;
3. checks: peak deck acceleration (EN 1990 frequency range) against the EN 1990 A2 limit
   (3.5 m/s² ballasted / 5 m/s² direct fastening), the dynamic factors of deflection, moment
   and shear against Phi2 (EN 1991-2 6.4.5.2) and the Annex C factor, largest
   wheel unloading ΔQ/Q (EN 14363's 0.6 shown as the reference), with pass/fail; per run for up
   to 24 runs, else the governing ones;
4. sign-off checks (toolbox/signoff.py) and the governing run's bearing reactions;
5. the study's figures, as its registry entry lists them (bridgetrain.studies): sweep plots
   (two or more runs: DAF, deck acceleration, ΔQ/Q vs speed), or for braking and accelerating
   studies the longitudinal bearing force of every run against the study's EN 1991-2 force
   (braking 20 kN/m·L, traction 33 kN/m·L), an HSLM study's envelopes over the trains;
6. envelopes along the span over every run of the study that kept its time histories
   (deflection, EN 1990 deck acceleration, EN 1991-2 design moment and shear; per variant),
   when two or more did (an HSLM study keeps its governing runs' only: the caption says how many);
7. the governing run (largest value of the study's governing metric, default the deck
   acceleration): time histories, envelopes (deflection, acceleration, bending moment and shear
   against the static envelope x Phi2 and x the Annex C factor), and for
   multibody/force-driven trains wheel, coupler, speed and braking figures;
8. the span's mode shapes (recomputed from the stored configuration), one panel per mode.
A quantity with nothing to show (constant or all zero: figures.empty, a range below 1e-9 x a
physical scale or an absolute floor) is no figure: a line of text on the first figure page of
its run or study says so ("coupler forces: all zero in this run").
The case is the stored configuration with the input files stored in the results file
(bridgetrain.inputs): no input file is read from disk, and a path the configuration names
without stored data (a file of an older bridgetrain, a crafted /config) is refused, never opened.
Any results file of format_version <= the current one is read; missing datasets (older
layouts) leave their figure out. A damaged or foreign file is refused (ConfigError, exit 2), and
the PDF is written as .partial and renamed, so no half-written report is left.
"""
from __future__ import annotations

import datetime as _dt
import hashlib
import json
import logging
import os
import textwrap
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from bridgetrain import figures as fg
from bridgetrain.errors import ConfigError
from bridgetrain.solver_settings import FREIGHT_OUTPUT_STEP

log = logging.getLogger("bridgetrain")
UNLOADING_REFERENCE = 0.6   # EN 14363 limit of DeltaQ/Q0 (twist test), shown for reference
A4 = (8.27, 11.69)          # in, portrait: every page of the report


def _text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def _case(f, path="file"):
    """The file's case: its stored configuration with the input files stored with it (a path it
    names without stored data is refused, never opened: bridgetrain.inputs)."""
    from bridgetrain import inputs
    from bridgetrain.case import Case
    return Case.from_stored(_text(f["config"][()]), inputs.stored(f, str(path)), str(path))


def _checks(f, case, deck: str):
    """Rows of the checks table, one per run: the deck acceleration (the largest along the deck,
    EN 1990 A2.4.4.2.1) against the limit, with its x; the dynamic factors of deflection,
    sagging moment and vertical shear; which load model governs the EN 1991-2 6.4.6.5(3) design
    envelope and by how much (the largest dynamic / Phi alpha LM71 effect: below 1 LM71 governs;
    toolbox/design_check.py) and, for reference, the Annex C factor 1 + phi' + phi''/2 at the
    run's speed; Delta Q/Q; Y/Q against Nadal's limit of the run's wheel profile."""
    from bridgetrain import en1991
    s = f["summary"]
    length, n0 = case.span.determinant_length(), case.span.vertical_frequency(1)
    from bridgetrain.design_check import factors
    phi2 = factors(case)["Phi"]        # Phi2 or Phi3 (en1991.phi)
    limit = fg.EN1990_LIMITS[deck]

    def value(key, k):
        return float(s[key][k]) if key in s else np.nan

    def shown(v):
        return f"{v:.3f}" if np.isfinite(v) else "-"

    rows = []
    for k in range(s["run"].shape[0]):
        speed = float(s["speed"][k])
        if _text(s["status"][k]) != "ok":
            rows.append([_text(s["run"][k]), f"{speed * 3.6:.1f}", "failed"] + [""] * 10)
            continue
        acc = value("max_acceleration_en1990", k)
        at = value("max_acceleration_en1990_x", k)
        dafs = [value(key, k) for key in ("daf", "daf_moment", "daf_shear")]
        finite = [d for d in dafs if np.isfinite(d)]
        annex_c = float(en1991.annex_c_factor(speed, length, n0))
        ratio = value("design_ratio", k)
        governs = _text(s["governs"][k]) if "governs" in s else ""
        rows.append([_text(s["run"][k]), f"{speed * 3.6:.1f}", f"{acc:.3f}",
                     ("pass" if acc <= limit else "FAIL") + (f" @{at:.1f} m" if np.isfinite(at) else ""),
                     *[shown(d) for d in dafs],
                     f"{governs} ({ratio:.2f})" if governs and np.isfinite(ratio) else "-",
                     shown(annex_c),
                     ("pass" if max(finite) <= annex_c else "above") if finite else "-",
                     shown(value("max_wheel_unloading", k)), shown(value("max_Y_over_Q", k)),
                     nadal_check(value("max_Y_over_Q", k), value("nadal_limit", k))])
    return rows, phi2, limit


def nadal_check(y_over_q: float, limit: float) -> str:
    """"pass"/"FAIL" of Y/Q against the run's Nadal limit (wheel profile runs), "-" without one."""
    if not (np.isfinite(y_over_q) and np.isfinite(limit)):
        return "-"
    return f"{'pass' if y_over_q <= limit else 'FAIL'} ({limit:.2f})"


def _table_page(rows, phi2, limit, deck):
    import matplotlib.pyplot as plt
    with plt.style.context(fg.style_path()):
        fig = plt.figure(figsize=A4)
        shown = rows if len(rows) <= 24 else sorted(rows, key=lambda r: -float(r[2]) if r[2] not in ("failed", "") else 0)[:24]
        head = ["run", "v\n[km/h]", "a_max\n[m/s²]", f"≤ {limit},\nat x [m]", "DAF_δ", "DAF_M", "DAF_V",
                f"governs\n(dyn / Φα·LM71,\nΦ {phi2:.3f})",
                "1+φ'+φ''/2", "≤ Annex C", "ΔQ/Q", "Y/Q", "≤ Nadal"]
        worst_acc = max((float(r[2]) for r in rows if r[2] not in ("failed", "")), default=np.nan)
        fails = sum(1 for r in rows if any(str(c).startswith("FAIL") for c in r))
        fig.suptitle("Checks", fontsize=13, x=0.04, ha="left")
        note = (f"Peak deck acceleration (EN 1990 A2.4.4.2.1: the largest along the deck on the track line, every "
                f"span, frequencies up to max(30 Hz, 1.5 n0, n3)) against {limit} m/s² ({deck} deck), with its x. "
                "Dynamic factors (max dynamic / max static of the same train) of the midspan deflection δ, the sagging "
                "moment M_y and the vertical shear V_z. Design envelope (EN 1991-2 6.4.6.5(3)): per link and at "
                "midspan the run's (1 + φ'_dyn + φ''/2) × train effect against Φ·α·LM71; the column gives the "
                "load model that governs and the largest ratio dynamic / LM71 (below 1: LM71 governs, a DAF above Φ "
                "is no failure). For reference the real-train factor 1 + φ' + φ''/2 (EN 1991-2 Annex C) at the "
                "run's speed. "
                f"ΔQ/Q for reference against {UNLOADING_REFERENCE} (EN 14363); Y/Q (whole lateral wheel force over "
                "the vertical one) against Nadal's limit (tan γ − μ)/(1 + μ tan γ) of the wheel profile's flange "
                "angle γ and the wheel-rail μ (runs with a wheel profile). "
                f"{len(rows)} runs, {fails} with a failed check, largest acceleration {worst_acc:.3f} m/s²"
                + ("" if len(rows) <= 24 else "; the 24 with the largest accelerations are listed") + ".")
        lines = textwrap.wrap(note, 135)
        fig.text(0.04, 0.925, "\n".join(lines), fontsize=7.5, va="top")
        top = 0.925 - 0.0125 * len(lines) - 0.02          # the table below the note, never over it
        ax = fig.add_axes([0.04, 0.05, 0.92, top - 0.05])
        ax.axis("off")
        cells = [[c.replace(" @", "\n@") if str(c).startswith(("pass", "FAIL")) else c for c in r] for r in shown]
        table = ax.table(cellText=cells, colLabels=head, loc="upper center", cellLoc="center",
                         colWidths=[0.15, 0.055, 0.07, 0.075, 0.06, 0.06, 0.06, 0.11, 0.075, 0.07, 0.06, 0.06, 0.08])
        table.auto_set_font_size(False)
        table.set_fontsize(6.5)
        height = min(0.035, 0.92 / (len(cells) + 2))      # axes fraction: every row fits on the page
        for (row, _col), cell in table.get_celld().items():
            cell.set_height(2 * height if row == 0 else height)
        return fig


def _bearing_rows(f, run: str) -> list[list[str]]:
    """Per bearing of ``run``: name, dead load, min and max vertical force with dead load, largest
    |longitudinal force| [kN] (bridge/bearings/force, bridge/supports/*)."""
    group = f["runs"][run] if run and run in f["runs"] else None
    if group is None or "bridge/bearings/force" not in group:
        return []
    extreme = group["bridge/bearings/force"][()]
    dead = group["bridge/supports/dead_load_force"][()]
    force = group["bridge/supports/force"][()]
    names = [_text(n) for n in group["bridge/bearings/force"].attrs["names"]]

    def kn(v):
        return f"{v / 1e3:.1f}" if np.isfinite(v) else "-"
    return [[name, kn(dead[k, 2]) if np.isfinite(extreme[k, 0]) else "-", kn(extreme[k, 0]), kn(extreme[k, 1]),
             kn(float(np.abs(force[:, k, 0]).max()) if force.shape[0] else np.nan)]
            for k, name in enumerate(names)]


def _signoff_page(f, case, deck: str):
    """The sign-off page: every EN limit with its clause, the governing value and run, the
    utilisation (toolbox/signoff.py); the bearing reactions of the governing run."""
    import matplotlib.pyplot as plt

    from bridgetrain import signoff
    rows = signoff.checks(f["summary"], case, deck)
    run = _governing(f, _study(f))
    with plt.style.context(fg.style_path()):
        fig = plt.figure(figsize=A4)
        fig.suptitle("Sign-off checks", fontsize=13, x=0.04, ha="left")
        ax = fig.add_axes((0.04, 0.47, 0.92, 0.38))
        ax.axis("off")
        cells = []
        for r in rows:
            scale, unit = r.shown
            u = r.utilisation
            tiny = np.isfinite(r.value) and abs(r.value) <= fg.EMPTY_RELATIVE * abs(r.limit)   # round-off: shown as 0
            cells.append([r.clause, textwrap.fill(r.quantity, 48),
                          "0" if tiny else f"{r.value * scale:.4g}" if np.isfinite(r.value) else "-",
                          ("≤ " if r.upper else "≥ ") + f"{r.limit * scale:.4g} {unit}",
                          f"{u:.2f}" if np.isfinite(u) and r.limit != 0 else "-", r.verdict,
                          r.where])
        table = ax.table(cellText=cells, colLabels=["clause", "quantity", "value", "limit", "value/limit", "", "governing run"],
                         loc="upper center", cellLoc="left", colWidths=[0.15, 0.33, 0.08, 0.11, 0.08, 0.05, 0.2])
        table.auto_set_font_size(False)
        table.set_fontsize(6.5)
        table.scale(1.0, 2.0)
        bearings = _bearing_rows(f, run)
        if bearings:
            bx = fig.add_axes((0.04, 0.12, 0.6, 0.3))
            bx.axis("off")
            bx.set_title(f"Bearing reactions of {run} [kN]", fontsize=9, loc="left")
            bt = bx.table(cellText=bearings, colLabels=["bearing", "dead load", "min with dead", "max with dead",
                                                        "max |longitudinal|"], loc="upper left", cellLoc="center")
            bt.auto_set_font_size(False)
            bt.set_fontsize(7)
        note = ("Recommended values of EN 1990 Annex A2 and EN 1991-2 (a National Annex may change them); the line "
                "speed is the largest run speed. Twist and deflection of Phi alpha LM71 and the deck-end displacements "
                "of alpha LM71 on the track line by the span model's influence lines; the run's own train twist for "
                "information. value/limit at most 1 passes (for the lateral frequency limit/value). Bearing forces "
                "+ compression, a negative minimum is uplift; the lateral guides carry no vertical force.")
        fig.text(0.04, 0.925, textwrap.fill(note, 135), fontsize=7.5, va="top")
        return fig


def _hslm_names(trains) -> str:
    """"HSLM A1-A10" for a run of consecutive HSLM trains (3 or more), else "HSLM A1, A4"."""
    from bridgetrain.models.hslm import trains_text
    return trains_text(trains)


def _train_text(tr: dict) -> str:
    """One line naming a train of a configuration's [train] table."""
    kind = tr["kind"]
    axles = len(tr.get("axle_positions") or [])
    if kind == "hslm":
        return f"HSLM {tr.get('name') or 'A1'} (EN 1991-2 Annex E, moving forces)"
    if kind == "freight":
        wagon = Path(str(tr.get("wagon", ""))).stem if str(tr.get("wagon", "")).endswith(".toml") else tr.get("wagon")
        loco = tr.get("locomotive", "none")
        head = f"{tr.get('locomotives', 1)} × {Path(str(loco)).stem if str(loco).endswith('.toml') else loco} + " \
            if loco and loco != "none" else ""
        return f"freight train, {head}{tr['wagons']} × {wagon} (rigid-body vehicles)"
    if kind == "moving-forces":
        name = tr.get("name") or ""
        return f"moving axle forces, {axles} axles" + (f" ({name})" if name else "")
    if kind == "sprung-mass":
        return f"sprung mass {tr.get('mass', 0):g} kg on {tr.get('stiffness', 0):g} N/m"
    return kind


def _study_trains(f, cfg) -> str:
    """The trains of the file: an HSLM study's trains ("HSLM A1-A10"), else the base train."""
    a = f.attrs
    if _text(a.get("study", "")) == "hslm":
        trains = json.loads(_text(a.get("study_parameters", "{}"))).get("trains")
        if trains:
            return _hslm_names(trains) + " (EN 1991-2 Annex E, moving forces)"
    return _train_text(cfg["train"])


def _span_text(case) -> str:
    sp = case.span
    lengths = sp.span_lengths()
    text = f"{case.config['bridge']['preset']}: " + (
        f"L = {sp.length:g} m" if len(lengths) == 1 else
        ("continuous " if sp.continuous else "simply supported ") + "spans " + " + ".join(f"{v:g}" for v in lengths) + " m")
    return text + (f", {len(sp.sections)} section(s)" if sp.sections else "") \
        + f", n0 = {sp.vertical_frequency(1):.2f} Hz (Euler-Bernoulli), L_Φ = {sp.determinant_length():.3g} m"


def _speeds_text(speeds_kmh) -> str:
    v = np.unique(np.round(np.asarray(speeds_kmh, dtype=float), 1))
    if v.size == 0:
        return "-"
    if v.size <= 8:
        return ", ".join(f"{x:g}" for x in v) + " km/h"
    return f"{v.min():g} .. {v.max():g} km/h ({v.size} speeds)"


def _key_values(fig, rows, y: float, x_key: float = 0.08, x_value: float = 0.34, width: int = 80,
                size: float = 9.0, step: float = 0.022) -> float:
    """Rows (key, value) as two columns from height ``y`` down, each value wrapped at ``width``
    characters (a long line never runs off the page); returns the height below the last row.
    A row (heading, None) is a section heading."""
    for key, value in rows:
        if value is None:
            y -= 0.4 * step
            fig.text(x_key, y, key, fontsize=size + 1.5, weight="bold", parse_math=False)
            y -= 1.2 * step
            continue
        lines = textwrap.wrap(str(value), width) or ["-"]
        fig.text(x_key, y, textwrap.fill(str(key), 30), fontsize=size, weight="bold", va="top", parse_math=False)
        fig.text(x_value, y, "\n".join(lines), fontsize=size, va="top", linespacing=1.25, parse_math=False)
        y -= step * max(len(lines), len(textwrap.wrap(str(key), 30)) or 1) * 0.95 + 0.4 * step
    return y


def _title_page(f, case, path):
    import matplotlib.pyplot as plt

    from bridgetrain._version import __version__, solver_version
    VERSION = solver_version()
    a = f.attrs
    cfg = case.config
    config_hash = hashlib.sha256(_text(f["config"][()]).encode()).hexdigest()[:16]
    speeds = f["summary/speed"][()] * 3.6
    study = _text(a.get("study", ""))
    lines = [
        ("file", str(path)),
        ("study", f"{study} ({_study_description(study)})" if study else "single run"),
        ("span", _span_text(case)),
        ("train", _study_trains(f, cfg)),
        ("speeds", f"{_speeds_text(speeds)}, {speeds.size} run(s)" if speeds.size else "-"),
        ("nonlinear (base case)", ", ".join(f"{k} = {v}" for k, v in cfg["nonlinear"].items()
                                            if k in ("friction", "clearances", "wheel_profile"))),
        ("variants", ", ".join(json.loads(_text(a.get("study_parameters", "{}"))).get("variants", []) or ["-"])),
        ("motion", f"{cfg['motion']['driving']}" + (", braking" if cfg["braking"]["enabled"] else "")),
        ("results written by", f"bridgetrain {_text(a.get('bridgetrain_version', '?'))}, Exudyn {_text(a.get('exudyn_version', '?'))}, "
                               f"{_text(a.get('created', '?'))}"),
        ("report by", f"bridgetrain {__version__}, Exudyn {VERSION}, {_dt.date.today().isoformat()}"),
        ("configuration hash", f"SHA-256 {config_hash}…"),
        ("complete", str(bool(a.get("complete", True)))),
    ]
    with plt.style.context(fg.style_path()):
        fig = plt.figure(figsize=A4)
        fig.text(0.08, 0.90, "Bridge-train interaction: dynamic analysis", fontsize=16, weight="bold")
        fig.text(0.08, 0.87, "bridgetrain report (EN 1990 A2 / EN 1991-2 checks)", fontsize=10)
        fig.contents_top = _key_values(fig, lines, 0.81, width=75, step=0.026) - 0.02   # the contents go below
    return fig, config_hash


def _contents(fig, items) -> None:
    """The list of pages [(title, page)] on the title page, below its table (``contents_top``),
    in as small a type as it takes to fit."""
    top = getattr(fig, "contents_top", 0.4)
    fig.text(0.08, top, "Contents", fontsize=10.5, weight="bold", va="top", parse_math=False)
    step = min(0.016, (top - 0.06) / max(len(items), 1))
    size = max(4.5, min(8.0, step * 11.69 * 72 / 1.35))
    for k, (title, page) in enumerate(items):
        y = top - 0.025 - k * step
        fig.text(0.08, y, textwrap.shorten(title, 115), fontsize=size, va="top", parse_math=False)
        fig.text(0.92, y, str(page), fontsize=size, va="top", ha="right", parse_math=False)


def _study_description(name: str) -> str:
    from bridgetrain import studies
    study = studies.find(name) if name else None
    return study.description.split(":")[0] if study is not None and study.description else "study"


def _on_off(value: bool) -> str:
    return "on" if value else "off"


def nonlinear_text(nl: dict) -> str:
    """The input page's nonlinear elements row, in words: the friction and clearance switches
    (on/off) and the wheel-rail contact law (the cone, or the wheel profile on its rail)."""
    wheel = nl["wheel_profile"]
    if wheel == "cone-1:20":
        law = "1:20 cone (linear law)"
    else:
        rail = os.path.basename(nl["rail_profile_file"]) if nl["rail_profile"] == "file" else nl["rail_profile"]
        name = f"wheel profile file {os.path.basename(nl['wheel_profile_file'])}" if wheel == "file" else f"{wheel} wheels"
        law = f"{name} on {rail} rails, inclined {nl['rail_inclination']}"
    return (f"friction elements {_on_off(nl['friction'])}, clearances {_on_off(nl['clearances'])}; "
            f"wheel-rail contact: {law}")


def bearing_lines_text(case) -> str:
    """The input page's bearing lines: per line (A at x = 0, B, ...) whether it holds the
    longitudinal fixed point or slides (per girder where two simply supported girders meet), its
    substructure's longitudinal stiffness (``[bridge] supports`` stiffness, else
    bridge.pier_stiffness; 0 = rigid) and, with nonlinear.friction, its sliding bearings'
    friction coefficient (its own, else nonlinear.bearing_friction): models/supports.py."""
    from bridgetrain.models.supports import fixed_ends, line_friction, line_letter, line_stiffness
    p = case.span
    n_spans = len(p.span_lengths())
    fixed = fixed_ends(p.supports, n_spans, p.continuous)
    friction_on = bool(case.config["nonlinear"]["friction"])
    mu = case.config["nonlinear"]["bearing_friction"]
    lines = []
    for line in range(n_spans + 1):
        girders = [0] if p.continuous or n_spans == 1 else [g for g in (line - 1, line) if 0 <= g < n_spans]
        held = [(line, g) in fixed for g in girders]
        if all(held):
            how = "fixed"
        elif not any(held):
            how = "sliding"
        else:
            how = ", ".join(f"girder {g + 1} {'fixed' if h else 'sliding'}" for g, h in zip(girders, held))
        k = line_stiffness(p, line)
        text = f"{line_letter(line)} {how}, substructure " + (f"{k:.3g} N/m" if k > 0 else "rigid")
        if friction_on and not all(held):
            text += f", μ = {line_friction(p, line, mu):g}"
        lines.append(text)
    return "; ".join(lines)


def _damping_text(case) -> str:
    """The damping ratio and where it comes from (bridge.damping, the preset, given)."""
    from bridgetrain import en1991
    from bridgetrain.models import presets
    b = case.config["bridge"]
    zeta = b["damping_ratio"]
    if b["damping"] == "EN1991-2":
        got = en1991.girder_damping(b["deck_type"], b.get("spans") or [b["length"]], case.config["en1991"]["delta_zeta"])
        how = (f"EN 1991-2 Table 6.6 lower limit, {b['deck_type']} deck, L = {got['length']:g} m "
               f"({100 * got['table']:.3g} %)" + (f" + Δζ of eq. 6.13 ({100 * got['delta']:.3g} %)" if got["delta"] else ""))
    else:
        try:
            preset = presets.span_preset(b["preset"]).get("damping_ratio")
        except ConfigError:
            preset = None
        how = (f"the preset's value ({b['preset']})" if preset is not None and np.isclose(preset, zeta)
               else "given in the configuration (bridge.damping_ratio)")
    return f"ζ = {100 * zeta:.3g} % of critical in the first vertical bending mode, {how}"


def _run_configs(f) -> list[dict]:
    """The resolved [train], [solver], [motion] tables of every run (parsed from /runs/<name>/config)."""
    import tomllib
    out = []
    for name in f["runs"]:
        g = f["runs"][name]
        if "config" in g:
            try:
                out.append(tomllib.loads(_text(g["config"][()])))
            except (tomllib.TOMLDecodeError, UnicodeDecodeError):
                continue
    return out


def _input_page(f, case, deck: str):
    """The inputs: span, train, motion and solver as the stored configuration has them."""
    import matplotlib.pyplot as plt
    cfg, b, tr = case.config, case.config["bridge"], case.config["train"]
    sp = case.span
    a = f.attrs
    params = json.loads(_text(a.get("study_parameters", "{}")))
    s = f["summary"]
    runs = _run_configs(f)
    lengths = sp.span_lengths()
    model = b["model"]
    modal = model == "modal"
    seg = b["segments"]
    # span
    rows = [("Span", None),
            ("preset", b["preset"]),
            ("span length(s)", (f"L = {sp.length:g} m" if len(lengths) == 1 else
                                " + ".join(f"{v:g}" for v in lengths) + f" m = {sp.length:g} m, "
                                + ("continuous girder" if sp.continuous else "simply supported spans"))
             + f"; determinant length L_Φ = {sp.determinant_length():.3g} m"),
            ("model", "modal: the modes of the segment model, integrated exactly" if modal else
             "segments: rigid girder segments (6 DOF each) joined by elastic links (Exudyn)"),
            ("segments", f"{seg} (the end segments half length)"),
            ("mass per length", f"{b['mass_per_length']:.6g} kg/m" + (f" × mass factor {b['mass_factor']:g}"
                                                                    if b["mass_factor"] != 1 else "")
             + (f"; mass bounds {params['bounds'][0]:g} / {params['bounds'][1]:g} (EN 1991-2 6.4.6.3.2)"
                if params.get("bounds") else "")
             + ("; sections: " + "; ".join(_section_text(sec) for sec in (b.get("sections") or []))
                if b.get("sections") else "")),
            ("EI", f"vertical {b['EI_vertical']:.4g} N m², lateral {b['EI_lateral']:.4g} N m²; GJ {b['GJ']:.4g} N m², "
                   f"EA {b['EA']:.4g} N" + (f", GA {b['GA_shear']:.4g} N" if b["GA_shear"] else " (rigid in shear)")),
            ("frequencies", f"n0 = {sp.vertical_frequency(1):.3f} Hz, n3 = {sp.vertical_frequency(3):.3f} Hz "
                            "(Euler-Bernoulli)"),
            ("damping ratio", _damping_text(case)),
            ("deck type", f"{b['deck_type'] or '-'}; EN 1990 A2 deck acceleration limit of a {deck} deck"),
            ("bearings", f"vertical stiffness {b['bearing_stiffness_vertical']:g} N/m (0 = rigid), bearing spacing "
                         f"{b['bearing_spacing']:g} m; lines (longitudinal): {bearing_lines_text(case)}")]
    # train
    kinds = sorted({r.get("train", {}).get("kind", tr["kind"]) for r in runs} or {tr["kind"]})
    names = sorted({str(r.get("train", {}).get("name", "")) for r in runs if r.get("train", {}).get("name")})
    if _text(a.get("study", "")) == "hslm" and params.get("trains"):
        names_text = _hslm_names(params["trains"])
        from bridgetrain.models.hslm import TABLE_E1
        vehicles = ", ".join(f"{t}: {TABLE_E1[t][0] + 4}" for t in params["trains"] if t in TABLE_E1)
        vehicles = f"{vehicles} (N intermediate coaches of Table E.1 + 2 power cars + 2 end coaches)"
    else:
        names_text = ", ".join(names) or tr.get("name") or "-"
        if tr["kind"] == "freight":
            locos = tr["locomotives"] if tr.get("locomotive", "none") != "none" else 0
            vehicles = f"{tr['wagons']} wagons ({tr['wagon']})" + (f" + {locos} locomotive(s) ({tr['locomotive']})"
                                                                   if locos else "")
        else:
            vehicles = "-" if tr["kind"] in ("moving-forces", "hslm") else "1"
    loads = np.asarray(tr.get("axle_loads") or [], dtype=float)
    axles = (f"{loads.size} axles, {loads.sum() / 1e3:.5g} kN in all, largest {loads.max() / 1e3:.4g} kN"
             if loads.size else "-")
    if _text(a.get("study", "")) == "hslm" and params.get("trains"):
        from bridgetrain.models.hslm import hslm_train
        axles = ", ".join(f"{t}: {hslm_train(t)[0].size} × {hslm_train(t)[1].max() / 1e3:g} kN" for t in params["trains"])
    rows += [("Train", None),
             ("kind", ", ".join(kinds)),
             ("train(s)", names_text if names_text != "-" else _train_text(tr)),
             ("vehicles", vehicles),
             ("axles", axles),
             ("speed(s)", f"{_speeds_text(s['speed'][()] * 3.6)} in {s['run'].shape[0]} run(s)"),
             ("motion", f"{cfg['motion']['driving']}" + (f", acceleration {cfg['motion']['acceleration']:g} m/s²"
                                                        if cfg["motion"]["acceleration"] else "")
              + (", braking" if cfg["braking"]["enabled"] else "")
              + f"; first axle starts at x = {cfg['motion']['start_position']:g} m"),
             ("nonlinear elements", nonlinear_text(cfg["nonlinear"]))]
    # modes and solver
    if modal and "modes" in s:
        m = s["modes"][()]
        m = m[np.isfinite(m)]
        used = (f"{int(m.min())}" if m.size and m.min() == m.max() else f"{int(m.min())} .. {int(m.max())}" if m.size
                else "-") + (" modes of the modal span" + (" (bridge.modes = 0: every mode below the EN deck filter's "
                                                          "stop frequency, at least 3 per family)" if not b["modes"]
                                                          else f" (bridge.modes = {b['modes']})"))
    elif modal:
        used = f"bridge.modes = {b['modes'] or 'automatic'}"
    else:
        used = f"none: the segment span is integrated in all its {6 * seg} coordinates (no modal reduction)"
    steps = sorted({float(r.get("solver", {}).get("time_step", case.solver.time_step)) for r in runs}
                   or {case.solver.time_step})
    sv = cfg["solver"]
    rows += [("Analysis", None),
             ("modes used", used + "; the mode shapes page shows the span's 4 lowest modes"),
             ("time step", ", ".join(f"{1e3 * h:g} ms" for h in steps)
              + (" (exact modal integration: the step samples the moving loads)" if modal else
                 f" (generalized-α, spectral radius {case.solver.spectral_radius:g})")),
             ("outputs", f"every {1e3 * case.solver.output_step:g} ms, every {case.solver.output_every} step(s) "
                         + ("(solver.output_step)" if sv["output_step"] else
                            f"(automatic: freight trains every k-th step within {1e3 * FREIGHT_OUTPUT_STEP:g} ms, "
                            "else every step)")),
             ("simulated time", f"{sv['end_time']:g} s (solver.end_time)" if sv["end_time"] else
              f"until the last axle has left, then {sv['after_time']:g} s of free vibration"),
             ("EN 1991-2", f"α = {cfg['en1991']['alpha']:g}, {cfg['en1991']['phi']} with LM71"),
             ("study", f"{_text(a.get('study'))}: " + "; ".join(f"{k} = {_short(k, v)}" for k, v in params.items())
              if a.get("study") else "single run")]
    with plt.style.context(fg.style_path()):
        fig = plt.figure(figsize=A4)
        fig.suptitle("Input data", fontsize=13, x=0.04, ha="left")
        fig.text(0.04, 0.925, "From the configuration stored in the results file (/config, resolved; every run's own "
                 "under /runs/<name>/config).", fontsize=7.5, va="top")
        _key_values(fig, rows, 0.89, x_key=0.06, x_value=0.28, width=84, size=8.0, step=0.019)
    return fig


def _section_text(section: dict) -> str:
    """One girder section of bridge.sections: its x range and its own values."""
    values = ", ".join(f"{k} {v:.4g}" for k, v in section.items() if k not in ("from", "to")
                       and isinstance(v, (int, float)))
    return f"x {section.get('from', 0):g}-{section.get('to', 0):g} m: {values}"


def _short(key: str, v) -> str:
    """A study parameter shown briefly: speeds [m/s] in km/h, lists of more than 6 numbers as
    their range, names without quotes."""
    factor, unit = (3.6, " km/h") if "speed" in key else (1.0, "")
    if isinstance(v, list) and v and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
        values = [x * factor for x in v]
        if len(values) > 6:
            return f"{len(values)} values {min(values):.4g} .. {max(values):.4g}{unit}"
        return ", ".join(f"{x:.4g}" for x in values) + unit
    if isinstance(v, list):
        return ", ".join(str(x) for x in v) or "-"
    if isinstance(v, float):
        return f"{v * factor:.4g}{unit}"
    return str(v)


def _study(f):
    """The registered study that wrote the file (bridgetrain.studies), or None (a results file,
    or a study not installed here: then the defaults of a speed sweep)."""
    from bridgetrain import studies
    name = _text(f.attrs.get("study", ""))
    return studies.find(name) if name else None


def _governing(f, study):
    """The run shown in detail: the largest value of the study's governing metric (default:
    the EN 1990 deck acceleration)."""
    s = f["summary"]
    ok = [k for k in range(s["run"].shape[0]) if _text(s["status"][k]) == "ok"]
    if not ok:
        return None
    key = study.governing_metric if study is not None and study.governing_metric in s else "max_acceleration_en1990"
    k = max(ok, key=lambda i: float(s[key][i]))
    return _text(s["run"][k])


def _reference_force(f, study):
    """(EN reference force [N], legend label) of the study's longitudinal bearing forces, or (None, "")."""
    if study is None or study.reference_force is None:
        return None, ""
    path, label = study.reference_force
    return (float(f["study"][path][()]), label) if "study" in f and path in f["study"] else (None, label)


@dataclass(frozen=True)
class FigureInput:
    """What a study-level figure reads: the open file, its summary group, the number of runs,
    the deck type of the EN 1990 limit, and the study's EN reference force (value [N], label),
    the train's weight [N] (the scale of the empty-quantity test) and the span length [m]."""

    file: object
    summary: object
    runs: int
    deck: str
    reference: tuple
    weight: float = 0.0
    length: float = 0.0


@dataclass
class Entry:
    """One figure of the report: ``draw(ax)`` draws it into an axes (``panels`` > 1: a list of
    axes; None: a figure of its own, returned as (fig, ax)); ``caption`` what it shows,
    ``subject`` which run or study; ``empty()`` a line of text when its quantity is constant or
    all zero (the figure is then left out and the line is written on the page of its group)."""

    name: str
    draw: Callable
    caption: str
    subject: str
    group: str
    panels: int = 1
    empty: Callable | None = None
    title: str = ""          # its line in the contents (default: the axes' title)


def _note(what: str, values, scale: float, kind: str, unit: str, factor: float, about: str = "range",
          where: str = "in this run"):
    """The line of text that replaces the figure of an empty quantity (figures.empty), or None."""
    v = np.asarray(values, dtype=float)
    if not fg.empty(v, scale, kind, about=about):
        return None
    finite = v[np.isfinite(v)]
    if finite.size == 0:
        return f"{what}: no values " + ("in any run" if where == "in every run" else where)
    if fg.empty(finite, scale, kind, about="magnitude"):
        return f"{what}: all zero {where} (|value| ≤ {max(fg.EMPTY_RELATIVE * abs(scale), fg.EMPTY_FLOORS[kind]) * factor:.2g} {unit})"
    return f"{what}: constant {float(np.mean(finite)) * factor:.4g} {unit} {where}"


def _summary_note(what, c, keys, kind="ratio", scale=1.0, unit="", factor=1.0):
    values = np.concatenate([c.summary[k][()] for k in keys if k in c.summary] or [np.array([np.nan])])
    return _note(what, values, scale, kind, unit, factor, about="magnitude", where="in every run")


# study-level figures by name (a study lists the ones it shows):
# (needs(FigureInput), draw(FigureInput, ax), caption, empty(FigureInput) -> note or None)
STUDY_FIGURES = {
    "daf_vs_speed": (lambda c: c.runs >= 2 and "daf" in c.summary, lambda c, ax: fg.daf_vs_speed(c.file, ax=ax),
                     "Dynamic amplification DAF of the midspan deflection (largest dynamic / largest static "
                     "deflection of the same train) against speed, per variant, with Φ2 and Φ3 (EN 1991-2 6.4.5.2), "
                     "the Annex C factor 1 + φ' + φ''/2 and the predicted resonance speeds where the study has them",
                     lambda c: _summary_note("DAF of the deflection", c, ["daf"])),
    "section_daf_vs_speed": (lambda c: c.runs >= 2 and "daf_moment" in c.summary,
                             lambda c, ax: fg.section_daf_vs_speed(c.file, ax=ax),
                             "Dynamic factors of the sagging moment M_y and the vertical shear V_z against speed, "
                             "with Φ2 and the Annex C factor",
                             lambda c: _summary_note("dynamic factors of moment and shear", c,
                                                     ["daf_moment", "daf_shear"])),
    "acceleration_vs_speed": (lambda c: c.runs >= 2,
                              lambda c, ax: fg.acceleration_vs_speed(c.file, deck=c.deck, ax=ax),
                              "Peak vertical deck acceleration (EN 1990 A2.4.4.2.1: the largest along the deck in "
                              "the EN frequency range) of every run against speed, with the EN 1990 limit",
                              lambda c: _summary_note("peak deck acceleration", c, ["max_acceleration_en1990"],
                                                      "acceleration", 9.81, "m/s²")),
    "wheel_unloading_vs_speed": (lambda c: c.runs >= 2 and "max_wheel_unloading" in c.summary,
                                 lambda c, ax: fg.wheel_unloading_vs_speed(c.file, ax=ax),
                                 "Largest wheel unloading ΔQ/Q and Y/Q of every run against speed",
                                 lambda c: _summary_note("wheel unloading ΔQ/Q and Y/Q", c,
                                                         ["max_wheel_unloading", "max_Y_over_Q"])),
    "bearing_longitudinal_by_run": (lambda c: "max_bearing_longitudinal" in c.summary,
                                    lambda c, ax: fg.bearing_longitudinal_by_run(c.file, en_force=c.reference[0],
                                                                                 en_label=c.reference[1], ax=ax),
                                    "Peak |sum of the longitudinal bearing forces| of every run against the study's "
                                    "EN 1991-2 reference force",
                                    lambda c: _summary_note("longitudinal bearing forces", c,
                                                            ["max_bearing_longitudinal"], "force", c.weight, "kN",
                                                            1e-3)),
    "irregularity_band_vs_speed": (
        lambda c: "study/irregularity" in c.file,
        lambda c, ax: fg.band_vs_speed(c.file, "max_acceleration_en1990", ax=ax, limits=(
            (fg.EN1990_LIMITS[c.deck], f"EN 1990 limit, {c.deck} ({fg.EN1990_LIMITS[c.deck]} m/s²)"),)),
        "Peak deck acceleration on the irregular track: per variant the mean over the track realisations and "
        "the 95 % fractile against speed, with their confidence intervals and the EN 1990 limit", None),
    "irregularity_daf_band_vs_speed": (
        lambda c: "study/irregularity" in c.file,
        lambda c, ax: fg.band_vs_speed(c.file, "daf_moment" if "daf_moment" in c.summary else "daf", ax=ax),
        "Dynamic factor on the irregular track: mean and 95 % fractile over the realisations against speed", None),
    "irregularity_wheel_band_vs_speed": (
        lambda c: "study/irregularity" in c.file and "max_wheel_unloading" in c.summary,
        lambda c, ax: fg.band_vs_speed(c.file, "max_wheel_unloading", ax=ax, limits=(
            (UNLOADING_REFERENCE, f"EN 14363 reference ΔQ/Q0 = {UNLOADING_REFERENCE}"),)),
        "Wheel unloading ΔQ/Q on the irregular track: mean and 95 % fractile over the realisations against speed",
        None),
    "tbi_rail_stress": (lambda c: "runs" in c.file, lambda c, ax: fg.tbi_rail_stress(c.file, ax=ax),
                        "Additional rail stress along the track of every track-bridge interaction load case "
                        "(UIC 774-3 / EN 1991-2 6.5.4) with the EN 1991-2 6.5.4.5.1 limits", None),
    "tbi_support_forces": (lambda c: "runs" in c.file, lambda c, ax: fg.tbi_support_forces(c.file, ax=ax),
                           "Longitudinal force on the fixed bearing line(s) of every track-bridge interaction load case",
                           None),
    "hslm_envelope_vs_speed": (lambda c: "study/hslm" in c.file,
                               lambda c, ax: fg.hslm_envelope_vs_speed(c.file, deck=c.deck, ax=ax),
                               "Peak deck acceleration (EN 1990 range) of every HSLM train against speed (thin, "
                               "labelled at its peak), the envelope over the trains (bold), the governing train and "
                               "speed, and the EN 1990 A2.4.4.2.1 limit",
                               lambda c: _note("HSLM deck acceleration envelope",
                                               c.file["study/hslm/envelope/max_acceleration_en1990"][()], 9.81,
                                               "acceleration", "m/s²", 1.0, about="magnitude", where="in every run")
                               if "study/hslm/envelope/max_acceleration_en1990" in c.file else None),
    "hslm_daf_envelope_vs_speed": (lambda c: "study/hslm" in c.file and "daf" in c.file["study/hslm"],
                                   lambda c, ax: fg.hslm_daf_envelope_vs_speed(c.file, ax=ax),
                                   "DAF of the midspan deflection of every HSLM train against speed, their envelope "
                                   "and the governing train, with Φ2 and the Annex C factor", None),
}
DEFAULT_FIGURES = ("daf_vs_speed", "section_daf_vs_speed", "acceleration_vs_speed", "wheel_unloading_vs_speed")

# envelopes along the span over every run of a study that kept its time histories
# (name, datasets of which every run needs one, draw(file, ax, deck), caption, kind, scale(FigureInput), factor, unit)
RUN_ENVELOPES = (
    ("deflection_envelope_all_runs", (fg.DEFLECTION_ENVELOPE, "bridge/segments/displacement"),
     lambda f, ax, _deck: fg.deflection_envelope_runs(f, ax=ax),
     "Deflection envelope along the span over the runs: per run the largest downward deflection at every segment "
     "reference point (thin grey) and the envelope over the runs (bold; per variant where the study has variants)",
     lambda g: fg.deflection_extremes(g)[:, 0], "displacement", lambda c: c.length, 1e3, "mm"),
    ("acceleration_envelope_all_runs", ("bridge/deck/acceleration_envelope",),
     lambda f, ax, deck: fg.acceleration_envelope_runs(f, ax=ax, deck=deck),
     "Peak vertical deck acceleration in the EN 1990 A2 frequency range along the deck over the runs: per run "
     "(thin grey) and the envelope over the runs (bold; per variant where the study has variants), with the EN "
     "1990 limit",
     lambda g: g["bridge/deck/acceleration_envelope"][()], "acceleration", lambda _c: 9.81, 1.0, "m/s²"),
    ("design_envelope_moment_all_runs", ("bridge/links/design_moment",),
     lambda f, ax, _deck: fg.design_envelope_runs(f, ax=ax, quantity="moment"),
     "EN 1991-2 6.4.6.5(3) design moment (1 + φ'dyn + φ''/2) × train along the span over the runs: per run (thin "
     "grey), the envelope over the runs (bold; per variant where the study has variants) and Φ·α·LM71",
     lambda g: g["bridge/links/design_moment"][()], "moment", lambda c: c.weight * c.length, 1e-3, "kN m"),
    ("design_envelope_shear_all_runs", ("bridge/links/design_shear",),
     lambda f, ax, _deck: fg.design_envelope_runs(f, ax=ax, quantity="shear"),
     "EN 1991-2 6.4.6.5(3) design shear along the span over the runs: per run (thin grey), the envelope over the "
     "runs (bold; per variant where the study has variants) and Φ·α·LM71",
     lambda g: g["bridge/links/design_shear"][()], "force", lambda c: c.weight, 1e-3, "kN"),
)


def _weight(case, run=None) -> float:
    """The train's weight [N] (sum of its axle loads): the scale of the empty-force test."""
    if run is not None and "train/axle_loads" in run:
        return float(np.sum(run["train/axle_loads"][()]))
    return float(np.sum(case.axle_loads))


STUDY_NAMES = {"hslm": "HSLM", "tbi": "Track-bridge interaction (tbi)"}    # a study's kind in a caption


def _file_subject(f, path) -> str:
    """Which study (kind and name) or file a study-level figure shows."""
    name = Path(str(path)).name
    study = _text(f.attrs.get("study", ""))
    n = f["summary/run"].shape[0]
    if not study:
        return f"Results file {name}, {n} run(s)"
    params = json.loads(_text(f.attrs.get("study_parameters", "{}")))
    what = f"{STUDY_NAMES.get(study, study[:1].upper() + study[1:])} study {name}"
    if study == "hslm" and params.get("trains"):
        what = f"HSLM study {name} ({_hslm_names(params['trains'])})"
    variants = params.get("variants") or []
    return f"{what}, {n} run(s)" + (f", variants {', '.join(variants)}" if variants else "")


def _run_subject(f, name: str, path, governing: bool) -> str:
    """Which run a figure shows: its name, train and speed [km/h] (and of which study)."""
    import tomllib
    g = f["runs"][name]
    try:
        tr = tomllib.loads(_text(g["config"][()]))["train"] if "config" in g else None
    except (tomllib.TOMLDecodeError, KeyError):
        tr = None
    speed = float(g.attrs.get("speed", np.nan)) * 3.6
    text = f"Run “{name}”: " + (_train_text(tr) if tr else "train ?") + (f", {speed:.1f} km/h" if np.isfinite(speed) else "")
    if governing and f["summary/run"].shape[0] > 1:
        of = _file_subject(f, path)
        text += "; the governing run of the " + (of if of.startswith("HSLM") else of[0].lower() + of[1:])
    return text


def _entries(f, case, deck: str, path="file") -> list:
    """The report's figures (Entry) this file supports: the study's figures (from the study
    registry; a figure whose data is missing is left out), the envelopes over the study's runs,
    then the governing run's, then the span's mode shapes."""
    out = []
    s = f["summary"]
    study = _study(f)
    ref = _reference_force(f, study)
    weight = _weight(case)
    given = FigureInput(f, s, s["run"].shape[0], deck, ref, weight, case.span.length)
    subject = _file_subject(f, path)
    for name in (study.figures if study is not None else DEFAULT_FIGURES):
        needs, draw, caption, empty = STUDY_FIGURES[name]
        if needs(given):
            out.append(Entry(name, lambda ax, draw=draw: draw(given, ax), caption, subject, "study",
                             empty=(lambda empty=empty: empty(given)) if empty else None))
    for name, paths, draw_runs, caption, values, kind, scale, factor, unit in RUN_ENVELOPES:
        runs = fg.runs_with(f, *paths)
        if len(runs) < 2:
            continue
        total = int(sum(1 for k in range(s["run"].shape[0]) if _text(s["status"][k]) == "ok"))
        kept = f"{len(runs)} of {total} runs" + ("" if len(runs) == total else
                                                   " (the others were stored without their time histories)")
        out.append(Entry(name, lambda ax, draw_runs=draw_runs: draw_runs(f, ax, deck), f"{caption}; {kept}", subject, "study",
                         empty=lambda values=values, runs=runs, kind=kind, scale=scale, factor=factor, unit=unit, name=name:
                         _note(name.replace("_all_runs", "").replace("_", " ") + " over the runs",
                               np.concatenate([np.ravel(values(g)) for _, _, g in runs]), scale(given), kind, unit,
                               factor, about="magnitude", where="in every run")))
    name = _governing(f, study)
    if name is not None and "bridge/midspan/displacement" in f["runs"][name]:     # a crossing (not a tbi run)
        run = f["runs"][name]
        who = _run_subject(f, name, path, governing=True)
        W, L = _weight(case, run), case.span.length
        if ref[0] is None and "train/brakes/force" in run:
            from bridgetrain import en1991
            ref = (en1991.braking_force(case.span.loaded_length()), "EN 1991-2 braking force 20 kN/m·L")

        def add(key, draw, caption, empty=None, panels=1):
            out.append(Entry(key, draw, caption, who, "run", panels, empty))

        def longitudinal():
            return run["bridge/supports/longitudinal_force"][()] if "bridge/supports/longitudinal_force" in run \
                else run["bridge/supports/force"][:, :, 0].sum(axis=1)

        add("midspan_deflection", lambda ax: fg.midspan_deflection(run, ax=ax),
            "Vertical midspan deflection over time (downward negative)",
            lambda: _note("midspan deflection", run["bridge/midspan/displacement"][:, 2], L, "displacement", "mm", 1e3))
        add("midspan_acceleration", lambda ax: fg.midspan_acceleration(run, ax=ax),
            "Vertical midspan acceleration over time, raw and filtered to the EN 1990 A2 frequency range",
            lambda: _note("midspan acceleration", run["bridge/midspan/acceleration"][:, 2], 9.81, "acceleration",
                          "m/s²", 1.0))
        add("support_reactions_vertical", lambda ax: fg.support_reactions(run, ax=ax),
            "Train-induced vertical bearing forces over time (upward on the span positive, dead load not included; "
            "bearings without vertical force, the lateral guides, are left out)",
            lambda: _note("vertical bearing forces", run["bridge/supports/force"][:, :, 2], W, "force", "kN", 1e-3))
        add("bearing_longitudinal", lambda ax: fg.bearing_longitudinal(run, en_force=ref[0], en_label=ref[1], ax=ax),
            "Sum of the longitudinal bearing forces on the span over time" + (f", against ± the {ref[1]}" if ref[0] else ""),
            lambda: _note("longitudinal bearing force (sum of the bearings)", longitudinal(), W, "force", "kN", 1e-3))
        add("deflection_envelope", lambda ax: fg.deflection_envelope(run, ax=ax),
            "Deflection envelope along the span: the largest downward and upward deflection at every segment "
            "reference point",
            lambda: _note("deflection envelope", fg.deflection_extremes(run), L, "displacement", "mm",
                          1e3, about="magnitude"))
        add("moment_envelope", lambda ax: fg.section_envelope(run, "moment", factors=_factors(case, run), ax=ax),
            "Envelope of the train-induced sagging moment M_y along the span against the static envelope of the same "
            "train, × Φ2 and × the Annex C factor at the run's speed",
            lambda: _note("bending moment envelope", run["bridge/links/moment"][:, :, 1], W * L, "moment", "kN m", 1e-3,
                          about="magnitude"))
        add("shear_envelope", lambda ax: fg.section_envelope(run, "shear", factors=_factors(case, run), ax=ax),
            "Envelope of the vertical shear |V_z| at the links against the static envelope, × Φ2 and × the Annex C "
            "factor",
            lambda: _note("shear envelope", run["bridge/links/force"][:, :, 2], W, "force", "kN", 1e-3, about="magnitude"))
        add("acceleration_envelope", lambda ax: fg.acceleration_envelope(run, deck=deck, ax=ax),
            "Peak vertical deck acceleration along the track, raw and in the EN 1990 A2 frequency range, with the EN "
            "1990 limit and the governing peak",
            lambda: _note("deck acceleration envelope", run["bridge/deck/acceleration_envelope_raw"][()]
                          if "bridge/deck/acceleration_envelope_raw" in run else
                          run["bridge/segments/acceleration"][:, :, 2], 9.81, "acceleration", "m/s²", 1.0,
                          about="magnitude"))
        if "bridge/links/design_moment" in run:
            add("design_envelope_moment", lambda ax: fg.design_envelope(run, quantity="moment", ax=ax),
                "EN 1991-2 6.4.6.5(3) design envelope of the sagging moment: the run's (1 + φ'dyn + φ''/2) × train "
                "effect against Φ·α·LM71 at every link",
                lambda: _note("design moment", run["bridge/links/design_moment"][()], W * L, "moment", "kN m", 1e-3,
                              about="magnitude"))
            add("design_envelope_shear", lambda ax: fg.design_envelope(run, quantity="shear", ax=ax),
                "EN 1991-2 6.4.6.5(3) design envelope of the vertical shear against Φ·α·LM71 at every link",
                lambda: _note("design shear", run["bridge/links/design_shear"][()], W, "force", "kN", 1e-3,
                              about="magnitude"))
        if "track/irregularity/x" in run:
            add("irregularity_profile", lambda ax: fg.irregularity_profile(run, ax=ax),
                "Vertical track irregularity of the left and right rail along the track (the stored track)",
                lambda: _note("track irregularity", run["track/irregularity/vertical"][()], L, "displacement", "mm",
                              1e3, about="magnitude"))
            add("irregularity_spectrum", lambda ax: fg.irregularity_spectrum(run, ax=ax),
                "One-sided PSD of the stored vertical irregularity and alignment against the target spectrum")
        if "train/wheels/normal_force" in run:
            add("wheel_forces_Q", lambda ax: fg.wheel_forces(run, quantity="Q", ax=ax),
                "Vertical wheel-rail force Q of the first axle's wheels over time",
                lambda: _note("vertical wheel forces Q (first axle)", run["train/wheels/normal_force"][:, :2], W,
                              "force", "kN", 1e-3))
            add("wheel_forces_Y", lambda ax: fg.wheel_forces(run, quantity="Y", ax=ax),
                "Lateral wheel-rail force Y of the first axle's wheels over time",
                lambda: _note("lateral wheel forces Y (first axle)", run["train/wheels/lateral_force"][:, :2], W,
                              "force", "kN", 1e-3))
        if "train/couplers/force" in run:
            couplers = lambda: _note("coupler forces", run["train/couplers/force"][()], W, "force", "kN", 1e-3)  # noqa: E731
            add("coupler_forces", lambda ax: fg.coupler_forces(run, ax=ax),
                "Longitudinal coupler forces over time (tension positive), every coupler", couplers)
            if "train/brakes/force" in run or "train/traction/force" in run:
                add("coupler_force_map", lambda ax: fg.coupler_force_map(run, ax=ax),
                    "Coupler force over coupler number and time: the longitudinal wave along the train", couplers)
        speed = lambda: run["train/speed"][()]  # noqa: E731
        add("train_speed", lambda ax: fg.train_speed(run, ax=ax), "Train speed over time",
            lambda: _note("train speed", speed(), float(np.nanmax(np.abs(speed()))) if speed().size else 0.0, "speed",
                          "km/h", 3.6))
    modes = {}

    def draw_modes(ax):
        if "m" not in modes:
            modes["m"] = _mode_list(case)
        return fg.mode_shapes(modes["m"], _mode_x(case), ax=ax, count=MODE_COUNT)
    out.append(Entry("mode_shapes", draw_modes,
                     f"The span's {MODE_COUNT} lowest natural modes (recomputed from the stored configuration, "
                     "segment model), one panel each: the dominant displacement component along the span, "
                     "normalised, with the mode's frequency", f"Span {_span_text(case)}", "span", panels=MODE_COUNT,
                     title="Mode shapes of the span"))
    return out


def _figures(f, case, deck: str):
    """[(name, callable -> (fig, ax))] of the figures this file supports, each on a figure of its
    own (the report draws them on its A4 pages: ``_entries``)."""
    return [(e.name, lambda e=e: e.draw(None)) for e in _entries(f, case, deck)]


def _factors(case, run):
    """[(factor, label)] the section-force envelopes are drawn against: Phi2 (EN 1991-2 6.4.5.2)
    and the Annex C factor 1 + phi' + phi''/2 at the run's (mean) speed."""
    from bridgetrain import en1991
    length, n0 = case.span.determinant_length(), case.span.vertical_frequency(1)
    speed = float(np.mean(run["train/speed"][()])) if "train/speed" in run else case.speed
    return [(en1991.phi2(length), "Φ2"),
            (float(en1991.annex_c_factor(speed, length, n0)), f"(1 + φ' + φ''/2) at {speed * 3.6:.0f} km/h")]


MODE_COUNT = 4      # modes on the mode-shape page, one panel each


def _mode_list(case):
    from bridgetrain.modes import compute_modes
    return compute_modes(case, 6)


def _mode_x(case):
    from bridgetrain.models.span import span_geometry
    return span_geometry(case.span).x_ref


def _modes(case):
    return fg.mode_shapes(_mode_list(case), _mode_x(case), count=MODE_COUNT)


# the page layout (fractions of the A4 page): plot region [left, bottom, width, height]
PLOT_RECT = (0.07, 0.45, 0.86, 0.49)
PANEL_RECT = (0.07, 0.17, 0.86, 0.77)       # several panels (the mode shapes)
PAGE_HOOK = None     # tests: called as PAGE_HOOK(fig, info dict) before each page is saved


def _figure_page(entry: Entry):
    """An A4 page with ``entry``'s figure in its plot region (constrained layout inside it); the
    caption is written later (``_finish_page``), when the figure's number is known."""
    import matplotlib.pyplot as plt
    from matplotlib.layout_engine import ConstrainedLayoutEngine
    rect = PANEL_RECT if entry.panels > 1 else PLOT_RECT
    with plt.style.context(fg.style_path()):
        fig = plt.figure(figsize=A4, layout=ConstrainedLayoutEngine(rect=rect, h_pad=0.06, w_pad=0.06))
        if entry.panels > 1:
            axes = list(fig.subplots(entry.panels, 1, sharex=True))
            entry.draw(axes)
        else:
            entry.draw(fig.add_subplot())
    return fig, rect


def _finish_page(fig, page: int, pages: int, header: str, caption: str | None = None, rect=None, notes=()):
    """The page's header (file and study), the caption under the plot region and the lines of the
    quantities left out (``notes``), and the page number."""
    # user text (run and train names) is printed as written, never parsed as TeX (parse_math off)
    fig.text(0.04, 0.015, textwrap.shorten(header, 120), fontsize=7, color="0.35", va="bottom", parse_math=False)
    fig.text(0.96, 0.015, f"page {page} of {pages}", fontsize=8, ha="right", va="bottom", parse_math=False)
    y = (rect[1] - 0.02) if rect else 0.10
    if caption:
        fig.text(0.07, y, textwrap.fill(caption, 110), fontsize=9, va="top", linespacing=1.35, parse_math=False)
        y -= 0.017 * (len(textwrap.wrap(caption, 110)) + 1)
    if notes:
        text = "Not plotted (nothing to show): " + "; ".join(notes) + "."
        fig.text(0.07, y, textwrap.fill(text, 120), fontsize=8, va="top", style="italic", linespacing=1.3,
                 parse_math=False)


def _check_outputs(pdf_path: Path, png_dir) -> None:
    """Refuse output paths that cannot be written, before anything is drawn."""
    if pdf_path.suffix != ".pdf" or pdf_path.is_dir():
        raise ConfigError("-o", str(pdf_path), "a .pdf file name (not a folder)")
    if not pdf_path.parent.is_dir() or not os.access(pdf_path.parent, os.W_OK):
        raise ConfigError("-o", str(pdf_path), "a .pdf file name in an existing, writable folder")
    if png_dir:
        png = Path(png_dir)
        if png.exists() and not png.is_dir():
            raise ConfigError("--png", str(png), "a folder for the PNG figures (this is a file)")
        target = png if png.exists() else png.parent
        if not target.is_dir() or not os.access(target, os.W_OK):
            raise ConfigError("--png", str(png), "a writable folder (or a new one in a writable folder)")


def build_report(path, pdf_path=None, png_dir=None, deck: str = "ballasted") -> dict:
    """Write the report of results/study file ``path`` to ``pdf_path`` (default: same stem .pdf) and
    the figure pages as PNGs to ``png_dir`` if given. Every page is A4 portrait; every figure page
    has a numbered caption naming the run or study it shows and a page number; a quantity that is
    constant or all zero (figures.empty) is a line of text instead of a figure. Returns {"pdf":
    path, "pages": n, "figures": names, "captions": [..], "notes": [..], "page_sizes": [(w, h)]}."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.backends.backend_pdf import PdfPages

    from bridgetrain.hdf5io import damaged_file_guard, open_results

    if deck not in fg.EN1990_LIMITS:
        raise ConfigError("--deck", deck, "one of " + ", ".join(fg.EN1990_LIMITS))
    path = Path(path)
    pdf_path = Path(pdf_path) if pdf_path else path.with_suffix(".pdf")
    _check_outputs(pdf_path, png_dir)
    # a name with a character the fonts lack (an emoji) is drawn as a box: matplotlib's warning
    # about it is not for the user (filtered for this report only)
    import contextlib
    import warnings

    with warnings.catch_warnings(), damaged_file_guard(path), open_results(path) as f, contextlib.ExitStack() as stack:
        warnings.filterwarnings("ignore", message=r"Glyph \d+ .* missing from font", category=UserWarning)
        # a log axis over a quantity that stayed zero (e.g. a spectrum of an idle coupler): drawn empty
        warnings.filterwarnings("ignore", message="Data has no positive values", category=UserWarning)
        stack.enter_context(plt.rc_context({"savefig.bbox": "standard",     # the page size as made: A4
                                            "figure.max_open_warning": 0}))   # the pages are kept until saved
        try:
            f["summary/run"], f["runs"], f["config"]
        except KeyError:
            raise ConfigError("file", str(path), "a finished bridgetrain results file (with /config, /runs, /summary)") from None
        from bridgetrain.inputs import using_case
        case = _case(f, path)
        stack.enter_context(using_case(case))     # every reader of the case: its stored input files
        entries = _entries(f, case, deck, path)
        if png_dir:
            Path(png_dir).mkdir(parents=True, exist_ok=True)
        partial = pdf_path.with_name(pdf_path.name + ".partial")
        header = f"bridgetrain report · {path.name} · {_file_subject(f, path)}"
        try:
            title, _ = _title_page(f, case, path)
            rows, phi2, limit = _checks(f, case, deck)
            pages = [(title, None, None, "title"), (_input_page(f, case, deck), None, None, "inputs"),
                     (_table_page(rows, phi2, limit, deck), None, None, "checks"),
                     (_signoff_page(f, case, deck), None, None, "signoff")]
            drawn: list = []
            notes: dict[str, list] = {}     # group -> lines of the quantities left out
            for entry in entries:
                before = set(plt.get_fignums())
                try:
                    note = entry.empty() if entry.empty is not None else None
                    if note:
                        notes.setdefault(entry.group, [])
                        if note not in notes[entry.group]:
                            notes[entry.group].append(note)
                        continue
                    fig, rect = _figure_page(entry)
                except (KeyError, ValueError, IndexError, TypeError) as exc:   # its data is missing or damaged
                    log.warning("report: figure %s left out (%s: %s)", entry.name, type(exc).__name__, exc)
                    for num in set(plt.get_fignums()) - before:      # the failed figure only
                        plt.close(num)
                    continue
                title_ = fig.axes[0].get_title() if entry.panels == 1 and fig.axes else ""
                drawn.append((fig, rect, entry, entry.title or title_.replace("\n", " ") or entry.name))
            hosts: dict[str, int] = {}      # group -> the index of its first drawn figure (its notes go there)
            for k, (_, _, entry, _) in enumerate(drawn):
                hosts.setdefault(entry.group, k)
            for group in notes:       # a group without a figure: its notes on the last figure page
                hosts.setdefault(group, len(drawn) - 1)
            total = len(pages) + len(drawn)
            for k, (fig, _, _, _) in enumerate(pages, 1):
                _finish_page(fig, k, total, header)
            captions = []
            for k, (fig, rect, entry, _) in enumerate(drawn, 1):
                caption = f"Figure {k}: {entry.caption}. {entry.subject}."
                captions.append(caption)
                lines = [n for group, i in hosts.items() if i == k - 1 for n in notes.get(group, [])]
                _finish_page(fig, len(pages) + k, total, header, caption, rect, lines)
            _contents(title, [("Input data", 2), ("Checks", 3), ("Sign-off checks", 4)]
                      + [(f"Figure {k}: {short}", len(pages) + k) for k, (_, _, _, short) in enumerate(drawn, 1)])
            sizes, names = [], []
            with PdfPages(partial, metadata={"Title": f"bridgetrain report: {path.name}", "Author": "bridgetrain",
                                             "Subject": "railway bridge - train dynamic analysis",
                                             "CreationDate": _dt.datetime.now(_dt.UTC)}) as pdf:
                for k, (fig, _, _, kind) in enumerate(pages, 1):
                    if PAGE_HOOK is not None:
                        PAGE_HOOK(fig, {"page": k, "kind": kind, "caption": None})
                    sizes.append(tuple(float(v) for v in fig.get_size_inches()))
                    pdf.savefig(fig)
                for k, (fig, _, entry, _) in enumerate(drawn, 1):
                    if PAGE_HOOK is not None:
                        PAGE_HOOK(fig, {"page": len(pages) + k, "kind": entry.name, "caption": captions[k - 1]})
                    sizes.append(tuple(float(v) for v in fig.get_size_inches()))
                    pdf.savefig(fig)
                    if png_dir:
                        fig.savefig(Path(png_dir) / f"{k:02d}_{entry.name}.png", dpi=150)
                    names.append(entry.name)
            os.replace(partial, pdf_path)
        finally:
            plt.close("all")
            if partial.exists():
                partial.unlink()
    return {"pdf": pdf_path, "pages": len(sizes), "figures": names, "captions": captions,
            "notes": [n for lines in notes.values() for n in lines], "page_sizes": sizes}
