"""The bad-input matrix: every command, every refused input -> one line naming the option and the fix, exit 2.

Run in-process through the console entry point (``rotorrub.cli.main.main``,
which returns the exit code), so each row costs milliseconds: every one of
these is refused while the options are checked, before any run starts.
Grow the table with every new command and every new refusal.

Each row: (argv, substring of the error line). The substring is the option
or field the message must name together with (part of) the fix, so a row
fails if the message stops saying what to change.
"""

from __future__ import annotations

import json
import sys

import pytest

from rotorrub.cli.main import main

PRESETS_HINT = "available presets: paper-rigid"

# Files the rows refer to, created in the test's working folder (see `workdir`).
FILES = {
    "bad.toml": "m1 = = 3\n",
    "quoted.toml": 'extends = "paper-rigid"\nm1 = "32"\n',
    "dangling.toml": 'extends = "gone.toml"\n',
    "typo.toml": 'extends = "paper-rigid"\nmass = 3.0\n',
    "partial.toml": "m1 = 3.0\n",
    "cycle.toml": 'extends = "cycle.toml"\n',
    "empty-folder/.keep": "",
    "unit.toml": 'extends = "paper-rigid"\nm1 = "32 kg"\n',
    "tiny-h.toml": 'extends = "paper-rigid"\nh = 1e-320\n',
}

# Non-root: /proc is not writable by its mode; root: by its mode it is, and only a real write tells.
PROC = "folder '/proc' is not writable"

SIM = ["simulate", "--speed", "300"]
BIF = ["bifurcation", "--speeds", "300:320:10"]
CLS = ["classify", "--speeds", "300:320:10"]
DES = ["design", "--speeds", "300:320:10", "--values", "1e6:1e8", "--num", "2"]

