"""Report figures from results and study files: each ``f(source, ..., ax=None) -> (fig, ax)``.

``run`` is a run group of a results file (``f["runs"][name]``), ``study`` an open results or
study file (``open_results``). Every function draws into ``ax`` if given (else a new figure in
the package style, toolbox/style/bridgetrain.mplstyle), labels the axes with quantity and SI
unit, and never calls ``plt.show()``. The plotted arrays are the HDF5 datasets themselves
(scaled to mm or kN where the label says so), so a figure can be checked against the file.
"""
from __future__ import annotations

import functools
from importlib import resources

import numpy as np

EN1990_LIMITS = {"ballasted": 3.5, "direct fastening": 5.0}   # m s-2, EN 1990 A2.4.4.2.1


def style_path() -> str:
    """Path of the package's matplotlib style file."""
    return str(resources.files("bridgetrain").joinpath("style", "bridgetrain.mplstyle"))


def _styled(fn):
    @functools.wraps(fn)
    def wrapper(*args, ax=None, **kwargs):
        import matplotlib.pyplot as plt
        with plt.style.context(style_path()):
            if ax is None:
                fig, ax = plt.subplots(layout="constrained")
            else:
                fig = ax.figure
            fn(*args, ax=ax, **kwargs)
            return fig, ax
    return wrapper


def _names(ds) -> list[str]:
    names = ds.attrs.get("names", [])
    return [n.decode() if isinstance(n, bytes) else str(n) for n in names]


def _time(run) -> np.ndarray:
    return run["time"][()]


# --- empty quantities ---------------------------------------------------------------
EMPTY_RELATIVE = 1e-9    # a quantity is empty when it varies by less than this x its physical scale ...
# ... or by less than this absolute floor, in SI units of the quantity (report.py: "kind" of each figure)
EMPTY_FLOORS = {"force": 1e-3, "moment": 1e-3, "displacement": 1e-9, "speed": 1e-6, "acceleration": 1e-9,
                "ratio": 1e-12}


