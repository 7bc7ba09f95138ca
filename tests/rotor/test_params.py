"""Parameter layer: presets match the paper's tables, bad input is refused clearly."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest

from rotorrub.rotor.params import (
    ParameterError,
    Params,
    check_params,
    check_speed,
    coefficients,
    is_preset_name,
    load_params,
    parse_assignments,
    preset_names,
    preset_text,
    to_toml,
)
from rotorrub.rotor.models.model import rotor_model

# Paper Table 1 / Table 2 (docs/model.md section 6), SI units.
TABLE_1 = dict(m1=32.0, m2=4.0, c1=2100.0, c2=1050.0, ks1=7.5e6, r0=0.02e-3, beta=math.pi / 4, em=0.05e-3, h=0.11e-3, g=9.8, f=0.1)
TABLE_2 = dict(ms=10.0, cs=2100.0, ks=7.5e6)


def test_presets_are_the_paper_tables():
    assert set(preset_names()) >= {"paper-rigid", "paper-stator", "paper-rigid-literal"}
    rigid = load_params("paper-rigid")
    stator = load_params("paper-stator")
    literal = load_params("paper-rigid-literal")
    for key, value in {**TABLE_1, **TABLE_2}.items():
        for p in (rigid, stator, literal):
            assert getattr(p, key) == pytest.approx(value, rel=1e-15), key
    assert (rigid.stator, stator.stator, literal.stator) == ("rigid", "dynamic", "rigid")
    assert rigid.k == 2.5e7 and stator.k == 2.5e7  # docs/model.md section 6 assumption
    assert literal.k == 2.5e4  # Table 1 as printed
    # Assumed bearing values (docs/model.md section 6), kept separate from h.
    assert (rigid.mu, rigid.R, rigid.L, rigid.c) == (0.018, 25e-3, 12e-3, 0.11e-3)


def test_every_assumption_is_commented_in_the_preset_files():
    for name in ("paper-rigid", "paper-stator"):
        text = preset_text(name)
        assert text.count("ASSUMPTION") >= 3, name  # shaft stiffness, bearing, stator weight
        for line in text.splitlines():
            if "=" in line and not line.lstrip().startswith("#"):
                assert "#" in line, f"{name}: value without unit comment: {line!r}"


def test_nondimensional_coefficients_by_hand():
    p = load_params("paper-rigid")
    W = 300.0
    q = coefficients(p, W)
    assert q[0] == pytest.approx(2100 / (32 * W))  # c1 / (m1 W)
    assert q[1] == pytest.approx(2.5e7 / (32 * W**2))  # k / (m1 W^2)
    assert q[5] == pytest.approx(9.8 / (W**2 * 0.11e-3))  # g / (W^2 h)
    bow = 2.5e7 * 0.02e-3 / (32 * W**2 * 0.11e-3)
    assert q[3] == pytest.approx(0.05 / 0.11 + bow * math.cos(math.pi / 4))
    film = 0.018 * 25e-3 * 12e-3 * (25 / 0.11) ** 2 * (12 / 50) ** 2 / (4 * W * 0.11e-3)
    assert q[9] == pytest.approx(film)


def test_overrides_and_files(tmp_path):
    p = load_params("paper-rigid", ks=7.5e10, stator="dynamic")
    assert p.ks == 7.5e10 and p.stator == "dynamic" and rotor_model(p).n_states == 12
    assert load_params("paper-rigid", {"mu": "0.02"}).mu == 0.02  # strings as from --set
    f = tmp_path / "mine.toml"
    f.write_text('extends = "paper-stator"\n[stator]\nks = 1e8  # N/m\n')
    mine = load_params(f)
    assert mine.ks == 1e8 and mine.stator == "dynamic" and mine.m1 == 32.0
    full = tmp_path / "full.toml"
    full.write_text(to_toml(p))
    assert load_params(full) == p


@pytest.mark.parametrize(
    "overrides, field",
    [
        ({"m1": 0.0}, "m1"),
        ({"m2": -4.0}, "m2"),
        ({"ms": 0.0}, "ms"),
        ({"k": -1.0}, "k"),
        ({"ks1": 0.0}, "ks1"),
        ({"ks": -7.5e6}, "ks"),
        ({"h": 0.0}, "h"),
        ({"c": -1e-4}, "c"),
        ({"c1": -1.0}, "c1"),
        ({"cs": -0.1}, "cs"),
        ({"f": -0.1}, "f"),
        ({"mu": "abc"}, "mu"),
        ({"m1": "nan"}, "m1"),
        ({"stator": "floppy"}, "stator"),
        ({"bearing": "ball"}, "bearing"),
        ({"nonsense": 1.0}, "nonsense"),
    ],
)
def test_bad_values_name_the_field(overrides, field):
    with pytest.raises(ParameterError) as info:
        load_params("paper-rigid", overrides)
    msg = str(info.value)
    assert field in msg and "\n" not in msg


def test_zero_damping_is_allowed():
    p = load_params("paper-stator", c1=0.0, c2=0.0, cs=0.0)
    assert (p.c1, p.c2, p.cs) == (0.0, 0.0, 0.0)


def test_bad_sources(tmp_path):
    with pytest.raises(ParameterError, match="unknown preset"):
        load_params("no-such-preset")
    with pytest.raises(ParameterError, match="not found"):
        load_params("no-such-file.toml")  # a .toml name is a file, never looked up as a preset
    with pytest.raises(ParameterError, match="not found"):
        load_params(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("m1 = [\n")
    with pytest.raises(ParameterError, match="malformed TOML"):
        load_params(bad)
    partial = tmp_path / "partial.toml"
    partial.write_text("m1 = 3.0\n")
    with pytest.raises(ParameterError, match="missing parameter"):
        load_params(partial)


def test_speed_must_be_positive():
    p = load_params("paper-rigid")
    for bad in (0.0, -10.0, float("nan")):
        with pytest.raises(ValueError):
            coefficients(p, bad)


# ---- where parameters come from, and input that would be ignored ----------


def test_preset_rule_needs_no_file_system():
    # The rule is a property of the text alone: separators or a .toml suffix make a file.
    for name in ("paper-rigid", "my-machine", "paper-stator-calibrated"):
        assert is_preset_name(name)
    for source in ("./paper-rigid", "dir/x", "x.toml", "X.TOML", Path("paper-rigid"), f"a{os.sep}b"):
        assert not is_preset_name(source)


def test_files_named_like_presets_in_the_cwd_do_not_hijack_them(tmp_path, monkeypatch):
    """A folder `paper-rigid` and a file `paper-stator` in the cwd: the packaged presets are still read."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "paper-rigid").mkdir()
    (tmp_path / "paper-stator").write_text('extends = "paper-rigid"\nm1 = 99.0\n')
    assert load_params("paper-rigid").stator == "rigid"
    stator = load_params("paper-stator")
    assert stator.stator == "dynamic" and stator.m1 == 32.0  # the packaged Table 2, not the file
    assert load_params("paper-stator") == load_params(Path(preset_path("paper-stator")))
    # The file itself is still reachable, as a path.
    mine = load_params(Path("paper-stator"))
    assert mine.m1 == 99.0 and mine.stator == "rigid"
    assert load_params("./paper-stator") == mine
    # A file whose name is no preset is not guessed at either; the message says how to name it.
    (tmp_path / "mine").write_text('extends = "paper-rigid"\n')
    with pytest.raises(ParameterError, match=r"unknown preset 'mine'.*for the file 'mine', give './mine'"):
        load_params("mine")
    assert load_params("./mine") == load_params("paper-rigid")


