"""Track irregularities: the published spectra, tracks generated from them, and track files.

Spectra (one-sided, in the spatial circular frequency Omega [rad/m]; S in m^2/(rad/m)):

- FRA classes 1..6 (US Federal Railroad Administration, as fitted by Hamid & Yang 1981 and
  quoted e.g. in Garg & Dukkipati, Dynamics of railway vehicle systems, 1984; status L:
  literature, from memory, to verify):
      vertical profile  S_v = k A_v Omega_c^2 / (Omega^2 (Omega^2 + Omega_c^2)),
      alignment         S_a = k A_a Omega_c^2 / (Omega^2 (Omega^2 + Omega_c^2)),
      cross level, gauge S_c = S_g = 4 k A_v Omega_c^2 / ((Omega^2 + Omega_c^2)(Omega^2 + Omega_s^2)),
  k = 0.25, A in cm^2 rad/m (converted here), Omega_c = 0.8245 rad/m, Omega_s per class.
- ERRI B176 low / high level (the ORE B176 RP1 form of the vertical and lateral spectra; the
  four-direction set, with the cross level and the gauge, as quoted for the "German high-speed
  spectrum, low / high interference" that goes back to ORE/ERRI B176 and DB, e.g. Lei,
  High-speed railway track dynamics, Springer 2017, ch. 5; status L, see the constants):
      vertical  S_v = A_v Omega_c^2 / ((Omega^2 + Omega_r^2)(Omega^2 + Omega_c^2)),
      alignment S_a = A_a Omega_c^2 / ((Omega^2 + Omega_r^2)(Omega^2 + Omega_c^2)),
      cross level, as the published angle S_phi = (A_v / b^2) Omega_c^2 Omega^2 / ((Omega^2 + Omega_r^2)
                (Omega^2 + Omega_c^2)(Omega^2 + Omega_s^2)) [rad^2/(rad/m)], b = 0.75 m half the
                distance of the rails' contact points; here as the height difference of the rails
                c = 2 b phi: S_c = (2 b)^2 S_phi = 4 A_v Omega_c^2 Omega^2 / (...) (b drops out),
      gauge     S_g = A_g Omega_c^2 Omega^2 / ((Omega^2 + Omega_r^2)(Omega^2 + Omega_c^2)(Omega^2 + Omega_s^2))
                (its own coefficient A_g, not the cross level's 4 A_v),
  Omega_c = 0.8246, Omega_r = 0.0206, Omega_s = 0.4380 rad/m; A_v = 4.032e-7 (low) / 1.080e-6
  (high), A_a = 2.119e-7 / 6.125e-7, A_g = 5.32e-8 / 1.032e-7 m rad (sources and status at the
  constants below). Until issue 24 (item 8) A_a (low) was 3.363e-7 and the gauge used 4 A_v:
  alignment sigma +26 %, gauge sigma x5.5 (low) / x6.5 (high).

Generation (sum of harmonics with random phase, Shinozuka): over the band [2 pi / l_max,
2 pi / l_min] (l the wavelengths) in n equal bins of width dOmega, each component
sqrt(2 S(Omega_k) dOmega) cos(Omega_k x + phi_k), Omega_k uniformly random inside its bin and
phi_k uniform in [0, 2 pi) (numpy Generator, seed): the one-sided spectrum of the track is S in
the band, and the same seed gives the identical track. Rails: z_left, right = z_v +- c/2,
y_left, right = y_a +- g/2 (c the cross level as the height difference left - right, g the gauge
deviation, left = +y).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

CM2 = 1e-4        # cm^2 -> m^2
# FRA classes: (A_v, A_a) [cm^2 rad/m], Omega_s [rad/m]; Omega_c = 0.8245 rad/m, k = 0.25 (status L;
# issue 24: all 6 classes' A_v, A_a, Omega_s and Omega_c, k agree with a public FRA implementation;
# its cross-level / gauge form not checked there)
FRA = {1: (1.2107, 3.3634, 0.6046), 2: (1.0181, 1.2107, 0.9308), 3: (0.6816, 0.4128, 0.8520),
       4: (0.5376, 0.3027, 1.1312), 5: (0.2095, 0.0762, 0.8209), 6: (0.0339, 0.0339, 0.4380)}
FRA_OMEGA_C, FRA_K = 0.8245, 0.25
# ERRI B176 (German high-speed spectrum): (A_v, A_a, A_g) [m rad], status L: the primary report
# (ORE B176 RP1, 1989) and the print tables (Lei 2017 ch. 5) were not in hand; every value below
# agrees digit for digit in three independent public quotations of the spectrum found by a code
# search for issue 24 item 8 (a German-spectrum PSD function with all four directions and both
# levels, a lateral vehicle model, an EN 13848 / ERRI plotting script; A_g in the first only), and
# A_a (low) and A_g reproduce the reviewer's measured ratios
# (alignment sigma x sqrt(3.363 / 2.119) = 1.26, gauge x sqrt(4 A_v / A_g) = 5.5 / 6.5).
ERRI = {"low": (4.032e-7,      # A_v, L (unchanged)
                2.119e-7,      # A_a, L (was 3.363e-7, in none of the quotations; the digits of FRA
                               #   class 1's A_a, 3.3634 cm^2 rad/m: a likely mix-up)
                5.32e-8),      # A_g, L (new: the gauge used 4 A_v = 1.613e-6 before)
        "high": (1.080e-6,     # A_v, L (unchanged)
                 6.125e-7,     # A_a, L (unchanged)
                 1.032e-7)}    # A_g, L (new: the gauge used 4 A_v = 4.32e-6 before)
# Omega_c, Omega_r, Omega_s [rad/m], L (unchanged; the same in the quotations, one rounding Omega_c
# to 0.825, Omega_s in two of them); b = 0.75 m (L)
# enters only the published cross-level angle, not the rails' height difference used here
ERRI_OMEGA = (0.8246, 0.0206, 0.4380)
SPECTRA = ("FRA-1", "FRA-2", "FRA-3", "FRA-4", "FRA-5", "FRA-6", "ERRI-low", "ERRI-high")
COMPONENTS = ("vertical", "alignment", "cross_level", "gauge")
HARMONICS = 1000          # components per quantity (dOmega = 6e-3 rad/m over 1-120 m: no repetition within 1 km)
FILE_HEADER = ("x", "z_left", "z_right", "y_left", "y_right")


def spectrum(name: str, component: str, omega) -> np.ndarray:
    """One-sided PSD [m^2/(rad/m)] of ``component`` (COMPONENTS) of spectrum ``name`` (SPECTRA)
    at Omega [rad/m] (module docstring)."""
    w2 = np.asarray(omega, dtype=float) ** 2
    if name.startswith("FRA-"):
        a_v, a_a, w_s = FRA[int(name[4:])]
        wc2 = FRA_OMEGA_C ** 2
        if component == "vertical":
            return FRA_K * a_v * CM2 * wc2 / (w2 * (w2 + wc2))
        if component == "alignment":
            return FRA_K * a_a * CM2 * wc2 / (w2 * (w2 + wc2))
        return 4.0 * FRA_K * a_v * CM2 * wc2 / ((w2 + wc2) * (w2 + w_s ** 2))
    if name.startswith("ERRI-"):
        a_v, a_a, a_g = ERRI[name[5:]]
        w_c, w_r, w_s = ERRI_OMEGA
        base = w_c ** 2 / ((w2 + w_r ** 2) * (w2 + w_c ** 2))
        if component == "vertical":
            return a_v * base
        if component == "alignment":
            return a_a * base
        if component == "cross_level":          # (2 b)^2 (A_v / b^2): the rails' height difference
            return 4.0 * a_v * base * w2 / (w2 + w_s ** 2)
        if component == "gauge":
            return a_g * base * w2 / (w2 + w_s ** 2)
        raise KeyError(component)
    raise KeyError(name)


def harmonics(name: str, component: str, wavelengths, rng: np.random.Generator, n: int = HARMONICS):
    """(Omega_k, amplitude_k, phase_k) of one quantity (module docstring)."""
    w_lo, w_hi = 2 * math.pi / float(wavelengths[1]), 2 * math.pi / float(wavelengths[0])
    width = (w_hi - w_lo) / n
    omega = w_lo + width * (np.arange(n) + rng.uniform(0.0, 1.0, n))
    amplitude = np.sqrt(2.0 * spectrum(name, component, omega) * width)
    return omega, amplitude, rng.uniform(0.0, 2 * math.pi, n)


def synthesise(x: np.ndarray, omega, amplitude, phase, chunk: int = 512) -> np.ndarray:
    """sum_k a_k cos(Omega_k x + phi_k) at the points x [m] (in chunks of harmonics). The sum is
    numpy's own (einsum), not BLAS: a matrix-vector product in OpenBLAS sums in an order that
    depends on its thread count, so the same seed gave another track (at round-off, which a
    friction run amplifies) on a machine with other cores, and in a dask worker (one BLAS thread)
    than in the study's process (issue 29)."""
    out = np.zeros(np.asarray(x).size)
    for k in range(0, omega.size, chunk):
        out += np.einsum("ij,j->i", np.cos(np.outer(x, omega[k:k + chunk]) + phase[k:k + chunk]), amplitude[k:k + chunk])
    return out