MATRIX = [
    # ---- simulate: speed, run lengths, solver ---------------------------------------------
    (["simulate", "--speed", "0"], "--speed: must be a finite number > 0 rad/s"),
    (["simulate", "--speed", "-5"], "--speed: must be a finite number > 0 rad/s"),
    (["simulate", "--speed", "inf"], "--speed: must be a finite number > 0 rad/s"),
    (["simulate", "--speed", "abc"], "Invalid value for '--speed'"),
    (["simulate"], "Missing option '--speed'"),
    ([*SIM, "--periods", "0"], "--periods: must be an integer >= 1"),
    ([*SIM, "--transient", "-1"], "--transient: must be an integer >= 0"),
    ([*SIM, "--samples-per-period", "2"], "--samples-per-period: must be >= 4"),
    ([*SIM, "--rtol", "-1"], "--method/--rtol/--atol/--rk4-steps"),
    ([*SIM, "--method", "rk4", "--rk4-steps", "0"], "--method/--rtol/--atol/--rk4-steps"),
    ([*SIM, "--method", "euler"], "Invalid value for '--method'"),
    ([*SIM, "--coord", "zz"], "--coord: unknown state 'zz'; states are x1"),
    ([*SIM, "--bogus"], "No such option '--bogus'"),
    # ---- parameters: values (field names in full, with the rule) -----------------------------
    ([*SIM, "--set", "m1=-1"], "--set m1: must be > 0 (disk mass [kg])"),
    ([*SIM, "--set", "h=0"], "--set h: must be > 0 (radial rub clearance between disk and stator [m])"),
    ([*SIM, "--set", "c=0"], "--set c: must be > 0 (journal bearing radial clearance [m])"),
    ([*SIM, "--set", "k=-1"], "--set k: must be > 0 (shaft stiffness [N/m])"),
    ([*SIM, "--set", "c2=-3"], "--set c2: must be >= 0 (journal viscous damping [N s/m]), got -3.0; use 0 to switch it off"),
    ([*SIM, "--set", "f=-0.2"], "--set f: must be >= 0 (Coulomb friction coefficient"),
    ([*SIM, "--set", "k=soft"], "--set k: 'soft' is not a number; give an SI float"),
    ([*SIM, "--set", "m1=nan"], "--set m1: must be a finite number"),
    ([*SIM, "--set", "max_eccentricity=1"], "--set max_eccentricity: must lie strictly between 0 and 1"),
    ([*SIM, "--set", "stator=floppy"], "--set stator: must be one of 'rigid', 'dynamic'"),
    ([*SIM, "--set", "foo=1"], "unknown parameter 'foo'; known keys: m1"),
    ([*SIM, "--set", "ks"], "--set 'ks': expected KEY=VALUE, e.g. --set ks=7.5e10"),
    ([*SIM, "--set", "m1=30", "--set", "m1=40"], "--set m1: given twice ('30' and '40'); give each key once"),
    ([*SIM, "--set", "ks=1"], "--set ks: unused with stator = rigid, so setting it changes nothing; set stator = dynamic"),
    ([*SIM, "--set", "bearing=rigid", "--set", "mu=0.02"], "--set mu: unused with bearing = rigid"),
    # ---- parameters: where they come from ---------------------------------------------------
    ([*SIM, "--preset", "nope"], f"--preset: unknown preset 'nope'; {PRESETS_HINT}"),
    ([*SIM, "--preset", "mine.toml"], "--preset: 'mine.toml' is a file path, not a preset name; give files with --params"),
    ([*SIM, "--preset", "./paper-rigid"], "give files with --params ./paper-rigid"),
    ([*SIM, "--preset", "paper-rigid", "--params", "bad.toml"], "give either --preset or --params, not both"),
    ([*SIM, "--params", "missing.toml"], "parameter file 'missing.toml' not found"),
    ([*SIM, "--params", "empty-folder"], "is a folder; give a .toml file"),
    ([*SIM, "--params", ""], "--params: give the path of a .toml parameter file"),
    ([*SIM, "--params", "bad.toml"], "bad.toml: malformed TOML"),
    ([*SIM, "--params", "quoted.toml"], "quoted.toml: m1 = '32' is a string; write the number without quotes"),
    ([*SIM, "--params", "dangling.toml"], "dangling.toml: extends = 'gone.toml': file"),
    ([*SIM, "--params", "typo.toml"], "typo.toml: unknown parameter 'mass'"),
    ([*SIM, "--params", "partial.toml"], "partial.toml: missing parameter(s) m2"),
    ([*SIM, "--params", "cycle.toml"], "(a cycle)"),
    # ---- initial state -----------------------------------------------------------------------
    ([*SIM, "--initial", "zz=1"], "--initial: unknown state 'zz'; states are x1"),
    ([*SIM, "--initial", "x1=abc"], "--initial x1: 'abc' is not a number"),
    ([*SIM, "--initial", "x1=inf"], "--initial x1: must be finite"),
    ([*SIM, "--initial", "x1=0.1", "--initial", "x1=0.2"], "--initial x1: given twice"),
    ([*SIM, "--initial", "x2=5"], "--initial: the journal (x2, y2) starts outside the bearing clearance"),
    ([*SIM, "--initial", "x2=0.8", "--initial", "y2=0.8"], "must be < max_eccentricity c/h = 0.999 h"),
    ([*SIM, "--set", "bearing=rigid", "--initial", "y2=0.1"], "--initial y2: the journal is pinned"),
    # ---- outputs -------------------------------------------------------------------------------
    ([*SIM, "--out", "figure"], "--out: 'figure' has no suffix, so its format is unknown; give one, e.g. figure.png"),
    ([*SIM, "--out", "fig.xyz"], "--out: cannot write a .xyz figure; use one of"),
    ([*SIM, "--out", "no/such/dir/fig.png"], "--out: folder"),
    ([*SIM, "--data", "no/such/dir/run.nc"], "--data: folder"),
    # ---- lyapunov ------------------------------------------------------------------------------
    (["lyapunov", "--speed", "0"], "--speed: must be a finite number > 0"),
    (["lyapunov", "--speed", "361", "--periods", "10"], "--periods: must be >= 20 revolutions (the uncertainty needs batches)"),
    (["lyapunov", "--speed", "361", "--exponents", "0"], "--exponents: must be an integer >= 1"),
    (["lyapunov", "--speed", "361", "--exponents", "9"], "--exponents: must lie in 1..8"),
    (["lyapunov", "--speed", "361", "--estimator", "benettin", "--exponents", "2"], "--exponents: the two-trajectory (benettin) estimator gives only the largest; use the tangent estimator"),
    (["lyapunov", "--speed", "361", "--rtol", "0"], "--rtol:"),
    (["lyapunov", "--speed", "361", "--out", "mle"], "--out: 'mle' has no suffix"),
    (["lyapunov", "--speed", "361", "--set", "cs=1"], "--set cs: unused with stator = rigid"),
    (["lyapunov", "--speed", "361", "--preset", "paper-rigid.toml"], "--preset: 'paper-rigid.toml' is a file path"),
    # ---- bifurcation -----------------------------------------------------------------------------
    (["bifurcation"], "nothing to sweep: give --speeds START:STOP:STEP or --param KEY"),
    (["bifurcation", "--speeds", "300:200:10"], "--speeds: the range runs backwards (300 > 200); give START <= STOP"),
    (["bifurcation", "--speeds", "300:400:0"], "--speeds: STEP must be > 0"),
    (["bifurcation", "--speeds", "300:400"], "--speeds: expected START:STOP:STEP"),
    ([*BIF, "--param", "ks", "--values", "1e6:1e8", "--num", "3"], "give either --speeds or --param/--values, not both"),
    ([*BIF, "--values2", "1e6:1e8"], "--values2: given without --param2, so it would be ignored; add --param2 KEY"),
    ([*BIF, "--num2", "40"], "--num2: given without --param2"),
    ([*BIF, "--log2"], "--log2: given without --param2"),
    ([*BIF, "--num", "4"], "--num: given without --param"),
    ([*BIF, "--param2", "ks"], "--param2: give the values with --values2 START:STOP --num2 N"),
    (["bifurcation", "--param", "ks", "--values", "1e6:1e8", "--speed", "300"], "--values: give the number of points with --num N"),
    ([*BIF, "--transient", "abc"], "--transient: give a number of revolutions or 'auto'"),
    ([*BIF, "--transient", "-3"], "--transient: must be >= 0"),
    ([*BIF, "--max-transient", "-1"], "--max-transient: must be >= 0"),
    ([*BIF, "--periods", "0"], "--periods: must be >= 1"),
    ([*BIF, "--resume"], "--resume needs --store"),
    ([*BIF, "--store", "s.zarr", "--resume", "--overwrite"], "give --resume or --overwrite, not both"),
    ([*BIF, "--scheduler", "tcp://x:1", "--dask", "local"], "give --scheduler or --dask local, not both"),
    ([*BIF, "--workers", "0"], "--workers: must be an integer >= 1"),
    ([*BIF, "--out", "bif"], "--out: 'bif' has no suffix"),
    ([*BIF, "--amplitude", "amp.xyz"], "--amplitude: cannot write a .xyz figure"),
    ([*BIF, "--param2", "ks", "--values2", "1e6:1e8", "--num2", "3", "--amplitude", "a.png", "--preset", "paper-stator"], "--amplitude: a response-amplitude figure needs a one-parameter sweep"),
    ([*BIF, "--coord", "xs"], "--coord: unknown state 'xs'"),
    ([*BIF, "--settle-tol", "-1"], "--settle-tol:"),
    ([*BIF, "--set", "m2=0"], "--set m2: must be > 0 (lumped journal (bearing) mass [kg])"),
    ([*BIF, "--preset", "nope"], "--preset: unknown preset 'nope'"),
    (["bifurcation", "--preset", "fe-paper-rigid", "--param", "rub.0.clearance", "--values", "-1e-4:1e-4", "--num", "3",
      "--speed", "300"], "--values rub.0.clearance: must be > 0, got -0.0001"),
    (["bifurcation", "--preset", "fe-paper-rigid", "--param", "rub.0.friction", "--values", "0.1:0.2", "--num", "2",
      "--speed", "300", "--param2", "bearing.9.kxx", "--values2", "1e6:1e7", "--num2", "2"],
     "--param2: bearing.9.kxx: the rotor has 3 bearings"),
    (["bifurcation", "--preset", "fe-two-disk-rub", "--param", "cutoff", "--values", "3000:10000", "--num", "3", "--speed",
      "100"], "--values cutoff = 3000: the machine has 28 states there, not its 36"),
    (["bifurcation", "--preset", "paper-rigid", "--param", "rub.0.friction", "--values", "0.1:0.2", "--num", "2",
      "--speed", "300"], "--param: 'rub.0.friction' is a key of a finite-element machine"),
    # ---- classify --------------------------------------------------------------------------------
    ([*CLS, "--lyapunov-periods", "10"], "--lyapunov-periods: must be >= 20 revolutions"),
    ([*CLS, "--param2", "ks", "--values2", "1e6:1e8", "--num2", "3", "--preset", "paper-stator"], "classify needs a one-parameter sweep (no --param2)"),
    ([*CLS, "--num2", "3"], "--num2: given without --param2"),
    (["classify", "--speeds", "1:2:a"], "--speeds: STEP 'a' is not a number"),
    ([*CLS, "--set", "ks=1e8"], "--set ks: unused with stator = rigid"),
    ([*CLS, "--out", "regimes.xyz"], "--out: cannot write a .xyz figure"),
    (["classify", "--preset", "fe-paper-rigid", "--param", "film.0.mu", "--values", "0:1", "--num", "2", "--speed", "300"],
     "--values film.0.mu: must be > 0, got 0.0"),
    # ---- design ------------------------------------------------------------------------------------
    (["design", "--speeds", "300:320:10", "--values", "1e6:1e10"], "--num N"),
    ([*DES, "--lyapunov-periods", "5"], "--lyapunov-periods: must be >= 20 revolutions"),
    ([*DES, "--out", "map"], "--out: 'map' has no suffix"),
    ([*DES, "--workers", "0"], "--workers: must be an integer >= 1"),
    ([*DES, "--set", "h=-1"], "--set h: must be > 0"),
    (["design", "--values", "1e6:1e8", "--num", "2"], "Missing option '--speeds'"),
    ([*DES, "--preset", "fe-paper-rigid"], "--param: preset fe-paper-rigid has a rigid stator at its first rub station"),
    ([*DES, "--preset", "fe-paper-rigid", "--param", "film.0.max_eccentricity"],
     "--values film.0.max_eccentricity: must lie in (0, 1), got 1000000.0"),
    # ---- plot ---------------------------------------------------------------------------------------
    (["plot", "nosuch.zarr", "--out", "x.png"], "store 'nosuch.zarr' does not exist"),
    (["plot", "empty-folder", "--out", "x.png"], "empty-folder: "),
    (["plot", "empty-folder", "--out", "x"], "--out: 'x' has no suffix"),
    (["plot", "empty-folder"], "Missing option '--out'"),
    (["plot", "empty-folder", "--out", "x.png", "--kind", "pie"], "Invalid value for '--kind'"),
    # ---- calibrate ----------------------------------------------------------------------------------
    (["calibrate", "--out", "cal", "--mu", ""], "--mu: give at least one value"),
    (["calibrate", "--out", "cal", "--c", ""], "--c: give at least one value"),
    (["calibrate", "--out", "cal", "--c", "0.05e-3,abc"], "--c '0.05e-3,abc': expected comma-separated numbers"),
    (["calibrate", "--out", "cal", "--top", "0"], "--top"),
    (["calibrate", "--out", "cal", "--workers", "0"], "--workers"),
    (["calibrate"], "Missing option '--out'"),
    # ---- reproduce: each preset must match its role ------------------------------------------------
    (["reproduce", "--out", "rep", "--rigid-preset", "paper-stator"], "--rigid-preset: 'paper-stator' has stator = dynamic, but this role needs stator = rigid"),
    (["reproduce", "--out", "rep", "--stator-preset", "paper-rigid-calibrated"], "--stator-preset: 'paper-rigid-calibrated' has stator = rigid, but this role needs stator = dynamic"),
    (["reproduce", "--out", "rep", "--rigid-preset", "nope"], f"--rigid-preset: unknown preset 'nope'; {PRESETS_HINT}"),
    (["reproduce", "--out", "rep", "--stator-preset", "quoted.toml"], "--stator-preset: quoted.toml: m1 = '32' is a string"),
    (["reproduce"], "Missing option '--out'"),
    # ---- presets, show-preset, the group --------------------------------------------------------------
    (["presets", "extra"], "Got unexpected extra argument (extra)"),
    (["show-preset", "nope"], f"unknown preset 'nope'; {PRESETS_HINT}"),
    (["show-preset"], "Missing argument 'NAME'"),
    # floquet / continue (periodic orbits)
    (["floquet", "--speed", "-5"], "--speed: must be a finite number > 0 rad/s"),
    (["floquet", "--speed", "800", "--n", "0"], "--n: the orbit's period in revolutions must lie in 1..64"),
    (["continue", "--param", "speed", "--from", "500", "--to", "100", "--step", "0"], "--step: must be a finite number > 0"),
    (["continue", "--param", "nope", "--from", "1", "--to", "2"], "--param: unknown parameter 'nope'; use speed or one of"),
    # basins
    (["basins", "--speed", "800", "--grid", "q1=-1:1:5", "--grid", "y1=-1:1:5"], "--grid: unknown state 'q1'; states are x1"),
    (["basins", "--speed", "800", "--grid", "x1=1:-1:5", "--grid", "y1=-1:1:5"], "--grid x1: LO must be < HI"),
    (["basins", "--speed", "800", "--grid", "x1=-1:1:1", "--grid", "y1=-1:1:5"], "--grid x1: N must be >= 2 points"),
    (["basins", "--speeds", "700:800:50", "--samples", "0"], "--samples: must be >= 1 start"),
    # ---- field names of the job specs, spelled as options (cli.app.OPTION_NAMES) -------------------
    (["floquet", "--speed", "800", "--max-iter", "0"], "--max-iter: must be an integer >= 1"),
    (["continue", "--from", "300", "--to", "400", "--max-points", "1"], "--max-points: must be an integer >= 2"),
    (["continue", "--from", "300", "--to", "400", "--param2", "mu", "--to2", "-1"], "--to2: mu: must be"),
    (["basins", "--speed", "800", "--samples", "5", "--eps", "0"], "--eps: must be an integer >= 1"),
    (["basins", "--speed", "800", "--grid", "x1=-1:1:5", "--samples", "5"], "--grid: give either grid (a slice) or samples"),
    (["basins", "--speed", "800", "--grid", "x1=-1:1:5", "--initial", "x1=0.2"], "--initial: x1 is also a grid or box axis"),
    # check (store integrity)
    (["check", "no-such-store.zarr"], "does not exist (give the folder of a sweep store)"),
    (["check"], "Missing argument 'STORE'"),
    # runup
    (["runup", "--from", "100", "--to", "500", "--rate", "0"], "--rate: the magnitude of the angular acceleration, > 0 rad/s^2"),
    (["runup", "--from", "500", "--to", "100", "--rate", "5"], "--to: 100 rad/s is below from = 500 rad/s, which is a coast-down; add --coast-down"),
    (["runup", "--from", "100", "--to", "500", "--profile", "exponential"], "--tau: required with --profile exponential"),
    # campbell / response (linear rotordynamics)
    (["campbell"], "Missing option '--speeds'"),
    (["campbell", "--speeds", "500:100:10"], "--speeds: the range runs backwards (500 > 100); give START <= STOP"),
    (["campbell", "--speeds", "100:500:10", "--set", "m1=-1"], "--set m1: must be > 0 (disk mass [kg])"),
    (["response", "--speeds", "0:500:10"], "--speeds: must be a finite number > 0 rad/s"),
    (["response", "--speeds", "100:500:10", "--operating", "300:200"], "--operating: need 0 < A <= B rad/s"),
    (["nosuch"], "No such command 'nosuch'"),
    # ---- parameters the equations cannot scale, and hints ---------------
    ([*SIM, "--set", "h=1e-320"], "--set h: 1e-320 is a subnormal number (radial rub clearance"),
    ([*SIM, "--set", "em=1e308"], "--set em: 1e+308 m is beyond any machine"),
    ([*SIM, "--params", "tiny-h.toml"], "--params tiny-h.toml: h: 1e-320 is a subnormal number"),
    ([*SIM, "--params", "unit.toml"], "write the number without quotes (m1 = 32.0  # kg)"),
    ([*SIM, "--params", "paper-rigid"], "--params: paper-rigid is a preset: use --preset paper-rigid"),
    ([*SIM, "--params", "paper-rigid-calibrated"], "--params: paper-rigid-calibrated is a preset: use --preset paper-rigid-calibrated"),
    # ---- floquet: budget, outputs, numbers -----------------------------------------------------
    (["floquet", "--speed", "1e308"], "--speed: 1e+308 rad/s is beyond any rotor (at most 1e+06 rad/s)"),
    (["floquet", "--speed", "800", "--tol", "1e308"], "--tol: must be < 1 (a relative tolerance"),
    (["floquet", "--speed", "800", "--tol", "1"], "--tol: must be < 1"),
    (["floquet", "--speed", "800", "--tol", "1e-320"], "--tol: 1e-320 is a subnormal number"),
    (["floquet", "--speed", "800", "--max-iter", "1000000000"], "--n/--max-iter: this run needs 1e+09 revolutions"),
    (["floquet", "--speed", "800", "--out", "/proc/x.png"], f"--out: {PROC}"),
    (["floquet", "--speed", "800", "--data", "/proc/x.nc"], f"--data: {PROC}"),
    (["floquet", "--speed", "361", "--set", "h=1e-320"], "--set h: 1e-320 is a subnormal number"),
    # ---- continue: budget, outputs --------------------------------------------------------------------------
    (["continue", "--from", "300", "--to", "400", "--max-points", "1000000000"], "--max-points/--max-period/--n: this run needs"),
    (["continue", "--from", "300", "--to", "400", "--data", "/proc/b.nc"], f"--data: {PROC}"),
    (["continue", "--from", "300", "--to", "400", "--out", "/proc/b.png"], f"--out: {PROC}"),
    (["continue", "--from", "300", "--to", "400", "--speed", "300", "--param", "c", "--set", "c=1e-320"], "--set c: 1e-320 is a subnormal"),
    # ---- whirl: the speed interval, the bearing, budget, outputs -------------------------------------------------
    (["whirl", "--from", "2500", "--to", "300"], "--to: must be above the start value (got 2500 .. 300 rad/s)"),
    (["whirl", "--from", "300", "--to", "300"], "--to: must differ from the start value"),
    (["whirl", "--from", "0", "--to", "300"], "--from: must be a finite number > 0 rad/s"),
    (["whirl", "--to", "300"], "Missing option '--from'"),
    (["whirl", "--from", "300", "--to", "2500", "--set", "bearing=rigid"], "bearing: a pinned journal (bearing = rigid) has no oil-film instability"),
    (["whirl", "--from", "300", "--to", "2500", "--max-points", "1"], "--max-points: must be an integer >= 2"),
    (["whirl", "--from", "300", "--to", "2500", "--max-points", "1000000000"], "--max-points: this run needs"),
    (["whirl", "--from", "300", "--to", "2500", "--out", "/proc/w.png"], f"--out: {PROC}"),
    (["whirl", "--from", "300", "--to", "2500", "--out", "w"], "--out: 'w' has no suffix"),
    (["whirl", "--from", "300", "--to", "2500", "--n", "2"], "No such option '--n'"),
    # ---- basins: budget, outputs, options that would be ignored --------------------------------------------
    (["basins", "--speed", "800", "--grid", "x1=-2:2:3000", "--grid", "y1=-2:2:3000"], "--grid/--samples/--speeds/--transient/--periods/--lyapunov-periods: this run needs 9000000 points"),
    (["basins", "--speeds", "100:2500:0.001", "--samples", "100"], "pass --yes to run it anyway"),
    (["basins", "--speed", "800", "--grid", "x1=-2:2:100000", "--grid", "y1=-2:2:100000"], "--grid/--samples/--speeds/--transient/--periods/--lyapunov-periods: this run needs 10000000000 points"),
    (["basins", "--speed", "800", "--samples", "1000000000"], "--grid/--samples/--speeds/--transient/--periods/--lyapunov-periods: this run needs 1000000000 points"),
    (["basins", "--speed", "800", "--samples", "1e9"], "Invalid value for '--samples': '1e9' is not a valid integer"),
    (["basins", "--speed", "800", "--samples", "10", "--transient", "1000000000"], "--grid/--samples/--speeds/--transient/--periods/--lyapunov-periods: this run needs 10 points, 1e+10 revolutions"),
    (["basins", "--speed", "800", "--samples", "10", "--branches"], "--branches: follows the period-1 orbit over a speed range; give --speeds"),
    (["basins", "--speed", "800", "--grid", "x1=-1:1:3", "--grid", "y1=-1:1:3", "--grid", "dx1=-1:1:3"], "--grid: a basin image has one or two axes, got 3"),
    (["basins", "--speed", "800", "--samples", "10", "--out", "/proc/x.png"], f"--out: {PROC}"),
    (["basins", "--speeds", "700:800:50", "--samples", "10", "--set", "h=1e-320"], "--set h: 1e-320 is a subnormal"),
    # ---- basins: starts drawn to a width -------------------------------------------------
    (["basins", "--speed", "800", "--samples", "10", "--width", "1"], "--width: must be < 1 (the full width of a 95 % interval"),
    (["basins", "--speed", "800", "--samples", "10", "--width", "0"], "--width: must be a finite number > 0"),
    (["basins", "--speed", "800", "--samples", "10", "--batch", "0"], "--batch: must be an integer >= 1"),
    (["basins", "--speed", "800", "--samples", "10", "--fixed", "--width", "0.1"], "--width: --fixed draws exactly --samples starts"),
    (["basins", "--speed", "800", "--grid", "x1=-1:1:5", "--width", "0.1"], "--width: a --grid draws no random starts"),
    (["basins", "--speed", "800", "--grid", "x1=-1:1:5", "--fixed"], "--fixed: a --grid draws no random starts"),
    (["basins", "--speed", "800", "--grid", "x1=-1:1:5", "--batch", "10"], "--batch: a --grid draws no random starts"),
    # ---- campbell / response: speeds, outputs, parameters ----------------------------------------------------
    (["campbell", "--speeds", "1e300:1e301:1e300"], "--speeds: 1e+300 rad/s is beyond any rotor"),
    (["campbell", "--speeds", "100:200:50", "--out", "/proc/x.png"], f"--out: {PROC}"),
    (["campbell", "--speeds", "100:200:50", "--set", "c=1e-320"], "--set c: 1e-320 is a subnormal number (journal bearing radial clearance"),
    (["campbell", "--speeds", "100:200:50", "--params", "tiny-h.toml"], "--params tiny-h.toml: h: 1e-320 is a subnormal"),
    (["response", "--speeds", "100:200:50", "--data", "/proc/x.nc"], f"--data: {PROC}"),
    (["response", "--speeds", "1e300:1e301:1e300"], "--speeds: 1e+300 rad/s is beyond any rotor"),
]