def preset_path(name: str) -> str:
    from importlib import resources

    return str(resources.files("rotorrub.rotor.params.presets").joinpath(f"{name}.toml"))


def test_relative_extends_is_read_from_the_containing_file_not_the_cwd(tmp_path, monkeypatch):
    machines = tmp_path / "machines"
    machines.mkdir()
    (machines / "base.toml").write_text('extends = "paper-rigid"\nks1 = 5e6\n')
    (machines / "mine.toml").write_text('extends = "base.toml"\nf = 0.2\n')
    # A decoy base.toml in the cwd that must not be used (dynamic stator, other m1).
    work = tmp_path / "work"
    work.mkdir()
    (work / "base.toml").write_text('extends = "paper-stator"\nm1 = 1.0\n')
    monkeypatch.chdir(work)
    p = load_params(machines / "mine.toml")
    assert (p.stator, p.m1, p.ks1, p.f) == ("rigid", 32.0, 5e6, 0.2)
    # Same answer from any cwd, given relatively.
    monkeypatch.chdir(tmp_path)
    assert load_params("machines/mine.toml") == p


def test_missing_extends_target_names_the_referencing_file(tmp_path):
    mine = tmp_path / "mine.toml"
    mine.write_text('extends = "gone.toml"\n')
    with pytest.raises(ParameterError) as info:
        load_params(mine)
    msg = str(info.value)
    assert msg.startswith(f"{mine}: extends = 'gone.toml'") and str(tmp_path / "gone.toml") in msg
    mine.write_text('extends = "paper-rigd"\n')
    with pytest.raises(ParameterError, match=r"mine.toml: extends = 'paper-rigd': unknown preset"):
        load_params(mine)


