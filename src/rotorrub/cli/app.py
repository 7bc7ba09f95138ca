"""What every command shares: the click group, one-line errors, parameter and solver options.

Every usage or parameter error is one line on stderr and exit code 2.
"""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import click
import numpy as np

from ..dynamics.integrate.solvers import SOLVERS  # the solver objects only (import-cheap)

from ..rotor.models.model import rotor_model
from ..rotor.params import ParameterError, Params, is_preset_name, load_params, parse_assignments, preset_names


# Exit codes of a run that completed (its JSON is still printed). 2 is bad input
# (UserError), 130 an interrupt. See EXIT_CODES_HELP, repeated in each command's epilog.
EXIT_OK = 0
EXIT_PHYSICAL = 3  # the rotor failed: bearing-failure at a trusted tolerance
EXIT_NUMERICAL = 4  # the integrator failed (step-underflow, max-steps, blow-up), or a bearing failure at a loose tolerance
EXIT_UNSETTLED = 5  # status ok, but the sampled window had not settled (a transient is still decaying)
EXIT_CODES_HELP = ("Exit codes: 0 ok; 2 bad input (nothing run); 3 physical failure (bearing-failure); "
                   "4 numerical failure (step-underflow, max-steps, blow-up, or a bearing failure at rtol > 1e-5: "
                   "possibly numerical); 5 ok but not settled (simulate only); 130 interrupted. "
                   "With --json the summary is printed whatever the code.")

SWEEP_EXIT_HELP = ("Exit codes: 0 the sweep completed, whatever its points' status (a failed point is a result: "
                   "counted per status in the summary, bifurcation --json `status_counts`, and kept in the store's "
                   "`status`; bearing-failure is physical, step-underflow, max-steps and blow-up numerical); "
                   "2 bad input (nothing run); 130 interrupted (finished blocks kept, --resume continues).")


def run_exit_code(failure_kind: str | None, settled: bool | None = True) -> int:
    """The exit code of one completed run from its ``failure_kind`` and ``settled`` flag (codes above).

    ``settled`` False is "not settled" for a simulation and "not converged"
    for an orbit: both exit 5. A command over many points or starts exits 0
    once complete (:func:`finish` with ``code=EXIT_OK``): its output records
    each point's status.
    """
    if failure_kind == "physical":
        return EXIT_PHYSICAL
    if failure_kind is not None:
        return EXIT_NUMERICAL
    return EXIT_UNSETTLED if settled is False else EXIT_OK


@dataclass
class Invocation:
    """The command being run: whether it prints JSON, and what it has finished so far.

    What a command records in :attr:`done` (blocks stored, speeds finished,
    the store it writes) is the JSON object printed when it is interrupted,
    with ``"status": "interrupted"``: ``--json`` prints exactly one object in
    every case.
    """

    command: str | None = None
    as_json: bool = False
    done: dict = field(default_factory=dict)  # values or callables (read when the interrupt comes)
    printed: bool = False

    def reset(self) -> None:
        self.command, self.as_json, self.done, self.printed = None, False, {}, False


INVOCATION = Invocation()


def emit_json(doc: dict) -> None:
    """Print the command's one JSON object on stdout (NaN and infinity are not JSON: refused)."""
    click.echo(json.dumps(doc, allow_nan=False))
    INVOCATION.printed = True


def finish(summary: dict, code: int = EXIT_OK, *, text: Callable[[], None] | None = None) -> None:
    """End a command that ran: its JSON object (``--json``) or its text, then its exit code.

    ``code``: :func:`run_exit_code` of a single run, ``EXIT_OK`` for a
    command over many points. ``text``: a function printing the plain
    summary (called without ``--json``).
    """
    if INVOCATION.as_json:
        emit_json(summary)
    elif text is not None:
        text()
    click.get_current_context().exit(code)


