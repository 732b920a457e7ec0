"""Fatigue of a link (a girder cut) from a run's bending-moment history (issue 26, part 4).

Cycles: rainflow counting by ASTM E1049-85 (Reapproved 2011) 5.4.4, the three-point rule with the
residue counted as half cycles, by the PyPI package ``rainflow`` (3.x, ``extract_cycles``): every
cycle with its range, mean and count (1 or 0.5). Counting is invariant under a positive factor, so
the cycles of the stress sigma = M_y / W are those of M_y divided by W.

S-N curve, EN 1993-1-9:2005 7.1, Fig. 7.1, eq. (7.1)/(7.2), direct stress ranges, detail category
Delta sigma_C [Pa] = the strength at N_C = 2e6 cycles:

    N = N_C (Delta sigma_C / Delta sigma)^3      Delta sigma >= Delta sigma_D     (m = 3)
    N = N_D (Delta sigma_D / Delta sigma)^5      Delta sigma_L <= Delta sigma < Delta sigma_D   (m = 5)
    N = infinity                                 Delta sigma < Delta sigma_L     (no damage)

    Delta sigma_D = (2/5)^(1/3) Delta sigma_C    at N_D = 5e6     (0.737 Delta sigma_C)
    Delta sigma_L = (5/100)^(1/5) Delta sigma_D  at N_L = 1e8     (0.405 Delta sigma_C)

with the partial factors: the range gamma_Ff Delta sigma on the design curve Delta sigma_C / gamma_Mf
(knees Delta sigma_D / gamma_Mf, Delta sigma_L / gamma_Mf). Status codes as in
shared/reference/README.md: N_C, N_D, N_L, m = 3, 5 L (EN 1993-1-9 Fig. 7.1; the same numbers in
the Altair HyperLife "Eurocode 3 classification parameters" manual page); the knees D (the formulas
above); gamma_Mf = 1.35 L (EN 1993-1-9 Table 3.1 recommended value, safe-life assessment, high
consequence of failure; the National Annex may set another); gamma_Ff = 1.0 L (EN 1993-2 9.3(1)
recommended value for bridges). The categories are those of EN 1993-1-9 Tables 8.1-8.10
(DETAIL_CATEGORIES, in MPa as the standard names them).

Damage (Palmgren-Miner, EN 1993-1-9 A.5): D = sum_i n_i / N_i over the rainflow cycles.

Dynamic stress-range factor (the idea of EN 1991-2 6.4.6.6: the fatigue check with the dynamic
stress range, free vibration after the train included): the largest rainflow range of the run's
history over the range of the same train's static history. For a link, the static history rises
from the unloaded span (0, train-induced) to ``bridge/links/static_moment_envelope`` (the largest
static sagging M_y of the train over every position) and back: static range = that envelope. Exact
for a simply supported span (its sagging influence lines do not change sign); on a continuous girder
the static hogging part is not stored, the static range is then too small and the factor on the
safe (high) side.

From a results file (``link_fatigue``): the train-induced ``bridge/links/moment[:, link, 1]`` (M_y,
dead load subtracted: a constant does not change a range; the means are train-induced too) of one
run. ``write_fatigue`` stores ``/runs/<run>/fatigue/`` (declared below): the file is copied to
``FILE.partial``, written there and renamed onto FILE under the writers' lock (output_lock), as
hdf5io writes files: a reader never sees a half-written group, a kill leaves FILE as it was.
"""
from __future__ import annotations

import math
import os
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from bridgetrain.declarations import fatigue as _declared  # noqa: F401 (this module's outputs and metrics)
from bridgetrain.errors import ConfigError, ParameterError

N_C, N_D, N_L = 2.0e6, 5.0e6, 1.0e8       # cycles: reference, constant amplitude limit, cut-off (Fig. 7.1)
M1, M2 = 3.0, 5.0                          # slopes below and above N_D
GAMMA_FF = 1.0                             # partial factor on the fatigue stress ranges (L: EN 1993-2 9.3(1))
GAMMA_MF = 1.35                            # partial factor on the fatigue strength (L: EN 1993-1-9 Table 3.1)
MPA = 1.0e6                                # Pa per MPa (N/mm2)
# EN 1993-1-9 Tables 8.1-8.10 detail categories Delta sigma_C [MPa] (direct stress)
DETAIL_CATEGORIES = (36, 40, 45, 50, 56, 63, 71, 80, 90, 100, 112, 125, 140, 160)
DEFAULT_DETAIL = 71                        # MPa, e.g. transverse butt welds, cover plate ends (a common girder detail)


