"""Speed profiles Omega(t) of a run-up or coast-down, and their packing for the compiled model.

Every profile is monotone in time, positive, and ends at a finite time
``duration`` [s]; the compiled model (:func:`rotorrub.rotor.models.runup.speed_profile`)
evaluates the same formulas from the block :meth:`Profile.block` returns.
Past ``duration`` a ramp or table holds its end speed and an exponential
continues its approach (the run stops on the first whole revolution at or
after ``duration``, so this covers less than one revolution).

* :class:`Linear`: constant acceleration ``rate`` [rad/s^2] (negative for a
  coast-down) from ``start`` to ``end``.
* :class:`Exponential`: ``end + (start - end) exp(-t / tau)``; it ends when
  within 0.1 % of ``end`` (``|Omega - end| <= 1e-3 end``).
* :class:`Table`: a CSV table (``time`` [s], ``speed`` [rad/s]) through the
  monotone cubic (PCHIP, Fritsch-Carlson) of its points: C1, no overshoot
  between points, so a monotone table gives a monotone speed and a
  continuous angular acceleration, which the unbalance's ``W'`` term needs
  (linear interpolation would make ``W'`` jump at every point, a kink the
  step control would have to find at each one). Its coefficients go to the
  compiled model as they are (scipy's ``PchipInterpolator``).
* :class:`Constant`: one speed for ``duration`` (the reference case: it must
  equal :func:`rotorrub.simulate`).

Invalid profiles raise :class:`~rotorrub.rotor.params.ParameterError` whose
message starts with the field (``rate: ...``), which the command line turns
into its option name.
"""

from __future__ import annotations

import csv
import math
import os
import sys
from dataclasses import dataclass, field
from types import ModuleType
from typing import Any

import numpy as np

from ..specs import check_positive
from ..params.schema import MAX_SPEED, ParameterError, check_speed, real_number

EXPONENTIAL_END = 1e-3  # an exponential approach ends within this share of its end speed
# A run of more whole revolutions than this is no run-up (2000 years at 100 rad/s); below it the
# budget (rotorrub.rotor.budget.runup_estimate) decides, so the count is always a finite int to allocate by.
MAX_REVOLUTIONS = 1e12
# |dOmega/dt| / Omega^2 = (1/Omega) dOmega/dphi: the share by which the speed changes per radian of shaft
# angle, the extra damping the variable speed adds to the equations. Real machines stay far below 0.1;
# at 1 the speed doubles within a radian, a jump rather than a run-up, and beyond it the terms overflow.
MAX_RELATIVE_ACCELERATION = 1.0


def _speed(name: str, value: Any) -> float:
    return check_speed(value, name)


def _num(v: float) -> str:
    """A number as people write it (``nan``, ``1.5``), not numpy's ``np.float64(nan)``."""
    return repr(float(v))


def _shown(value: Any) -> str:
    """A value as typed (``True``, ``'20'``), a numpy scalar as its Python value (not ``np.True_``)."""
    return repr(value.item() if isinstance(value, np.generic) else value)


def _check_direction(start: float, end: float, direction: str | None) -> str:
    if start == end:
        raise ParameterError(f"to: equals from ({start:g} rad/s); a run-up or coast-down needs two different speeds")
    got = "up" if end > start else "down"
    if direction is not None and got != direction:
        if direction == "up":
            raise ParameterError(f"to: {end:g} rad/s is below from = {start:g} rad/s, which is a coast-down; add --coast-down or swap the speeds")
        raise ParameterError(f"to: a coast-down needs to < from, got from = {start:g}, to = {end:g} rad/s; drop --coast-down or swap the speeds")
    return got


