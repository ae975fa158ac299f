"""Adaptive search along one parameter: scan coarsely, then refine where the answer lies.

A study that asks a 1-D question — where a measured quantity has its local minima or maxima,
or where it crosses a threshold — describes it as a :class:`Scan`: the parameter scanned,
the coarse values, how a value turns into sweep points, how the rows measured there give
the quantity (with its standard error), and the :class:`Goal`. :func:`search` runs the
coarse points, then lets an :class:`adaptive.Learner1D` place new points, round after round,
with a loss that is non-zero only on the intervals that still hold an unresolved answer:

- :class:`Extrema`: an interval is refined while it lies inside the bracket of a local
  minimum (maximum) that the scan's points show, read as :func:`local_extrema` reads them,
  and that extremum's interval is wider than twice the resolution. Noise on a flat stretch
  seldom makes an extremum (about one in 80 stretches of 41 points of pure noise, at the
  default three errors); a bracket that noise keeps wide stops being refined once it holds
  ``BRACKET_POINTS`` points;
- :class:`Crossing`: an interval is refined while it is wider than the resolution and the
  quantity crosses ``level`` across it.

Every point, coarse or refined, is an ordinary row of the study's sweep
(:func:`studies.sweep.run_sweep`): cached, resumable, and run on the same executor. The
learner is rebuilt every round from all the rows so far, and deterministic given them, so a
search started again asks for the same points and finds them in the cache. What the refined
points show is read by :func:`local_extrema` and :func:`crossings`, which also give each
answer its interval.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence

import adaptive
import numpy as np
import pandas as pd

from studies.sweep import open_executor, point_key, run_sweep

#: Rounds of refinement at most (a bisection from a 0.05 grid to 0.002 takes 5).
MAX_ROUNDS = 12
#: Points a bracket may hold before it is refined no further: then the noise, not the
#: spacing, sets its width.
BRACKET_POINTS = 24
#: Reduced chi-square above which a quadratic is the wrong model of an extremum's points (a
#: plateau): its interval is then the bracket, not the vertex's.
CHI2_MAX = 4.0


@dataclasses.dataclass(frozen=True)
class Extrema:
    """Local minima (``kind="minimum"``) or maxima of the quantity, to ``resolution``."""

    kind: str
    resolution: float
    significance: float = 3.0

    def __post_init__(self):
        if self.kind not in ("minimum", "maximum"):
            raise ValueError(f"kind must be 'minimum' or 'maximum'; got {self.kind!r}")
        _check_resolution(self.resolution)

    def loss(self, x_scale: float, x, y, err):
        """The :class:`adaptive.Learner1D` loss per interval, given the scan's points so far.

        The extrema the points show are read as :func:`local_extrema` reads them; an
        interval inside the bracket of one whose interval is still wider than twice the
        resolution has its width as its loss, any other none. Intervals narrower than a
        quarter of the resolution are not split again (a bracket that stays wide then is
        the noise's: the extremum is level with its neighbours there).

        Parameters
        ----------
        x_scale : float
            The learner's scale of x (its bounds' width): it hands the loss ``x / x_scale``.
        x, y, err : ndarray, shape (K,)
            The points measured so far.
        """
        resolution = self.resolution / x_scale
        open_brackets = [(m["bracket_low"] / x_scale, m["bracket_high"] / x_scale)
                         for m in self.answers(x, y, err)
                         if not m["resolved"] and m["points"] < BRACKET_POINTS]

        @adaptive.learner.learner1D.uses_nth_neighbors(0)
        def loss(xs, ys):
            left, right = xs
            if right - left <= resolution / 4:
                return 0.0
            slack = 1e-9 * resolution
            inside = any(lo - slack <= left and right <= hi + slack for lo, hi in open_brackets)
            return right - left if inside else 0.0

        return loss

    def told(self, y, err):
        """What the learner is told at a point: the quantity and its error."""
        return np.array([y, err])

    def answers(self, x, y, err) -> list[dict]:
        """The extrema the points show (:func:`local_extrema`), each with ``resolved``: its
        interval within the resolution on each side."""
        found = local_extrema(x, y, err, kind=self.kind, significance=self.significance)
        for m in found:
            m["resolved"] = m["high"] - m["low"] <= 2 * self.resolution * (1 + 1e-9)
        return found


@dataclasses.dataclass(frozen=True)
class Crossing:
    """Where the quantity crosses ``level``, to ``resolution``."""

    level: float
    resolution: float

    def __post_init__(self):
        if not math.isfinite(self.level):
            raise ValueError(f"level must be a finite number; got {self.level!r}")
        _check_resolution(self.resolution)

    def loss(self, x_scale: float, x=None, y=None, err=None):
        """The :class:`adaptive.Learner1D` loss per interval; the learner holds ``y - level``
        (the crossing is read from the interval's own ends, not from the other points)."""
        resolution = self.resolution / x_scale

        @adaptive.learner.learner1D.uses_nth_neighbors(0)
        def loss(xs, ys):
            width = xs[1] - xs[0]
            if width <= resolution * (1 + 1e-9):
                return 0.0
            return width if ys[0][0] * ys[1][0] <= 0 else 0.0

        return loss

    def told(self, y, err):
        return np.array([y - self.level, err])

    def answers(self, x, y, err) -> list[dict]:
        """The crossings the points show (:func:`crossings`), each with ``resolved``: its
        bracket within the resolution."""
        found = crossings(x, y, self.level)
        for c in found:
            c["resolved"] = c["high"] - c["low"] <= self.resolution * (1 + 1e-9)
        return found


Goal = Extrema | Crossing


def _check_resolution(resolution):
    if not (isinstance(resolution, (int, float)) and math.isfinite(resolution) and resolution > 0):
        raise ValueError(f"resolution must be a positive, finite number; got {resolution!r}")


@dataclasses.dataclass
class Scan:
    """One 1-D question of a study.

    Parameters
    ----------
    fixed : dict
        Parameters shared by every point of the scan (e.g. ``{"n_a": 2.5}``).
    axis : str
        The parameter scanned.
    coarse : sequence of float
        The first values of ``axis`` (at least 3).
    goal : Extrema or Crossing
        What is looked for; the range refined is the coarse values' range (``bounds``).
    points : callable, optional
        ``points(x) -> list of dict``: the sweep points measured at ``x`` (default: one,
        ``{**fixed, axis: x}``).
    value : callable, optional
        ``value(rows) -> (y, y_err)``: the quantity at ``x`` from the rows of its points, a
        DataFrame (default: the single row's ``column`` and ``column + "_err"``). NaN marks a
        value that could not be measured: no answer is read from it, and it is not asked for
        again (an interval split there stays as it is).
    column : str
        The column the default ``value`` reads.
    """

    fixed: dict
    axis: str
    coarse: Sequence[float]
    goal: Goal
    points: Callable[[float], list[dict]] | None = None
    value: Callable[[pd.DataFrame], tuple[float, float]] | None = None
    column: str = "y"

    def __post_init__(self):
        self.coarse = sorted({float(x) for x in self.coarse})
        if len(self.coarse) < 3:
            raise ValueError(f"coarse must hold at least 3 distinct values of {self.axis}; got "
                             f"{self.coarse}")
        if not all(math.isfinite(x) for x in self.coarse):
            raise ValueError(f"coarse must hold finite values of {self.axis}; got {self.coarse}")
        self.bounds = (self.coarse[0], self.coarse[-1])

    def points_at(self, x: float) -> list[dict]:
        if self.points is not None:
            return [dict(p) for p in self.points(x)]
        return [{**self.fixed, self.axis: x}]

    def value_of(self, rows: pd.DataFrame) -> tuple[float, float]:
        if self.value is not None:
            y, err = self.value(rows)
        elif len(rows) != 1 or self.column not in rows:
            y, err = math.nan, math.nan   # the point failed: its row holds only the error
        else:
            row = rows.iloc[0]
            y, err = row[self.column], row.get(f"{self.column}_err", 0.0)
        return float(y), float(err) if err is not None and np.isfinite(err) else 0.0

    def digits(self) -> int:
        """Decimals the refined values are rounded to (stable cache keys)."""
        return max(0, math.ceil(-math.log10(self.goal.resolution))) + 3


def search(study: str, run_point, scans: Sequence[Scan], *, extra=(), columns=(),
           max_rounds=MAX_ROUNDS, executor=None, cache_dir=None, workers=None,
           scheduler=None) -> pd.DataFrame:
    """Run every scan's coarse points, then refine each until its goal is resolved.

    Parameters
    ----------
    study, run_point, columns, executor, cache_dir, workers, scheduler
        As for :func:`studies.sweep.run_sweep`, which runs every round's points.
    scans : sequence of Scan
        The questions; their points run together, round by round.
    extra : sequence of dict
        Points of the study that no scan asks about; they run with the coarse scan.
    max_rounds : int
        Refinement rounds at most.

    Returns
    -------
    pandas.DataFrame
        Every point's row, once each (a point shared by two scans runs once), with
        ``stage`` (``"coarse"`` or ``"refined"``) and ``round`` (0 for the coarse scan).
        ``table.attrs["counts"]`` adds up the sweeps' counts; ``table.attrs["search"]``
        lists per scan the points it asked for, the answers its points show and whether
        every one ended resolved (an extremum within its resolution; one that noise keeps
        wide does not).
    """
    if isinstance(max_rounds, bool) or not isinstance(max_rounds, int) or max_rounds < 0:
        raise ValueError(f"max_rounds must be an integer >= 0; got {max_rounds!r}")
    scans = list(scans)
    measured = [{} for _ in scans]        # per scan: x -> (y, err), NaN where unmeasurable
    rows: dict[str, dict] = {}           # point key -> row
    meta: dict[str, tuple[str, int]] = {}  # point key -> (stage, round)
    counts: dict[str, int] = {}          # the sweeps' counts, added up
    asked = [list(scan.coarse) for scan in scans]
    history = [{"fixed": scan.fixed, "axis": scan.axis, "asked": len(scan.coarse),
                "resolved": False} for scan in scans]
    with open_executor(executor, scheduler, workers) as pool:
        for round_ in range(max_rounds + 1):
            todo = {} if round_ else {point_key(study, p): dict(p) for p in extra}
            for scan, xs in zip(scans, asked, strict=True):
                for x in xs:
                    for p in scan.points_at(x):
                        key = point_key(study, p)
                        if key not in rows and key not in todo:
                            todo[key] = p
            if todo:
                table = run_sweep(study, run_point, list(todo.values()), executor=pool,
                                  cache_dir=cache_dir, workers=workers, columns=columns,
                                  desc=f"{study} round {round_}")
                for key, row in zip(todo, table.to_dict("records"), strict=True):
                    rows[key] = row
                    meta[key] = ("coarse" if round_ == 0 else "refined", round_)
                for name, value in table.attrs["counts"].items():
                    counts[name] = counts.get(name, 0) + value
            for k, (scan, xs) in enumerate(zip(scans, asked, strict=True)):
                for x in xs:
                    measured[k][x] = scan.value_of(pd.DataFrame(
                        [rows[point_key(study, p)] for p in scan.points_at(x)]))
                learner = _learner(scan, measured[k])
                asked[k] = _next_points(scan, learner, measured[k]) if round_ < max_rounds else []
                history[k]["asked"] += len(asked[k])
                answers = scan.goal.answers(*_arrays(measured[k]))
                history[k]["answers"] = len(answers)
                history[k]["resolved"] = all(a["resolved"] for a in answers)
            if not any(asked):
                break
    order = list(rows)
    table = pd.DataFrame([rows[k] for k in order])
    table["stage"] = [meta[k][0] for k in order]
    table["round"] = [meta[k][1] for k in order]
    table = table.reindex(columns=[c for c in columns if c in table]
                          + [c for c in table if c not in columns])
    table.attrs["counts"] = counts
    table.attrs["search"] = history
    return table


def coarse_points(scans: Sequence[Scan]) -> list[dict]:
    """Every sweep point of the scans' coarse values (a study's ``default_grid``; the search
    adds its refined points to them)."""
    return [p for scan in scans for x in scan.coarse for p in scan.points_at(x)]


def _arrays(measured: dict):
    """``x, y, err`` of the measured points of a scan, in order of x (NaN values left out)."""
    good = sorted(x for x, (y, _) in measured.items() if math.isfinite(y))
    return (np.array(good, dtype=float), np.array([measured[v][0] for v in good], dtype=float),
            np.array([measured[v][1] for v in good], dtype=float))


def _learner(scan: Scan, measured: dict):
    """A learner told every measured point of the scan so far, its loss built from all of
    them (so a rerun with the same rows asks for the same points). A point that failed is
    told as pending: the learner splits the intervals around it and never asks for it
    again. Its bounds are the outermost measured points (a failed end of the range would
    otherwise draw points towards itself)."""
    x, y, err = _arrays(measured)
    if x.size < 2:
        return None
    bounds = (float(x[0]), float(x[-1]))
    learner = adaptive.Learner1D(None, bounds=bounds, loss_per_interval=scan.goal.loss(
        bounds[1] - bounds[0], x, y, err))
    for v in x:
        learner.tell(float(v), scan.goal.told(*measured[float(v)]))
    for v, (value, _) in measured.items():
        if not math.isfinite(value) and bounds[0] < v < bounds[1]:
            learner.tell_pending(v)
    return learner


def _next_points(scan: Scan, learner, measured: dict) -> list[float]:
    """The learner's next points: as many as intervals still hold an answer, and one more
    for each failed point inside them (the learner shares them out by loss), none asked
    before."""
    open_ = [] if learner is None else [ival for ival, loss in learner.losses.items() if loss > 0]
    if not open_:
        return []
    # a failed point inside an open interval takes a share of the points the learner hands
    # out (it splits that interval): one more point for each keeps the others' share
    wanted = len(open_) + sum(any(a < p < b for a, b in open_) for p in learner.pending_points)
    points, _ = learner.ask(wanted, tell_pending=False)
    digits = scan.digits()
    return sorted({round(float(x), digits) for x in points} - set(measured))


# ------------------------------------------------------------------- reading the answers
def local_extrema(x, y, y_err, *, kind="minimum", significance=3.0, level=2.0) -> list[dict]:
    """The local minima (or maxima) that the sampled points show, each with its interval.

    A point is a minimum when it is the lowest of its stretch and, on each side, the
    quantity rises above it by more than ``significance`` combined standard errors before
    any lower point comes (its prominence stands out from the noise on both sides; a single
    point above that falls back level at the next is an outlier, not the rise). Its
    bracket holds every point of that stretch that is level with it (within ``level``
    combined errors), and one point more on each side: a noisy plateau is bracketed whole.
    Where the bracket holds five points or more and a quadratic weighted by the errors fits
    them (a reduced chi-square up to ``CHI2_MAX``) with a curvature of three standard
    errors (a flat bottom has none to speak of), the minimum is its vertex and the
    interval the vertex's 95% interval (delta method, the covariance scaled up by the
    chi-square when that exceeds 1) within the bracket; otherwise the minimum is the lowest
    point and the interval the bracket. The ends of the range are not minima.

    Parameters
    ----------
    x, y, y_err : array_like, shape (K,)
        The scanned values, the quantity and its standard error.
    kind : {"minimum", "maximum"}
    significance, level : float
        Errors by which a minimum must stand out, and by which its bracket's ends must.

    Returns
    -------
    list of dict
        ``x`` (the fitted vertex, or the extremal point without a fit), ``low``, ``high``
        (the interval), ``bracket_low``, ``bracket_high``, ``lowest`` (the extremal point),
        ``y``, ``y_err`` (there), ``prominence`` (the lesser rise to either side, in units
        of y), ``points`` (in the bracket), in order of x.
    """
    if kind not in ("minimum", "maximum"):
        raise ValueError(f"kind must be 'minimum' or 'maximum'; got {kind!r}")
    x, y, err = (np.asarray(a, dtype=float) for a in (x, y, y_err))
    if not x.shape == y.shape == err.shape or x.ndim != 1:
        raise ValueError(f"x, y and y_err must be 1-D arrays of one length; got {x.shape}, "
                         f"{y.shape}, {err.shape}")
    finite = np.isfinite(x) & np.isfinite(y)
    order = np.argsort(x[finite])
    x, y, err = x[finite][order], y[finite][order], np.nan_to_num(err[finite][order])
    s = 1.0 if kind == "minimum" else -1.0
    z = s * y
    out = []
    for k in range(1, len(x) - 1):
        if not (z[k - 1] > z[k] <= z[k + 1]):
            continue
        edges = [_first_above(z, err, k, step, significance) for step in (-1, 1)]
        if None in edges:   # a lower point first on one side: not this stretch's minimum
            continue
        # the bracket: from the outermost points of the stretch still level with the minimum
        # (within `level` errors) one point further out, so that a noisy plateau is
        # bracketed whole, not between two of its dips
        stretch = np.arange(edges[0], edges[1] + 1)
        level_with = stretch[z[stretch] - z[k] <= level * np.hypot(err[k], err[stretch])]
        left, right = max(level_with.min() - 1, edges[0]), min(level_with.max() + 1, edges[1])
        chi2, vertex = _vertex(x[left:right + 1], z[left:right + 1], err[left:right + 1])
        if chi2 > CHI2_MAX:   # not a parabola (a plateau): only the bracket says where
            vertex = None
        low, high = x[left], x[right]
        if vertex is not None:
            low, high = max(low, vertex[1]), min(high, vertex[2])
        out.append({"x": float(x[k]) if vertex is None else float(vertex[0]),
                    "low": float(low), "high": float(high),
                    "bracket_low": float(x[left]), "bracket_high": float(x[right]),
                    "lowest": float(x[k]),
                    "y": float(y[k]), "y_err": float(err[k]),
                    "prominence": float(min(z[edges[0]], z[edges[1]]) - z[k]),
                    "points": int(right - left + 1)})
    return out


def _first_above(z, err, k, step, errors):
    """The nearest point from ``k`` towards ``step`` more than ``errors`` combined errors
    above it, or None if a lower point (or the end) comes first. A point above whose next
    point falls back level with ``k`` is an outlier of a flat stretch, not its end; one
    followed by a point above too, or by a lower one (the next dip), ends it."""
    j = k + step
    while 0 <= j < len(z):
        if z[j] < z[k]:
            return None
        if z[j] - z[k] > errors * math.hypot(err[k], err[j]):
            after = j + step
            if (not 0 <= after < len(z) or z[after] < z[k]
                    or z[after] - z[k] > errors * math.hypot(err[k], err[after])):
                return j
        j += step
    return None


def _vertex(x, z, err):
    """A weighted quadratic through five points or more: ``(chi2, vertex)``, its reduced
    chi-square (1 with fewer points) and ``(x0, low, high)``, the vertex and its 95%
    interval from the fit's covariance (delta method, scaled up by ``chi2`` when that
    exceeds 1), or None without an upward curvature of three standard errors, or with fewer
    than two points on either side of the vertex."""
    if len(x) < 5 or not np.all(err > 0):
        return 1.0, None
    centre, scale = x.mean(), max(np.ptp(x), 1e-300)
    u = (x - centre) / scale
    coef, cov = np.polyfit(u, z, 2, w=1 / err, cov="unscaled")
    chi2 = float(np.sum(((z - np.polyval(coef, u)) / err) ** 2)) / (len(x) - 3)
    cov = cov * max(chi2, 1.0)
    a, b, _ = coef
    # a curvature the errors cannot tell from none (a flat bottom) locates nothing, and a
    # vertex is read between points, not extrapolated beside them: two on each side
    if not a > 3 * math.sqrt(cov[0, 0]) or min(np.sum(u < -b / (2 * a)),
                                                np.sum(u > -b / (2 * a))) < 2:
        return chi2, None
    vertex = -b / (2 * a)
    gradient = np.array([b / (2 * a * a), -1 / (2 * a)])
    half = 1.96 * math.sqrt(float(gradient @ cov[:2, :2] @ gradient))
    return chi2, (centre + scale * vertex, centre + scale * (vertex - half),
                  centre + scale * (vertex + half))


def crossings(x, y, level) -> list[dict]:
    """Where the sampled ``y(x)`` crosses ``level``: between each pair of neighbours on
    opposite sides, with the linear interpolation between them. A point exactly on the
    level is a crossing where its neighbours lie on opposite sides of it (a touch is none).

    Returns
    -------
    list of dict
        ``x`` (interpolated), ``low``, ``high`` (the bracketing points), ``rising`` (True
        where y increases through the level), in order of x.
    """
    x, y = (np.asarray(a, dtype=float) for a in (x, y))
    finite = np.isfinite(x) & np.isfinite(y)
    order = np.argsort(x[finite])
    x, y = x[finite][order], y[finite][order] - level
    out = []
    for k in range(len(x) - 1):
        if y[k] * y[k + 1] < 0:
            at = x[k] + (x[k + 1] - x[k]) * y[k] / (y[k] - y[k + 1])
            out.append({"x": float(at), "low": float(x[k]), "high": float(x[k + 1]),
                        "rising": bool(y[k + 1] > y[k])})
        elif y[k + 1] == 0 and y[k] != 0:
            # on the level: a crossing if the next point off it lies on the other side
            ahead = y[k + 2:][y[k + 2:] != 0]
            if ahead.size and ahead[0] * y[k] < 0:
                j = k + 2 + int(np.flatnonzero(y[k + 2:] != 0)[0])
                out.append({"x": float(x[k + 1]), "low": float(x[k]), "high": float(x[j]),
                            "rising": bool(y[k] < 0)})
    return out