def empty(values, scale: float = 0.0, kind: str = "force", about: str = "range") -> bool:
    """True if ``values`` [SI] show nothing worth a plot: no finite value, or their spread is at
    most max(EMPTY_RELATIVE x |scale|, EMPTY_FLOORS[kind]): the relative test against a physical
    scale of the quantity in the same unit (the train's weight for forces, weight x span length
    for moments, the span length for displacements, g for accelerations, the run's largest speed
    for speeds), or the absolute floor (1e-3 N, 1e-3 N m, 1e-9 m, 1e-6 m/s, 1e-9 m/s2), whichever
    is larger. ``about``: "range" (time histories: largest minus smallest value, so a constant is
    empty too) or "magnitude" (envelopes along the span: the largest |value|)."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return True
    spread = float(np.ptp(v)) if about == "range" else float(np.abs(v).max())
    return spread <= max(EMPTY_RELATIVE * abs(float(scale)), EMPTY_FLOORS[kind])


# --- time histories ---------------------------------------------------------------
@_styled
def midspan_deflection(run, ax=None):
    """Vertical midspan deflection [mm] (downward negative) over time [s]."""
    ax.plot(_time(run), run["bridge/midspan/displacement"][:, 2] * 1e3, label="midspan")
    ax.set(xlabel="time t [s]", ylabel="vertical deflection w [mm]", title="Midspan deflection")


@_styled
def midspan_acceleration(run, ax=None):
    """Vertical midspan acceleration [m s-2]: raw and filtered to the EN 1990 A2 frequency range."""
    from bridgetrain.signals import lowpass
    t = _time(run)
    ds = run["bridge/midspan/acceleration"]
    az = ds[:, 2]
    ax.plot(t, az, label="raw", color="0.6", linestyle="-", linewidth=0.7)
    cutoff = float(ds.attrs.get("en1990_cutoff_Hz", 0.0))
    if cutoff > 0 and t.size > 10:
        ax.plot(t, lowpass(az, float(t[1] - t[0]), cutoff), label=f"EN 1990 range (≤ {cutoff:.0f} Hz)",
                color="black", linestyle="-")
    ax.set(xlabel="time t [s]", ylabel="vertical acceleration a [m/s²]", title="Midspan acceleration")
    ax.legend()


@_styled
def support_reactions(run, ax=None, component: str = "vertical"):
    """Train-induced bearing forces [kN] over time: vertical per bearing, or the longitudinal sum."""
    t = _time(run)
    if component == "vertical":
        ds = run["bridge/supports/force"]
        forces = ds[:, :, 2]
        scale = float(np.abs(forces).max()) if forces.size else 0.0
        for k, name in enumerate(_names(ds)):     # a bearing without vertical force (a guide) is left out
            f = forces[:, k]
            if not empty(f, scale, "force", about="magnitude"):
                ax.plot(t, f / 1e3, label=name)
        ax.set(ylabel="vertical bearing force [kN]", title="Support reactions, vertical (train-induced)")
    else:
        if "bridge/supports/longitudinal_force" in run:
            f = run["bridge/supports/longitudinal_force"][()]
        else:  # files before the longitudinal sum was stored
            f = run["bridge/supports/force"][:, :, 0].sum(axis=1)
        ax.plot(t, f / 1e3, label="sum of all bearings")
        ax.set(ylabel="longitudinal bearing force [kN]", title="Support reactions, longitudinal (train-induced)")
    ax.set_xlabel("time t [s]")
    ax.legend()


@_styled
def wheel_forces(run, wheels=None, ax=None, quantity: str = "Q"):
    """Wheel-rail forces [kN] of the chosen wheels (names or indices; default the first axle's two
    wheels): Q vertical or Y lateral."""
    path = "train/wheels/normal_force" if quantity == "Q" else "train/wheels/lateral_force"
    ds = run[path]
    names = _names(ds)
    idx = _wheel_indices(names, wheels)
    t = _time(run)
    for k in idx:
        ax.plot(t, ds[:, k] / 1e3, label=names[k])
    what = "vertical wheel force Q" if quantity == "Q" else "lateral wheel force Y"
    ax.set(xlabel="time t [s]", ylabel=f"{what} [kN]", title=f"Wheel forces {quantity}")
    ax.legend()


def _wheel_indices(names, wheels):
    if wheels is None:
        return list(range(min(2, len(names))))
    return [names.index(w) if isinstance(w, str) else int(w) for w in wheels]


@_styled
def coupler_forces(run, ax=None, couplers=None):
    """Longitudinal coupler forces [kN] (tension positive) over time, every coupler or the chosen ones."""
    ds = run["train/couplers/force"]
    names = _names(ds)
    t = _time(run)
    for k in (range(len(names)) if couplers is None else couplers):
        ax.plot(t, ds[:, k] / 1e3, label=names[k], linewidth=0.9)
    ax.set(xlabel="time t [s]", ylabel="coupler force (tension +) [kN]", title="Coupler forces")
    if len(names) <= 8:
        ax.legend(ncols=2)


@_styled
def train_speed(run, ax=None):
    """Train speed [km/h] over time (prescribed, or the force-driven wheelsets' mean)."""
    ax.plot(_time(run), run["train/speed"][()] * 3.6)
    ax.set(xlabel="time t [s]", ylabel="train speed v [km/h]", title="Train speed")


# --- envelopes along the span ------------------------------------------------------
DEFLECTION_ENVELOPE = "bridge/segments/deflection_envelope"


def deflection_extremes(run) -> np.ndarray:
    """(segment, 2) smallest and largest vertical displacement z [m] of every segment reference
    point over the run: bridge/segments/deflection_envelope, or from bridge/segments/displacement
    in a file without it (written before it was stored)."""
    if DEFLECTION_ENVELOPE in run:
        return run[DEFLECTION_ENVELOPE][()]
    w = run["bridge/segments/displacement"][:, :, 2]
    return np.stack([w.min(axis=0), w.max(axis=0)], axis=1)


@_styled
def deflection_envelope(run, ax=None):
    """Largest downward and upward deflection [mm] at each segment reference point x [m]."""
    x = run["bridge/segments/x"][()]
    w = deflection_extremes(run) * 1e3
    ax.plot(x, w[:, 0], marker="o", markersize=3, label="min (down)")
    ax.plot(x, w[:, 1], marker="s", markersize=3, label="max (up)")
    ax.set(xlabel="position along the span x [m]", ylabel="vertical deflection w [mm]", title="Deflection envelope")
    ax.legend()


@_styled
def acceleration_envelope(run, ax=None, deck: str = "ballasted"):
    """The vertical deck acceleration along the track [m s-2] over x [m]: the largest |a_z| at
    every deck point raw and in the EN 1990 A2 frequency range (bridge/deck/*), the EN limit and
    the governing peak with its x; files without bridge/deck: the raw segment values."""
    if "bridge/deck/acceleration_envelope" not in run:
        x = run["bridge/segments/x"][()]
        a = np.abs(run["bridge/segments/acceleration"][:, :, 2]).max(axis=0)
        ax.plot(x, a, marker="o", markersize=3, label="max |a_z| (raw)")
        ax.set(xlabel="position along the span x [m]", ylabel="vertical acceleration |a| [m/s²]",
               title="Acceleration envelope")
        ax.legend()
        return
    x = run["bridge/deck/x"][()]
    env = run["bridge/deck/acceleration_envelope"]
    cutoff = float(env.attrs.get("en1990_cutoff_Hz", 0.0))
    en = env[()]
    ax.plot(x, run["bridge/deck/acceleration_envelope_raw"][()], color="0.55", linestyle=":", linewidth=1.2,
            label="raw")
    ax.plot(x, en, color="black", linestyle="-", label=f"EN 1990 range (≤ {cutoff:.0f} Hz)")
    k = int(np.argmax(en))
    ax.plot([x[k]], [en[k]], marker="v", color="black", linestyle="none",
            label=f"peak {en[k]:.2f} m/s² at x = {x[k]:.1f} m")
    limit = EN1990_LIMITS[deck]
    ax.axhline(limit, color="black", linestyle="--", linewidth=1.0, label=f"EN 1990 limit, {deck} ({limit} m/s²)")
    if "bridge/spans/midspan/x" in run:
        for xm in run["bridge/spans/midspan/x"][()]:
            ax.axvline(float(xm), color="0.8", linewidth=0.6, zorder=0)
    ax.set(xlabel="position along the deck x [m]", ylabel="peak vertical acceleration |a| [m/s²]", ylim=(0, None),
           title="Deck acceleration along the track (EN 1990 A2.4.4.2.1)")
    ax.legend()


@_styled
def design_envelope(run, ax=None, quantity: str = "moment"):
    """EN 1991-2 6.4.6.5(3) design envelope along the span [kN m or kN]: the run's dynamic design
    effect (1 + phi'_dyn + c phi'') x train and Phi alpha LM71 at every link."""
    x = run["bridge/links/x"][()]
    key = {"moment": ("design_moment", "lm71_moment", "sagging moment M_y [kN m]"),
           "shear": ("design_shear", "lm71_shear", "vertical shear |V_z| [kN]")}[quantity]
    dyn, lm = run[f"bridge/links/{key[0]}"], run[f"bridge/links/{key[1]}"][()]
    phi = float(dyn.attrs.get("Phi", np.nan))
    ax.plot(x, dyn[()] * 1e-3, color="black", linestyle="-", marker="o", markersize=3,
            label="(1 + φ'dyn + φ''/2) × train")
    ax.plot(x, lm * 1e-3, color="black", linestyle="--", label=f"Φ·α·LM71 (Φ = {phi:.3f})")
    ax.set(xlabel="position along the span x [m]", ylabel=key[2], ylim=(0, None),
           title=f"Design envelope, {quantity} (EN 1991-2 6.4.6.5(3))")
    ax.legend()


def _section_envelope(run, quantity: str):
    """(x [m], dynamic max, dynamic min, static max) of the sagging moment M_y [N m] at the links
    and reference points, or of the vertical shear |V_z| [N] at the links."""
    from bridgetrain.models.section_forces import reference_point_moments

    force, moment = run["bridge/links/force"][()], run["bridge/links/moment"][()]
    if quantity == "shear":
        v = np.abs(force[:, :, 2])
        return run["bridge/links/x"][()], v.max(axis=0), None, run["bridge/links/static_shear_envelope"][()]
    x_seg = run["bridge/segments/x"][()]
    pairs = run["bridge/links/segments"][()] if "bridge/links/segments" in run else None
    at_points = reference_point_moments(x_seg, force, moment, run["bridge/links/x"][()], pairs)[:, :, 1]
    x = np.concatenate([run["bridge/links/x"][()], x_seg])
    values = np.concatenate([moment[:, :, 1], at_points], axis=1)
    static = np.concatenate([run["bridge/links/static_moment_envelope"][()],
                             run["bridge/segments/static_moment_envelope"][()]])
    order = np.argsort(x, kind="stable")
    return x[order], values.max(axis=0)[order], values.min(axis=0)[order], static[order]


@_styled
def section_envelope(run, quantity: str = "moment", factors=(), ax=None):
    """Envelope along the span of the train-induced sagging moment M_y [kN m] (links and
    reference points) or vertical shear |V_z| [kN] (links) against the static envelope of the
    same train and the static envelope times each (factor, label) in ``factors`` (e.g. Phi2,
    1 + phi' + phi''/2)."""
    x, high, low, static = _section_envelope(run, quantity)
    ax.plot(x, high / 1e3, marker="o", markersize=3, label="dynamic, max")
    if low is not None and low.min() < -0.02 * max(abs(high).max(), 1.0):   # hogging worth showing
        ax.plot(x, low / 1e3, marker="v", markersize=3, label="dynamic, min (hogging)")
    ax.plot(x, static / 1e3, color="0.2", linewidth=1.0, label="static (same train)")
    for k, (factor, label) in enumerate(factors):
        ax.plot(x, factor * static / 1e3, color="0.45", linestyle=("--", "-.", ":")[k % 3], linewidth=0.9,
                label=f"static × {label} = {factor:.3f}")
    if quantity == "shear":
        ax.set(ylabel="vertical shear |V_z| [kN]", title="Shear envelope")
    else:
        ax.set(ylabel="bending moment M_y [kN m] (sagging +)", title="Bending moment envelope")
    ax.set(xlabel="position along the span x [m]")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncols=2)


