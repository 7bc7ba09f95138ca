"""Parameter layer: presets match the paper's tables, bad input is refused clearly."""

from __future__ import annotations

import math

import pytest

from rotorrub.params import ParameterError, coefficients, load_params, preset_names, preset_text, to_toml

# Paper Table 1 / Table 2 (MODEL.md section 6), SI units.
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
    assert rigid.k == 2.5e7 and stator.k == 2.5e7  # MODEL.md section 6 assumption
    assert literal.k == 2.5e4  # Table 1 as printed
    # Assumed bearing values (MODEL.md section 6), kept separate from h.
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
    assert p.ks == 7.5e10 and p.stator == "dynamic" and p.n_states == 12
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
    assert load_params("paper-rigid", c1=0.0, c2=0.0, cs=0.0).c1 == 0.0


def test_bad_sources(tmp_path):
    with pytest.raises(ParameterError, match="unknown preset"):
        load_params("no-such-preset")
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