def report_interrupt(code: int) -> None:
    """Say that the command was interrupted: one line on stderr and, with ``--json``, its one object."""
    if INVOCATION.as_json and not INVOCATION.printed:
        done = {}
        for key, value in INVOCATION.done.items():
            try:  # a callable reads what is finished now (a store's finished points)
                done[key] = value() if callable(value) else value
            except Exception:  # noqa: BLE001 - a half-written store: what it holds is unknown
                done[key] = None
        emit_json({"command": INVOCATION.command, "status": "interrupted", "exit_code": code, **done})


def _remember_json(ctx: click.Context, param: click.Parameter, value: bool) -> bool:
    INVOCATION.command = ctx.command.name
    INVOCATION.as_json = bool(value)
    return value


def json_option(help: str = "Print one JSON object on stdout (also when interrupted: its \"status\" is \"interrupted\").") -> object:
    """``--json``: the command prints exactly one object on stdout, whatever happens after parsing."""
    return click.option("--json", "as_json", is_flag=True, is_eager=True, callback=_remember_json, help=help)


class UserError(click.ClickException):
    exit_code = 2


def fail(message: str) -> None:
    raise UserError(message)


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised by the entry point's handler: handled like Ctrl-C, exit code 128 + 15."""

    exit_code = 143


@contextmanager
def one_line_errors(interrupted_hint: str = "") -> Iterator[None]:
    """Bad input or an unwritable output -> one line and exit 2; Ctrl-C -> one line (with
    ``interrupted_hint``) and exit 130; SIGTERM the same with exit 143."""
    from ..files.outputs import OutputError

    try:
        yield
    except (ParameterError, OutputError) as exc:
        fail(str(exc))
    except KeyboardInterrupt as exc:
        code = Terminated.exit_code if isinstance(exc, Terminated) else 130
        report_interrupt(code)
        click.echo(f"rotorrub: {'terminated' if code != 130 else 'interrupted'}{interrupted_hint}", err=True)
        raise SystemExit(code) from None


def load_kernels():
    """Import the compiled layers, telling the user when the compiler is running.

    numba caches compiled kernels on disk: only the first run compiles
    (tens of seconds); later runs load them in about a second.
    """
    done = threading.Event()

    def note() -> None:
        if not done.wait(2.0):
            click.echo("rotorrub: compiling numerical kernels (first run only; they are cached for later runs) ...", err=True)

    start = time.perf_counter()
    watcher = threading.Thread(target=note, daemon=True)
    watcher.start()
    from ..rotor.simulation import simulate as run_simulation  # triggers compilation or cache load

    done.set()
    elapsed = time.perf_counter() - start
    if elapsed > 2.0:
        click.echo(f"rotorrub: kernels ready after {elapsed:.0f} s", err=True)
    return run_simulation


# The one place where the library's field names are spelled as options (a spec's field, or its first
# word: "grid x1: ..." is "--grid x1: ...").
OPTION_NAMES = {
    "speed": "--speed", "transient": "--transient", "max_transient": "--max-transient", "periods": "--periods",
    "samples_per_period": "--samples-per-period", "n_exponents": "--exponents", "estimator": "--estimator",
    "initial state": "--initial", "continuation": "--follow", "block": "--block",
    "lyapunov_periods": "--lyapunov-periods", "workers": "--workers",
    # orbits (floquet, continue)
    "n": "--n", "tol": "--tol", "max_iter": "--max-iter", "param": "--param", "start": "--from", "to": "--to",
    "step": "--step", "max_points": "--max-points", "max_period": "--max-period", "param2": "--param2",
    "start2": "--from2", "to2": "--to2",
    # basins
    "grid": "--grid", "box": "--box", "samples": "--samples", "seed": "--seed", "initial": "--initial", "eps": "--eps",
    "speeds": "--speeds", "stability": "--stability", "stability_size": "--stability-size", "store": "--store",
    "resume": "--resume", "width": "--width", "batch": "--batch",
    # linear (campbell, response)
    "operating": "--operating",
    # runup
    "from": "--from", "rate": "--rate", "tau": "--tau", "profile": "--profile", "duration": "--profile",
    "samples_per_revolution": "--samples-per-rev",
}