@dataclass
class TrackIrregularity:
    """Irregularities of both rails on a grid x [m] (left = +y): vertical (n, 2) [m, up +]
    and lateral (n, 2) [m, +y] per rail (left, right); cross level (z_left - z_right) and
    gauge deviation (y_left - y_right) follow. Linear interpolation between grid points,
    zero outside the grid."""

    x: np.ndarray
    vertical: np.ndarray
    lateral: np.ndarray
    name: str = "file"
    seed: int | None = None
    wavelengths: tuple = ()
    attrs: dict = field(default_factory=dict)

    @property
    def cross_level(self) -> np.ndarray:
        """Cross level z_left - z_right [m] on the grid x."""
        return self.vertical[:, 0] - self.vertical[:, 1]

    @property
    def gauge(self) -> np.ndarray:
        """Gauge deviation y_left - y_right [m] on the grid x."""
        return self.lateral[:, 0] - self.lateral[:, 1]

    def _at(self, values: np.ndarray, x, side) -> np.ndarray:
        """values (n, 2) at points x for rails ``side`` (+1 left, -1 right, 0 the mean)."""
        x = np.asarray(x, dtype=float)
        left = np.interp(x, self.x, values[:, 0], left=0.0, right=0.0)
        right = np.interp(x, self.x, values[:, 1], left=0.0, right=0.0)
        side = np.broadcast_to(np.asarray(side, dtype=float), x.shape)
        return np.where(side > 0, left, np.where(side < 0, right, 0.5 * (left + right)))

    def height(self, x, side) -> np.ndarray:
        """Vertical irregularity [m] of the rail(s) ``side`` at x."""
        return self._at(self.vertical, x, side)

    def lateral_at(self, x, side) -> np.ndarray:
        """Lateral irregularity [m] of the rail(s) ``side`` at x (side 0: the alignment of the
        track centre line)."""
        return self._at(self.lateral, x, side)

    def slope(self, x, side) -> np.ndarray:
        """d(height)/dx [-] of the rail(s) ``side`` at x (of the linear interpolation)."""
        x = np.asarray(x, dtype=float)
        dz = np.diff(self.vertical, axis=0) / np.diff(self.x)[:, None]
        piece = np.searchsorted(self.x, x, side="right") - 1
        inside = (piece >= 0) & (piece < dz.shape[0])
        piece = np.clip(piece, 0, dz.shape[0] - 1)
        side = np.broadcast_to(np.asarray(side, dtype=float), x.shape)
        value = np.where(side > 0, dz[piece, 0], np.where(side < 0, dz[piece, 1], 0.5 * (dz[piece, 0] + dz[piece, 1])))
        return np.where(inside, value, 0.0)