class Profile:
    """Common interface: ``start``, ``end`` [rad/s], ``duration`` [s], ``speed(t)``, ``angle(t)``."""

    kind: str = "profile"
    start: float
    end: float
    duration: float

    def speed(self, t: np.ndarray | float) -> np.ndarray:
        """Omega(t) [rad/s] (past ``duration``: see the module docs)."""
        raise NotImplementedError

    def acceleration(self, t: np.ndarray | float) -> np.ndarray:
        """dOmega/dt [rad/s^2]."""
        raise NotImplementedError

    def angle(self, t: np.ndarray | float) -> np.ndarray:
        """Shaft angle phi(t) = integral of Omega from 0 [rad]."""
        raise NotImplementedError

    def block(self) -> np.ndarray:
        """The slots of the compiled model's parameter vector from ``R_KIND`` on."""
        raise NotImplementedError

    def reverse(self) -> Profile:
        """The same profile run the other way: end -> start (a run-up's coast-down and vice versa)."""
        raise NotImplementedError

    @property
    def revolutions(self) -> int:
        """Whole revolutions integrated: the first at or after ``duration``."""
        return max(1, int(math.ceil(float(self.angle(self.duration)) / (2 * math.pi) - 1e-9)))

    def max_relative_acceleration(self) -> float:
        """The largest ``|dOmega/dt| / Omega^2`` over the profile [1/rad]."""
        raise NotImplementedError

    def _check_derived(self, field_name: str, fix: str) -> None:
        """Refuse, naming ``field_name``, a profile whose duration, revolution count or acceleration is not
        a usable number: each is computed from the fields, and an extreme field overflows one of them."""
        d = self.duration
        what = f"{self.start:g} -> {self.end:g} rad/s"
        if not (math.isfinite(d) and d > 0.0):
            raise ParameterError(f"{field_name}: {what} would last {d:g} s, not a finite time; {fix}")
        turns = float(self.angle(d)) / (2 * math.pi)
        if not (math.isfinite(turns) and turns <= MAX_REVOLUTIONS):
            raise ParameterError(f"{field_name}: {what} over {d:.3g} s is {turns:.3g} revolutions, more than any run "
                                 f"(at most {MAX_REVOLUTIONS:.0e}); {fix}")
        a = self.max_relative_acceleration()
        if not (math.isfinite(a) and a <= MAX_RELATIVE_ACCELERATION):
            raise ParameterError(f"{field_name}: {what} in {d:.3g} s changes the speed by {a:.3g} of itself per radian of the "
                                 f"shaft's turn (|dOmega/dt| / Omega^2; at most {MAX_RELATIVE_ACCELERATION:g}): a jump, "
                                 f"not a run-up; {fix}")

    @property
    def direction(self) -> str:
        return "up" if self.end > self.start else ("down" if self.end < self.start else "constant")

    def describe(self) -> dict[str, Any]:
        """Plain-JSON description (the ``profile`` of ``runup --json``)."""
        return {"kind": self.kind, "direction": self.direction, "from": self.start, "to": self.end, "duration": self.duration}

    def _header(self) -> tuple[np.ndarray, ModuleType]:
        # The layout lives with the compiled model; imported here so that
        # checking a profile loads no kernels.
        from ..models import runup as lay

        return np.zeros(lay.N_HEADER - lay.R_KIND), lay


def _slot(lay: ModuleType, i: int) -> int:
    return i - lay.R_KIND


@dataclass(frozen=True)
class Linear(Profile):
    """Constant angular acceleration ``rate`` [rad/s^2] from ``start`` to ``end`` [rad/s].

    ``rate`` may be given as its magnitude; its sign follows the direction.
    ``direction`` ("up"/"down"), if given, must match ``start -> end``.
    """

    start: float
    end: float
    rate: float
    direction_asked: str | None = None
    kind: str = field(default="linear", init=False)

    def __post_init__(self) -> None:
        s, e = _speed("from", self.start), _speed("to", self.end)
        _check_direction(s, e, self.direction_asked)
        r = real_number(self.rate)
        if r is None:
            raise ParameterError(f"rate: {_shown(self.rate)} is not a number; give the angular acceleration in rad/s^2")
        if not (math.isfinite(r) and r != 0.0):
            raise ParameterError(f"rate: must be a finite nonzero angular acceleration in rad/s^2, got {_shown(self.rate)}")
        check_positive("rate", abs(r))
        object.__setattr__(self, "start", s)
        object.__setattr__(self, "end", e)
        object.__setattr__(self, "rate", math.copysign(abs(r), e - s))
        self._check_derived("rate", "give a rate that ramps the speed over seconds to hours")

    @property
    def duration(self) -> float:  # type: ignore[override]
        return (self.end - self.start) / self.rate

    def speed(self, t):
        t = np.asarray(t, dtype=float)
        return np.where(t < self.duration, self.start + self.rate * t, self.end)

    def acceleration(self, t):
        t = np.asarray(t, dtype=float)
        return np.where(t < self.duration, self.rate, 0.0)

    def angle(self, t):
        t = np.asarray(t, dtype=float)
        tc = np.minimum(t, self.duration)
        return self.start * tc + 0.5 * self.rate * tc * tc + self.end * (t - tc)

    def max_relative_acceleration(self) -> float:
        return abs(self.rate) / min(self.start, self.end) ** 2

    def block(self) -> np.ndarray:
        b, lay = self._header()
        b[_slot(lay, lay.R_KIND)] = lay.PROFILE_RAMP
        for slot, v in ((lay.R_W0, self.start), (lay.R_W1, self.end), (lay.R_RATE, self.rate), (lay.R_TEND, self.duration)):
            b[_slot(lay, slot)] = v
        return b

    def reverse(self) -> Linear:
        return Linear(self.end, self.start, abs(self.rate))

    def describe(self) -> dict[str, Any]:
        return {**super().describe(), "rate": self.rate}


