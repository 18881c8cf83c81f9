"""The mechanism XML format (docs/mechanism-xml.md): exact round trips, hand-written files, errors,
and the registered models' files in assets/mechanisms (STORM Sec. II: models stored as XML)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from text_compare import ATOL, RTOL, assert_same_text

from storm_core import Cable, Joint, Mechanism, SubLoop, analyze, save_mechanism
from storm_core.io import (
    Visual,
    analysis_csv,
    load_mechanism_xml,
    mechanism_from_xml,
    mechanism_to_xml,
    read_mechanism_document,
    write_library,
)

pytestmark = pytest.mark.numerics

X, Y, Z = [1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]


def assert_same_mechanism(a: Mechanism, b: Mechanism, *, exact: bool = True) -> None:
    """Field by field, arrays bit for bit (clearer failures than ``a == b``), then ``a == b`` itself.

    ``exact=False`` compares numbers within text_compare.RTOL/ATOL instead (a file written on another
    CPU against the builder run here: the last digit of a float may differ) and skips ``a == b``."""
    def same(x: object, y: object) -> bool:
        if exact:
            return bool(np.array_equal(x, y))  # type: ignore[arg-type]
        xa, ya = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        return xa.shape == ya.shape and bool(np.allclose(xa, ya, rtol=RTOL, atol=ATOL, equal_nan=True))

    def key(m: Mechanism) -> tuple[object, ...]:
        return m.name, m.topology, m.joint_order, m.loop_size

    assert key(a) == key(b)
    assert len(a.legs) == len(b.legs)

    def same_joint(j: Joint, k: Joint) -> None:
        assert (j.kind, j.name) == (k.kind, k.name) and same(j.pitch, k.pitch), (j.name, "pitch")
        assert (j.actuated, j.inverted) == (k.actuated, k.inverted)
        for field in ("point", "axes", "limits"):
            assert same(getattr(j, field), getattr(k, field)), (j.name, field)

    for la, lb in zip(a.legs, b.legs, strict=True):
        assert la.name == lb.name and len(la.elements) == len(lb.elements)
        for ea, eb in zip(la.elements, lb.elements, strict=True):
            assert type(ea) is type(eb)
            if isinstance(ea, Joint):
                assert isinstance(eb, Joint)
                same_joint(ea, eb)
            else:
                assert isinstance(ea, SubLoop) and isinstance(eb, SubLoop)
                assert ea.name == eb.name and len(ea.branches) == len(eb.branches)
                for ba, bb in zip(ea.branches, eb.branches, strict=True):
                    assert len(ba) == len(bb)
                    for j, k in zip(ba, bb, strict=True):
                        same_joint(j, k)
    assert len(a.carried) == len(b.carried)
    for j, k in zip(a.carried, b.carried, strict=True):
        same_joint(j, k)
    assert len(a.cables) == len(b.cables)
    for c, d in zip(a.cables, b.cables, strict=True):
        assert (c.name, c.link) == (d.name, d.link)
        assert same(c.anchor, d.anchor) and same(c.attachment, d.attachment)
    if exact:
        assert a == b  # the dataclass equality agrees


# ---- mechanisms to round-trip ------------------------------------------------------------------

def four_bar() -> Mechanism:
    """Planar four-bar (Sec. III-A), with a skew fourth axis so that unit axes are not round numbers."""
    return Mechanism.loop([Joint.revolute([0, 0, 0], Z, name="crank", actuated=True),
                           Joint.revolute([1, 2, 0], Z), Joint.revolute([4, 2.5, 0], Z),
                           Joint.revolute([3.5, 0, 0], [0.1, 0.2, 1.0])], platform_link=2, name="four-bar")


def delta_leg_subloop() -> Mechanism:
    """One Delta-like leg with a parallelogram sub-loop, plus a second plain leg."""
    u, n = np.array(Y), np.array([0.3, 0.0, 1.0])
    a, e, f = np.array([0.2, 0, 0]), np.array([0.45, 0, -0.1]), np.array([0.1, 0, -0.45])
    pa = SubLoop.of([Joint.revolute(e - 0.03 * u, n), Joint.revolute(f - 0.03 * u, n)],
                    [Joint.revolute(e + 0.03 * u, n), Joint.revolute(f + 0.03 * u, n)], name="Pa")
    leg1 = [Joint.revolute(a, u, actuated=True, limits=(-1.0, 1.5)), Joint.revolute(e, u), pa,
            Joint.revolute(f, u)]
    leg2 = [Joint.spherical([-0.2, 0, 0]),
            Joint.prismatic([-0.2, 0, 0], [0.3, 0.0, -0.45], actuated=True)]
    return Mechanism.parallel([leg1, leg2], name="delta-leg", leg_names=["arm", "strut"])


def exechon_like_hybrid() -> Mechanism:
    """Two RRPR legs and an SPR leg (Exechon, Fig. 7) carrying a spherical-revolute wrist."""
    def rrpr(a: np.ndarray, c: np.ndarray) -> list[Joint]:
        return [Joint.revolute(a, X), Joint.revolute(a, Y), Joint.prismatic(a, c - a, actuated=True),
                Joint.revolute(c, Y)]

    a1, c1 = np.array([0.4, 0, 0]), np.array([0.15, 0, 0.6])
    a2, c2 = np.array([-0.4, 0, 0]), np.array([-0.15, 0, 0.6])
    b3, c3 = np.array([0, 0.45, 0]), np.array([0, 0.15, 0.6])
    spr = [Joint.spherical(b3), Joint.prismatic(b3, c3 - b3, actuated=True), Joint.revolute(c3, X)]
    w = np.array([0.0, 0.0, 0.5])
    return Mechanism.hybrid([rrpr(a1, c1), rrpr(a2, c2), spr],
                            [Joint.spherical(w, name="wrist"),
                             Joint.revolute(w + [0, 0, -0.1], Z, name="spindle")],
                            name="exechon-like")


def cable_chain() -> Mechanism:
    """2R cable chain (Fig. 9c), four cables."""
    return Mechanism.serial([Joint.revolute([0, 0, 0], Z, name="shoulder"), Joint.revolute([1, 0, 0], Z)],
                            cables=[Cable([-0.5, 1, 0], [0.5, 0, 0], link=1, name="c1"),
                                    Cable([-0.5, -1, 0], [0.5, 0, 0], link=1),
                                    Cable([1.5, 1, 0], [1.8, 0, 0], link=2, name="c3"),
                                    Cable([1.5, -1, 0], [1.8, 0, 0], link=2, name="c4")],
                            name="cable-2r")


def every_joint_type() -> Mechanism:
    """One joint of each type, actuated freedoms, limits per freedom, a custom coordinate order."""
    joints = [
        Joint.revolute([0.1, 0.2, 0.3], [1, 2, 3], name="r", limits=(-0.5, 0.25)),
        Joint.prismatic([0.0, 0.0, 0.0], [3, -1, 2], name="p", actuated=True, limits=(0.0, 0.3)),
        Joint.helical([0, 1, 0], [0, 1, 1], 0.0125, name="h"),
        Joint.cylindrical([1, 0, 0], [1, 1, 0], name="c", actuated="P",
                          limits=[(-math.pi, math.pi), (0, 0.1)]),
        Joint.universal([0, 0, 1], X, [0, 1, 0.5], name="u", actuated=[True, False]),
        Joint.spherical([1e-17, 2.5e8, -3], axes=[[1, 0, 0], [1, 1, 0], [0, 1, 1]], name="s"),
        Joint.planar([0, 0, 2], [0, 1, 1], u=[1, 0, 0], name="e", actuated=2),
    ]
    mech = Mechanism.serial(joints, name="all <joints> & \"quotes\"")
    order = ("e", "u", "r", "s", "p", "h", "c")
    return Mechanism(mech.legs, mech.topology, mech.carried, mech.cables, mech.name, order)


MECHANISMS = {"loop": four_bar, "subloop": delta_leg_subloop, "hybrid": exechon_like_hybrid,
              "cables": cable_chain, "every-joint-type": every_joint_type}


@pytest.mark.parametrize("name", sorted(MECHANISMS))
def test_save_load_round_trip_is_exact(name: str, tmp_path: Path) -> None:
    mech = MECHANISMS[name]()
    path = save_mechanism(mech, tmp_path / f"{name}.xml")
    loaded = load_mechanism_xml(path)
    assert_same_mechanism(loaded, mech)
    # and again: saving the loaded mechanism writes the same bytes
    assert mechanism_to_xml(loaded) == path.read_text(encoding="utf-8")


def test_round_trip_keeps_the_analysis(tmp_path: Path) -> None:
    mech = exechon_like_hybrid()
    loaded = load_mechanism_xml(save_mechanism(mech, tmp_path / "h.xml"))
    assert analysis_csv(analyze(loaded)) == analysis_csv(analyze(mech))  # same process: repr round-trips


_finite = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, allow_subnormal=True)
_vec = st.tuples(_finite, _finite, _finite)
_axis = _vec.filter(lambda v: 1e-3 < float(np.linalg.norm(v)) < 1e6)


@settings(max_examples=60, deadline=None)
@given(points=st.lists(_vec, min_size=1, max_size=4), axes=st.lists(_axis, min_size=4, max_size=4),
       kinds=st.lists(st.sampled_from(["R", "P", "H", "C"]), min_size=1, max_size=4),
       pitch=_finite, lo=st.floats(-10, 0), hi=st.floats(0, 10))
def test_round_trip_property(points: list[tuple[float, float, float]], axes: list[tuple[float, float, float]],
                             kinds: list[str], pitch: float, lo: float, hi: float) -> None:
    # Random points, any axis lengths (re-normalized by Joint), random limits: read back bit for bit.
    joints = []
    for i, kind in enumerate(kinds):
        p = points[i % len(points)]
        joints.append(Joint.from_spec(kind, point=p, axis=axes[i], pitch=pitch if kind == "H" else 0.0,
                                      name=f"j{i}", actuated=i % 2 == 0, limits=(lo, hi)))
    mech = Mechanism.serial(joints, name="random")
    assert_same_mechanism(mechanism_from_xml(mechanism_to_xml(mech)), mech)


def test_visuals_description_and_source_round_trip(tmp_path: Path) -> None:
    mech = cable_chain()
    pose = np.eye(4)
    pose[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
    pose[:3, 3] = [0.1, 0.2, 0.3]
    vis = {"link1": (Visual("meshes/upper.stl", [0.5, 0.5, 2.0], pose, "upper"),)}
    path = save_mechanism(mech, tmp_path / "m.xml", description="a <2R> arm & cables", source="Fig. 9c",
                          visuals=vis)
    doc = read_mechanism_document(path)
    assert_same_mechanism(doc.mechanism, mech)
    assert (doc.description, doc.source) == ("a <2R> arm & cables", "Fig. 9c")
    (v,) = doc.visuals["link1"]
    # the mesh resolved against the file's folder (storm_core.io._visuals.MeshSearch), inside it: no problem
    assert Path(v.mesh) == (tmp_path / "meshes" / "upper.stl").resolve() and v.problem == ""
    assert v.source_link == "upper"
    assert np.array_equal(v.scale, [0.5, 0.5, 2.0]) and np.array_equal(v.pose, pose)


def test_hand_written_file_with_defaults() -> None:
    text = """<?xml version="1.0"?>
    <mechanism version="1" topology="serial" name="hand">
      <!-- comments are fine -->
      <leg>
        <joint type="P" axis="0 0 2"/>
        <joint type="S" point="1 2 3"/>
        <joint type="E" point="0 0 1" normal="0 0 5" u="1 1 0"/>
        <joint type="C" point="0 0 0" axis="1 0 0" actuated="false true" limits="-1 1"/>
      </leg>
    </mechanism>"""
    m = mechanism_from_xml(text)
    p, s, e, c = m.joints
    # P: point defaults to the origin, axis normalized
    assert np.array_equal(p.point, [0, 0, 0]) and np.array_equal(p.axes, [[0, 0, 1]])
    # S: default axes are the world axes
    assert np.array_equal(s.axes, np.eye(3))
    # E from normal + u: u = (1, 1, 0)/sqrt 2, v = n x u = (-1, 1, 0)/sqrt 2, n = z
    r = 1 / math.sqrt(2)
    assert np.allclose(e.axes, [[r, r, 0], [-r, r, 0], [0, 0, 1]], atol=1e-15)
    # C: one flag per freedom (R, P), one limit pair for both freedoms
    assert c.actuated == (False, True)
    assert np.array_equal(c.limits, [[-1, 1], [-1, 1]])
    # unnamed joints get the Mechanism's default names, serial chain: "<kind><i>"
    assert [j.name for j in m.joints] == ["P1", "S2", "E3", "C4"]


# ---- errors: one line naming the file, the element and the problem --------------------------------

GOOD_JOINT = '<joint type="R" name="a" point="0 0 0" axis="0 0 1"/>'
V1 = 'version="1"'


def _file(tmp_path: Path, body: str, version: str = 'version="1"', name: str = "bad.xml") -> Path:
    path = tmp_path / name
    path.write_text(f'<?xml version="1.0"?>\n<mechanism {version} topology="serial" name="t">\n{body}\n'
                    "</mechanism>\n", encoding="utf-8")
    return path


@pytest.mark.parametrize(("body", "version", "expected"), [
    (f"<leg>{GOOD_JOINT}<joint type='X' name='j' point='0 0 0' axis='0 0 1'/></leg>", V1,
     r"bad\.xml:3: <joint> #2 'j': unknown joint type 'X'"),
    ("<leg></leg>", V1, r"bad\.xml:3: <leg> #1: a leg needs at least one <joint> \(it does not reach"),
    ("<leg>\n<joint type='P' name='leg2.P' axis='0 0 0'/></leg>", V1,
     r"bad\.xml:4: <joint> #1 'leg2\.P': axis: zero-length axis \('0 0 0'\)"),
    ("<leg><joint type='R' name='r' axis='0 0 1'/></leg>", V1,
     r"bad\.xml:3: <joint> #1 'r': missing attribute 'point'"),
    ("<leg><joint name='r' point='0 0 0' axis='0 0 1'/></leg>", V1,
     r"<joint> #1 'r': missing attribute 'type'"),
    ("<leg><joint type='H' name='h' point='0 0 0' axis='0 0 1'/></leg>", V1,
     r"<joint> #1 'h': missing attribute 'pitch'"),
    ("<leg><joint type='R' name='r' point='0 0 x' axis='0 0 1'/></leg>", V1,
     r"<joint> #1 'r': point: cannot read '0 0 x' as numbers"),
    ("<leg><joint type='R' name='r' point='0 0' axis='0 0 1'/></leg>", V1,
     r"<joint> #1 'r': point: expected 3 numbers"),
    ("<leg><joint type='U' name='u' point='0 0 0' axis='0 0 1' axis2='0 0 2'/></leg>", V1,
     r"<joint> #1 'u': axis1 and axis2 are parallel"),
    ("<leg><joint type='C' name='c' point='0 0 0' axis='0 0 1' actuated='true true true'/></leg>", V1,
     r"<joint> #1 'c': actuated: expected 1 or 2 flags"),
    ("<leg><joint type='R' name='r' point='0 0 0' axis='0 0 1' limits='1 0'/></leg>", V1,
     r"<joint> #1 'r': limits: each range must be \(lower, upper\)"),
    ("<leg><joint type='R' name='r' point='0 0 0' axis='0 0 1' colour='red'/></leg>", V1,
     r"<joint> #1 'r': unknown attribute 'colour'"),
    (f"<leg>{GOOD_JOINT}</leg><linkage/>", V1, r"bad\.xml:3: <linkage> #1: unexpected element"),
    (f"<leg>{GOOD_JOINT}{GOOD_JOINT}</leg>", V1,
     r"bad\.xml:2: <mechanism> 't': joint name 'a' is used twice"),
    (f"<leg>{GOOD_JOINT}</leg><cable link='5' anchor='0 0 0' attachment='1 0 0'/>", V1,
     r"<mechanism> 't': cables\[0\]: link 5 out of range"),
    (f"<leg>{GOOD_JOINT}</leg><cable anchor='0 0 0' attachment='1 0 0'/>", V1,
     r"<cable> #1: missing attribute 'link'"),
    (f"<leg>{GOOD_JOINT}</leg><joint_order><item joint='zz'/></joint_order>", V1,
     r"joint_order: must list every joint once"),
    (f"<leg>{GOOD_JOINT}</leg>", 'version="3"',
     r"bad\.xml:2: <mechanism> 't': unsupported format version '3'"),
    (f"<leg>{GOOD_JOINT}</leg>", "", r"bad\.xml:2: <mechanism> 't': missing attribute 'version'"),
    (f"<leg>{GOOD_JOINT}</leg", V1, r"bad\.xml:\d+: malformed XML: "),
])
def test_bad_file_is_one_line_naming_file_element_problem(tmp_path: Path, body: str, version: str,
                                                          expected: str) -> None:
    path = _file(tmp_path, body, version)
    with pytest.raises(ValueError, match=expected) as info:
        load_mechanism_xml(path)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(str(path))


def test_wrong_root_and_empty_mechanism(tmp_path: Path) -> None:
    robot = tmp_path / "robot.xml"
    robot.write_text("<robot name='r'/>", encoding="utf-8")
    with pytest.raises(ValueError, match=r"robot\.xml:1: <robot> 'r': the root element must be <mechanism>"):
        load_mechanism_xml(robot)
    with pytest.raises(ValueError, match=r"a mechanism needs at least one <leg>"):
        load_mechanism_xml(_file(tmp_path, ""))


def test_missing_file_is_file_not_found_naming_the_path(tmp_path: Path) -> None:
    missing = tmp_path / "nope" / "model.xml"
    with pytest.raises(FileNotFoundError, match=str(missing)):
        load_mechanism_xml(missing)


def test_entities_are_not_expanded(tmp_path: Path) -> None:
    # An external entity must not be read (no file access from a model file).
    secret = tmp_path / "secret.txt"
    secret.write_text("SECRET", encoding="utf-8")
    text = (f'<?xml version="1.0"?><!DOCTYPE m [<!ENTITY e SYSTEM "file://{secret}">]>'
            '<mechanism version="1" topology="serial"><description>&e;</description>'
            f"<leg>{GOOD_JOINT}</leg></mechanism>")
    path = tmp_path / "ent.xml"
    path.write_text(text, encoding="utf-8")
    # refused outright (issue 10): every loader would otherwise drop or expand it differently
    with pytest.raises(ValueError, match=r"ent\.xml:1: a <!DOCTYPE> declaration .* is not supported") as info:
        read_mechanism_document(path)
    assert "SECRET" not in str(info.value)


# ---- the registered models as files ---------------------------------------------------------------

def _library_names() -> list[str]:
    from storm_core.library._library import library_names

    return list(library_names())


def _asset(name: str) -> Path:
    import storm_assets

    path: Path = storm_assets.asset_path("mechanisms", f"{name}.xml")
    return path


@pytest.mark.parametrize("name", _library_names())
def test_library_file_loads_to_the_builders_analysis(name: str) -> None:
    from storm_core.library._library import load_mechanism

    path = _asset(name)
    assert path.is_file(), f"{path} missing: run `python -m storm_core.library._write_library`"
    from_file = load_mechanism_xml(path)
    built = load_mechanism(name)
    assert_same_mechanism(from_file, built, exact=False)
    a, b = analyze(from_file), analyze(built)
    assert (a.dof, a.motion_type, a.mobility, a.cgk, a.redundant_constraints) == \
        (b.dof, b.motion_type, b.mobility, b.cgk, b.redundant_constraints)
    assert_same_text(analysis_csv(b), analysis_csv(a), f"CSV of {name} from {path.name}")


def test_library_files_are_up_to_date(tmp_path: Path) -> None:
    written = write_library(tmp_path)
    assert sorted(p.name for p in written) == sorted(f"{n}.xml" for n in _library_names())
    folder = _asset("x").parent
    on_disk = sorted(p.name for p in folder.glob("*.xml"))
    assert on_disk == sorted(p.name for p in written), "stale or missing files in assets/mechanisms"
    for p in written:
        # numbers within text_compare.RTOL: the last digit of a float differs across CPUs and BLAS kernels
        assert_same_text(p.read_text(encoding="utf-8"), (folder / p.name).read_text(encoding="utf-8"),
                         f"{p.name} is out of date (run `python -m storm_core.library._write_library`)")


@pytest.mark.parametrize("where, text", [("coefficient", "nan"), ("value", "inf"), ("precision", "nan")])
def test_non_finite_coupling_numbers_and_precision_are_one_line_errors(where: str, text: str) -> None:
    """A coupling's coefficient and value and the root's precision must be finite numbers (a NaN would
    make every analysis of the mechanism silently wrong): refused with the element and the text."""
    numbers = {"coefficient": "1", "value": "0", "precision": "1e-9"} | {where: text}
    xml = f"""<mechanism version="1" name="pair" topology="serial" precision="{numbers['precision']}">
  <leg name="chain">
    <joint type="R" name="a" point="0 0 0" axis="0 0 1"/>
    <joint type="R" name="b" point="1 0 0" axis="0 0 1"/>
  </leg>
  <coupling name="mimic" value="{numbers['value']}">
    <term coordinate="a" coefficient="{numbers['coefficient']}"/>
    <term coordinate="b" coefficient="-1"/>
  </coupling>
</mechanism>"""
    with pytest.raises(ValueError, match=rf"{where}: expected a finite number, got '{text}'$"):
        mechanism_from_xml(xml)
