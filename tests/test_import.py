"""URDF (yourdfpy) and SDF import, STL link visuals (trimesh), and the storm loop-closure extension
(STORM Sec. II: SDF, URDF and STL files into the toolbox; rules in docs/mechanism-xml.md).

Every expected joint screw is derived by hand from the fixture's numbers, in the comments."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from storm_core import Joint, Mechanism, analyze, save_mechanism
from storm_core.io import ImportedModel, load_sdf, load_urdf, read_mechanism, read_mechanism_document

pytestmark = pytest.mark.numerics

DATA = Path(__file__).resolve().parent / "data"
BOX_EXTENTS = 0.1  # the fixture mesh: a cube of side 0.1 m centred on its frame


def screw(point: list[float], axis: list[float]) -> np.ndarray:
    """Unit zero-pitch twist [u; p × u] (eq. 1)."""
    u = np.asarray(axis, float) / np.linalg.norm(axis)
    return np.concatenate([u, np.cross(point, u)])


def by_name(model: ImportedModel) -> dict[str, Joint]:
    return {j.name: j for j in model.mechanism.joints}


@pytest.fixture()
def mesh_folder(tmp_path: Path) -> Path:
    """A folder with meshes/box.stl (a trimesh cube) and copies of the fixtures that use it."""
    import trimesh

    (tmp_path / "meshes").mkdir()
    trimesh.creation.box(extents=[BOX_EXTENTS] * 3).export(tmp_path / "meshes" / "box.stl")
    for name in ("chain_3link_mesh.urdf", "chain_mixed.sdf"):
        shutil.copy(DATA / name, tmp_path / name)
    return tmp_path


# ---- URDF ---------------------------------------------------------------------------------------

def test_urdf_planar_2r_is_a_serial_chain() -> None:
    m = load_urdf(DATA / "planar_2r.urdf")
    mech = m.mechanism
    assert mech.topology == "serial" and mech.name == "planar-2r"
    assert [c.name for c in mech.coordinates] == ["shoulder", "elbow"]
    j = by_name(m)
    # shoulder at the origin about z: [0,0,1; 0,0,0]; elbow at (1,0,0) about z: (1,0,0) × z = (0,-1,0)
    assert np.allclose(j["shoulder"].reference_screws(), [[0, 0, 1, 0, 0, 0]], atol=1e-15)
    assert np.allclose(j["elbow"].reference_screws(), [[0, 0, 1, 0, -1, 0]], atol=1e-15)
    # the transmission actuates the shoulder; revolute limits kept, continuous unlimited
    assert [c.actuated for c in mech.coordinates] == [True, False]
    assert (mech.coordinates[0].lower, mech.coordinates[0].upper) == (-3.0, 3.0)
    assert math.isinf(mech.coordinates[1].upper)
    # the fixed tool frame is merged into the forearm
    assert m.links == {"base": "base", "upper": "link1", "fore": "link2", "tool": "link2"}
    a = analyze(mech, space="planar")
    assert (a.dof, a.motion_type) == (2, "1T1R")  # a planar 2R: one rotation, one translation


def test_urdf_3link_chain_turned_frames_and_mesh(mesh_folder: Path) -> None:
    m = load_urdf(mesh_folder / "chain_3link_mesh.urdf")
    j = by_name(m)
    # J1: origin (0,0,0.5), axis z -> [0,0,1; (0,0,0.5) × z = 0].
    assert np.allclose(j["J1"].reference_screws(), [screw([0, 0, 0.5], [0, 0, 1])], atol=1e-15)
    # J2: l2 at (0,0,0.8) turned by roll π/2 (Rx): its z axis is Rx z = (0,-1,0);
    #     (0,0,0.8) × (0,-1,0) = (0.8, 0, 0).
    assert np.allclose(j["J2"].reference_screws(), [[0, -1, 0, 0.8, 0, 0]], atol=1e-12)
    # J3: prismatic along l2's x = Rx x = (1,0,0) -> [0; (1,0,0)].
    assert np.allclose(j["J3"].reference_screws(), [[0, 0, 0, 1, 0, 0]], atol=1e-12)
    assert [(c.lower, c.upper) for c in m.mechanism.coordinates] == [(-1.5, 1.5), (-1.0, 1.0), (0.0, 0.2)]
    # the mesh: on link2 at l2's frame moved 0.2 along l2's x: (0.2, 0, 0.8), turned by Rx(π/2), scale 0.5
    (vis,) = m.visuals["link2"]
    assert vis.source_link == "l2" and Path(vis.mesh) == mesh_folder / "meshes" / "box.stl"
    assert np.array_equal(vis.scale, [0.5, 0.5, 0.5])
    assert np.allclose(vis.pose[:3, 3], [0.2, 0, 0.8], atol=1e-15)
    assert np.allclose(vis.pose[:3, :3], [[1, 0, 0], [0, 0, -1], [0, 1, 0]], atol=1e-15)
    # a cube corner (0.05, 0.05, 0.05) scaled to 0.025, turned (x, y, z) -> (x, -z, y), moved
    import trimesh

    mesh = trimesh.load(vis.mesh, force="mesh")
    corner = np.full(3, BOX_EXTENTS / 2)
    i = int(np.argmin(np.linalg.norm(mesh.vertices - corner, axis=1)))
    assert np.allclose(vis.vertices(mesh.vertices)[i], [0.225, -0.025, 0.825], atol=1e-12)
    # moved with its link: turn J1 by π/2 about z through (0,0,0.5): (x, y) -> (-y, x)
    q = m.mechanism.configuration({"J1": math.pi / 2})
    g = m.mechanism.link_displacements(q)[m.mechanism.link_names.index("link2")]
    assert np.allclose(vis.vertices(mesh.vertices, g)[i], [0.025, 0.225, 0.825], atol=1e-12)


def test_urdf_rpy_is_fixed_axis_roll_pitch_yaw(tmp_path: Path) -> None:
    # URDF rpy = (r, p, y) is R = Rz(y) Ry(p) Rx(r); the x axis goes to (cos y cos p, sin y cos p, -sin p).
    r, p, y = 0.3, 0.2, 0.1
    path = tmp_path / "rpy.urdf"
    path.write_text(f"""<robot name="rpy"><link name="a"/><link name="b"/>
      <joint name="j" type="continuous"><parent link="a"/><child link="b"/>
        <origin xyz="1 2 3" rpy="{r} {p} {y}"/><axis xyz="1 0 0"/></joint></robot>""", encoding="utf-8")
    (j,) = load_urdf(path).mechanism.joints
    u = [math.cos(y) * math.cos(p), math.sin(y) * math.cos(p), -math.sin(p)]
    assert np.allclose(j.reference_screws(), [screw([1, 2, 3], u)], atol=1e-12)


def _four_bar_joints_by_hand() -> dict[str, np.ndarray]:
    # Sec. III-A four-bar, all axes z: J1 (0,0), J2 (1,2), J3 (4,2.5), J4 (3.5,0);
    # [z; p × z] = [z; (py, -px, 0)]
    return {"J1": screw([0, 0, 0], [0, 0, 1]), "J2": screw([1, 2, 0], [0, 0, 1]),
            "J3": screw([4, 2.5, 0], [0, 0, 1]), "J4": screw([3.5, 0, 0], [0, 0, 1])}


def test_urdf_four_bar_with_declared_loop_closure() -> None:
    m = load_urdf(DATA / "fourbar_closure.urdf")
    mech = m.mechanism
    assert mech.topology == "loop" and mech.loop_size == 4
    assert [c.name for c in mech.coordinates] == ["J1", "J2", "J3", "J4"]
    for name, s in _four_bar_joints_by_hand().items():
        assert np.allclose(by_name(m)[name].reference_screws(), [s], atol=1e-12), name
    # the closure joint's frame: rocker frame (4, 2.5) + origin (-0.5, -2.5) = (3.5, 0)
    assert np.allclose(by_name(m)["J4"].point, [3.5, 0, 0], atol=1e-15)
    assert m.links == {"base": "base", "crank": "link1", "coupler": "link2", "rocker": "link3"}
    assert [c.actuated for c in mech.coordinates] == [True, False, False, False]
    a = analyze(mech)
    assert (a.dof, a.motion_type, a.cgk) == (1, "1R", -2)  # 6 (4 - 1 - 4) + 4 = -2
    # the declared loop closes at other crank angles too
    closed = mech.close(mech.configuration({"J1": 0.3}))
    assert bool(closed.converged)


def test_urdf_four_bar_as_a_tree_gives_the_same_linkage() -> None:
    tree = load_urdf(DATA / "fourbar_tree.urdf")
    chain = load_urdf(DATA / "fourbar_closure.urdf")
    for name, s in _four_bar_joints_by_hand().items():
        assert np.allclose(by_name(tree)[name].reference_screws(), [s], atol=1e-12), name
    # leg 2 runs base -> rocker (J4, as in the file) -> coupler (J3: the closure coupler -> rocker, inverted)
    leg2 = tree.mechanism.legs[1].joints
    assert [(j.name, j.inverted) for j in leg2] == [("J4", False), ("J3", True)]
    a, b = analyze(tree.mechanism), analyze(chain.mechanism)
    assert (a.dof, a.motion_type, a.redundant_constraints) == (b.dof, b.motion_type, b.redundant_constraints)
    assert [len(leg.constraint_descriptions) for leg in a.legs] == [4, 4]


def test_urdf_planar_3rrr_parallel_with_two_closures() -> None:
    m = load_urdf(DATA / "planar_3rrr.urdf")
    mech = m.mechanism
    assert mech.topology == "parallel" and len(mech.legs) == 3
    assert [[j.name for j in leg.joints] for leg in mech.legs] == [
        [f"leg{i}.A", f"leg{i}.B", f"leg{i}.C"] for i in (1, 2, 3)]
    # closure leg2.C: b2 at A2 + (-1, 1) = (3, 1), plus (-0.8, 0.2) = C2 = (2.2, 1.2)
    assert np.allclose(by_name(m)["leg2.C"].reference_screws(), [screw([2.2, 1.2, 0], [0, 0, 1])], atol=1e-12)
    assert np.allclose(by_name(m)["leg3.C"].point, [2, 2.2, 0], atol=1e-12)
    a = analyze(mech, space="planar")
    # planar 3-RRR: 3 (8 - 1 - 9) + 9 = 3 = DOF (Grübler in the plane), 2T1R
    assert (a.dof, a.motion_type, a.cgk, a.cgk_disagrees) == (3, "2T1R", 3, False)
    assert a.actuation.rigid
    assert m.links["platform"] == "platform" and m.links["b2"] == "leg2.link2"


def test_urdf_tree_needs_tip_or_closures(tmp_path: Path) -> None:
    path = tmp_path / "tree.urdf"
    path.write_text("""<robot name="tree"><link name="base"/><link name="a"/><link name="b"/>
      <joint name="ja" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint>
      <joint name="jb" type="continuous"><parent link="base"/><child link="b"/>
        <origin xyz="1 0 0"/><axis xyz="0 1 0"/></joint></robot>""", encoding="utf-8")
    with pytest.raises(ValueError, match=r"link 'base' has 2 moving child joints \('ja', 'jb'\)"):
        load_urdf(path)
    m = load_urdf(path, tip="b")
    assert [j.name for j in m.mechanism.joints] == ["jb"]
    assert np.allclose(m.mechanism.joints[0].reference_screws(), [screw([1, 0, 0], [0, 1, 0])], atol=1e-15)
    assert "a" not in m.links


# ---- SDF ----------------------------------------------------------------------------------------

def test_sdf_chain_pose_chain_and_joint_types(mesh_folder: Path) -> None:
    m = load_sdf(mesh_folder / "chain_mixed.sdf")
    mech = m.mechanism
    assert mech.topology == "serial" and [j.kind for j in mech.joints] == ["R", "U", "S", "P"]
    j = by_name(m)
    # model pose z = 0.1; l1 = base + (0,0,0.5) yawed 90°: origin (0,0,0.6); the joint frame is l1's, so
    # axis x -> Rz(90°) x = (0,1,0); (0,0,0.6) × (0,1,0) = (-0.6, 0, 0).
    assert np.allclose(j["J1"].reference_screws(), [[0, 1, 0, -0.6, 0, 0]], atol=1e-12)
    # l2 = l1 + Rz(90°)(0.4,0,0) = (0, 0.4, 0.6); U axis 1 in the joint frame -> (0,1,0),
    # axis 2 expressed in the model frame -> (0,0,1).
    assert np.allclose(j["J2"].reference_screws(), [screw([0, 0.4, 0.6], [0, 1, 0]),
                                                    screw([0, 0.4, 0.6], [0, 0, 1])], atol=1e-12)
    # l3 = l2 + (0,0,-0.3) = (0,0.4,0.3); ball joint 0.1 above it (joint pose relative to the child)
    assert np.allclose(j["J3"].point, [0, 0.4, 0.4], atol=1e-12)
    assert np.allclose(j["J3"].reference_screws(), [screw([0, 0.4, 0.4], e) for e in np.eye(3)], atol=1e-12)
    # l4 at slide_frame = l3 pitched 90° (Ry): its x axis is Ry x = (0, 0, -1)
    assert np.allclose(j["J4"].reference_screws(), [[0, 0, 0, 0, 0, -1]], atol=1e-12)
    assert (mech.coordinates[0].lower, mech.coordinates[0].upper) == (-1.0, 2.0)
    assert [c.actuated for c in mech.coordinates][-1] is True
    assert m.links["world"] == "base" and m.links["base"] == "base" and m.links["l4"] == "link4"
    # the visual: 0.1 along l2's x = Rz(90°)(0.1,0,0) = (0,0.1,0) from (0,0.4,0.6), scale 2
    (vis,) = m.visuals["link2"]
    assert np.allclose(vis.pose[:3, 3], [0, 0.5, 0.6], atol=1e-12)
    assert np.allclose(vis.pose[:3, :3], [[0, -1, 0], [1, 0, 0], [0, 0, 1]], atol=1e-12)
    assert np.array_equal(vis.scale, [2, 2, 2])


def test_sdf_four_bar_native_loop() -> None:
    m = load_sdf(DATA / "fourbar_loop.sdf")
    mech = m.mechanism
    assert mech.topology == "loop"
    for name, s in _four_bar_joints_by_hand().items():
        assert np.allclose(by_name(m)[name].reference_screws(), [s], atol=1e-12), name
    assert m.links["coupler"] == "link2"  # the declared platform is link k = 2 of the loop J4, J3, J2, J1
    a = analyze(mech)
    assert (a.dof, a.motion_type) == (1, "1R")
    assert [c.actuated for c in mech.coordinates if c.name == "J1"] == [True]


# ---- files, visuals in XML, errors --------------------------------------------------------------

def test_read_mechanism_dispatches_on_suffix_and_root(tmp_path: Path) -> None:
    urdf = read_mechanism(DATA / "planar_2r.urdf")
    sdf = read_mechanism(DATA / "fourbar_loop.sdf")
    assert urdf.name == "planar-2r" and sdf.topology == "loop"
    renamed = tmp_path / "arm.xml"  # a URDF under a .xml name is told by its root element
    shutil.copy(DATA / "planar_2r.urdf", renamed)
    assert read_mechanism(renamed) == urdf
    xml = save_mechanism(urdf, tmp_path / "saved.xml")
    assert read_mechanism(xml) == urdf


def test_imported_visuals_survive_the_xml_file(mesh_folder: Path) -> None:
    m = load_urdf(mesh_folder / "chain_3link_mesh.urdf")
    path = save_mechanism(m.mechanism, mesh_folder / "chain.xml", visuals=m.visuals)
    doc = read_mechanism_document(path)
    assert doc.mechanism == m.mechanism
    (a,), (b,) = doc.visuals["link2"], m.visuals["link2"]
    assert a.mesh == b.mesh and np.array_equal(a.scale, b.scale) and np.array_equal(a.pose, b.pose)


def _write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


URDF_HEAD = ('<?xml version="1.0"?>\n<robot name="r" xmlns:storm="urn:storm-sim:1">\n'
             '<link name="a"/><link name="b"/>\n')
RJ = '<joint name="j" type="revolute"><parent link="a"/><child link="b"/>'  # unclosed: a -> b


@pytest.mark.parametrize(("body", "expected"), [
    ('<joint name="j" type="ball"><parent link="a"/><child link="b"/></joint>',
     r"bad\.urdf:4: <joint> #1 'j': unknown joint type 'ball'"),
    ('<joint name="j" type="floating"><parent link="a"/><child link="b"/></joint>',
     r"<joint> #1 'j': a floating joint is not supported"),
    ('<joint name="j" type="revolute"><child link="b"/></joint>', r"<joint> #1 'j': missing <parent link="),
    ('<joint name="j" type="revolute"><parent link="a"/><child link="c"/></joint>',
     r"<joint> #1 'j': <child> names link 'c', which is not defined"),
    ('<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/></joint>',
     r"bad\.urdf:4: <joint> #1 'j': <axis>: zero-length axis"),
    ('<joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0"/></joint>',
     r"<joint> #1 'j': <origin>: xyz: expected 3 finite numbers"),
    ('<joint type="revolute"><parent link="a"/><child link="b"/></joint>',
     r"<joint> #1: missing attribute 'name'"),
    ('<joint name="j" type="revolute"><parent link="a"/><child link="b"/></joint>'
     '<storm:loop_closure name="k" type="revolute"><parent link="b"/><child link="a"/></storm:loop_closure>',
     r"<storm:loop_closure> #1 'k': missing <axis"),
    (RJ + '</joint><storm:loop_closuer/>',
     r"<storm:loop_closuer> #1: unknown storm extension element"),
    (RJ + '</joint><joint name="k" type="fixed"><parent link="a"/><child link="b"/></joint>',
     r"<joint> #2 'k': link 'b' already has the parent joint 'j'"),
    ('<joint name="j" type="revolute"><parent link="a"/><child link="b"/></joint><storm:actuated joint="x"/>',
     r"<storm:actuated> #1: names joint 'x', which is not defined"),
    ('<joint name="j" type="revolute"><parent link="a"/><child link="b"/>', r"bad\.urdf:\d+: malformed XML"),
])
def test_bad_urdf_is_one_line_naming_file_element_problem(tmp_path: Path, body: str, expected: str) -> None:
    path = _write(tmp_path, "bad.urdf", URDF_HEAD + body + "\n</robot>\n")
    with pytest.raises(ValueError, match=expected) as info:
        load_urdf(path)
    assert "\n" not in str(info.value) and str(info.value).startswith(str(path))


def test_urdf_closure_must_end_on_the_platform(tmp_path: Path) -> None:
    text = URDF_HEAD + """<link name="c"/><link name="d"/>
      <joint name="ja" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
      <joint name="jc" type="continuous"><parent link="a"/><child link="c"/><axis xyz="0 0 1"/></joint>
      <joint name="jd" type="continuous"><parent link="a"/><child link="d"/><axis xyz="0 0 1"/></joint>
      <storm:loop_closure name="k1" type="revolute"><parent link="c"/><child link="b"/><axis xyz="0 0 1"/>
      </storm:loop_closure>
      <storm:loop_closure name="k2" type="revolute"><parent link="d"/><child link="c"/><axis xyz="0 0 1"/>
      </storm:loop_closure>
      <storm:platform link="b"/>
    </robot>"""
    with pytest.raises(ValueError, match=r"<storm:loop_closure> #2 'k2': the loop closure joins 'd' and 'c', "
                                         r"neither of them the platform 'b'"):
        load_urdf(_write(tmp_path, "p.urdf", text))


def test_missing_and_unreadable_mesh(tmp_path: Path) -> None:
    """A mesh that cannot be used is a warning (the analysis does not need it) and the visual's problem;
    an error with require_meshes=True."""
    from storm_core.io._visuals import MeshWarning

    shutil.copy(DATA / "chain_3link_mesh.urdf", tmp_path / "c.urdf")
    missing = r"<link> #3 'l2': <visual> #1: mesh file '.*box\.stl' not found or not readable"
    with pytest.raises(ValueError, match=missing):
        load_urdf(tmp_path / "c.urdf", require_meshes=True)
    with pytest.warns(MeshWarning, match=missing):
        (vis,) = load_urdf(tmp_path / "c.urdf").visuals["link2"]
    assert vis.mesh.endswith("box.stl") and "not found" in vis.problem
    assert load_urdf(tmp_path / "c.urdf", check_meshes=False).visuals["link2"][0].mesh.endswith("box.stl")
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "box.stl").write_bytes(b"solid nothing here\nendsolid\n")
    with pytest.raises(ValueError, match=r"<link> #3 'l2': <visual> #1: mesh file '.*box\.stl' "):
        load_urdf(tmp_path / "c.urdf", require_meshes=True)


SDF_HEAD = '<?xml version="1.0"?>\n<sdf version="1.7">\n<model name="m"><link name="a"/><link name="b"/>\n'


@pytest.mark.parametrize(("body", "expected"), [
    ('<joint name="j" type="screw"><parent>a</parent><child>b</child></joint>',
     r"bad\.sdf:4: <joint> #1 'j': unknown joint type 'screw'"),
    ('<joint name="j" type="revolute"><parent>a</parent><child>b</child><axis><xyz>0 0 0</xyz></axis>'
     '</joint>',
     r"<joint> #1 'j': <axis><xyz>: zero-length axis"),
    ('<joint name="j" type="revolute"><parent>a</parent><child>b</child></joint>',
     r"<joint> #1 'j': missing <axis><xyz>"),
    ('<joint name="j" type="revolute"><parent>a</parent></joint>', r"<joint> #1 'j': missing <child>"),
    ('<joint name="j" type="revolute"><parent>a</parent><child>zz</child></joint>',
     r"<joint> #1 'j': <child> names link 'zz', which is not defined"),
    ('<joint name="j" type="revolute"><pose relative_to="nowhere">0 0 0 0 0 0</pose><parent>a</parent>'
     '<child>b</child><axis><xyz>0 0 1</xyz></axis></joint>', r"relative_to names 'nowhere'"),
    ('<joint name="j" type="revolute"><pose>0 0 0 0 0</pose><parent>a</parent><child>b</child></joint>',
     r"<joint> #1 'j': <pose>: expected 6 numbers"),
    ('<joint name="j" type="revolute"><parent>a</parent><child>b</child>', r"bad\.sdf:\d+: malformed XML"),
])
def test_bad_sdf_is_one_line_naming_file_element_problem(tmp_path: Path, body: str, expected: str) -> None:
    path = _write(tmp_path, "bad.sdf", SDF_HEAD + body + "\n</model>\n</sdf>\n")
    with pytest.raises(ValueError, match=expected) as info:
        load_sdf(path)
    assert "\n" not in str(info.value) and str(info.value).startswith(str(path))


def test_sdf_free_link_and_two_models(tmp_path: Path) -> None:
    free = _write(tmp_path, "free.sdf", SDF_HEAD + "<link name='c'/>"
                  "<joint name='j' type='revolute'><parent>world</parent><child>a</child>"
                  "<axis><xyz>0 0 1</xyz></axis></joint></model></sdf>")
    with pytest.raises(ValueError, match=r"<link> #2 'b': link 'b' is not connected to the base 'world'"):
        load_sdf(free)
    two = _write(tmp_path, "two.sdf", "<sdf version='1.7'><world name='w'><model name='x'/><model name='y'/>"
                 "</world></sdf>")
    with pytest.raises(ValueError, match=r"2 models \('x', 'y'\); pass model="):
        load_sdf(two)


def test_wrong_format_and_missing_files(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match=r"fourbar_loop\.sdf:\d+: <sdf>: the root element must be <robot>"):
        load_urdf(DATA / "fourbar_loop.sdf")
    with pytest.raises(ValueError, match=r"planar_2r\.urdf:\d+: <robot> 'planar-2r': the root element must "
                                         r"be <sdf>"):
        load_sdf(DATA / "planar_2r.urdf")
    for loader in (load_urdf, load_sdf, read_mechanism):
        missing = tmp_path / "missing.file"
        with pytest.raises(FileNotFoundError, match=str(missing)):
            loader(missing)  # type: ignore[operator]
    binary = _write(tmp_path, "junk.urdf", "\x00\x01 not xml")
    with pytest.raises(ValueError, match=r"junk\.urdf(:\d+)?: malformed XML"):
        load_urdf(binary)


def test_the_imported_mechanism_is_an_ordinary_mechanism() -> None:
    # The loop import equals the same loop built by hand (Mechanism.loop in loop order, platform link 2).
    hand = Mechanism.loop([Joint.revolute([0, 0, 0], [0, 0, 1], name="J1", actuated=True),
                           Joint.revolute([1, 2, 0], [0, 0, 1], name="J2"),
                           Joint.revolute([4, 2.5, 0], [0, 0, 1], name="J3"),
                           Joint.revolute([3.5, 0, 0], [0, 0, 1], name="J4")],
                          platform_link=2, name="four-bar")
    imported = load_urdf(DATA / "fourbar_closure.urdf").mechanism
    assert imported.topology == hand.topology and imported.joint_order == hand.joint_order
    for a, b in zip(imported.joints, hand.joints, strict=True):
        assert a.name == b.name and a.inverted == b.inverted and a.actuated == b.actuated
        assert np.allclose(a.point, b.point, atol=1e-12) and np.allclose(a.axes, b.axes, atol=1e-12)


def test_urdf_joint_on_no_leg_is_an_error(tmp_path: Path) -> None:
    # Two closures end legs on the platform b; the branch a -> d leads nowhere: not a leg, not carried.
    text = URDF_HEAD + """<link name="c"/><link name="d"/><link name="e"/>
      <joint name="ja" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
      <joint name="jc" type="continuous"><parent link="a"/><child link="c"/><axis xyz="0 0 1"/></joint>
      <joint name="je" type="continuous"><parent link="a"/><child link="e"/><axis xyz="0 0 1"/></joint>
      <joint name="jd" type="continuous"><parent link="a"/><child link="d"/><axis xyz="0 0 1"/></joint>
      <storm:loop_closure name="k1" type="revolute"><parent link="c"/><child link="b"/><axis xyz="0 0 1"/>
      </storm:loop_closure>
      <storm:loop_closure name="k2" type="revolute"><parent link="e"/><child link="b"/><axis xyz="0 0 1"/>
      </storm:loop_closure>
    </robot>"""
    with pytest.raises(ValueError, match=r"<joint> #4 'jd': joint 'jd' \(to link 'd'\) is not on a leg "
                                         r"to the platform 'b' nor carried by it"):
        load_urdf(_write(tmp_path, "dangling.urdf", text))


@pytest.mark.parametrize("pose", ['<pose degrees="true">1 2 3 0 0 90</pose>',
                                  '<pose rotation_format="quat_xyzw">1 2 3 0 0 0.7071067811865476 '
                                  "0.7071067811865476</pose>"])
def test_sdf_pose_in_degrees_and_quaternions(tmp_path: Path, pose: str) -> None:
    # A yaw of 90° (or the quaternion (0, 0, sin 45°, cos 45°)) turns the joint's x axis to y; the link sits
    # at (1, 2, 3): screw [y; (1,2,3) × y] = [0,1,0; -3, 0, 1].
    text = f"""<sdf version="1.9"><model name="m"><link name="a">{pose}</link>
      <joint name="j" type="revolute"><parent>world</parent><child>a</child><axis><xyz>1 0 0</xyz></axis>
      </joint></model></sdf>"""
    (j,) = load_sdf(_write(tmp_path, "p.sdf", text)).mechanism.joints
    assert np.allclose(j.reference_screws(), [[0, 1, 0, -3, 0, 1]], atol=1e-12)