# ---- runup: every profile option a bad value, an overflow, a subnormal, a wrong type; budget; outputs ----------
RUN = ["runup", "--from", "100", "--to", "200"]
FILES.update({
    "runup-long.csv": "time,speed\n0,100\n1e9,200\n",  # 1e9 s: 2.4e10 revolutions
    "runup-nan.csv": "time,speed\n0,100\n1,nan\n2,300\n",
    "runup-jump.csv": "time,speed\n0,100\n1e-320,200\n",
    "runup-flat.csv": "time,speed\n0,100\n1,100\n",
})
MATRIX += [
    ([*RUN, "--profile", "exponential", "--tau", "1e-320"], "--tau: 1e-320 is a subnormal number"),
    ([*RUN, "--profile", "exponential", "--tau", "1e308"], "--tau: 100 -> 200 rad/s would last inf s, not a finite time; give a time constant"),
    ([*RUN, "--profile", "exponential", "--tau", "1e-300"], "--tau: 100 -> 200 rad/s in 6.21e-300 s changes the speed by"),
    ([*RUN, "--profile", "exponential", "--tau", "0"], "--tau: must be a finite time constant > 0 s"),
    ([*RUN, "--profile", "exponential", "--tau", "nan"], "--tau: must be a finite time constant > 0 s"),
    ([*RUN, "--profile", "exponential", "--tau", "ten"], "Invalid value for '--tau'"),
    ([*RUN, "--profile", "exponential", "--tau", "5", "--rate", "5"], "--rate: belongs to --profile linear"),
    ([*RUN, "--rate", "1e-320"], "--rate: 1e-320 is a subnormal number; give a value >= 2.23e-308"),
    ([*RUN, "--rate", "1e-300"], "--rate: 100 -> 200 rad/s over 1e+302 s is 2.39e+303 revolutions, more than any run"),
    ([*RUN, "--rate", "1e308"], "a jump, not a run-up; give a rate that ramps the speed"),
    ([*RUN, "--rate", "inf"], "--rate: must be a finite nonzero angular acceleration"),
    ([*RUN, "--rate", "fast"], "Invalid value for '--rate'"),
    ([*RUN, "--rate", "5", "--tau", "5"], "--tau: belongs to --profile exponential"),
    (["runup", "--from", "1e-320", "--to", "200", "--rate", "5"], "--from: 1e-320 rad/s is a subnormal number"),
    (["runup", "--from", "100", "--to", "2e6", "--rate", "5"], "--to: 2e+06 rad/s is beyond any rotor"),
    (["runup", "--from", "100", "--to", "inf", "--rate", "5"], "--to: must be a finite number > 0 rad/s"),
    (["runup", "--to", "200", "--rate", "5"], "--from: required with --profile linear"),
    (["runup", "--from", "100", "--to", "x", "--rate", "5"], "Invalid value for '--to'"),
    ([*RUN, "--rate", "1e-6"], "--from/--to/--rate/--samples-per-rev: this run needs 2.39e+09 revolutions"),
    ([*RUN, "--rate", "20", "--samples-per-rev", "100000000"], "more memory than this machine has"),
    ([*RUN, "--rate", "20", "--samples-per-rev", "6"], "--samples-per-rev: must be an even integer >= 8"),
    ([*RUN, "--rate", "20", "--samples-per-rev", "1e3"], "Invalid value for '--samples-per-rev'"),
    ([*RUN, "--rate", "20", "--method", "rk4", "--rk4-steps", "1000000"], "--rk4-steps: at most 400000 steps per revolution"),
    ([*RUN, "--rate", "20", "--rtol", "1e-320"], "--method/--rtol/--atol/--rk4-steps"),
    ([*RUN, "--rate", "20", "--initial", "x1=nan"], "--initial x1: must be finite"),
    (["runup", "--profile", "runup-long.csv"], "--profile/--samples-per-rev: this run needs"),
    (["runup", "--profile", "runup-long.csv", "--both"], "pass --yes to run it anyway"),
    (["runup", "--profile", "runup-nan.csv"], "--profile: speed nan at row 2"),
    ([*RUN, "--rate", "5", "--preset", "fe-two-disk-rub", "--node", "5"], "--node: unknown node '5'; the nodes of preset fe-two-disk-rub"),
    ([*RUN, "--rate", "5", "--node", "1"], "--node: belongs to finite-element machines"),
    (["runup", "--profile", "runup-jump.csv"], "within 1e-320 s at rows 1-2 in 'runup-jump.csv'"),
    (["runup", "--profile", "runup-flat.csv"], "--to: equals from (100 rad/s)"),
    (["runup", "--profile", "runup-nan.csv", "--rate", "5"], "--rate: the CSV profile sets the speeds and times itself"),
    ([*RUN, "--rate", "20", "--out", "/proc/x.png"], "'/proc'"),
    ([*RUN, "--rate", "20", "--data", "/proc/x.nc"], "'/proc'"),
    ([*RUN, "--rate", "20", "--both", "--data", "empty-folder"], "Invalid value for '--data'"),
    ([*RUN, "--rate", "20", "--out", "runup"], "--out: 'runup' has no suffix"),
]


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    for name, text in FILES.items():
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    # A folder and a file named like presets: they must not stand in for the packaged ones.
    (tmp_path / "paper-rigid").mkdir()
    (tmp_path / "paper-stator").write_text("m1 = 1.0\n")
    monkeypatch.chdir(tmp_path)
    return tmp_path