# --- envelopes over the runs of a study ----------------------------------------------
def runs_with(study, path: str, *alternatives: str) -> list:
    """[(run name, label, run group)] of the file's ok runs that hold dataset ``path`` or one of
    the ``alternatives`` (a study run stored without its time histories, ``--histories
    governing``, holds none), in run order."""
    out = []
    s = study["summary"]
    labels = [v.decode() if isinstance(v, bytes) else str(v) for v in s["label"][()]] if "label" in s else None
    status = {(v.decode() if isinstance(v, bytes) else str(v)): (st.decode() if isinstance(st, bytes) else str(st))
              for v, st in zip(s["run"][()], s["status"][()])}
    names = [v.decode() if isinstance(v, bytes) else str(v) for v in s["run"][()]]
    for k, name in enumerate(names):
        if status.get(name) != "ok" or name not in study["runs"]:
            continue
        g = study["runs"][name]
        if any(p in g for p in (path, *alternatives)):
            out.append((name, labels[k] if labels else "", g))
    return out


def _variants(study) -> bool:
    """True if the study's run labels are its variants (linear/nonlinear, the mass bounds), so
    the envelopes over its runs are drawn per label; False when they name something else (the
    HSLM trains): one envelope over every run."""
    import json
    params = json.loads(study.attrs.get("study_parameters", "{}") or "{}")
    return bool(params.get("variants") or params.get("labels"))


