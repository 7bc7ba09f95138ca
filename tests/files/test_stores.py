"""Every store has the same rules: sweeps, basins, branches.

Played from the command line: a store is created, refused when it exists,
resumed (interrupted or finished, damaged blocks recomputed to the same
numbers), replaced only when rotorrub wrote it, locked while written; an
input store with one bad chunk is one line, exit 2, for every option that
reads one.
"""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest
import xarray as xr
import zarr
from commandline import SMALL_SWEEP as SWEEP
from commandline import run as cli

from rotorrub.files.outputs import FolderLock

FRACTIONS = ["basins", "--speeds", "300:320:10", "--samples", "4", "--transient", "20", "--periods", "8",
             "--lyapunov-periods", "0", "--workers", "1", "--quiet"]
ONE_SPEED = ["basins", "--speed", "300", "--samples", "4", "--transient", "20", "--periods", "8",
             "--lyapunov-periods", "0", "--workers", "1", "--quiet"]
BRANCH = ["continue", "--from", "300", "--to", "320", "--max-points", "4", "--max-period", "1", "--quiet"]


def one_error_line(err: str) -> str:
    lines = [line for line in err.strip().splitlines() if line.startswith("rotorrub: error")]
    assert len(lines) == 1 and "Traceback" not in err and "Warning" not in err, err
    return lines[0]


def assert_same_data(path, reference: xr.Dataset) -> None:
    again = xr.open_zarr(path).load()
    assert sorted(again.variables) == sorted(reference.variables)
    for name in reference.variables:
        a, b = again[name].values, reference[name].values
        assert a.dtype == b.dtype, name
        assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f"), name


# --- every chunk of every variable ---------------------------------------------------------------------


def test_check_names_every_damaged_block_and_resume_equals_a_clean_run(capsys, store, pristine):
    s = store
    (s / "poincare" / "c" / "1" / "0" / "0").unlink()  # reads as NaN
    (s / "poincare" / "c" / "0" / "0" / "0").write_bytes(b"junk")  # does not decode
    (s / "period" / "c" / "1").unlink()  # an integer: reads as its fill value 0, a valid period
    (s / "status" / "c" / "0").unlink()  # reads as 0: "ok"
    code, out, _ = cli(capsys, "check", str(s), "--json")
    doc = json.loads(out)
    assert code == 1 and doc["damaged"] == 2 and doc["done"] == 0
    assert {"poincare", "period", "status"} <= set(doc["damaged_variables"])
    reasons = {tuple(d["block"]): d["reason"] for d in doc["damaged_blocks"]}
    assert "status: missing chunk" in reasons[(0, 0, 0)] and "poincare: unreadable chunk" in reasons[(0, 0, 0)]
    assert "poincare: missing chunk" in reasons[(1, 0, 0)] and "period: missing chunk" in reasons[(1, 0, 0)]
    code, out, _ = cli(capsys, "check", str(s))
    assert code == 1 and "block (0, 0, 0)" in out and "block (1, 0, 0)" in out
    code, out, err = cli(capsys, *SWEEP, "--store", str(s), "--resume", "--json")
    assert code == 0 and json.loads(out)["recomputed_damaged"] == 8, err
    assert_same_data(s, pristine[1])
    assert cli(capsys, "check", str(s))[0] == 0


def test_a_damaged_coordinate_is_found_and_written_again(capsys, store, pristine):
    (store / "speed" / "c" / "0").write_bytes(b"junk")
    code, out, _ = cli(capsys, "check", str(store))
    assert code == 1 and "coordinate speed" in out
    assert cli(capsys, *SWEEP, "--store", str(store), "--resume")[0] == 0
    assert_same_data(store, pristine[1])


def test_a_corrupt_array_definition_is_damage(capsys, store):
    (store / "period" / "zarr.json").write_text("{truncated")
    code, out, _ = cli(capsys, "check", str(store))
    assert code == 1 and "damaged" in out and "period" in out
    code, _, err = cli(capsys, *SWEEP, "--store", str(store), "--resume")
    assert code == 2 and "period" in one_error_line(err) and "--overwrite" in err


# --- input stores ---------------------------------------------------------------------------------


@pytest.mark.parametrize("args, option", [
    (["floquet", "--speed", "300", "--from-store", "{s}"], "--from-store"),
    ([*BRANCH, "--background", "{s}", "--out", "{tmp}/b.png"], "--background"),
    ([*BRANCH, "--param2", "mu", "--to2", "0.2", "--map", "{s}", "--curve-out", "{tmp}/c.png"], "--map"),
    (["runup", "--from", "300", "--to", "310", "--rate", "100", "--steady", "{s}", "--kind", "keyphasor",
      "--out", "{tmp}/k.png"], "--steady"),
    (["plot", "{s}", "--out", "{tmp}/p.png"], "{s}"),
], ids=["from-store", "background", "map", "steady", "plot"])
def test_an_input_store_with_one_junk_chunk_is_one_line(capsys, store, tmp_path, args, option):
    (store / "final_state" / "c" / "1" / "0").write_bytes(b"junk")
    argv = [a.format(s=store, tmp=tmp_path) for a in args]
    code, _, err = cli(capsys, *argv)
    line = one_error_line(err)
    option = option.format(s=store)
    assert code == 2 and line.startswith(f"rotorrub: error: {option}: store {str(store)!r} is damaged")
    assert "final_state" in line and "rotorrub check" in line


