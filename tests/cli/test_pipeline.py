"""The path every command shares: outputs checked and owned, one JSON object in every case, one exit-code rule.

Run in-process through the console entry point (``rotorrub.cli.main.main``);
an interruption is simulated by making the library call raise
``KeyboardInterrupt`` (the real signal path is tested in test_safety.py
and test_runup.py), so each test costs a fraction of a second.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import xarray as xr
from commandline import run as cli

from rotorrub.cli.app import EXIT_NUMERICAL, EXIT_OK, EXIT_PHYSICAL, EXIT_UNSETTLED, run_exit_code
from rotorrub.files.outputs import OutputError, check_writable, save_figure, write_text, written_by_rotorrub


def error_line(err: str) -> str:
    lines = [x for x in err.strip().splitlines() if not x.startswith("rotorrub: compiling") and "kernels ready" not in x]
    assert len(lines) == 1, err
    return lines[0]


# --- files: rotorrub replaces only what it wrote ------------------------------------------------


def test_a_users_file_is_refused_before_computing_and_rotorrubs_own_is_replaced(capsys, tmp_path, monkeypatch):
    mine = tmp_path / "notes.png"
    mine.write_bytes(b"\x89PNG my holiday picture")
    called = []
    import rotorrub.rotor.simulation

    monkeypatch.setattr(rotorrub.rotor.simulation, "run_simulation", lambda *a, **k: called.append(1))
    code, out, err = cli(capsys, "simulate", "--speed", "300", "--out", str(mine))
    assert code == 2 and "--out: will not replace" in error_line(err) and "rotorrub did not write it" in err
    assert mine.read_bytes() == b"\x89PNG my holiday picture" and not called
    data = tmp_path / "theirs.nc"
    data.write_bytes(b"CDF\x01 someone else's data")
    code, _, err = cli(capsys, "simulate", "--speed", "300", "--data", str(data))
    assert code == 2 and "--data: will not replace" in error_line(err)


@pytest.mark.parametrize("suffix", ["png", "pdf", "svg", "eps", "ps"])
def test_every_figure_format_carries_the_mark(tmp_path, suffix):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure()
    fig.gca().plot([0, 1])
    target = tmp_path / f"fig.{suffix}"
    save_figure(fig, target)
    plt.close(fig)
    assert written_by_rotorrub(target)
    check_writable(target, "--out")  # its own figure: replaceable


def test_marks_of_text_netcdf_and_the_empty_file(tmp_path):
    toml = tmp_path / "x-calibrated.toml"
    write_text(toml, "# x-calibrated (rotorrub calibrate)\nc = 1e-4\n")
    assert written_by_rotorrub(toml)
    user = tmp_path / "user.toml"
    user.write_text("# my machine\nc = 1e-4\n")
    assert not written_by_rotorrub(user)
    with pytest.raises(OutputError, match="rotorrub did not write it"):
        check_writable(user, "--presets-dir")
    from rotorrub.rotor.datasets import write_netcdf

    nc = tmp_path / "run.nc"
    write_netcdf(xr.Dataset({"a": ("x", [1.0])}), nc)
    assert written_by_rotorrub(nc)
    xr.Dataset({"a": ("x", [1.0])}).to_netcdf(tmp_path / "plain.nc")  # a NetCDF file someone else made
    assert not written_by_rotorrub(tmp_path / "plain.nc")
    (tmp_path / "empty.png").write_bytes(b"")  # nothing to lose (mktemp, touch)
    assert written_by_rotorrub(tmp_path / "empty.png")


def test_calibrate_keeps_a_users_file_named_like_a_preset(capsys, tmp_path, monkeypatch):
    presets = tmp_path / "presets"
    presets.mkdir()
    mine = presets / "paper-rigid-calibrated.toml"
    mine.write_text('extends = "paper-rigid"\nc = 1.0e-4  # my own bearing\n')
    import rotorrub.cli.reproduce as command

    searched = []
    monkeypatch.setattr(command, "load_kernels", lambda: searched.append(1))
    code, _, err = cli(capsys, "calibrate", "--out", str(tmp_path / "cal"), "--presets-dir", str(presets))
    assert code == 2 and "--presets-dir: will not replace" in error_line(err)
    assert mine.read_text() == 'extends = "paper-rigid"\nc = 1.0e-4  # my own bearing\n'
    assert not searched  # refused before the search (minutes) started


def test_devices_are_written_in_place_and_need_no_suffix(capsys):
    code, out, err = cli(capsys, "simulate", "--speed", "300", "--transient", "2", "--periods", "2", "--out", "/dev/null",
                         "--data", "/dev/null", "--json")
    assert code in (EXIT_OK, EXIT_UNSETTLED), err
    assert json.loads(out)["status"] == "ok"
    assert Path("/dev/null").is_char_device()


def test_figure_formats_without_a_mark_are_refused(capsys, tmp_path):
    code, _, err = cli(capsys, "simulate", "--speed", "300", "--out", str(tmp_path / "fig.jpg"))
    assert code == 2 and "--out: cannot write a .jpg figure; use one of .png, .pdf" in error_line(err)


# --- JSON: exactly one object, also when interrupted -----------------------------------------


def _interrupt(*args, **kwargs):
    raise KeyboardInterrupt


def test_simulate_json_interrupted_prints_one_object(capsys, monkeypatch):
    import rotorrub.rotor.simulation

    monkeypatch.setattr(rotorrub.rotor.simulation, "run_simulation", _interrupt)
    code, out, err = cli(capsys, "simulate", "--speed", "300", "--json")
    assert code == 130 and "interrupted" in err
    doc = json.loads(out)  # exactly one object: json.loads refuses two
    assert doc["status"] == "interrupted" and doc["command"] == "simulate" and doc["speed"] == 300.0


def test_sweep_json_interrupted_prints_one_object_with_what_was_kept(capsys, monkeypatch, tmp_path):
    import rotorrub.sweeps

    monkeypatch.setattr(rotorrub.sweeps, "run_sweep", _interrupt)
    store = tmp_path / "b.zarr"
    code, out, err = cli(capsys, "bifurcation", "--speeds", "300:320:10", "--store", str(store), "--json", "--workers", "1")
    assert code == 130
    doc = json.loads(out)
    assert doc["status"] == "interrupted" and doc["command"] == "bifurcation" and doc["points"] == 3
    assert doc["store"] == str(store)


def test_lyapunov_json_interrupted_outside_any_handler(capsys, monkeypatch):
    """An interrupt the command does not catch itself reaches the entry point, which prints the object."""
    import rotorrub.rotor.exponents

    monkeypatch.setattr(rotorrub.rotor.exponents, "run_lyapunov", _interrupt)
    code, out, err = cli(capsys, "lyapunov", "--speed", "300", "--json")
    assert code == 130
    assert json.loads(out)["status"] == "interrupted"


def test_no_json_prints_nothing_on_stdout_when_interrupted(capsys, monkeypatch):
    import rotorrub.rotor.simulation

    monkeypatch.setattr(rotorrub.rotor.simulation, "run_simulation", _interrupt)
    code, out, err = cli(capsys, "simulate", "--speed", "300")
    assert code == 130 and out == ""


def test_classify_json_is_one_object(capsys, tmp_path):
    code, out, err = cli(capsys, "classify", "--speeds", "300:310:10", "--periods", "8", "--transient", "20",
                         "--lyapunov-periods", "20", "--workers", "1", "--quiet", "--json")
    assert code == 0, err
    doc = json.loads(out)
    assert isinstance(doc, dict) and doc["command"] == "classify"
    assert [p["speed"] for p in doc["points"]] == [300.0, 310.0]


# --- one exit-code rule ---------------------------------------------------------------------


def test_the_exit_code_rule():
    assert run_exit_code(None, True) == EXIT_OK
    assert run_exit_code(None, None) == EXIT_OK
    assert run_exit_code(None, False) == EXIT_UNSETTLED
    assert run_exit_code("physical", True) == EXIT_PHYSICAL
    assert run_exit_code("numerical", False) == EXIT_NUMERICAL


@pytest.mark.parametrize("preset", ["paper-rigid", "paper-stator", "paper-rigid-calibrated"])
def test_show_preset_makes_a_parameter_file_of_your_own(capsys, tmp_path, preset):
    """The README's way to start a machine file: `show-preset NAME > my-machine.toml` loads as the preset."""
    from rotorrub import load_params

    code, out, _ = cli(capsys, "show-preset", preset)
    assert code == 0
    mine = tmp_path / "my-machine.toml"
    mine.write_text(out)
    assert load_params(mine).to_dict() == load_params(preset).to_dict()