def as_option(exc: Exception, options: dict[str, str] | None = None) -> str:
    """An error from a spec or settings object, its leading field name spelled as the option that sets it.

    ``options`` adds or overrides names for one command (e.g. calibrate's).
    """
    names = OPTION_NAMES if options is None else {**OPTION_NAMES, **options}
    head, sep, rest = str(exc).partition(": ")
    if sep and head in names:
        return f"{names[head]}: {rest}"
    first, space, detail = head.partition(" ")
    if sep and space and first in names and not first.startswith("-"):
        return f"{names[first]} {detail}: {rest}"
    return str(exc)


def build_spec(spec_type, options: dict[str, str] | None = None, **fields):
    """``spec_type(**fields)``, or exit 2 with its error spelled in option names (no kernel is loaded)."""
    try:
        return spec_type(**fields)
    except ParameterError as exc:
        fail(as_option(exc, options))


def params_from_options(preset: str | None, params_file: str | None, sets: tuple[str, ...]):
    """The run's :class:`~rotorrub.rotor.params.Params` from ``--preset`` / ``--params`` / ``--set`` (exit 2 on bad input).

    ``--preset`` takes only the packaged presets (a file of that name in the
    current folder cannot stand in for one); ``--params`` is always a file,
    whatever its name. A ``--set`` key given twice, or one the chosen models
    ignore (``ks`` with a rigid stator), is refused.
    """
    if preset and params_file:
        fail("give either --preset or --params, not both")
    if (machine := fe_source(preset, params_file)) is not None:
        refuse_machine(machine)
    try:
        overrides = parse_assignments(sets)
    except ParameterError as exc:
        fail(str(exc))
    if params_file is not None:
        if not params_file.strip():
            fail("--params: give the path of a .toml parameter file")
        if params_file in preset_names() and not Path(params_file).is_file():
            fail(f"--params: {params_file} is a preset: use --preset {params_file} (--params takes a .toml file)")
        if not Path(params_file).expanduser().exists():
            # The library's message offers a preset name too; --params takes only files.
            fail(f"--params: parameter file {params_file!r} not found; give an existing .toml path "
                 "(a packaged preset: --preset NAME)")
        source: str | Path = Path(params_file)
    else:
        source = preset or "paper-rigid"
        if not is_preset_name(source):
            fail(f"--preset: {source!r} is a file path, not a preset name; give files with --params {source}")
        if source not in preset_names():
            fail(f"--preset: unknown preset {source!r}; available presets: {', '.join(preset_names())} "
                 "(a file of your own: --params FILE.toml)")
    try:
        return load_params(source, overrides)
    except ParameterError as exc:
        msg = str(exc)
        head = msg.partition(":")[0]
        if head in overrides:
            fail(f"--set {msg}")
        if params_file is not None and params_file not in msg:
            fail(f"--params {params_file}: {msg}")
        fail(msg)


def fe_source(preset: str | None, params_file: str | None):
    """The finite-element machine or rotor named by --preset / --params (a preset name or a Path), or None (the Jeffcott rotor)."""
    if preset and params_file:
        return None  # params_from_options says "give either"
    from ..rotor.fe.files import is_fe_source, preset_names as fe_preset_names

    if preset is not None and preset in fe_preset_names():
        return preset
    if params_file is not None and params_file.strip() and Path(params_file).expanduser().is_file() and is_fe_source(Path(params_file)):
        return Path(params_file)
    return None


FE_COMMANDS = ("simulate", "lyapunov", "floquet", "continue", "bifurcation", "classify", "design", "basins", "campbell",
               "response", "runup")  # those that take finite-element rotors


def refuse_machine(source) -> None:
    """Exit 2 with one line: this command runs on the Jeffcott rotor only, so far (FE_COMMANDS: those that take a machine)."""
    try:
        command = click.get_current_context().info_name
    except RuntimeError:  # not inside a command (a library caller): the loader's own message follows
        return
    fail(f"{command}: {source} is a finite-element rotor or machine; this command takes the Jeffcott rotor only so "
         f"far (finite-element machines run in {', '.join(FE_COMMANDS)})")