def test_an_input_store_with_a_missing_chunk_is_one_line(capsys, store):
    (store / "status" / "c" / "1").unlink()  # reads back as "ok": only its absence shows it
    code, _, err = cli(capsys, "floquet", "--speed", "300", "--from-store", str(store))
    assert code == 2 and "status" in one_error_line(err)


# --- one store class for sweeps, basins and branches -------------------------------------------------


def test_fractions_store_create_resume_overwrite_lock(capsys, tmp_path):
    store = tmp_path / "f.zarr"
    code, out, err = cli(capsys, *FRACTIONS, "--store", str(store), "--json")
    assert code == 0, err
    full = json.loads(out)
    # Exists: one line naming --store and both fixes.
    code, _, err = cli(capsys, *FRACTIONS, "--store", str(store))
    line = one_error_line(err)
    assert code == 2 and "--store" in line and "--resume" in line and "--overwrite" in line
    # Resume of a finished store: nothing to compute, the same answer (it used to be "'S' is a folder").
    code, out, err = cli(capsys, *FRACTIONS, "--store", str(store), "--resume", "--json")
    assert code == 0 and json.loads(out) == full, err
    # Resume of an interrupted store: the speeds after the first are computed again, to the same answer.
    zarr.open_group(str(store), mode="r+", use_consolidated=False).attrs["finished"] = 1
    code, out, err = cli(capsys, *FRACTIONS, "--store", str(store), "--resume", "--json")
    assert code == 0 and json.loads(out) == full, err
    # A damaged speed is found and computed again.
    (store / "speed_0001" / "label" / "c" / "0").write_bytes(b"junk")
    code, out, err = cli(capsys, *FRACTIONS, "--store", str(store), "--resume", "--json")
    assert code == 0 and json.loads(out) == full and "speed 2" in err and "damaged" in err
    # Other settings: one line naming them.
    code, _, err = cli(capsys, *FRACTIONS, "--seed", "5", "--store", str(store), "--resume")
    assert code == 2 and "seed" in one_error_line(err)
    # Overwrite of our own store; a second writer refused.
    code, out, err = cli(capsys, *FRACTIONS, "--store", str(store), "--overwrite", "--json")
    assert code == 0 and json.loads(out) == full, err
    with FolderLock(store):
        code, _, err = cli(capsys, *FRACTIONS, "--store", str(store), "--resume")
    assert code == 2 and "in use by process" in one_error_line(err)
    # Resume of what is not there, or of another kind of store.
    code, _, err = cli(capsys, *FRACTIONS, "--store", str(tmp_path / "none.zarr"), "--resume")
    assert code == 2 and "does not exist" in one_error_line(err)


def test_user_folders_are_never_replaced(capsys, tmp_path):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep")
    for argv in ([*FRACTIONS, "--store", str(mine), "--overwrite"], [*ONE_SPEED, "--store", str(mine), "--overwrite"],
                 [*BRANCH, "--store", str(mine), "--overwrite"], [*SWEEP, "--store", str(mine), "--overwrite"]):
        code, _, err = cli(capsys, *argv)
        assert code == 2 and "will not replace" in one_error_line(err), argv
    assert (mine / "notes.txt").read_text() == "keep"


def test_one_speed_basins_store(capsys, tmp_path):
    store = tmp_path / "b.zarr"
    code, out, err = cli(capsys, *ONE_SPEED, "--store", str(store), "--json")
    assert code == 0 and "Warning" not in err, err
    first = xr.open_zarr(store).load()
    code, _, err = cli(capsys, *ONE_SPEED, "--store", str(store))
    line = one_error_line(err)
    assert code == 2 and "--store" in line and "--overwrite" in line and "--resume" not in line
    code, _, err = cli(capsys, *ONE_SPEED, "--store", str(store), "--resume")
    assert code == 2 and "--resume" in one_error_line(err)
    assert cli(capsys, *ONE_SPEED, "--store", str(store), "--overwrite")[0] == 0
    assert_same_data(store, first)
    assert not list(tmp_path.glob(".b.zarr*")) and not (tmp_path / "b.zarr.creating").exists()


def zarr_warnings(caught) -> list[str]:
    return [str(w.message) for w in caught if "zarr" in w.category.__module__ or "Zarr" in str(w.message)]


def test_branch_store_create_overwrite_lock_and_no_zarr_warnings(capsys, tmp_path):
    store = tmp_path / "br.zarr"
    with warnings.catch_warnings(record=True) as caught:  # pytest would otherwise swallow them
        warnings.simplefilter("always")
        code, _, err = cli(capsys, *BRANCH, "--store", str(store))
        assert code == 0, err
        assert cli(capsys, *ONE_SPEED, "--store", str(tmp_path / "one.zarr"))[0] == 0
        assert cli(capsys, *FRACTIONS, "--store", str(tmp_path / "f.zarr"))[0] == 0
    assert zarr_warnings(caught) == []
    first = xr.open_zarr(store).load()
    code, _, err = cli(capsys, *BRANCH, "--store", str(store))
    line = one_error_line(err)
    assert code == 2 and "--store" in line and "--overwrite" in line and "is a folder" not in line
    with FolderLock(store):
        code, _, err = cli(capsys, *BRANCH, "--store", str(store), "--overwrite")
    assert code == 2 and "in use by process" in one_error_line(err)
    code, _, err = cli(capsys, *BRANCH, "--store", str(store), "--overwrite")
    assert code == 0 and "Warning" not in err, err
    assert_same_data(store, first)
    assert cli(capsys, *BRANCH, "--overwrite")[0] == 2  # --overwrite without --store