def one_error_line(capfd) -> str:
    out, err = capfd.readouterr()
    assert out == "", out
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("rotorrub: error: "), err
    assert "Traceback" not in err
    return lines[0]


KERNEL_MODULES = ("rotorrub.rotor.simulation", "rotorrub.rotor.models.rotor", "rotorrub.dynamics.integrate.driver")
# `plot` reads the store to tell whether it is one, and `rotorrub.sweeps.store` imports the compiled
# layers today (a known gap: its refusal is still one line, only slower on a first run).
OPENS_A_STORE = ("plot",)


@pytest.mark.parametrize("argv, needle", MATRIX, ids=[" ".join(a)[:70] for a, _ in MATRIX])
def test_bad_input_matrix(argv, needle, workdir, capfd):
    fresh = not any(m in sys.modules for m in KERNEL_MODULES)
    code = main(list(argv))
    line = one_error_line(capfd)
    assert code == 2, line
    assert needle in line, line
    if fresh and argv[0] not in OPENS_A_STORE:  # refused while the options were checked: no compiled layer imported
        assert not any(m in sys.modules for m in KERNEL_MODULES), argv


# Refused by the sweep specification, which the kernels' modules check (so these load them first:
# the "compiling" note of a first run is not part of the refusal). The same rules as --set, spelled
# for the option.
AFTER_KERNELS = [
    ([*BIF, "--speed", "300"], "--speed: it is swept; do not also give a fixed --speed"),
    (["bifurcation", "--param", "ks", "--values", "1e6:1e8", "--num", "3", "--speed", "300"],
     "ks: unused with stator = rigid, so sweeping it changes nothing; set stator = dynamic"),
    (["bifurcation", "--preset", "paper-stator", "--param", "ks", "--values", "1e6:1e8", "--num", "3"],
     "speed: sweeping 'ks' needs a fixed shaft speed (--speed, rad/s)"),
]