def _envelope_over_runs(ax, runs, per_run, combine, scale: float, by_label: bool = True) -> int:
    """Each run's curve ``per_run(group) -> (x, y)`` thin grey, and (per label of the runs, with
    ``by_label``) the envelope ``combine`` (np.fmax / np.fmin) over them bold; returns the
    number of runs drawn."""
    groups: dict = {}
    for _name, label, g in runs:
        x, y = per_run(g)
        ax.plot(x, y * scale, color="0.75", linewidth=0.6, linestyle="-", zorder=1)
        groups.setdefault(label if by_label else "", []).append((x, y))
    for label, curves in groups.items():
        x0 = curves[0][0]
        same = [y for x, y in curves if x.shape == x0.shape and np.allclose(x, x0)]
        env = functools.reduce(combine, same)
        text = f"envelope over {len(same)} run(s)" + (f", {label}" if label else "")
        ax.plot(x0, env * scale, linewidth=1.8, zorder=3, label=text)
    if runs:
        ax.plot([], [], color="0.75", linewidth=0.6, linestyle="-", label="each run")
    return len(runs)


@_styled
def deflection_envelope_runs(study, ax=None):
    """Largest downward deflection [mm] along the span of every run of a study that kept its
    deflection envelope or its segment displacements (thin), and its envelope over those runs
    per label (bold, the most downward)."""
    runs = runs_with(study, DEFLECTION_ENVELOPE, "bridge/segments/displacement")
    _envelope_over_runs(ax, runs, lambda g: (g["bridge/segments/x"][()], deflection_extremes(g)[:, 0]), np.fmin, 1e3,
                        _variants(study))
    ax.set(xlabel="position along the span x [m]", ylabel="vertical deflection w, min over time [mm]",
           title="Deflection envelope over the runs")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncols=2)


@_styled
def acceleration_envelope_runs(study, ax=None, deck: str = "ballasted"):
    """Peak vertical deck acceleration in the EN 1990 A2 range [m s-2] along the deck of every run
    of a study that kept its histories (bridge/deck/acceleration_envelope, thin) and its envelope
    over those runs per label (bold), with the EN 1990 limit of the deck type."""
    runs = runs_with(study, "bridge/deck/acceleration_envelope")
    _envelope_over_runs(ax, runs, lambda g: (g["bridge/deck/x"][()], g["bridge/deck/acceleration_envelope"][()]),
                        np.fmax, 1.0, _variants(study))
    limit = EN1990_LIMITS[deck]
    ax.axhline(limit, color="black", linestyle="--", linewidth=1.0, label=f"EN 1990 limit, {deck} ({limit} m/s²)")
    ax.set(xlabel="position along the deck x [m]", ylabel="peak vertical acceleration |a| [m/s²]", ylim=(0, None),
           title="Deck acceleration envelope over the runs (EN 1990 A2.4.4.2.1)")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncols=2)


@_styled
def design_envelope_runs(study, ax=None, quantity: str = "moment"):
    """EN 1991-2 6.4.6.5(3) design envelope [kN m or kN] along the span of every run of a study
    that kept its histories (thin), its envelope over them per label (bold) and Phi alpha LM71."""
    key = {"moment": ("design_moment", "lm71_moment", "sagging moment M_y [kN m]"),
           "shear": ("design_shear", "lm71_shear", "vertical shear |V_z| [kN]")}[quantity]
    runs = runs_with(study, f"bridge/links/{key[0]}")
    _envelope_over_runs(ax, runs, lambda g: (g["bridge/links/x"][()], g[f"bridge/links/{key[0]}"][()]),
                        np.fmax, 1e-3, _variants(study))
    if runs:
        g = runs[0][2]
        phi = float(g[f"bridge/links/{key[0]}"].attrs.get("Phi", np.nan))
        ax.plot(g["bridge/links/x"][()], g[f"bridge/links/{key[1]}"][()] * 1e-3, color="black", linestyle="--",
                label=f"Φ·α·LM71 (Φ = {phi:.3f})")
    ax.set(xlabel="position along the span x [m]", ylabel=key[2], ylim=(0, None),
           title=f"Design envelope over the runs, {quantity} (EN 1991-2 6.4.6.5(3))")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncols=2)


# --- track ---------------------------------------------------------------------------
@_styled
def irregularity_spectrum(run, ax=None):
    """One-sided PSD [m2/(rad/m)] of the stored vertical irregularity (mean of the rails) and
    alignment over the spatial circular frequency Omega [rad/m] (Welch), against the target
    spectrum the track was generated from (models/irregularities.spectrum)."""
    from scipy.signal import welch

    from bridgetrain.models.irregularities import SPECTRA, spectrum

    x = run["track/irregularity/x"][()]
    name = run["track/irregularity/x"].attrs.get("spectrum", "file")
    name = name.decode() if isinstance(name, bytes) else str(name)
    dx = float(x[1] - x[0])
    for key, values, label in (("vertical", run["track/irregularity/vertical"][()].mean(axis=1), "vertical profile"),
                               ("alignment", run["track/irregularity/lateral"][()].mean(axis=1), "alignment")):
        f, p = welch(values, fs=1.0 / dx, nperseg=min(1024, values.size))
        omega, psd = 2 * np.pi * f[1:], p[1:] / (2 * np.pi)
        line, = ax.loglog(omega, psd, label=f"{label} (this track)")
        if name in SPECTRA:
            ax.loglog(omega, spectrum(name, key, omega), color=line.get_color(), linestyle="--", linewidth=0.9,
                      label=f"{label}, {name} target")
    ax.set(xlabel="spatial frequency Ω [rad/m]", ylabel="PSD [m²/(rad/m)]", title=f"Track irregularity spectrum ({name})")
    ax.legend()