def model_from_options(preset: str | None, params_file: str | None, sets: tuple[str, ...]):
    """What a nonlinear command that takes finite-element machines runs on: a
    :class:`~rotorrub.rotor.fe.machine.Machine` for a machine, rotor or ROSS file (or an ``fe-`` preset), else
    :func:`params_from_options`' Parameters (exit 2 on bad input, one line naming the field)."""
    source = fe_source(preset, params_file)
    if source is None:
        return params_from_options(preset, params_file, sets)
    from ..rotor.fe.files import load_machine

    return load_fe(load_machine, source, params_file, sets, example="rub.0.friction=0.2")


def load_fe(loader, source, params_file: str | None, sets: tuple[str, ...], *, example: str):
    """``loader(source, overrides)`` (a finite-element rotor or machine), or exit 2 with its error as one line that
    names the --set or --params it came from."""
    try:
        overrides = parse_assignments(sets, example=example)
    except ParameterError as exc:
        fail(str(exc))
    try:
        return loader(source, overrides)
    except ParameterError as exc:
        msg = str(exc)
        if msg.partition(":")[0] in overrides:
            fail(f"--set {msg}")
        if params_file is not None and params_file not in msg:
            fail(f"--params {params_file}: {msg}")
        fail(msg)


def param_options(f):
    f = click.option("--set", "sets", multiple=True, metavar="KEY=VALUE", help="Override a parameter (SI units), repeatable: --set ks=7.5e10")(f)
    f = click.option("--params", "params_file", metavar="FILE.toml", help="A TOML parameter file instead of a preset.")(f)
    f = click.option("--preset", metavar="NAME", help="A packaged preset (see `rotorrub presets`); default paper-rigid.")(f)
    return f


def solver_options(rtol: float, atol: float):
    def add(f):
        f = click.option("--rk4-steps", type=int, default=400, show_default=True, help="Steps per revolution for --method rk4.")(f)
        f = click.option("--atol", type=float, default=atol, show_default=True, help="Absolute tolerance on the dimensionless state.")(f)
        f = click.option("--rtol", type=float, default=rtol, show_default=True, help="Relative tolerance (adaptive methods).")(f)
        f = click.option("--method", type=click.Choice(list(SOLVERS)), default="auto", show_default=True, help="Integration method.")(f)
        return f

    return add


def solver_from_options(method: str, rtol: float, atol: float, rk4_steps: int):
    from ..dynamics.integrate import RK4, make_solver  # the solver objects, not the compiled loop

    try:
        fixed = RK4(steps_per_period=rk4_steps)  # checked with any method: a bad value is never silently unused
        return fixed if method == "rk4" else make_solver(method, rtol=rtol, atol=atol)
    except ValueError as exc:
        fail(f"--method/--rtol/--atol/--rk4-steps: {exc}")


def check_scaling(params, speed: float) -> None:
    """--speed: the dimensionless equations (divided by m speed^2 h) must exist in floating point (before the kernels load)."""
    from ..rotor.params.nondim import coefficients

    if not isinstance(params, Params):  # a machine: its matrices scale as 1/speed^2, only the speed's own rule applies
        from ..rotor.params.schema import check_speed

        try:
            check_speed(speed)
        except ParameterError as exc:
            fail(as_option(exc))
        return
    try:
        coefficients(params, speed)
    except ParameterError as exc:
        fail(as_option(exc))


def check_workers_option(workers: int | None) -> None:
    """--workers: None (all cores) or a number of processes this machine can run (exit 2 otherwise)."""
    if workers is None:
        return
    from ..sweeps.executors import check_workers

    try:
        check_workers(workers)
    except ParameterError as exc:
        fail(as_option(exc))


def yes_option(f):
    return click.option("--yes", is_flag=True, help="Start even when the estimate exceeds this machine's memory or a day of its cores.")(f)


