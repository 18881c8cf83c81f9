"""Design parameters: declared by the registered models and by mechanism XML files (version 2), checked
against their ranges, and a file rebuilt for new values without parsing it again."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import storm_core as sc
from storm_core.io import read_parametric
from storm_core.library import LIBRARY, DesignParameter, ParametricModel

DATA = Path(__file__).parent / "data"
RPS = DATA / "parametric-3-rps.xml"


def test_each_registered_model_declares_its_scalar_dimensions() -> None:
    for entry in LIBRARY:
        assert isinstance(entry, ParametricModel)
        defaults = entry.parameters
        for p in entry.design_parameters:
            assert p.low <= p.default <= p.high
            assert p.default == defaults[p.name]  # the builder's own default
    names = [p.name for p in LIBRARY["3-rps"].design_parameters]
    assert names == ["base_radius", "platform_radius", "height"]
    assert [p.name for p in LIBRARY["exechon"].design_parameters][:2] == ["base_half_width",
                                                                          "platform_half_width"]
    assert {p.name for p in LIBRARY["four-bar"].design_parameters} >= {"ground", "crank", "coupler", "rocker"}


def test_a_registered_model_builds_for_values_within_range() -> None:
    m = LIBRARY["3-rps"].build_design(height=0.6, platform_radius=0.2)
    # S of leg 1 at (platform_radius, 0, height) by the builder's definition
    np.testing.assert_allclose(m.joints[2].point, [0.2, 0.0, 0.6], atol=1e-15)
    with pytest.raises(ValueError, match=r"mechanism '3-rps': parameter 'height': value 0.9 is outside its "
                                         r"range \[0.2, 0.8\]"):
        LIBRARY["3-rps"].build_design(height=0.9)
    with pytest.raises(ValueError, match=r"unknown design parameter\(s\) heigth"):
        LIBRARY["3-rps"].build_design(heigth=0.5)


def test_the_parameter_type_checks_itself() -> None:
    with pytest.raises(ValueError, match="default 2 is outside its range"):
        DesignParameter("h", 2.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="identifier"):
        DesignParameter("1h", 0.5, 0.0, 1.0)
    with pytest.raises(ValueError, match="finite"):
        DesignParameter("h", 0.5, 0.0, math.inf)
    assert DesignParameter("a", 0.1, 0.0, 1.0, "rad").check(0.25) == 0.25


def test_the_parametric_file_is_the_library_model_for_every_value() -> None:
    doc = read_parametric(RPS)
    assert [p.name for p in doc.design_parameters] == ["base_radius", "platform_radius", "height"]
    for values in ({}, {"height": 0.55}, {"base_radius": 0.42, "platform_radius": 0.11, "height": 0.3}):
        m, ref = doc.build_design(**values), LIBRARY["3-rps"].build_design(**values)
        for a, b in zip(m.joints, ref.joints, strict=True):
            assert (a.name, a.kind, a.actuated) == (b.name, b.kind, b.actuated)
            np.testing.assert_allclose(a.point, b.point, atol=1e-12)
            np.testing.assert_allclose(a.axes, b.axes, atol=1e-12)
    # hand: leg 2's S at platform_radius (cos 120°, sin 120°) at the height
    m = doc.build_design(platform_radius=0.2, height=0.5)
    np.testing.assert_allclose(m.joints[5].point, [-0.1, 0.2 * math.sqrt(3) / 2, 0.5], atol=1e-15)
    # the usual loader: defaults, or values
    np.testing.assert_allclose(sc.load(RPS).joints[2].point, [0.15, 0.0, 0.4])
    np.testing.assert_allclose(sc.load(RPS, height=0.7).joints[2].point, [0.15, 0.0, 0.7])


def _write(tmp_path: Path, body: str, version: str = "2") -> Path:
    p = tmp_path / "model.xml"
    p.write_text(f'<mechanism version="{version}" name="m" topology="serial">\n{body}\n</mechanism>\n')
    return p


JOINT = '<leg><joint type="R" name="j" point="{r} 0 0" axis="0 0 1"/></leg>'
PARAM = '<parameter name="r" default="0.3" min="0.1" max="0.5"/>'


@pytest.mark.parametrize(("body", "message"), [
    (PARAM + JOINT.replace("{r}", "{rr}"),
     r"model.xml:2: <joint> #1 'j': point: unknown parameter 'rr' in '\{rr\}' \(parameters: r\)"),
    ('<parameter name="r" default="0.9" min="0.1" max="0.5"/>' + JOINT,
     r"model.xml:2: <parameter> #1 'r': default 0.9 is outside its range \[0.1, 0.5\]"),
    ('<parameter name="r" default="0.3"/>' + JOINT, r"<parameter> #1 'r': a parameter needs its range"),
    ('<parameter name="r" default="x" min="0" max="1"/>' + JOINT, r"default: expected a number, got 'x'"),
    (PARAM + PARAM + JOINT, r"<parameter> #2 'r': a parameter 'r' is already declared"),
    (PARAM + JOINT.replace("{r}", "{__import__('os')}"), r"<joint> #1 'j': point: .*unknown function"),
    (PARAM + JOINT.replace("{r}", "{r.real}"), r"<joint> #1 'j': point: .*only numbers"),
    (PARAM + JOINT.replace("{r}", "{r +}"), r"cannot read '\{r \+\}' as an expression"),
    (PARAM + JOINT.replace("{r}", "{r} }"), r"unbalanced braces"),
    (PARAM.replace('min="0.1"', 'min="0.1" step="1"'), r"<parameter> #1 'r': unknown attribute 'step'"),
])
def test_bad_declarations_and_references_are_one_line_errors(tmp_path: Path, body: str, message: str) -> None:
    p = _write(tmp_path, body)
    with pytest.raises(ValueError, match=message) as info:
        sc.load(p)
    assert "\n" not in str(info.value)
    assert str(p) in str(info.value)


def test_values_are_checked_and_version_1_has_no_parameters(tmp_path: Path) -> None:
    doc = read_parametric(_write(tmp_path, PARAM + JOINT))
    np.testing.assert_allclose(doc.build_design(r=0.2).joints[0].point, [0.2, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"model.xml:2: <parameter> #1 'r': value 0.7 is outside its range"):
        doc.build_design(r=0.7)
    with pytest.raises(ValueError, match=r"model.xml: unknown design parameter\(s\) s \(parameters: r\)"):
        doc.build_design(s=0.2)
    with pytest.raises(ValueError, match=r"need format version 2"):
        sc.load(_write(tmp_path, PARAM + JOINT, version="1"))
    # a value making the geometry invalid names the element
    axis = '<leg><joint type="R" name="j" point="0 0 0" axis="{r - 0.3} 0 0"/></leg>'
    doc = read_parametric(_write(tmp_path, PARAM + axis))
    with pytest.raises(ValueError, match=r"<joint> #1 'j': axis: zero-length axis"):
        doc.build_design()
    assert doc.build_design(r=0.4).joints[0].axes[0][0] == pytest.approx(1.0)