@_styled
def irregularity_profile(run, ax=None):
    """Vertical irregularity [mm] of the left and right rail along x [m] (stored track)."""
    x = run["track/irregularity/x"][()]
    z = run["track/irregularity/vertical"][()] * 1e3
    ax.plot(x, z[:, 0], linewidth=0.7, label="left rail")
    ax.plot(x, z[:, 1], linewidth=0.7, label="right rail")
    ax.set(xlabel="position along the track x [m]", ylabel="vertical irregularity [mm]", title="Track irregularity")
    ax.legend()


# --- sweeps ------------------------------------------------------------------------
def _by_label(study, key):
    """[(label, speed [m/s] sorted, values)] of the ok runs of a study's summary."""
    s = study["summary"]
    labels = [v.decode() for v in s["label"][()]] if "label" in s else [""] * s["run"].shape[0]
    status = np.array([v.decode() for v in s["status"][()]])
    speed, values = s["speed"][()], s[key][()] if key in s else np.full(s["speed"].shape, np.nan)
    out = []
    for label in dict.fromkeys(labels):
        sel = (np.array(labels) == label) & (status == "ok")
        order = np.argsort(speed[sel])
        out.append((label or "runs", speed[sel][order], values[sel][order]))
    return out


def _bounds_envelopes(study, ax, metric: str) -> None:
    """The envelope over the EN 1991-2 mass bounds per variant (study/bounds/<variant>/), when the
    study ran with bounds: a thick grey line under the bounds' own curves."""
    if "study/bounds" not in study:
        return
    for variant, g in study["study/bounds"].items():
        if f"{metric}_envelope" in g:
            ax.plot(g["speeds"][()] * 3.6, g[f"{metric}_envelope"][()], color="0.6", linewidth=3.0, alpha=0.6,
                    zorder=1, label=f"{variant}: envelope over the mass bounds")


def _resonances(study, ax):
    if "study/resonance/predicted_speeds" in study:
        for k, v in enumerate(study["study/resonance/predicted_speeds"][()]):
            ax.axvline(v * 3.6, color="0.5", linestyle=":", linewidth=0.8,
                       label="resonance n0·D/i" if k == 0 else None)


def _en_factors(study, ax, phi3: bool = False) -> None:
    """Phi2 (and Phi3), the Annex C factor over the speeds and the resonance speeds, when the
    study file has them."""
    names = (("study/en1991/phi2", "Φ2 (EN 1991-2)"),) + ((("study/en1991/phi3", "Φ3 (EN 1991-2)"),) if phi3 else ())
    for key, name in names:
        if key in study:
            ax.axhline(float(study[key][()]), color="0.3", linestyle="--" if "phi2" in key else "-.", linewidth=0.9, label=name)
    if "study/en1991/annex_c_factor" in study:
        ax.plot(study["study/en1991/speeds"][()] * 3.6, study["study/en1991/annex_c_factor"][()], color="0.5",
                linestyle=(0, (5, 1, 1, 1)), label="1 + φ' + φ''/2 (Annex C)")
    _resonances(study, ax)


@_styled
def daf_vs_speed(study, ax=None):
    """DAF (max dynamic / static midspan deflection of the same train) vs speed [km/h], with the
    EN 1991-2 Phi2/Phi3 and the resonance speeds when the study file has them."""
    for label, v, daf in _by_label(study, "daf"):
        ax.plot(v * 3.6, daf, marker="o", markersize=3, label=label)
    _bounds_envelopes(study, ax, "daf")
    _en_factors(study, ax, phi3=True)
    ax.set(xlabel="speed v [km/h]", ylabel="dynamic amplification DAF [-]", title="DAF vs speed")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncols=3)


@_styled
def section_daf_vs_speed(study, ax=None):
    """Dynamic factors of the bending moment (daf_moment) and the shear (daf_shear) vs speed
    [km/h], with Phi2 and the Annex C factor when the study file has them."""
    for key, name, marker in (("daf_moment", "DAF of M_y", "o"), ("daf_shear", "DAF of V_z", "s")):
        for label, v, val in _by_label(study, key):
            if np.all(np.isnan(val)):
                continue
            ax.plot(v * 3.6, val, marker=marker, markersize=3, label=f"{name} {label}".strip())
    _en_factors(study, ax)
    ax.set(xlabel="speed v [km/h]", ylabel="dynamic factor [-]", title="Dynamic factors of moment and shear vs speed")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncols=3)


@_styled
def acceleration_vs_speed(study, ax=None, deck: str = "ballasted"):
    """Peak deck acceleration (EN 1990 frequency range) vs speed, with the EN 1990 A2 limit."""
    for label, v, a in _by_label(study, "max_acceleration_en1990"):
        ax.plot(v * 3.6, a, marker="o", markersize=3, label=label)
    _bounds_envelopes(study, ax, "max_acceleration_en1990")
    limit = EN1990_LIMITS[deck]
    ax.axhline(limit, color="black", linestyle="--", linewidth=1.0, label=f"EN 1990 limit, {deck} ({limit} m/s²)")
    _resonances(study, ax)
    ax.set(xlabel="speed v [km/h]", ylabel="peak deck acceleration [m/s²]", title="Deck acceleration vs speed",
           ylim=(0, None))
    ax.legend()