@dataclass(frozen=True)
class Cycles:
    """Rainflow cycles of a history: ``ranges`` and ``means`` in the history's unit, ``counts`` 1 or 0.5."""

    ranges: np.ndarray
    means: np.ndarray
    counts: np.ndarray

    @property
    def total(self) -> float:
        """Number of cycles (half cycles count 0.5)."""
        return float(self.counts.sum())

    @property
    def max_range(self) -> float:
        """Largest cycle range (0 without cycles)."""
        return float(self.ranges.max()) if self.ranges.size else 0.0

    def table(self) -> list[tuple[float, float]]:
        """[(range, total count)] by increasing range (equal ranges summed)."""
        out: dict[float, float] = {}
        for r, n in zip(self.ranges.tolist(), self.counts.tolist()):
            out[r] = out.get(r, 0.0) + n
        return sorted(out.items())


def _history(values, name: str) -> np.ndarray:
    x = np.asarray(values, dtype=float)
    if x.ndim != 1:
        raise ParameterError(name, f"array of shape {x.shape}", "a one-dimensional history")
    if not np.all(np.isfinite(x)):
        raise ParameterError(name, f"{int((~np.isfinite(x)).sum())} non-finite value(s)", "a history of finite values")
    return x


def rainflow(history) -> Cycles:
    """Rainflow cycles of ``history`` (any unit) by ASTM E1049-85 5.4.4 (package ``rainflow``); cycles of
    range 0 (a flat history) are left out."""
    import rainflow as _rainflow

    x = _history(history, "history")
    rows = [(r, m, n) for r, m, n, _, _ in _rainflow.extract_cycles(x.tolist()) if r > 0]
    if not rows:
        return Cycles(np.zeros(0), np.zeros(0), np.zeros(0))
    r, m, n = (np.array(c, dtype=float) for c in zip(*rows))
    return Cycles(r, m, n)