@pytest.mark.parametrize("argv, needle", AFTER_KERNELS, ids=[" ".join(a)[:70] for a, _ in AFTER_KERNELS])
def test_bad_input_refused_by_the_sweep_spec(argv, needle, workdir, capfd):
    import rotorrub.sweeps.run  # noqa: F401  (compiles or loads the kernels before the row runs)

    capfd.readouterr()
    assert main(list(argv)) == 2
    assert needle in one_error_line(capfd)


def test_every_command_is_in_the_matrix():
    """The table grows with the CLI: a new command without a bad-input row fails here."""
    from rotorrub.cli.app import cli

    covered = {argv[0] for argv, _ in MATRIX}
    assert set(cli.commands) <= covered, sorted(set(cli.commands) - covered)


def test_presets_named_in_the_cwd_do_not_hijack_show_preset_or_simulate(workdir, capfd):
    """The folder `paper-rigid` and the file `paper-stator` in the cwd: the packaged presets are used."""
    assert main(["show-preset", "paper-stator"]) == 0
    out, err = capfd.readouterr()
    assert 'stator = "dynamic"' in out and "m1 = 32.0" in out and err == ""


def test_bare_rotorrub_prints_the_whole_help(capfd):
    """No arguments: click's own help, laid out on many lines (not squashed into one error line)."""
    code = main([])
    out, err = capfd.readouterr()
    text = out + err
    assert code in (0, 2)
    assert "rotorrub: error" not in text
    lines = text.splitlines()
    assert lines[0].startswith("Usage: rotorrub")
    from rotorrub.cli.app import cli

    for name in cli.commands:  # one help line per command
        assert any(line.strip().startswith(name + " ") for line in lines), name
    assert main(["--help"]) == 0 and capfd.readouterr().out.splitlines()[0].startswith("Usage: rotorrub")