@_styled
def wheel_unloading_vs_speed(study, ax=None):
    """Largest wheel unloading ΔQ/Q and Y/Q vs speed."""
    for key, name, marker in (("max_wheel_unloading", "ΔQ/Q", "o"), ("max_Y_over_Q", "Y/Q", "s")):
        for label, v, val in _by_label(study, key):
            if np.all(np.isnan(val)):
                continue
            ax.plot(v * 3.6, val, marker=marker, markersize=3, label=f"{name} {label}".strip())
    ax.set(xlabel="speed v [km/h]", ylabel="ratio [-]", title="Wheel unloading ΔQ/Q and Y/Q vs speed")
    ax.legend()


BAND_LABELS = {"max_acceleration_en1990": ("peak deck acceleration (EN 1990 range) [m/s²]", "Deck acceleration"),
               "daf": ("DAF of the deflection [-]", "DAF"), "daf_moment": ("DAF of M_y [-]", "DAF of the bending moment"),
               "max_wheel_unloading": ("ΔQ/Q [-]", "Wheel unloading"), "max_Y_over_Q": ("Y/Q [-]", "Y/Q")}


@_styled
def band_vs_speed(study, metric: str = "max_acceleration_en1990", ax=None, limits=()):
    """Irregularity study: per variant, the mean of ``metric`` over the track realisations vs
    speed [km/h] with its Student 95 % confidence interval (error bars), and the empirical 95 %
    fractile (dashed) with its distribution-free 95 % confidence interval (shaded; order
    statistics), with ``limits`` [(value, label)] as dashed lines (the datasets
    study/irregularity/<variant>/<metric>/mean, mean_ci_low, mean_ci_high, p95, p95_ci_low,
    p95_ci_high; a file written before the intervals: the band from the mean up to the fractile).
    What is NaN is not drawn: a speed without an interval (the fractile's needs 59 realisations;
    the legend names an interval only where one is drawn), a variant whose metric is NaN at every
    speed. The title gives the realisations per speed and
    at how many speeds (of every variant drawn) this metric's fractile interval is within the
    study's tolerance (p95_ci_rel_half_width; tolerance_met's attribute tolerance)."""
    import json

    root = study["study/irregularity"]
    v = root["speeds"][()] * 3.6

    def interval(lo, hi, color, band) -> bool:
        """Draw an interval where it is finite; False if it is nowhere."""
        ok = np.isfinite(lo) & np.isfinite(hi)
        if not ok.any():
            return False
        if band:    # shaded over runs of neighbouring speeds with an interval, a bar where a speed has none
            ax.fill_between(v, np.where(ok, lo, np.nan), np.where(ok, hi, np.nan), color=color, alpha=0.25,
                            linewidth=0)
            alone = ok & ~(np.r_[False, ok[:-1]] | np.r_[ok[1:], False])
            if alone.any():
                ax.vlines(v[alone], lo[alone], hi[alone], color=color, alpha=0.5, linewidth=4)
        else:
            mid = (lo[ok] + hi[ok]) / 2
            ax.errorbar(v[ok], mid, yerr=(hi[ok] - lo[ok]) / 2, fmt="none", ecolor=color, elinewidth=0.9, capsize=2.5)
        return True

    counts, met, tolerance = [], [], None
    for variant in [k for k in root if isinstance(root[k], type(root)) and metric in root[k]]:
        g = root[variant][metric]
        mean, p95 = g["mean"][()], g["p95"][()]
        if not (np.isfinite(mean).any() or np.isfinite(p95).any()):
            continue
        if "count" in root[variant]:
            counts.append(root[variant]["count"][()])
        if "tolerance_met" in root[variant] and "p95_ci_rel_half_width" in g:
            tolerance = float(root[variant]["tolerance_met"].attrs.get("tolerance", np.nan))
            met.append(g["p95_ci_rel_half_width"][()])
        line, = ax.plot(v, mean, marker="o", markersize=3, label=f"{variant}: mean")
        color = line.get_color()
        if "p95_ci_low" not in g:
            ax.fill_between(v, mean, p95, color=color, alpha=0.25, label=f"{variant}: up to the 95 % fractile")
            continue
        if interval(g["mean_ci_low"][()], g["mean_ci_high"][()], color, band=False):
            line.set_label(f"{variant}: mean, bars: 95 % CI")
        fractile, = ax.plot(v, p95, marker="^", markersize=3, linestyle="--", color=color,
                            label=f"{variant}: 95 % fractile")
        if interval(g["p95_ci_low"][()], g["p95_ci_high"][()], color, band=True):
            fractile.set_label(f"{variant}: 95 % fractile, band: 95 % CI")
    for value, label in limits:
        ax.axhline(value, color="black", linestyle="--", linewidth=1.0, label=label)
    if metric.startswith("daf"):
        _en_factors(study, ax)
    if counts:
        c = np.concatenate(counts)
        lo, hi = int(c.min()), int(c.max())
        n = str(lo) if lo == hi else f"{lo}–{hi}"
    else:
        n = json.loads(study.attrs.get("study_parameters", "{}")).get("realisations")
    ylabel, title = BAND_LABELS.get(metric, (metric, metric))
    title = f"{title} on irregular track" + (f" ({n} realisations per speed)" if n else "")
    if met and tolerance is not None and np.isfinite(tolerance):
        w = np.concatenate(met)
        if not np.isfinite(w).any():
            title += "\n95 % fractile: no confidence interval with fewer than 59 realisations"
        else:
            title += (f"\n95 % fractile's 95 % interval within ±{100 * tolerance:g} % at "
                      f"{int(np.sum(w <= tolerance + 1e-12))} of {w.size} speeds" + (" (all variants)" if len(met) > 1 else ""))
    ax.set(xlabel="speed v [km/h]", ylabel=ylabel, title=title)
    if not metric.startswith("daf"):
        ax.set_ylim(0, None)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncols=2)