@dataclass(frozen=True)
class Constant(Profile):
    """One speed [rad/s] held for ``duration`` [s] (at least one revolution)."""

    speed_value: float
    duration_s: float
    kind: str = field(default="constant", init=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "speed_value", _speed("speed", self.speed_value))
        d = self.duration_s.item() if isinstance(self.duration_s, np.generic) else self.duration_s  # shown as typed
        object.__setattr__(self, "duration_s", check_positive("duration", d, unit="s"))
        self._check_derived("duration", "give a shorter duration")

    @property
    def start(self) -> float:  # type: ignore[override]
        return self.speed_value

    @property
    def end(self) -> float:  # type: ignore[override]
        return self.speed_value

    @property
    def duration(self) -> float:  # type: ignore[override]
        return float(self.duration_s)

    def speed(self, t):
        return np.full_like(np.asarray(t, dtype=float), self.speed_value)

    def acceleration(self, t):
        return np.zeros_like(np.asarray(t, dtype=float))

    def angle(self, t):
        return self.speed_value * np.asarray(t, dtype=float)

    def reverse(self) -> Constant:
        return self

    def max_relative_acceleration(self) -> float:
        return 0.0

    def block(self) -> np.ndarray:
        b, lay = self._header()
        b[_slot(lay, lay.R_KIND)] = lay.PROFILE_RAMP
        b[_slot(lay, lay.R_W0)] = b[_slot(lay, lay.R_W1)] = self.speed_value
        b[_slot(lay, lay.R_TEND)] = math.inf  # rate 0: W0 for ever
        return b


@dataclass(frozen=True)
class Exponential(Profile):
    """``Omega = end + (start - end) exp(-t / tau)`` with ``tau`` [s] > 0; ends within 0.1 % of ``end``."""

    start: float
    end: float
    tau: float
    direction_asked: str | None = None
    kind: str = field(default="exponential", init=False)

    def __post_init__(self) -> None:
        s, e = _speed("from", self.start), _speed("to", self.end)
        _check_direction(s, e, self.direction_asked)
        tau = real_number(self.tau)
        if tau is None:
            raise ParameterError(f"tau: {_shown(self.tau)} is not a number; give the time constant in s")
        if not (math.isfinite(tau) and tau > 0):
            raise ParameterError(f"tau: must be a finite time constant > 0 s, got {_shown(self.tau)}")
        check_positive("tau", tau)
        if abs(s - e) <= EXPONENTIAL_END * e:
            raise ParameterError(f"to: from = {s:g} rad/s is already within {EXPONENTIAL_END:.1%} of it; nothing to run")
        object.__setattr__(self, "start", s)
        object.__setattr__(self, "end", e)
        object.__setattr__(self, "tau", tau)
        self._check_derived("tau", "give a time constant of seconds to hours")

    @property
    def duration(self) -> float:  # type: ignore[override]
        return self.tau * math.log(abs(self.start - self.end) / (EXPONENTIAL_END * self.end))

    def speed(self, t):
        return self.end + (self.start - self.end) * np.exp(-np.asarray(t, dtype=float) / self.tau)

    def acceleration(self, t):
        return -(self.start - self.end) / self.tau * np.exp(-np.asarray(t, dtype=float) / self.tau)

    def angle(self, t):
        t = np.asarray(t, dtype=float)
        return self.end * t + (self.start - self.end) * self.tau * (1.0 - np.exp(-t / self.tau))

    def max_relative_acceleration(self) -> float:
        # |W'| / W^2 = x / (tau (end + x)^2) with x = (start - end) exp(-t / tau). A run-up (x < 0) is
        # fastest relative to its speed at the start; a coast-down (x > 0, shrinking) where x = end
        # if it passes there, else at the start.
        d = self.start - self.end
        if d < 0:
            return -d / (self.tau * self.start**2)
        return (1.0 / (4.0 * self.end) if d >= self.end else d / self.start**2) / self.tau

    def block(self) -> np.ndarray:
        b, lay = self._header()
        b[_slot(lay, lay.R_KIND)] = lay.PROFILE_EXPONENTIAL
        for slot, v in ((lay.R_W0, self.start), (lay.R_W1, self.end), (lay.R_TAU, self.tau), (lay.R_TEND, self.duration)):
            b[_slot(lay, slot)] = v
        return b

    def reverse(self) -> Exponential:
        return Exponential(self.end, self.start, self.tau)

    def describe(self) -> dict[str, Any]:
        return {**super().describe(), "tau": self.tau}