def test_good_input_still_passes_the_checks(workdir, capfd):
    """The refusals are not over-eager: the same options spelled right get past validation.

    `show-preset` output read back as a --params file (through a path, also one without a
    .toml suffix) gives exactly the preset; keys the model uses may be set.
    """
    assert main(["show-preset", "paper-stator"]) == 0
    (workdir / "copy").write_text(capfd.readouterr().out)
    from rotorrub.cli.app import params_from_options
    from rotorrub.rotor.params import load_params

    assert params_from_options(None, "copy", ()) == load_params("paper-stator")
    assert params_from_options("paper-stator", None, ("ks=1e8",)).ks == 1e8
    assert params_from_options(None, None, ("stator=dynamic", "ks=1e8")).ks == 1e8
    assert json.loads(json.dumps(params_from_options(None, None, ()).to_dict())) == load_params("paper-rigid").to_dict()


# ---- the API entry points: the same rules, as exceptions -------------------------------------------


def test_api_refuses_a_dict_a_flag_for_a_speed_and_a_journal_outside_the_bearing():
    import numpy as np

    import rotorrub
    from rotorrub.rotor.params import ParameterError, load_params

    p = load_params("paper-rigid")
    with pytest.raises(TypeError, match=r"simulate: params must be a rotorrub Params, got a dict; build it with rotorrub.load_params"):
        rotorrub.simulate(p.to_dict(), 300.0)
    for entry in (lambda s: rotorrub.simulate(p, s, transient=0, periods=1),
                  lambda s: rotorrub.rotor_lyapunov(p, s, transient=0, periods=20)):
        with pytest.raises(ParameterError, match="speed: True is a flag, not a speed"):
            entry(True)
    with pytest.raises(ParameterError, match="speed: True is a flag"):
        rotorrub.sweep(load_params("paper-stator"), "ks", [1e6, 1e7], speed=True)
    with pytest.raises(TypeError, match="sweep: params must be a rotorrub Params"):
        rotorrub.sweep({"m1": 32.0}, "speed", [300.0])
    y0 = np.zeros(8)
    y0[4] = 5.0  # x2 = 5 h: c/h = 1 for this preset, so the journal sits 5 clearances out
    with pytest.raises(ParameterError, match="outside the bearing clearance"):
        rotorrub.simulate(p, 300.0, y0=y0)
    # The bound is the failure eccentricity: max_eccentricity c / h = 0.999 h here.
    assert p.c / p.h == 1.0 and p.max_eccentricity == 0.999
    y0[4] = 0.9995
    with pytest.raises(ParameterError, match="must be < max_eccentricity c/h = 0.999 h"):
        rotorrub.simulate(p, 300.0, y0=y0)
    y0[4] = 0.5  # inside: accepted and integrated
    r = rotorrub.simulate(p, 300.0, transient=0, periods=2, samples_per_period=4, y0=y0)
    rest = rotorrub.simulate(p, 300.0, transient=0, periods=2, samples_per_period=4)
    assert r.status == rest.status == "ok" and not np.allclose(r.poincare[0], rest.poincare[0])