def test_extends_cycle_is_refused(tmp_path):
    (tmp_path / "a.toml").write_text('extends = "b.toml"\n')
    (tmp_path / "b.toml").write_text('extends = "a.toml"\n')
    with pytest.raises(ParameterError, match="cycle"):
        load_params(tmp_path / "a.toml")


@pytest.mark.parametrize("line, key", [('m1 = "32"', "m1"), ('ks = "7.5e6"', "ks"), ("h = true", "h")])
def test_toml_values_must_be_numbers(tmp_path, line, key):
    f = tmp_path / "mine.toml"
    f.write_text(f'extends = "paper-stator"\n{line}\n')
    with pytest.raises(ParameterError) as info:
        load_params(f)
    assert key in str(info.value) and "\n" not in str(info.value)
    # The same value written as a number is accepted, and equals the override given as a string.
    f.write_text('extends = "paper-stator"\nm1 = 32\n')
    assert load_params(f).m1 == load_params("paper-stator", m1="32").m1 == 32.0


def test_unknown_key_in_a_file_names_the_file(tmp_path):
    f = tmp_path / "mine.toml"
    f.write_text('extends = "paper-rigid"\nmass = 3.0\n')
    with pytest.raises(ParameterError, match=r"mine.toml: unknown parameter 'mass'"):
        load_params(f)


def test_keys_the_model_ignores_are_refused_as_sweeps_refuse_them():
    """One rule (Params.check_used) for setting and sweeping: ks means nothing to a rigid stator."""
    with pytest.raises(ParameterError, match=r"^ks: unused with stator = rigid, so setting it changes nothing"):
        load_params("paper-rigid", ks=1.0)
    with pytest.raises(ParameterError, match=r"^mu: unused with bearing = rigid"):
        load_params("paper-rigid", bearing="rigid", mu=0.02)
    # With the model that uses it, the same key is accepted; the rule depends on the final model.
    assert load_params("paper-rigid", stator="dynamic", ks=1.0).ks == 1.0
    from rotorrub.dynamics.integrate import Auto
    from rotorrub.sweeps.grid import Axis
    from rotorrub.sweeps.plan import SweepSpec

    with pytest.raises(ParameterError, match=r"^ks: unused with stator = rigid, so sweeping it changes nothing"):
        SweepSpec(params=load_params("paper-rigid"), axis=Axis("ks", np.array([1e6, 1e7])), solver=Auto(), speed=300.0)


def test_duplicates_are_refused():
    with pytest.raises(ParameterError, match=r"--set ks: given twice \('1' and '2'\)"):
        parse_assignments(["ks=1", "mu=3", "ks=2"])
    with pytest.raises(ParameterError, match="given twice"):
        load_params("paper-stator", {"ks": 1.0}, ks=2.0)
    assert parse_assignments(["ks=1", "mu=3"]) == {"ks": "1", "mu": "3"}


@pytest.mark.parametrize("speed", [True, False, 0, -1.0, float("nan"), float("inf"), "fast", None])
def test_speed_rule(speed):
    with pytest.raises(ParameterError, match="^speed: "):
        check_speed(speed)