def generate(name: str, seed: int, x_range: tuple, wavelengths=(1.0, 120.0), step: float | None = None) -> TrackIrregularity:
    """A track of spectrum ``name`` over x_range [m] (grid ``step``, default l_min / 20) from
    ``seed`` (module docstring); the four quantities from independent streams of one seed."""
    step = step or float(wavelengths[0]) / 20.0
    x = np.arange(float(x_range[0]), float(x_range[1]) + step, step)
    rng = np.random.default_rng(seed)
    q = {c: synthesise(x, *harmonics(name, c, wavelengths, rng)) for c in COMPONENTS}
    vertical = np.column_stack([q["vertical"] + 0.5 * q["cross_level"], q["vertical"] - 0.5 * q["cross_level"]])
    lateral = np.column_stack([q["alignment"] + 0.5 * q["gauge"], q["alignment"] - 0.5 * q["gauge"]])
    return TrackIrregularity(x, vertical, lateral, name, int(seed), tuple(float(v) for v in wavelengths))


QUOTE = 80     # characters of a file's content quoted in a message (a 5 MB line is not echoed whole)


def quoted(text: str, limit: int = QUOTE) -> str:
    """``text`` as a message quotes it: its repr (invisible characters such as a BOM shown as
    escapes), cut to ``limit`` characters with the full length stated."""
    if len(text) <= limit:
        return repr(text)
    return f"{text[:limit]!r}... ({len(text)} characters)"