def test_api_refuses_numpy_flags_and_text_for_a_speed():
    """numpy's bool is a flag like Python's, and text is not a number, although float() takes both."""
    import numpy as np

    import rotorrub
    from rotorrub.rotor.params import ParameterError, load_params

    p = load_params("paper-rigid")
    with pytest.raises(ParameterError, match=r"^speed: np.True_ is a flag, not a speed"):
        rotorrub.simulate(p, speed=np.bool_(True))
    with pytest.raises(ParameterError, match=r"^speed: '800' is not a number"):
        rotorrub.simulate(p, speed="800")


# ---- the generated matrix: every numeric and choice option of every command ---------------------
#
# For each command, a valid base invocation; for each of its options of type float or int, four
# values that must be refused while the options are checked (one line naming the option, exit 2):
# a bad value (-1), an overflow (1e308, or 10**20 for an integer), a subnormal number (1e-320) and a
# wrong type (text). A choice gets a value outside it. Every other option (text, paths) must appear
# in a MATRIX row of its command, or in NOT_GENERATED with the reason. So a new command or a new
# option without rows fails the suite.

BASES = {
    "simulate": ["simulate", "--speed", "300"],
    "lyapunov": ["lyapunov", "--speed", "300"],
    "bifurcation": ["bifurcation", "--speeds", "300:320:10"],
    "classify": ["classify", "--speeds", "300:320:10"],
    "design": ["design", "--preset", "paper-stator", "--speeds", "300:320:10", "--values", "1e6:1e8", "--num", "2"],
    "floquet": ["floquet", "--speed", "300"],
    "continue": ["continue", "--from", "300", "--to", "400"],
    "whirl": ["whirl", "--from", "300", "--to", "2500"],
    "basins": ["basins", "--speed", "300", "--samples", "10"],
    "campbell": ["campbell", "--speeds", "100:200:10"],
    "response": ["response", "--speeds", "100:200:10"],
    "runup": ["runup", "--from", "100", "--to", "200", "--rate", "20"],
    "calibrate": ["calibrate", "--out", "cal-out"],
    "reproduce": ["reproduce", "--out", "rep-out"],
    "plot": ["plot", "no-store.zarr"],
    "check": ["check", "no-store.zarr"],
    "presets": ["presets"],
    "show-preset": ["show-preset", "paper-rigid"],
}