def _hslm_lines(study, metric: str, ax, scale: float = 1.0) -> None:
    """Every HSLM train's curve (thin, labelled at its peak) and the envelope over them (bold)."""
    g = study["study/hslm"]
    v = g["speeds"][()] * 3.6
    table = g[metric][()] * scale
    trains = [n.decode() if isinstance(n, bytes) else str(n) for n in g[metric].attrs["trains"]]
    for i, name in enumerate(trains):
        run = np.isfinite(table[i])           # a train's own speeds (refined speeds differ by train)
        ax.plot(v[run], table[i][run], color="0.65", linewidth=0.8, linestyle="-")
        if np.isfinite(table[i]).any():
            j = int(np.nanargmax(table[i]))
            ax.annotate(name, (v[j], table[i, j]), fontsize=6, color="0.4", ha="center", va="bottom")
    ax.plot(v, g[f"envelope/{metric}"][()] * scale, color="black", linewidth=1.8, linestyle="-",
            label="envelope of the HSLM trains")
    gov = g.get(f"governing/{metric}")
    if gov is not None:
        ax.plot(float(gov.attrs["speed"]) * 3.6, float(gov[()]) * scale, marker="o", color="black", linestyle="none",
                label=f"governing: {gov.attrs['train']} at {float(gov.attrs['speed']) * 3.6:.0f} km/h")


def _hslm_trains(study) -> str:
    """"HSLM A1–A10" (a run of consecutive trains) or "HSLM A1, A4": the trains of the study."""
    from bridgetrain.models.hslm import trains_text
    g = study["study/hslm"]
    names = [n.decode() if isinstance(n, bytes) else str(n) for n in g["trains"].attrs.get("names", [])] \
        if "trains" in g else []
    return trains_text(names, dash="–")


@_styled
def hslm_envelope_vs_speed(study, ax=None, deck: str = "ballasted"):
    """HSLM study: peak deck acceleration (EN 1990 range) of every train and their envelope vs
    speed, with the EN 1990 A2.4.4.2.1 limit of the deck type."""
    _hslm_lines(study, "max_acceleration_en1990", ax)
    limit = EN1990_LIMITS[deck]
    ax.axhline(limit, color="black", linestyle="--", linewidth=1.0, label=f"EN 1990 limit, {deck} ({limit} m/s²)")
    ax.set(xlabel="speed v [km/h]", ylabel="peak deck acceleration [m/s²]", ylim=(0, None),
           title=f"{_hslm_trains(study)}: deck acceleration envelope")
    ax.legend(loc="upper left")


@_styled
def hslm_daf_envelope_vs_speed(study, ax=None):
    """HSLM study: DAF of the deflection of every train and the envelope vs speed, with Phi2 and
    the Annex C factor."""
    _hslm_lines(study, "daf", ax)
    _en_factors(study, ax)
    ax.set(xlabel="speed v [km/h]", ylabel="dynamic amplification DAF [-]", title=f"{_hslm_trains(study)}: DAF envelope")
    ax.legend(loc="upper left")


# --- braking -------------------------------------------------------------------------
@_styled
def coupler_force_map(run, ax=None):
    """Coupler force [kN] over coupler (along the train) and time: the longitudinal wave."""
    ds = run["train/couplers/force"]
    t = _time(run)
    data = ds[()] / 1e3
    lim = float(np.abs(data).max()) or 1.0
    # cividis: luminance rises monotonically, so compression (dark) and tension (light) stay
    # apart in greyscale print
    im = ax.imshow(data.T, aspect="auto", origin="lower", cmap="cividis", vmin=-lim, vmax=lim,
                   extent=(t[0], t[-1], 0.5, data.shape[1] + 0.5), interpolation="nearest")
    ax.figure.colorbar(im, ax=ax, label="coupler force (tension +) [kN]")
    ax.set(xlabel="time t [s]", ylabel="coupler number (from the head)", title="Coupler force map")
    from matplotlib.ticker import MaxNLocator
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax.grid(False)


@_styled
def bearing_longitudinal(run, ax=None, en_force: float | None = None,
                         en_label: str = "EN 1991-2 braking force 20 kN/m·L"):
    """Sum of the longitudinal bearing forces [kN] against an EN 1991-2 reference force (±)
    ``en_force`` [N] named ``en_label`` (braking 20 kN/m·L or traction 33 kN/m·L)."""
    support_reactions(run, ax=ax, component="longitudinal")
    if en_force:
        for sign in (1, -1):
            ax.axhline(sign * en_force / 1e3, color="black", linestyle="--", linewidth=1.0,
                       label=en_label if sign > 0 else None)
        ax.set_title(f"Longitudinal bearing force vs {en_label.split(' force')[0]} force")
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncols=2)