def test_speed_rule_accepts_numbers():
    assert check_speed(361) == 361.0 and check_speed(np.float32(2.5)) == 2.5
    with pytest.raises(ParameterError, match="'100' is not a number"):  # text is not a speed, although float() takes it
        check_speed("100")
    p = load_params("paper-rigid")
    with pytest.raises(ParameterError, match="flag, not a speed"):
        coefficients(p, True)
    # True would have been 1 rad/s: the coefficients at speed 1 are what it silently gave before.
    assert coefficients(p, 1.0)[1] == pytest.approx(p.k / p.m1)


def test_a_dict_is_not_params():
    with pytest.raises(TypeError, match="load_params"):
        check_params({"m1": 32.0}, "simulate")
    p = load_params("paper-rigid")
    assert check_params(p, "simulate") is p


def test_initial_journal_inside_the_clearance():
    """|journal| / c = hypot(x2, y2) h / c must stay below max_eccentricity (the failure threshold)."""
    p = load_params("paper-rigid", c=0.22e-3)  # c/h = 2
    y = np.zeros(8)
    limit = p.max_eccentricity * p.c / p.h  # in units of h
    y[4], y[6] = 0.6 * limit, 0.79 * limit  # hypot = 0.99 of the limit
    rotor_model(p).check_journal_start(p, y)
    y[6] = 0.81 * limit  # hypot = 1.006 of the limit
    with pytest.raises(ParameterError, match="outside the bearing clearance"):
        rotor_model(p).check_journal_start(p, y)
    # A pinned journal (rigid bearing) has no clearance to leave.
    rigid = Params(**{**p.to_dict(), "bearing": "rigid"})
    rotor_model(rigid).check_journal_start(rigid, y)


def test_a_speed_too_low_to_scale_is_refused_by_the_library_itself():
    """The coefficients grow as 1/speed^2: at 1e-320 rad/s they overflow; every entry point says so, naming speed."""
    import rotorrub
    from rotorrub.rotor.params.nondim import coefficients

    p = load_params("paper-rigid")
    with pytest.raises(ParameterError, match=r"^speed: .*too slow to scale .*\(k / \(m1 speed\^2\) grows"):
        coefficients(p, 1e-200)
    with pytest.raises(ParameterError, match="^speed: .*too slow to scale"):
        rotorrub.simulate(p, 1e-200)
    with pytest.raises(ParameterError, match="^speed: .*subnormal"):
        coefficients(p, 1e-320)
    assert np.all(np.isfinite(coefficients(p, 1e-3)))  # slow but representable: accepted


@pytest.mark.parametrize("key, value, needle", [
    ("h", 1e-320, "h: 1e-320 is a subnormal number (radial rub clearance"),
    ("c", 1e-320, "c: 1e-320 is a subnormal number (journal bearing radial clearance"),
    ("c1", 5e-324, "c1: 5e-324 is a subnormal number (disk (shaft) viscous damping [N s/m]); give a value of at least 2.23e-308 (or 0"),
    ("em", 1e308, "em: 1e+308 m is beyond any machine (mass eccentricity"),
    ("ks1", 1e300, "ks1: 1e+300 N/m is beyond any machine (disk-stator contact (rub) stiffness"),
    ("c", 1e-300, "c: 1e-300 makes the dimensionless coefficient mu R L (R/c)^2"),
])
def test_a_parameter_that_cannot_be_scaled_is_named_not_the_speed(key, value, needle):
    """A subnormal value, or one whose ratio in the equations overflows at every speed, is the parameter's
    fault: Params names it (the message used to blame the speed: "361 rad/s is too slow")."""
    with pytest.raises(ParameterError) as exc:
        load_params("paper-rigid", {key: value})
    assert str(exc.value).startswith(needle), str(exc.value)
    assert "speed" not in str(exc.value).split(":")[0]


def test_a_tiny_clearance_that_still_scales_is_accepted():
    """Small but normal values whose coefficients are floats at every speed stay allowed."""
    p = load_params("paper-rigid", {"h": 1e-305, "c1": 0.0})
    assert np.all(np.isfinite(coefficients(p, 361.0)))