def check_budget(estimate, options: str, yes: bool, time_limited: bool = True, announce: bool = True) -> None:
    """Refuse (one line, exit 2) a run beyond the machine, unless --yes; announce a long one on stderr
    (``announce=False``: the caller calls :func:`announce_long` once its other checks have passed)."""
    from ..rotor.budget import refusal

    why = None if yes or estimate is None else refusal(estimate, options, time_limited)
    if why:
        fail(why)
    if announce:
        announce_long(estimate)


def announce_long(estimate) -> None:
    """Say on stderr what a run of more than a minute will take (nothing for a shorter one)."""
    from ..rotor.budget import announcement

    note = None if estimate is None else announcement(estimate)
    if note:
        click.echo(note, err=True)


def check_folder(label: str, path) -> None:
    """An output file path: its folder exists and is writable, it is not a folder (checked before computing)."""
    from ..files.outputs import OutputError, check_writable

    if path:
        try:
            check_writable(path, label)
        except OutputError as exc:
            fail(str(exc))


def check_figure(label: str, path) -> None:
    """A figure path: its folder exists, it has a suffix rotorrub can mark (checked before computing).

    A device (``/dev/null``) needs no suffix: it is written in place, as PNG.
    """
    check_folder(label, path)
    if not path:
        return
    from ..files.outputs import FIGURE_FORMATS, is_regular_or_absent

    if not is_regular_or_absent(path):
        return
    suffix = Path(path).suffix.lower().lstrip(".")
    if not suffix:
        # matplotlib would silently write PATH.png while the command printed PATH: refuse instead.
        fail(f"{label}: {str(path)!r} has no suffix, so its format is unknown; give one, e.g. {Path(path).name}.png "
             "(or .pdf, .svg)")
    if suffix not in FIGURE_FORMATS:
        fail(f"{label}: cannot write a .{suffix} figure; use one of {', '.join('.' + f for f in FIGURE_FORMATS)} "
             "(formats that keep rotorrub's mark, so a later run may replace the file)")


def parse_initial_state(items: tuple[str, ...], names: tuple[str, ...], params: Params | None = None) -> np.ndarray:
    """The dimensionless initial state from ``--initial STATE=VALUE`` items (exit 2 on bad input).

    Lengths in units of h, derivatives d/dtau, every other entry 0. A state
    given twice is refused; with ``params``, so is a journal entry of a
    pinned journal (``bearing = rigid``, it would be ignored) and a journal
    outside the clearance (``hypot(x2, y2) >= max_eccentricity c / h``).
    Checked here, before the kernels load.
    """
    y0 = np.zeros(len(names)) if params is None else rotor_model(params).default_state()
    try:
        values = parse_assignments(items, option="--initial", example="x1=0.5")
    except ParameterError as exc:
        fail(str(exc))
    for key, raw in values.items():
        if key not in names:
            fail(f"--initial: unknown state {key!r}; states are {', '.join(names)}")
        try:
            y0[names.index(key)] = float(raw)
        except ValueError:
            fail(f"--initial {key}: {raw!r} is not a number")
        if not np.isfinite(y0[names.index(key)]):
            fail(f"--initial {key}: must be finite")
    if params is not None:
        model = rotor_model(params)
        held = {model.states[i] for i in model.pinned(getattr(params, "bearing", ""))}
        pinned = [k for k in values if k in held and y0[names.index(k)] != 0.0]
        if pinned:
            fail(f"--initial {pinned[0]}: the journal is pinned at the bearing centre with bearing = rigid, so it "
                 "would be ignored; drop it or --set bearing=oil-film")
        try:
            model.check_journal_start(params, y0, label="--initial")
        except ParameterError as exc:
            fail(str(exc))
    return y0


def fmt_num(v, unit: str = "") -> str:
    return "n/a" if v is None else f"{v:.4g}" + (f" {unit}" if unit else "")


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="rotorrub")
def cli() -> None:
    """Nonlinear dynamics of a rub-impact rotor-disk-bearing system."""