def read_file(path: str) -> TrackIrregularity:
    """A track file: CSV (UTF-8, a byte order mark as Excel writes it allowed) with the header
    ``x, z_left, z_right, y_left, y_right`` (m), then five numbers per line (blank lines and
    ``#`` comments skipped), x strictly ascending. Raises ValueError with what is wrong, file
    content quoted to at most QUOTE characters (the configuration turns it into a ConfigError)."""
    with open(path, "rb") as f:
        raw = f.read()
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise ValueError(f"UTF-8 text (byte 0x{raw[e.start]:02x} at position {e.start} is not UTF-8)") from None
    lines = text.splitlines()
    first = lines[0] if lines else ""
    if tuple(h.strip() for h in first.split(",")) != FILE_HEADER:
        raise ValueError(f"the first line must be the header '{', '.join(FILE_HEADER)}' (found {quoted(first)})")
    rows = []
    for number, line in enumerate(lines[1:], start=2):
        content = line.split("#", 1)[0].strip()
        if not content:
            continue
        cells = content.split(",")
        try:
            if len(cells) != 5:
                raise ValueError
            rows.append([float(c) for c in cells])
        except ValueError:
            raise ValueError(f"five numeric columns after the header, separated by commas (line {number}: "
                             f"{quoted(line)})") from None
    if len(rows) < 2:
        raise ValueError("at least two rows of five columns")
    data = np.array(rows, dtype=float)
    if not np.all(np.isfinite(data)):
        raise ValueError("finite numbers only")
    if np.any(np.diff(data[:, 0]) <= 0):
        raise ValueError("strictly ascending x")
    if np.abs(data[:, 1:]).max() > 0.1:
        raise ValueError("irregularities in m within +-0.1 m (is the file in mm?)")
    return TrackIrregularity(data[:, 0], data[:, 1:3], data[:, 3:5], "file")


def for_case(config: dict, x_range: tuple) -> TrackIrregularity | None:
    """The irregularity of a resolved configuration over x_range [m] (None for 'none')."""
    track = config["track"]
    name = track["irregularity"]
    if name == "none":
        return None
    if name == "file":
        return read_file(track["irregularity_file"])
    return generate(name, track["irregularity_seed"], x_range, tuple(track["irregularity_wavelengths"]))