@dataclass(frozen=True, eq=False)
class Table(Profile):
    """A tabulated profile through the PCHIP interpolant of (``time`` [s], ``speed`` [rad/s]).

    Times strictly increasing from 0 (a table starting later is shifted to
    0), at least two points, speeds finite and > 0, and monotone in the
    direction of the run (``direction``: "up", "down" or None = from the
    table's ends): a run-up that stops or reverses is refused.
    """

    time: np.ndarray
    speed_values: np.ndarray
    direction_asked: str | None = None
    source: str = "table"
    kind: str = field(default="table", init=False)

    def __post_init__(self) -> None:
        from scipy.interpolate import PchipInterpolator

        where = f" in {self.source}" if self.source != "table" else ""
        for label, values in (("time", self.time), ("speed", self.speed_values)):
            # float() would read True as 1 and "100" as 100: a flag or a text is not a time or a speed.
            if np.asarray(values).dtype.kind not in "iuf":
                raise ParameterError(f"profile: the {label} column{where} must hold numbers, got {np.asarray(values).dtype} values")
        t = np.asarray(self.time, dtype=float).ravel()
        w = np.asarray(self.speed_values, dtype=float).ravel()
        if t.size != w.size or t.size < 2:
            raise ParameterError(f"profile: need at least two (time, speed) rows{where}, got {min(t.size, w.size)}")
        if not np.all(np.isfinite(t)):
            raise ParameterError(f"profile: a time{where} is not a finite number (row {int(np.argmin(np.isfinite(t))) + 1})")
        bad = ~(np.isfinite(w) & (w > 0))
        if bad.any():
            i = int(np.argmax(bad))
            raise ParameterError(f"profile: speed {_num(w[i])} at row {i + 1}{where} is not a finite speed > 0 rad/s")
        odd = (w < sys.float_info.min) | (w > MAX_SPEED)
        if odd.any():
            i = int(np.argmax(odd))
            raise ParameterError(f"profile: speed {_num(w[i])} at row {i + 1}{where} is no shaft speed "
                                 f"(give {sys.float_info.min:.3g} to {MAX_SPEED:g} rad/s)")
        dt = np.diff(t)
        if np.any(dt <= 0):
            i = int(np.argmax(dt <= 0))
            raise ParameterError(f"profile: time must increase strictly{where}; row {i + 2} ({t[i + 1]:g} s) does not follow row {i + 1} ({t[i]:g} s)")
        _check_direction(float(w[0]), float(w[-1]), self.direction_asked)
        dw = np.diff(w)
        up = w[-1] > w[0]
        wrong = dw < 0 if up else dw > 0
        if wrong.any():
            i = int(np.argmax(wrong))
            verb = "falls" if up else "rises"
            raise ParameterError(f"profile: the speed {verb} from {w[i]:g} to {w[i + 1]:g} rad/s at rows {i + 1}-{i + 2}{where}; "
                                 f"a {'run-up' if up else 'coast-down'} must not reverse (split it into two runs)")
        t = t - t[0]
        with np.errstate(all="ignore"):
            steep = np.abs(dw / np.diff(t)) / np.minimum(w[:-1], w[1:]) ** 2
        bad = ~(steep <= MAX_RELATIVE_ACCELERATION)  # NaN and inf too: a time step so short that the slope overflows
        if bad.any():
            i = int(np.argmax(bad))
            raise ParameterError(f"profile: the speed changes from {w[i]:g} to {w[i + 1]:g} rad/s within {t[i + 1] - t[i]:.3g} s "
                                 f"at rows {i + 1}-{i + 2}{where}, by more than {MAX_RELATIVE_ACCELERATION:g} of itself per radian "
                                 "of the shaft's turn: a jump, not a run-up; spread the change over more time")
        turns = float(t[-1]) * float(w.min()) / (2 * math.pi)  # at least this many revolutions
        if not turns <= MAX_REVOLUTIONS:
            raise ParameterError(f"profile: {t[-1]:.3g} s at {w.min():g} rad/s or more is over {turns:.3g} revolutions{where}, "
                                 f"more than any run (at most {MAX_REVOLUTIONS:.0e}); check the times (s)")
        object.__setattr__(self, "time", t)
        object.__setattr__(self, "speed_values", w)
        try:
            with np.errstate(all="ignore"):
                pchip = PchipInterpolator(t, w, extrapolate=False)
        except ValueError:  # its slopes overflow: times near the largest float
            raise ParameterError(f"profile: the times{where} are too large to interpolate (up to {t[-1]:.3g} s); check the times (s)") from None
        object.__setattr__(self, "_pchip", pchip)
        self._check_derived("profile", f"check the times (s) and speeds (rad/s){where}")

    @classmethod
    def from_csv(cls, path: str | os.PathLike, direction: str | None = None) -> Table:
        """Read a CSV with a header naming columns ``time`` and ``speed`` (other columns ignored)."""
        name = os.fspath(path)
        try:
            with open(name, newline="") as fh:
                rows = list(csv.DictReader(fh))
        except OSError as exc:
            raise ParameterError(f"profile: cannot read {name!r} ({exc.strerror or exc})") from None
        if not rows or not {"time", "speed"} <= {k.strip().lower() for k in rows[0] if k}:
            raise ParameterError(f"profile: {name!r} needs a header with columns 'time' [s] and 'speed' [rad/s]")
        key = {k.strip().lower(): k for k in rows[0] if k}
        t, w = [], []
        for i, row in enumerate(rows, start=2):
            for col, out in (("time", t), ("speed", w)):
                raw = (row.get(key[col]) or "").strip()
                try:
                    out.append(float(raw))
                except ValueError:
                    raise ParameterError(f"profile: {col} {raw!r} on line {i} of {name!r} is not a number") from None
        return cls(np.array(t), np.array(w), direction_asked=direction, source=repr(name))

    @property
    def start(self) -> float:  # type: ignore[override]
        return float(self.speed_values[0])

    @property
    def end(self) -> float:  # type: ignore[override]
        return float(self.speed_values[-1])

    @property
    def duration(self) -> float:  # type: ignore[override]
        return float(self.time[-1])

    def speed(self, t):
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration)
        return self._pchip(t)

    def acceleration(self, t):
        t = np.asarray(t, dtype=float)
        d = self._pchip.derivative()(np.clip(t, 0.0, self.duration))
        return np.where(t >= self.duration, 0.0, d)

    def angle(self, t):
        t = np.asarray(t, dtype=float)
        tc = np.clip(t, 0.0, self.duration)
        return self._pchip.antiderivative()(tc) + self.end * (t - tc)

    def max_relative_acceleration(self) -> float:
        # On 8 points per segment, ends included: the derivative is a quadratic per segment, so this
        # finds its size to well within the margin of MAX_RELATIVE_ACCELERATION.
        u = np.linspace(0.0, 1.0, 8)
        tt = (self.time[:-1, None] + np.diff(self.time)[:, None] * u[None, :]).ravel()
        with np.errstate(all="ignore"):
            ratio = np.abs(self._pchip.derivative()(tt)) / self._pchip(tt) ** 2
        return float(np.max(ratio)) if np.all(np.isfinite(ratio)) else math.inf

    def block(self) -> np.ndarray:
        c = self._pchip.c  # (4, m): highest power first, in (t - t_i)
        m = c.shape[1]
        head, lay = self._header()
        b = np.concatenate([head, self.time, c.T.ravel()])
        for slot, v in ((lay.R_KIND, lay.PROFILE_TABLE), (lay.R_NSEG, m), (lay.R_W0, self.start), (lay.R_W1, self.end), (lay.R_TEND, self.duration)):
            b[_slot(lay, slot)] = v
        return b

    def reverse(self) -> Table:
        """The table played backwards in time: ``Omega'(t) = Omega(T - t)``."""
        return Table(self.duration - self.time[::-1], self.speed_values[::-1], source=f"{self.source} reversed")

    def describe(self) -> dict[str, Any]:
        return {**super().describe(), "points": int(self.time.size), "source": self.source}