# Options whose value is not a number of their own (flags need none; these are read as text or paths,
# and their bad values are rows of MATRIX or of the store and output tests): named with the reason.
NOT_GENERATED = {
    "--preset": "a name: MATRIX rows", "--params": "a path: MATRIX rows", "--set": "KEY=VALUE: MATRIX rows",
    "--out": "a path: test_safety, test_pipeline", "--data": "a path: test_safety, test_pipeline",
    "--amplitude": "a path: test_safety", "--multipliers-out": "a path: test_orbits", "--curve-out": "a path",
    "--store": "a store: test_safety, test_stores", "--from-store": "a store: test_stores",
    "--background": "a store: test_stores", "--map": "a store: test_stores", "--steady": "a store: test_stores",
    "--presets-dir": "a folder: test_pipeline", "--scheduler": "an address: test_sweeps",
    "--coord": "a state name: MATRIX rows", "--initial": "STATE=VALUE: MATRIX rows",
    "--param": "a key: MATRIX rows", "--param2": "a key: MATRIX rows", "--profile": "a profile or file: test_runup",
    "--rigid-preset": "a preset name: MATRIX rows", "--stator-preset": "a preset name: MATRIX rows",
    "--modes-out": "a path: tests/cli/test_fe_cli.py", "--ucs-out": "a path: tests/cli/test_fe_cli.py",
}
# Text options that hold numbers (ranges, lists): their generated cases, spelled per option.
NUMBER_TEXT = {
    "--speeds": ["300:1e308:10", "1e-320:1e-319:1e-320", "300:200:10", "a:b:c"],
    "--values": ["1e6:1e308", "1e-320:1e-319", "1e8:1e6", "a:b"],
    "--values2": ["1e6:1e308", "1e-320:1e-319", "1e8:1e6", "a:b"],
    "--transient": ["-1", "100000000000000000000", "1e-320", "abc"],
    "--grid": ["x1=-2:2:100000000000", "x1=1e-320:2e-320:3", "x1=2:-2:11", "x1=a:b:c"],
    "--box": ["x1=-1e308:1e308", "x1=1e-320:2e-320", "x1=2:-2", "x1=a:b"],
    "--operating": ["1e300:1e301", "1e-320:2e-320", "900:100", "a:b"],
    "--c": ["1e308", "1e-320", "-1", "abc"],
    "--mu": ["1e308", "1e-320", "-1", "abc"],
}


def _generated_rows():
    import click

    from rotorrub.cli.app import cli

    rows = []
    for name, command in sorted(cli.commands.items()):
        base = BASES[name]
        for param in command.params:
            if not isinstance(param, click.Option) or param.is_flag or param.hidden:
                continue
            option = param.opts[0]
            if isinstance(param.type, click.Choice):
                values = ["no-such-choice"]
            elif option in NUMBER_TEXT:
                values = NUMBER_TEXT[option]
            elif isinstance(param.type, click.types.FloatParamType):
                values = ["-1", "1e308", "1e-320", "abc"]
            elif isinstance(param.type, click.types.IntParamType):
                values = ["-1", "100000000000000000000", "1e-320", "abc"]
            else:
                continue
            for value in values:
                argv = list(base)
                if option in argv:
                    argv[argv.index(option) + 1] = value
                else:
                    argv += [option, value]
                rows.append((argv, option))
    return rows


GENERATED = _generated_rows()


class ReachedComputing(Exception):
    """The command got past its checks: the generated bad value was accepted."""


@pytest.fixture
def no_computing(monkeypatch):
    """Any command that gets as far as loading its kernels stops there (a bad value let through)."""
    import importlib

    def boom(*args, **kwargs):
        raise ReachedComputing

    for module in ("app", "simulate", "sweeps", "orbits", "basins", "linear", "runup", "reproduce", "store", "whirl"):
        mod = importlib.import_module(f"rotorrub.cli.{module}")
        for attr in ("load_kernels", "_load_runup_kernels"):
            if hasattr(mod, attr):
                monkeypatch.setattr(mod, attr, boom)


@pytest.mark.parametrize("argv, option", GENERATED, ids=[" ".join(a[:1] + a[-2:])[:70] for a, _ in GENERATED])
def test_generated_bad_values_are_refused_naming_the_option(argv, option, workdir, capfd, no_computing):
    try:
        code = main(list(argv))
    except ReachedComputing:
        pytest.fail(f"{' '.join(argv)}: accepted; it must be refused naming {option}")
    line = one_error_line(capfd)
    assert code == 2, line
    assert option in line or option.lstrip("-") in line, line


def test_every_option_of_every_command_has_rows():
    """A new command needs a base invocation; a new option a generated kind or MATRIX rows."""
    import click

    from rotorrub.cli.app import cli

    assert set(cli.commands) == set(BASES), sorted(set(cli.commands) ^ set(BASES))
    generated = {(argv[0], option) for argv, option in GENERATED}
    in_matrix = {(argv[0], word) for argv, _ in MATRIX for word in argv if word.startswith("--")}
    missing = []
    for name, command in cli.commands.items():
        for param in command.params:
            if not isinstance(param, click.Option) or param.is_flag or param.hidden:
                continue
            option = param.opts[0]
            if (name, option) in generated or (name, option) in in_matrix or option in NOT_GENERATED:
                continue
            missing.append(f"{name} {option}")
    assert not missing, missing