@_styled
def bearing_longitudinal_by_run(study, ax=None, en_force: float | None = None,
                                en_label: str = "EN 1991-2 braking force 20 kN/m·L"):
    """Peak |sum of longitudinal bearing forces| [kN] of every run (a braking or accelerating
    study), against an EN 1991-2 reference force ``en_force`` [N] named ``en_label``."""
    s = study["summary"]
    names = [v.decode() for v in s["run"][()]]
    values = s["max_bearing_longitudinal"][()] / 1e3
    y = np.arange(len(names))
    ax.barh(y, values, color="0.55", edgecolor="black", hatch="//", label="peak |longitudinal bearing force|")
    ax.set_yticks(y, names)
    ax.invert_yaxis()
    if en_force:
        ax.axvline(en_force / 1e3, color="black", linestyle="--", label=en_label)
    ax.set(xlabel="longitudinal bearing force [kN]", title="Longitudinal bearing forces per run")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncols=2)


# --- track-bridge interaction -----------------------------------------------------------
def _tbi_runs(study):
    """[(run name, its group)] of the study's track-bridge interaction runs (track/rail/x)."""
    runs = study["runs"] if "runs" in study else {}
    return [(name, g) for name, g in runs.items() if "track/rail/stress_additional" in g]


@_styled
def tbi_rail_stress(study, ax=None):
    """Additional rail stress [MPa] along x of every track-bridge interaction run (UIC 774-3 /
    EN 1991-2 6.5.4) with the EN 1991-2 6.5.4.5.1 limits (-72 / +92 MPa)."""
    from bridgetrain.models import track_bridge as tb

    for name, g in _tbi_runs(study):
        ax.plot(g["track/rail/x"][()], g["track/rail/stress_additional"][()] / 1e6, label=name)
    ax.axhline(-tb.RAIL_STRESS_LIMIT_COMPRESSION / 1e6, color="black", linestyle="--", linewidth=1.0,
               label="EN 1991-2 limits (-72 / +92 MPa)")
    ax.axhline(tb.RAIL_STRESS_LIMIT_TENSION / 1e6, color="black", linestyle="--", linewidth=1.0)
    ax.set(xlabel="x along the track [m] (bridge from 0)", ylabel="additional rail stress [MPa] (tension +)",
           title="Track-bridge interaction: additional rail stress")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncols=2)


@_styled
def tbi_support_forces(study, ax=None):
    """Longitudinal force of the fixed bearing line(s) [kN] of every track-bridge interaction run."""
    runs = _tbi_runs(study)
    names = [name for name, _ in runs]
    forces = [float(np.sum(g["bridge/supports/tbi_force"][()])) / 1e3 for _, g in runs]
    y = np.arange(len(names))
    ax.barh(y, forces, color="0.55", edgecolor="black", hatch="//", label="fixed bearings (sum, +x)")
    ax.set_yticks(y, names)
    ax.invert_yaxis()
    ax.axvline(0.0, color="black", linewidth=0.8)
    ax.set(xlabel="longitudinal force on the substructure [kN]", title="Track-bridge interaction: fixed bearing forces")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16))


# --- modes ----------------------------------------------------------------------------
MODE_COMPONENTS = {"vertical bending": (2, "u_z"), "lateral bending": (1, "u_y"), "torsion": (3, "θ_x"),
                   "axial": (0, "u_x")}


def mode_shapes(modes, x, ax=None, count: int = 4):
    """Mode shapes of the span (``bridgetrain.modes.compute_modes``) over the segment reference
    points x [m], one panel per mode: the mode's dominant displacement component (u_z for
    vertical bending, u_y lateral, θ_x torsion, u_x axial), normalised to a largest |value| of 1,
    with its frequency [Hz] and label in the panel's title. ``ax``: a sequence of at least
    ``count`` axes to draw into (default: a new figure with ``count`` panels, one above the
    other). Returns (fig, [axes])."""
    import matplotlib.pyplot as plt
    shown = list(modes[:count])
    with plt.style.context(style_path()):
        if ax is None:
            fig, axes = plt.subplots(max(len(shown), 1), 1, sharex=True, layout="constrained",
                                     figsize=(6.3, 1.9 * max(len(shown), 1)))
            axes = list(np.atleast_1d(axes))
        else:
            axes = list(np.atleast_1d(ax))
            if len(axes) < len(shown):
                raise ValueError(f"{len(shown)} modes need as many axes (got {len(axes)})")
            fig = axes[0].figure
        for k, (m, a) in enumerate(zip(shown, axes)):
            component, name = MODE_COMPONENTS[m["family"]]
            q = m["shape"][:, component]
            q = q / (np.abs(q).max() or 1.0)
            a.plot(x, q, marker="o", markersize=3, color="black", label=f"{m['frequency']:.2f} Hz, {m['label']}")
            a.axhline(0.0, color="0.6", linewidth=0.6)
            a.set(ylabel=f"{name} [-]", ylim=(-1.15, 1.15),
                  title=f"Mode {k + 1}: {m['frequency']:.2f} Hz, {m['label']}")
        axes[len(shown) - 1 if shown else 0].set_xlabel("position along the span x [m]")
        return fig, axes[:max(len(shown), 1)]