def _positive(name: str, value, what: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(name, value, what) from None
    if not (math.isfinite(v) and v > 0):
        raise ParameterError(name, value, what)
    return v


def check_detail(category, name: str = "detail") -> float:
    """Delta sigma_C [Pa] of EN 1993-1-9 detail category ``category`` [MPa] (one of DETAIL_CATEGORIES);
    ParameterError naming ``name`` otherwise."""
    allowed = "an EN 1993-1-9 detail category Delta sigma_C [MPa]: one of " + ", ".join(map(str, DETAIL_CATEGORIES))
    try:
        v = float(category)
    except (TypeError, ValueError):
        raise ParameterError(name, category, allowed) from None
    if v not in DETAIL_CATEGORIES:
        raise ParameterError(name, category, allowed)
    return v * MPA


@dataclass(frozen=True)
class SNCurve:
    """EN 1993-1-9 Fig. 7.1 fatigue strength curve of detail category ``detail`` = Delta sigma_C [Pa]
    (any positive value; ``check_detail`` for the standard's categories) with the partial factors."""

    detail: float
    gamma_Ff: float = GAMMA_FF
    gamma_Mf: float = GAMMA_MF

    def __post_init__(self):
        _positive("detail", self.detail, "a detail category Delta sigma_C > 0 [Pa]")
        _positive("gamma_Ff", self.gamma_Ff, "a partial factor > 0")
        _positive("gamma_Mf", self.gamma_Mf, "a partial factor > 0")

    @property
    def delta_sigma_D(self) -> float:
        """Constant amplitude fatigue limit [Pa] of the category (without gamma_Mf): (2/5)^(1/3) Delta sigma_C."""
        return (N_C / N_D) ** (1.0 / M1) * self.detail

    @property
    def delta_sigma_L(self) -> float:
        """Cut-off limit [Pa] of the category (without gamma_Mf): (5/100)^(1/5) Delta sigma_D."""
        return (N_D / N_L) ** (1.0 / M2) * self.delta_sigma_D

    def endurance(self, stress_range) -> np.ndarray:
        """Cycles to failure N [-] at stress range(s) [Pa] >= 0 (inf below the cut-off), factored."""
        s = self.gamma_Ff * np.asarray(stress_range, dtype=float)
        if np.any(~np.isfinite(s)) or np.any(s < 0):
            raise ParameterError("stress_range", "negative or non-finite value(s)", "stress ranges >= 0 [Pa]")
        c, d, low = (v / self.gamma_Mf for v in (self.detail, self.delta_sigma_D, self.delta_sigma_L))
        n = np.full(s.shape, np.inf)
        with np.errstate(divide="ignore"):
            upper = s >= d
            middle = (s >= low) & ~upper
            n[upper] = N_C * (c / s[upper]) ** M1
            n[middle] = N_D * (d / s[middle]) ** M2
        return n

    def damage(self, ranges, counts) -> float:
        """Palmgren-Miner D = sum n_i / N_i of cycles with stress ``ranges`` [Pa] and ``counts``."""
        n = np.asarray(counts, dtype=float)
        if np.any(~np.isfinite(n)) or np.any(n < 0):
            raise ParameterError("counts", "negative or non-finite value(s)", "cycle counts >= 0")
        return float(np.sum(n / self.endurance(ranges)))


def dynamic_factor(dynamic, static) -> float:
    """Largest rainflow range of the ``dynamic`` history over the range max - min of the ``static``
    history (same unit); NaN if the static range is 0."""
    s = _history(static, "static")
    static_range = float(s.max() - s.min()) if s.size else 0.0
    return rainflow(dynamic).max_range / static_range if static_range > 0 else math.nan


@dataclass(frozen=True)
class FatigueResult:
    """Fatigue of one link of one run. ``cycles``: of the stress M_y / W [Pa] with a section modulus
    ``modulus`` W [m3], else of M_y [N m] (``unit``); ``max_range``, ``static_range`` in that unit;
    ``damage`` per ``details`` (Delta sigma_C [Pa]; needs W)."""

    run: str
    link: int
    x: float
    modulus: float | None
    cycles: Cycles
    static_range: float
    details: np.ndarray
    gamma_Ff: float = GAMMA_FF
    gamma_Mf: float = GAMMA_MF
    source: tuple = ()      # (inode, size, mtime_ns) of the file read: write_fatigue refuses a file changed since

    @property
    def unit(self) -> str:
        """Unit of the cycles: Pa (stress, with a section modulus) or N m (moment)."""
        return "Pa" if self.modulus is not None else "N m"

    @property
    def ranges(self) -> np.ndarray:
        """Rainflow cycle ranges [``unit``]."""
        return self.cycles.ranges

    @property
    def counts(self) -> np.ndarray:
        """Rainflow cycle counts (0.5 for a half cycle)."""
        return self.cycles.counts

    @property
    def max_range(self) -> float:
        """Largest cycle range [``unit``]."""
        return self.cycles.max_range

    @property
    def dynamic_factor(self) -> float:
        """Largest cycle range over the static range [-] (NaN without a static range)."""
        return self.max_range / self.static_range if self.static_range > 0 else math.nan

    @property
    def damage(self) -> np.ndarray:
        """Miner damage [-] per detail category of ``details``; ParameterError naming ``modulus`` without W."""
        return np.array([self._curve(d).damage(self.ranges, self.counts) for d in self.details])

    def damage_of(self, category) -> float:
        """Damage [-] of EN detail category ``category`` [MPa]; ParameterError naming ``modulus`` without W."""
        return self._curve(check_detail(category)).damage(self.ranges, self.counts)

    def _curve(self, detail: float) -> SNCurve:
        if self.modulus is None:
            raise ParameterError("modulus", None, "a section modulus W > 0 [m3]: the damage needs the stress "
                                 "history M_y / W")
        return SNCurve(detail, self.gamma_Ff, self.gamma_Mf)


def _text(v) -> str:
    return v.decode() if isinstance(v, bytes) else str(v)


def _select_run(f, path, run):
    import h5py

    runs = f["runs"] if isinstance(f.get("runs"), h5py.Group) else None
    names = list(runs) if runs is not None else []
    if run is None:
        if len(names) != 1:
            raise ParameterError("run", None, "a run of the file (it has " + (
                f"{len(names)}: " + ", ".join(names[:20]) if names else "none") + ")")
        run = names[0]
    if run not in names or "/" in str(run):
        raise ParameterError("run", run, "a run of the file: " + (", ".join(names[:20]) or "none"))
    g = runs[run]
    status = _text(g.attrs.get("status", "ok"))
    if status != "ok":
        raise ConfigError("file", str(path), f"a finished run (run {run!r} has status {status!r}: "
                          f"{_text(g.attrs.get('message', ''))[:120]})")
    if "bridge/links/moment" not in g:
        why = _text(g.attrs["histories"]) if "histories" in g.attrs else "no bridge/links/moment in it"
        raise ConfigError("file", str(path), f"a run with link moment histories (run {run!r}: {why})")
    return run, g


def _select_link(g, link, x, total) -> int:
    xs = np.asarray(g["bridge/links/x"][()], dtype=float)
    n = xs.size
    if link is not None and x is not None:
        raise ParameterError("link", link, "either a link index or a position x along the span, not both")
    if link is not None:
        try:
            k = int(link)
            ok = float(link) == k
        except (TypeError, ValueError):
            ok = False
        if not ok or not 0 <= k < n:
            raise ParameterError("link", link, f"a link index 0..{n - 1} (the run has {n} links)")
        return k
    if x is not None:
        lo, hi = (0.0, total) if total > 0 else (float(xs.min()), float(xs.max()))
        try:
            v = float(x)
        except (TypeError, ValueError):
            v = math.nan
        if not (math.isfinite(v) and lo <= v <= hi):
            raise ParameterError("x", x, f"a position along the bridge in [{lo:g}, {hi:g}] m")
        return int(np.argmin(np.abs(xs - v)))
    return governing_link(g["bridge/links/moment"][:, :, 1])


def governing_link(my) -> int:
    """The link of the largest range max - min of the M_y history ``my`` (time x link) [N m]."""
    my = np.asarray(my, dtype=float)
    return int(np.argmax(my.max(axis=0) - my.min(axis=0)))


def link_fatigue(path, link=None, x=None, modulus=None, run=None, details=None, gamma_Ff=GAMMA_FF,
                 gamma_Mf=GAMMA_MF) -> FatigueResult:
    """Fatigue of link ``link`` (index), or the link nearest ``x`` [m] along the bridge, or else the
    link with the largest M_y range, of run ``run`` (default: the file's only run) of results file
    ``path``. With a section modulus ``modulus`` W [m3] the stress M_y / W is counted and the damage
    computed for ``details`` (Delta sigma_C [Pa], default every EN category), else M_y. Bad input:
    ParameterError / ConfigError naming the parameter (``file`` for the file)."""
    from bridgetrain.hdf5io import damaged_file_guard, open_results

    w = None if modulus is None else _positive("modulus", modulus, "a section modulus W > 0 [m3] (stress = M_y / W)")
    gamma_Ff = _positive("gamma_Ff", gamma_Ff, "a partial factor > 0")
    gamma_Mf = _positive("gamma_Mf", gamma_Mf, "a partial factor > 0")
    det = np.array([c * MPA for c in DETAIL_CATEGORIES] if details is None else details, dtype=float).ravel()
    for d in det:
        _positive("details", d, "detail categories Delta sigma_C > 0 [Pa]")
    with damaged_file_guard(path), open_results(path) as f:
        source = _stamp(path)
        run, g = _select_run(f, path, run)
        total = float(np.sum(g["bridge/spans/length"][()])) if "bridge/spans/length" in g else 0.0
        k = _select_link(g, link, x, total)
        moment = np.asarray(g["bridge/links/moment"][:, k, 1], dtype=float)
        xk = float(g["bridge/links/x"][k])
        static = float(g["bridge/links/static_moment_envelope"][k]) \
            if "bridge/links/static_moment_envelope" in g else math.nan
    if not np.all(np.isfinite(moment)):
        raise ConfigError("file", str(path), f"finite link moments (run {run!r}, link {k}: non-finite M_y)")
    scale = 1.0 if w is None else 1.0 / w
    static_range = abs(static) * scale if math.isfinite(static) else math.nan
    return FatigueResult(run, k, xk, w, rainflow(moment * scale), static_range, det, gamma_Ff, gamma_Mf, source)


def _stamp(path) -> tuple:
    st = os.stat(path)
    return st.st_ino, st.st_size, st.st_mtime_ns


def write_fatigue(path, result: FatigueResult) -> Path:
    """Store ``result`` under /runs/<run>/fatigue/ of results file ``path`` (a previous one replaced),
    atomically (module docstring) under the writers' lock; ConfigError naming ``file`` if the file
    cannot be written (another writer holds it, a read-only file or folder, an unfinished study index)."""
    import h5py

    from bridgetrain.catalogue import series
    from bridgetrain.hdf5io import PARTIAL, check_writable, damaged_file_guard, open_results, write_series
    from bridgetrain.output_lock import OutputLock

    p = Path(path)
    with damaged_file_guard(p), open_results(p):
        pass                                    # a bridgetrain results file (else ConfigError naming file)
    target = check_writable(Path(os.path.realpath(p)), "file")     # a symbolic link stays one: its target is rewritten
    if not os.access(target, os.W_OK):
        raise ConfigError("file", str(p), "a results file that may be written (this one is read-only; or --no-write)")
    partial = target.with_name(target.name + PARTIAL)
    with OutputLock(target, "fatigue", name="file"):
        if result.source and _stamp(target) != result.source:
            raise ConfigError("file", str(p), "the results file the fatigue was computed from (it has been "
                              "rewritten since it was read: run the command again)")
        try:
            shutil.copy2(target, partial)
            with h5py.File(partial, "r+") as f:
                link = f["runs"].get(result.run, getlink=True) if isinstance(f.get("runs"), h5py.Group) else None
                if link is None:
                    raise ConfigError("file", str(p), f"a results file with run {result.run!r}")
                if not isinstance(link, h5py.HardLink):
                    raise ConfigError("file", str(p), f"a complete results file (run {result.run!r} is in the run "
                                      "folder of an unfinished study: resume it first, or --no-write)")
                g = f["runs"][result.run]
                if "fatigue" in g:
                    del g["fatigue"]
                c = result.cycles
                w = result.modulus
                moment_ranges = c.ranges if w is None else c.ranges * w
                write_series(g, "fatigue/moment_ranges", series("fatigue/moment_ranges", moment_ranges))
                write_series(g, "fatigue/counts", series("fatigue/counts", c.counts))
                if w is not None:
                    write_series(g, "fatigue/ranges", series("fatigue/ranges", c.ranges))
                    out = series("fatigue/detail_category", result.details)
                    scale = g.create_dataset("fatigue/detail_category", data=out.data)
                    scale.attrs.update(units=out.units, description=out.description)
                    scale.make_scale("detail_category")
                    write_series(g, "fatigue/damage", series("fatigue/damage", result.damage))
                a = g["fatigue"].attrs
                max_moment = result.max_range if w is None else result.max_range * w
                static_moment = result.static_range if w is None else result.static_range * w
                a.update(link=result.link, x=result.x, modulus=math.nan if w is None else w,
                         gamma_Ff=result.gamma_Ff, gamma_Mf=result.gamma_Mf, max_moment_range=max_moment,
                         static_moment_range=static_moment, dynamic_factor=result.dynamic_factor,
                         cycles=c.total, method="rainflow ASTM E1049-85 (package rainflow); EN 1993-1-9 Fig. 7.1; "
                                                "Palmgren-Miner")
            os.replace(partial, target)
        except OSError as exc:
            raise ConfigError("file", str(p), "a results file in a folder where it can be rewritten (writing "
                              f"fatigue/ fails: {exc.strerror or exc}; or --no-write)") from None
        finally:
            partial.unlink(missing_ok=True)
    return target
