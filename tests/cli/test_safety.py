"""Nothing lost, nothing silently wrong.

Each test plays the hostile or unlucky user: --overwrite on folders that are
not stores, two writers on one store, damaged chunks, SIGTERM / kill -9 of a
sweep started from Python, requests far beyond the machine, unwritable or
full outputs, damaged metadata. What it checks is behaviour that can be seen
from outside: files that must survive, exit codes, one-line messages,
processes that must be gone, data equal to an undamaged copy.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
import tracemalloc
import warnings
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from commandline import SMALL_SWEEP as SWEEP
from commandline import run as cli

SRC = str(Path(__file__).resolve().parents[2] / "src")
# 8 speeds in 2 blocks of 4, short runs: a store in about a second once the kernels are loaded.


def one_error_line(err: str) -> str:
    lines = [line for line in err.strip().splitlines() if not line.startswith("rotorrub: compiling")
             and not line.startswith("rotorrub: kernels ready")]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


# --- 1. --overwrite replaces only rotorrub stores ------------------------------------------------

def test_overwrite_refuses_what_is_not_a_store(capsys, tmp_path, monkeypatch, store, pristine):
    user = tmp_path / "important"
    user.mkdir()
    (user / "thesis.tex").write_text("years of work")
    (store / "notes.txt").write_text("mine")  # a store the user added a file to is no longer ours
    work = tmp_path / "work"
    work.mkdir()
    (work / "keep.txt").write_text("x")
    monkeypatch.chdir(work)
    for target, reason in ((str(user), "not a rotorrub store"), ("..", "'..'"), (str(work), "current folder"),
                           (str(tmp_path), "parent of the current folder"), ("/", "root folder"),
                           (str(Path.home()), "home folder"),
                           (str(store), "notes.txt")):
        code, _, err = cli(capsys, *SWEEP, "--store", target, "--overwrite")
        assert code == 2, (target, err)
        line = one_error_line(err)
        assert "--overwrite" in line and reason in line, (target, line)
    assert (user / "thesis.tex").read_text() == "years of work"
    assert (work / "keep.txt").exists() and (store / "notes.txt").exists() and (store / "zarr.json").exists()
    # A genuine store is replaced: every point computed again, same numbers, nothing left beside it.
    (store / "notes.txt").unlink()
    code, out, err = cli(capsys, *SWEEP, "--store", str(store), "--overwrite", "--json")
    assert code == 0, err
    assert json.loads(out)["computed_this_run"] == 8
    np.testing.assert_array_equal(xr.open_zarr(store).poincare.values, pristine[1].poincare.values)
    assert sorted(p.name for p in store.parent.iterdir()) == ["important", "s.zarr", "work"]


def test_report_folders_only_new_empty_or_rotorrub(capsys, tmp_path):
    user = tmp_path / "mine"
    user.mkdir()
    (user / "data.csv").write_text("1,2")
    for command in (["reproduce", "--quick"], ["calibrate"]):
        code, _, err = cli(capsys, *command, "--out", str(user))
        assert code == 2 and "did not write" in one_error_line(err)
    assert sorted(p.name for p in user.iterdir()) == ["data.csv"]
    from rotorrub.files.outputs import OutputError, folder_kind, own_folder

    fresh = own_folder(tmp_path / "new", "--out", "report")
    assert folder_kind(fresh) == "report"
    assert own_folder(fresh, "--out", "report") == fresh  # reused
    with pytest.raises(OutputError, match="rotorrub report folder"):
        own_folder(fresh, "--out", "calibration")


# --- 2. one writer per store; atomic creation ---------------------------------------------------

def test_second_writer_refused_and_stale_lock_taken_over(capsys, store, tmp_path):
    holder = subprocess.Popen(
        [sys.executable, "-c", "import sys, time; from rotorrub.files.outputs import FolderLock; "
         f"FolderLock({str(store)!r}).acquire(); print('locked', flush=True); time.sleep(60)"],
        stdout=subprocess.PIPE, text=True, env={**os.environ, "PYTHONPATH": SRC})
    try:
        assert holder.stdout.readline().strip() == "locked"
        code, _, err = cli(capsys, *SWEEP, "--store", str(store), "--resume")
        assert code == 2 and f"in use by process {holder.pid}" in one_error_line(err)
        code, _, err = cli(capsys, *SWEEP, "--store", str(store), "--overwrite")
        assert code == 2 and f"in use by process {holder.pid}" in one_error_line(err)
        code, out, _ = cli(capsys, "check", str(store), "--json")
        assert code == 0 and json.loads(out)["in_use_by"] == holder.pid
    finally:
        holder.send_signal(signal.SIGKILL)
        holder.wait()
    lock = store.with_name(f".{store.name}.lock")
    assert lock.read_text().split()[0] == str(holder.pid)  # a kill -9 leaves the lock file ...
    code, out, err = cli(capsys, *SWEEP, "--store", str(store), "--resume", "--json")
    assert code == 0, err  # ... and the next run takes it over
    assert json.loads(out)["computed_this_run"] == 0 and not lock.exists()
    assert not list(tmp_path.glob("*.creating")) and not list(tmp_path.glob(".*deleting*"))


def test_resume_of_half_created_store_is_one_line(capsys, tmp_path):
    half = tmp_path / "h.zarr"
    (tmp_path / "h.zarr.creating").mkdir()  # what a kill during creation leaves
    code, _, err = cli(capsys, *SWEEP, "--store", str(half), "--resume")
    assert code == 2 and "never completed" in one_error_line(err)
    code, _, err = cli(capsys, *SWEEP, "--store", str(half))
    assert code == 0, err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["h.zarr"]  # the stale partial copy is gone


# --- 3. resume verifies; `check` reports ---------------------------------------------------------

def test_damaged_blocks_found_by_check_and_recomputed_by_resume(capsys, store, pristine):
    code, out, _ = cli(capsys, "check", str(store), "--json")
    doc = json.loads(out)
    assert code == 0 and doc["intact"] and doc["complete"] and doc["done"] == 2 and doc["consolidated"]
    (store / "poincare" / "c" / "1" / "0" / "0").unlink()  # a deleted chunk reads as NaN: only its missing file shows it
    (store / "rub_fraction" / "c" / "0").write_bytes(b"garbage")  # does not decode
    code, out, _ = cli(capsys, "check", str(store), "--json")
    doc = json.loads(out)
    assert code == 1 and not doc["intact"] and doc["damaged"] == 2
    reasons = {tuple(d["block"]): d["reason"] for d in doc["damaged_blocks"]}
    assert "unreadable" in reasons[(0, 0, 0)] and "missing chunk" in reasons[(1, 0, 0)]
    code, out, err = cli(capsys, *SWEEP, "--store", str(store), "--resume", "--json")
    assert code == 0, err
    assert json.loads(out)["recomputed_damaged"] == 8 and "damaged" in err
    # Recomputed from the same tasks: equal to the undamaged store (results are reproducible).
    again = xr.open_zarr(store).load()
    for name in ("poincare", "rub_fraction", "status", "steps"):
        np.testing.assert_array_equal(again[name].values, pristine[1][name].values)
    assert cli(capsys, "check", str(store))[0] == 0
    (store / "final_state" / "c" / "1" / "0").write_bytes(b"")  # an empty chunk file
    assert cli(capsys, "check", str(store))[0] == 1


def test_damaged_metadata_is_one_line(capsys, store, tmp_path):
    meta = json.loads((store / "zarr.json").read_text())
    meta["attributes"]["sweep_json"] = "{not json"
    (store / "zarr.json").write_text(json.dumps(meta))
    code, _, err = cli(capsys, *SWEEP, "--store", str(store), "--resume")
    assert code == 2 and "sweep_json" in one_error_line(err)
    code, out, _ = cli(capsys, "check", str(store), "--json")
    assert code == 1 and json.loads(out)["intact"] is False
    (store / "zarr.json").write_text("{truncated")
    for args in ((*SWEEP, "--store", str(store), "--resume"), ("plot", str(store), "--out", str(tmp_path / "f.png"))):
        code, _, err = cli(capsys, *args)
        assert code == 2, err
        one_error_line(err)
    assert not (tmp_path / "f.png").exists()
    not_store = tmp_path / "plain"
    not_store.mkdir()
    code, _, err = cli(capsys, "check", str(not_store))
    assert code == 2 and "not a rotorrub sweep store" in one_error_line(err)


# --- 17. consolidated metadata -------------------------------------------------------------------

def test_open_zarr_does_not_warn(store):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ds = xr.open_zarr(store)  # the README's way to read a store
    assert "consolidated_metadata" in json.loads((store / "zarr.json").read_text())
    assert int((ds.status == 0).sum()) == 8


# --- 10. SIGTERM and kill -9 from a caller that holds pipes ---------------------------------------

def _descendants(pid: int) -> set[int]:
    children: dict[int, list[int]] = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            children.setdefault(int(fields[1]), []).append(int(entry.name))
    found, todo = set(), [pid]
    while todo:
        for child in children.get(todo.pop(), []):
            found.add(child)
            todo.append(child)
    return found


def _alive(pid: int) -> bool:
    try:
        return (Path("/proc") / str(pid) / "stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL])
def test_killed_sweep_leaves_no_process(tmp_path, sig):
    store = tmp_path / "k.zarr"
    proc = subprocess.Popen(
        [sys.executable, "-m", "rotorrub", "bifurcation", "--speeds", "300:1500:2", "--periods", "200", "--block", "8",
         "--workers", "2", "--quiet", "--store", str(store)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, env={**os.environ, "PYTHONPATH": SRC}, cwd=tmp_path)
    deadline = time.monotonic() + 600  # generous: a loaded machine is slow, not wrong
    while len(_descendants(proc.pid)) < 4 and time.monotonic() < deadline:  # tracker, forkserver, 2 workers
        time.sleep(0.2)
    time.sleep(1.0)
    family = _descendants(proc.pid)
    assert len(family) >= 4 and proc.poll() is None
    proc.send_signal(sig)
    proc.wait(timeout=60)
    gone = time.monotonic()
    while any(map(_alive, family)) and time.monotonic() - gone < 120:  # a hang guard: ends once they are gone
        time.sleep(0.1)
    alive = {pid: Path(f"/proc/{pid}/cmdline").read_text()[:120] for pid in family if _alive(pid)}
    assert not alive, alive
    err = proc.stderr.read()  # at EOF: no descendant holds the caller's pipe any more
    if sig == signal.SIGTERM:  # like Ctrl-C: one line, its own exit code, the store intact and resumable
        assert proc.returncode == 143
        assert one_error_line(err.decode()) == (
            f"rotorrub: terminated; the finished blocks are in {str(store)!r}: rerun the same command with --resume")
        check = subprocess.run([sys.executable, "-m", "rotorrub", "check", str(store), "--json"], capture_output=True,
                               text=True, env={**os.environ, "PYTHONPATH": SRC})
        assert check.returncode == 0 and json.loads(check.stdout)["intact"], check.stdout + check.stderr
        assert not store.with_name(f".{store.name}.lock").exists()


# --- 11. huge requests ----------------------------------------------------------------------------

@pytest.mark.parametrize("args, option", [
    (["simulate", "--speed", "300", "--periods", "10000000"], "--periods"),
    (["lyapunov", "--speed", "300", "--periods", "1000000000"], "--periods"),
    (["bifurcation", "--speeds", "1:9.999999:1e-6"], "--speeds"),
    (["bifurcation", "--param", "ks", "--values", "1e6:1e9", "--num", "100000000", "--speed", "300"], "--values"),
    (["design", "--speeds", "100:2500:1", "--values", "1e6:1e9", "--num", "5000"], "--values"),
])
def test_huge_requests_refused_before_allocating(capsys, args, option):
    tracemalloc.start()
    try:
        code, _, err = cli(capsys, *args)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    line = one_error_line(err)
    assert code == 2 and option in line and "--yes" in line and ("memory" in line or "day" in line)
    assert peak < 50e6  # the request itself would need gigabytes


def test_budget_rules():
    from rotorrub.rotor import budget

    # A classification of 100-2500 rad/s every 1 rad/s on 2 cores (defaults) is fine, and announced.
    typical = budget.sweep_estimate(2401, 500 + 100 + 300, 100, 8, budget.SWEEP_POINT_ARRAYS, 8, 2)
    assert budget.refusal(typical, "--speeds") is None and budget.announcement(typical) is not None
    assert typical.revolutions == 2401 * 900
    assert typical.seconds == pytest.approx(2401 * 900 * budget.SWEEP_S_PER_REV / 2)
    short = budget.simulate_estimate(200, 100, 128, 8)
    assert budget.announcement(short) is None and budget.refusal(short, "--periods") is None
    # Memory: the dense series of 1e7 revolutions x 128 samples x (8 states + t + tau), four copies.
    big = budget.simulate_estimate(0, 10_000_000, 128, 8)
    assert big.memory_bytes == 4 * 1e7 * 128 * 10 * 8 and "memory" in budget.refusal(big, "--periods")


def test_store_larger_than_the_free_disk_refused(capsys, tmp_path, monkeypatch):
    """A disk with 10 MB free (pretended): a 1000-point store of 2000 samples (128 MB) is refused."""
    from collections import namedtuple

    usage = namedtuple("usage", "total used free")
    monkeypatch.setattr(shutil, "disk_usage", lambda path: usage(10**9, 10**9 - 10**7, 10**7))
    code, _, err = cli(capsys, "bifurcation", "--param", "c1", "--values", "100:1000", "--num", "1000",
                       "--speed", "300", "--periods", "2000", "--transient", "0", "--store", str(tmp_path / "x.zarr"))
    line = one_error_line(err)
    assert code == 2 and "on disk" in line and "128 MB" in line and "--yes" in line
    assert not (tmp_path / "x.zarr").exists()


# --- 12. output paths -----------------------------------------------------------------------------

def test_unwritable_outputs_refused_before_computing(capsys, tmp_path, monkeypatch):
    import rotorrub.rotor.simulation

    monkeypatch.setattr(rotorrub.rotor.simulation, "simulate", lambda *a, **k: pytest.fail("computed before checking outputs"))
    (tmp_path / "afile").write_text("x")
    for option, path, fragment in (("--data", tmp_path / "afile" / "run.nc", "is a file"),
                                   ("--data", tmp_path / "nowhere" / "run.nc", "does not exist"),
                                   ("--out", tmp_path / "nowhere" / "f.png", "does not exist"),
                                   ("--data", tmp_path, "director")):  # click's own check
        code, _, err = cli(capsys, "simulate", "--speed", "300", option, str(path))
        line = one_error_line(err)
        assert code == 2 and option in line and fragment in line, line
    code, _, err = cli(capsys, "simulate", "--speed", "1e-320")
    assert code == 2 and "--speed" in one_error_line(err)


def test_full_disk_leaves_nothing_half_written(capsys, tmp_path, monkeypatch):
    """ENOSPC in the middle of a write: one line, the old file untouched, no temporary file left."""
    import errno

    import matplotlib.figure

    def full(path, *args, **kwargs):
        with open(path, "wb") as f:
            f.write(b"half a file")
        raise OSError(errno.ENOSPC, "No space left on device")

    nc, fig = tmp_path / "run.nc", tmp_path / "fig.png"
    from rotorrub.rotor.datasets import write_netcdf

    write_netcdf(xr.Dataset({"old": ("x", [1.0, 2.0])}), nc)  # an earlier run's results: rotorrub's to replace
    old = nc.read_bytes()
    monkeypatch.setattr(xr.Dataset, "to_netcdf", lambda self, path, *a, **k: full(path))
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", lambda self, path, *a, **k: full(path))
    base = ["simulate", "--speed", "300", "--transient", "5", "--periods", "2"]
    code, _, err = cli(capsys, *base, "--data", str(nc))
    assert code == 2 and "no space left" in one_error_line(err)
    code, _, err = cli(capsys, *base, "--out", str(fig))
    assert code == 2 and "no space left" in one_error_line(err)
    assert nc.read_bytes() == old and not fig.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.nc"]


def test_device_targets_are_written_in_place(capsys):
    """/dev/full refuses every byte (ENOSPC): one line, and the device is not replaced by a file."""
    if not Path("/dev/full").exists():
        pytest.skip("no /dev/full on this system")
    before = os.stat("/dev/full")
    code, _, err = cli(capsys, "simulate", "--speed", "300", "--transient", "5", "--periods", "2", "--data", "/dev/full")
    assert code == 2 and "/dev/full" in one_error_line(err)
    assert os.stat("/dev/full").st_rdev == before.st_rdev and not Path("/dev/full").is_file()
    from rotorrub.files.outputs import OutputError, write_text

    with pytest.raises(OutputError, match="no space left"):
        write_text("/dev/full", "x" * 100_000)
