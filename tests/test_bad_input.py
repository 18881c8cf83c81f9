"""Bad input: a ValueError whose one-line message starts with the argument's name and says what is wrong.

Also BatchReciprocal.uniform() on a batch of mixed orders (a clear message pointing at groups()), and
hostile files and command lines (issue 10): one table run through the real ``storm`` command, each an
exit code 2 with one ``storm: error:`` line naming the file or argument.
"""

from __future__ import annotations

import math
import os
import subprocess
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import sympy
from cli_helpers import assert_one_line_error, storm, storm_batch

import storm_core as sc
from storm_core.io import _reader as sc_reader

Z = [0.0, 0.0, 1.0]
NAN = math.nan
INF = math.inf
GOOD = np.array([[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]])


def raises_naming(name: str, problem: str, fn: Callable[[], Any]) -> str:
    """``fn()`` raises ValueError with one line ``"<name>: ... <problem> ..."``; returns the message."""
    with pytest.raises(ValueError) as info:
        fn()
    msg = str(info.value)
    assert "\n" not in msg, msg
    assert msg.startswith(f"{name}:"), msg
    assert problem.lower() in msg.lower(), msg
    return msg


# ---- screws ---------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("coords", "problem"),
    [
        (np.zeros(5), "shape"),
        (np.zeros((2, 7)), "shape"),
        (3.0, "shape"),
        ([0, 0, NAN, 0, 0, 0], "NaN"),
        ([0, 0, 1, INF, 0, 0], "infinite"),
        ([[0, 0, 1, 0, 0, 0], [0, -INF, 0, 0, 0, 0]], "infinite"),
        ("abc", "number"),
    ],
)
def test_bad_coords(coords: Any, problem: str) -> None:
    raises_naming("coords", problem, lambda: sc.Screw.from_plucker(coords))
    raises_naming("coords", problem, lambda: sc.Twist(coords))


@pytest.mark.parametrize(
    ("make", "name", "problem"),
    [
        (lambda: sc.Screw.revolute([0, 0, 0], [0, 0, 0]), "direction", "zero"),
        (lambda: sc.Screw.force([1, 2, 3], np.zeros(3)), "direction", "zero"),
        (lambda: sc.Screw.prismatic([0, 0, 0]), "direction", "zero"),
        (lambda: sc.Screw.couple([0.0, 0.0, 0.0]), "direction", "zero"),
        (lambda: sc.Screw.from_axis([0, 0, 0], [0, 0, 0], INF), "direction", "zero"),
        (lambda: sc.Screw.revolute([0, 0, 0], [[0, 0, 1], [0, 0, 0]]), "direction", "zero"),
        (lambda: sc.Screw.revolute([0, 0, 0], [0, 1]), "direction", "shape"),
        (lambda: sc.Screw.revolute([0, 0, 0], [0, NAN, 1]), "direction", "NaN"),
        (lambda: sc.Screw.revolute([NAN, 0, 0], Z), "point", "NaN"),
        (lambda: sc.Screw.revolute([INF, 0, 0], Z), "point", "infinite"),
        (lambda: sc.Screw.force([0, 0], Z), "point", "shape"),
        (lambda: sc.Screw.from_axis([0, 0, 0], Z, NAN), "pitch", "NaN"),
        (lambda: sc.Screw.from_axis([0, 0, 0], Z, "steep"), "pitch", "number"),  # type: ignore[arg-type]
        (lambda: sc.Screw.helical([0, 0, 0], Z, INF), "pitch", "finite"),
        (lambda: sc.Screw.helical([0, 0, 0], Z, NAN), "pitch", "NaN"),
    ],
)
def test_bad_constructor_arguments(make: Callable[[], Any], name: str, problem: str) -> None:
    raises_naming(name, problem, make)


def test_zero_screw_has_no_direction_and_cannot_be_normalized() -> None:
    zero = sc.Screw.from_plucker(np.zeros(6))
    raises_naming("coords", "zero", lambda: zero.direction)
    raises_naming("coords", "zero", lambda: zero.normalized())
    assert zero.is_zero() is True


@pytest.mark.parametrize("tol", [-1e-9, NAN, INF, "loose"])
def test_bad_tolerance_of_is_reciprocal(tol: Any) -> None:
    a = sc.Screw.revolute([0, 0, 0], Z)
    raises_naming("tol", "must be", lambda: sc.is_reciprocal(a, a, tol))
    raises_naming("tol", "must be", lambda: a.is_reciprocal(a, tol))
    raises_naming("tol", "must be", lambda: sc.screws.geometric_reciprocity(a, a, tol))


def test_bad_screw_arrays_in_functions() -> None:
    raises_naming("a", "shape", lambda: sc.reciprocal_product(np.zeros(5), np.zeros(6)))
    raises_naming("b", "NaN", lambda: sc.reciprocal_product(np.zeros(6), [NAN] * 6))
    raises_naming("b", "shape", lambda: sc.is_reciprocal(np.zeros(6), np.zeros((2, 4))))


def test_bad_rigid_motions() -> None:
    s = sc.Screw.revolute([0, 0, 0], Z)
    raises_naming("rotation", "shape", lambda: sc.screws.adjoint(np.eye(2), np.zeros(3)))
    raises_naming("rotation", "rotation", lambda: sc.screws.adjoint(2 * np.eye(3), np.zeros(3)))
    raises_naming("rotation", "rotation", lambda: sc.screws.adjoint(np.diag([1.0, 1.0, -1.0]), np.zeros(3)))
    raises_naming("rotation", "NaN", lambda: sc.screws.adjoint(np.full((3, 3), NAN), np.zeros(3)))
    raises_naming("translation", "shape", lambda: sc.screws.adjoint(np.eye(3), np.zeros(2)))
    raises_naming("translation", "infinite", lambda: s.displaced(np.eye(3), [INF, 0, 0]))
    raises_naming("rotation", "shape", lambda: s.in_frame(np.eye(2), np.zeros(3)))
    raises_naming("rotation", "rotation", lambda: s.in_frame(2 * np.eye(3), np.zeros(3)))
    raises_naming("origin", "shape", lambda: s.in_frame(np.eye(3), np.zeros(4)))


def test_pair_geometry_takes_single_screws() -> None:
    batch = sc.Screw.revolute(np.zeros((2, 3)), Z)
    raises_naming("a, b", "single", lambda: sc.screws.pair_geometry(batch, batch[0]))


# ---- systems --------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("coords", "problem"),
    [
        (np.zeros((3, 5)), "shape"),
        (np.zeros((2, 3, 6)), "shape"),
        (np.zeros(6), "shape"),
        ([[0, 0, 1, 0, NAN, 0]], "NaN"),
        ([[0, 0, 1, 0, 0, -INF]], "infinite"),
    ],
)
def test_bad_system_coords(coords: Any, problem: str) -> None:
    raises_naming("coords", problem, lambda: sc.ScrewSystem(coords))
    raises_naming("screws", problem, lambda: sc.ScrewSystem.from_screws(coords))


@pytest.mark.parametrize("tol", [-1.0, NAN, INF, None])
def test_bad_system_tolerance(tol: Any) -> None:
    raises_naming("tol", "must be", lambda: sc.ScrewSystem(GOOD, tol=tol))
    raises_naming("tol", "must be", lambda: sc.ScrewSystem.from_screws(GOOD, tol=tol))
    raises_naming("tol", "must be", lambda: sc.screws.batch_reciprocal(GOOD[None], tol=tol))


def test_bad_role_and_method() -> None:
    raises_naming("role", "force", lambda: sc.ScrewSystem(GOOD, role="force"))  # type: ignore[arg-type]
    raises_naming("role", "must be one of", lambda: sc.ScrewSystem.empty("joint"))  # type: ignore[arg-type]
    s = sc.ScrewSystem(GOOD)
    raises_naming("method", "qr", lambda: s.reciprocal("qr"))  # type: ignore[arg-type]
    raises_naming("method", "must be one of", lambda: sc.screws.batch_reciprocal(GOOD[None], method="exact"))  # type: ignore[arg-type]
    raises_naming("method", "must be one of", lambda: sc.screws.batch_reciprocal(GOOD[None], method="SVD"))  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("batch", "problem"),
    [
        (np.zeros((4, 6)), "shape"),
        (np.zeros(6), "shape"),
        (np.zeros((2, 3, 4, 6)), "shape"),
        (np.zeros((2, 3, 5)), "shape"),
        (np.full((2, 1, 6), NAN), "NaN"),
        (np.full((2, 1, 6), INF), "infinite"),
    ],
)
def test_bad_batch(batch: np.ndarray, problem: str) -> None:
    raises_naming("screws", problem, lambda: sc.screws.batch_reciprocal(batch))


def test_bad_other_system_in_relations() -> None:
    s = sc.ScrewSystem(GOOD)
    raises_naming("screw", "shape", lambda: s.contains(np.zeros((2, 5))))
    raises_naming("screw", "NaN", lambda: s.span(np.array([[NAN] * 6])))


def test_exact_method_refuses_floats_whose_exact_rank_differs() -> None:
    # 0.1 + 0.2 != 0.3 in binary, but rational() reads simple fractions back: a + b − c is exactly
    # zero for the fractions 1/10, 2/10, 3/10, so this is consistent ...
    rows = np.array([[0.1, 0, 0, 0, 0, 0], [0.2, 0, 0, 0, 0, 0], [0.3, 0, 0, 0, 0, 0]])
    assert sc.ScrewSystem(rows).reciprocal("exact").order == 5
    # ... while a dependency that exists only to rounding is exactly independent: refused, with the
    # numeric decision in the message.
    u = np.array([1.0, 2.0, 3.0]) / math.sqrt(14.0)
    v = np.array([3.0, -1.0, 2.0]) / math.sqrt(14.0)
    w = (u + v) / np.linalg.norm(u + v)
    near = np.array([np.r_[u, 0, 0, 0], np.r_[v, 0, 0, 0], np.r_[w, 0, 0, 0]])
    assert sc.ScrewSystem(near).order == 2
    assert sc.screws.exact_reciprocal(near).order == 3
    raises_naming("method", "exact rank", lambda: sc.ScrewSystem(near).reciprocal("exact"))


def test_exact_reciprocal_bad_rows() -> None:
    raises_naming("rows", "shape", lambda: sc.screws.exact_reciprocal([[1, 2, 3]]))
    raises_naming("rows", "columns", lambda: sc.screws.exact_reciprocal(sympy.Matrix([[1, 2, 3]])))
    a = sympy.Symbol("a")
    symbolic = sc.screws.exact_reciprocal(sympy.Matrix([[0, 0, 1, 0, -a, 0]]))
    assert symbolic.basis.free_symbols == {a}
    raises_naming("basis", "symbols", symbolic.as_float)


# ---- BatchReciprocal: uniform() and groups() -------------------------------------------------------
def mixed_batch() -> sc.screws.BatchReciprocal:
    z_line = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]
    x_line = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    zero = [0.0] * 6
    batch = np.array(
        [
            [z_line, x_line, zero],  # order 2 (planar pencil)
            [z_line, zero, zero],  # order 1
            [x_line, z_line, [0.0, 1.0, 0.0, 0.0, 0.0, 0.0]],  # order 3 (bundle)
            [x_line, 2 * np.array(x_line), zero],  # order 1
        ]
    )
    return sc.screws.batch_reciprocal(batch)


def test_uniform_raises_on_mixed_orders() -> None:
    out = mixed_batch()
    np.testing.assert_array_equal(out.orders, [2, 1, 3, 1])
    msg = raises_naming("screws", "different orders", out.uniform)
    assert "groups()" in msg and "system 0 has order 2" in msg and "system 1 has 1" in msg


def test_groups_split_a_mixed_batch() -> None:
    out = mixed_batch()
    groups = {order: (idx.tolist(), rec.shape) for order, idx, rec in out.groups()}
    assert groups == {1: ([1, 3], (2, 5, 6)), 2: ([0], (1, 4, 6)), 3: ([2], (1, 3, 6))}
    for order, idx, rec in out.groups():
        for i, r in zip(idx, rec, strict=True):
            assert out.system(int(i)).same_as(sc.ScrewSystem(r))
            assert r.shape == (6 - order, 6)


def test_uniform_on_one_order() -> None:
    batch = np.array([[[0.0, 0, 1, 0, 0, 0]], [[0.0, 0, 0, 0, 0, 1]]])
    out = sc.screws.batch_reciprocal(batch)
    assert out.uniform().shape == (2, 5, 6)


# ---- files and the command line (issue 10): one table, run through the real `storm` command -------
# Each case: a name, a function that writes its input into a temporary folder and returns the CLI
# arguments, and fragments of the one-line error (exit code 2, no traceback).
URDF_ONE_JOINT = ('<robot name="r"{extra}><link name="a"/><link name="b"/>'
                  '<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>'
                  '<limit lower="-1" upper="1"/></joint></robot>\n')
SDF_TWO_LINKS = ('<?xml version="1.0"?>\n{doctype}<sdf version="1.7"><model name="m">\n'
                 '<link name="a"/><link name="b"><pose>{pose}</pose></link>\n'
                 '<joint name="w" type="fixed"><parent>world</parent><child>a</child></joint>\n'
                 '<joint name="j" type="revolute"><parent>a</parent><child>b</child>'
                 '<axis><xyz>0 0 1</xyz></axis></joint>\n</model></sdf>\n')
FOUR_BAR = (Path(__file__).resolve().parents[1] / "assets" / "mechanisms" / "four-bar.xml")
SERIAL_XML = ('<mechanism version="1" topology="serial"{extra}><leg name="arm">'
              '<joint type="R" name="j1" point="0 0 0" axis="0 0 1"/></leg></mechanism>\n')


def _write(folder: Path, name: str, text: str | bytes) -> str:
    path = folder / name
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text, encoding="utf-8")
    return str(path)


def _fifo(folder: Path) -> list[str]:
    path = folder / "pipe.urdf"
    os.mkfifo(path)
    return ["analyze", str(path)]


def _sparse(folder: Path) -> list[str]:
    path = folder / "huge.xml"
    with open(path, "wb") as handle:
        handle.truncate(sc_reader.MAX_FILE_BYTES + 1)  # sparse: no disk space, st_size over the cap
    return ["analyze", str(path)]


def _folder_mp4(folder: Path) -> list[str]:
    (folder / "out.mp4").mkdir()
    return ["video", "four-bar", "-o", str(folder / "out.mp4"), "--seconds", "0.1"]


def _full_disk(folder: Path) -> list[str]:
    """An output that opens fine and fails on the first write (``/dev/full``: "No space left on device")."""
    (folder / "full.mp4").symlink_to("/dev/full")
    return ["video", "four-bar", "-o", str(folder / "full.mp4"), "--seconds", "0.1", "--size", "64x48"]


def _file_as_folder(folder: Path) -> list[str]:
    _write(folder, "plain.txt", "not a folder")
    return ["render", "four-bar", "-o", str(folder / "plain.txt" / "x.png")]


def _entity_urdf(folder: Path) -> list[str]:
    body = URDF_ONE_JOINT.format(extra="").replace('<link name="b"/>', '<link name="b">&e;</link>')
    head = '<?xml version="1.0"?>\n<!DOCTYPE robot [<!ENTITY e SYSTEM "file:///etc/hostname">]>\n'
    return ["analyze", _write(folder, "ext.urdf", head + body)]


def _doctype_xml(folder: Path) -> list[str]:
    body = FOUR_BAR.read_text(encoding="utf-8").split("\n", 1)[1]
    return ["analyze", _write(folder, "dt.xml", "<!DOCTYPE mechanism>\n" + body)]


FILE_CASES: list[tuple[str, Callable[[Path], list[str]], tuple[str, ...]]] = [
    ("urdf external entity", _entity_urdf, ("ext.urdf:2:", "<!DOCTYPE>", "not supported")),
    ("sdf internal entity",
     lambda f: ["analyze", _write(f, "int.sdf", SDF_TWO_LINKS.format(
         doctype='<!DOCTYPE sdf [<!ENTITY off "1 0 0 0 0 0">]>\n', pose="&off;"))],
     ("int.sdf:2:", "<!DOCTYPE>")),
    ("mechanism xml with a doctype", _doctype_xml, ("dt.xml:1:", "<!DOCTYPE>")),
    ("/dev/zero", lambda f: ["analyze", "/dev/zero"], ("/dev/zero", "not a regular file")),
    ("loop_size wrong", lambda f: ["render", _write(f, "ls.xml", FOUR_BAR.read_text(encoding="utf-8").replace(
        'loop_size="4"', 'loop_size="5"')), "-o", str(f / "ls.png")],
     ("ls.xml:2: <mechanism> 'four-bar': loop_size: must be the loop's number of joints, 4", "got 5")),
    ("loop_size on a serial chain",
     lambda f: ["analyze", _write(f, "ser.xml", SERIAL_XML.format(extra=' loop_size="3"'))],
     ("ser.xml:1: <mechanism>", "loop_size: only a topology=\"loop\" mechanism has one")),
    ("visual pose not rigid", lambda f: ["analyze", _write(f, "vis.xml", SERIAL_XML.format(extra="").replace(
        "</mechanism>", '<visual link="link1" mesh="m.stl" pose="2 0 0 0; 0 1 0 0; 0 0 1 0"/></mechanism>'))],
     ("vis.xml:1: <visual> #1: pose: not a rigid transform",)),
    ("fifo", _fifo, ("pipe.urdf", "not a regular file")),
    ("over the size cap", _sparse, ("huge.xml", "larger than 64 MiB")),
    ("a folder", lambda f: ["analyze", str(f)], ("is a folder",)),
    ("6 MB attribute echoed short",
     lambda f: ["analyze", _write(f, "long.urdf", URDF_ONE_JOINT.format(extra="").replace(
         'xyz="0 0 1"', 'xyz="' + "1 " * 3_000_000 + '"'))],
     ("long.urdf", "expected 3 finite numbers", "...' (6000000 characters)")),
    ("video into a folder", _folder_mp4, ("output:", "is a folder")),
    ("render into a missing folder", _file_as_folder, ("output:", "does not exist")),
    ("video onto a full disk", _full_disk, ("output:", "Error writing", "No space left on device")),
    ("analyze --csv into a folder", lambda f: ["analyze", "four-bar", "--csv", str(f)],
     ("--csv", "is a folder")),
    ("validate --seconds 1e9", lambda f: ["validate", "four-bar", "--seconds", "1e9"],
     ("--seconds", "must be in (0, 120]")),
    ("validate --seeds 1e9", lambda f: ["validate", "four-bar", "--seeds", "1000000000"],
     ("--seeds", "must be in 1..32")),
    ("validate seconds x seeds", lambda f: ["validate", "four-bar", "--seconds", "100", "--seeds", "30"],
     ("at most 600 simulated seconds",)),
    ("analyze --csv onto a full disk", lambda f: ["analyze", "four-bar", "--csv", "/dev/full"],
     ("/dev/full: cannot write the file", "No space left on device")),
    ("validate --json onto a full disk",
     lambda f: ["validate", "four-bar", "--seconds", "1e-9", "--seeds", "1", "--json", "/dev/full"],
     ("--json: cannot write '/dev/full'", "No space left on device")),
    ("validate --json into a folder", lambda f: ["validate", "four-bar", "--json", str(f)],
     ("--json", "is a folder")),
    ("video --fps 1e9", lambda f: ["video", "four-bar", "-o", str(f / "v.mp4"), "--fps", "1e9"],
     ("fps", "must be in [1, 120]")),
    ("video --seed -1", lambda f: ["video", "four-bar", "-o", str(f / "v.mp4"), "--seed", "-1"],
     ("seed", "must be in 0..4294967295")),
    ("video --seconds 1e9", lambda f: ["video", "four-bar", "-o", str(f / "v.mp4"), "--seconds", "1e9"],
     ("seconds", "must be in (0, 600]")),
    ("video too many frames", lambda f: ["video", "four-bar", "-o", str(f / "v.mp4"), "--seconds", "600",
                                         "--fps", "100"], ("at most 20000 frames",)),
    ("render --size 100000x3", lambda f: ["render", "four-bar", "-o", str(f / "r.png"), "--size", "100000x3"],
     ("size", "16..4096")),
]


@pytest.fixture(scope="module")
def file_case_results(tmp_path_factory: pytest.TempPathFactory
                      ) -> dict[str, subprocess.CompletedProcess[str]]:
    """Every case of :data:`FILE_CASES` through the command's entry point, in one subprocess."""
    argvs = []
    for name, make, _ in FILE_CASES:
        argvs.append(make(tmp_path_factory.mktemp(name.replace(" ", "-").replace("/", ""))))
    return dict(zip([c[0] for c in FILE_CASES], storm_batch(argvs), strict=True))


@pytest.mark.parametrize(("name", "needles"), [(c[0], c[2]) for c in FILE_CASES],
                         ids=[c[0] for c in FILE_CASES])
def test_bad_files_and_arguments_are_one_line_errors(file_case_results: dict[str, Any], name: str,
                                                     needles: tuple[str, ...]) -> None:
    result = file_case_results[name]
    assert_one_line_error(result, *needles)
    assert len(result.stderr) < 400, result.stderr[:400]


def test_the_table_holds_for_one_case_in_its_own_process(tmp_path: Path) -> None:
    """The batch runner calls the entry point of ``python -m storm_sim.app.cli``: one case, for real."""
    assert_one_line_error(storm("analyze", "/dev/zero"), "/dev/zero", "not a regular file")


def test_a_refused_output_leaves_no_file_behind(tmp_path: Path) -> None:
    result = storm("video", "four-bar", "-o", str(tmp_path / "v.mp4"), "--fps", "1e9")
    assert result.returncode == 2 and not (tmp_path / "v.mp4").exists()


#: Files MuJoCo or yourdfpy load, or whose flaws lie in parts the analysis does not read: each loads,
#: ``(name, file content, the stderr expected: "" or a fragment of the one warning line)``.
TOLERATED: list[tuple[str, bytes, str]] = [
    ("trailing NUL and version 0.0", URDF_ONE_JOINT.format(extra=' version="0.0"').encode() + b"\0", ""),
    ("UTF-16 with a byte order mark", URDF_ONE_JOINT.format(extra="").encode("utf-16"), ""),
    ("no robot name", URDF_ONE_JOINT.format(extra="").replace(' name="r"', "").encode(), ""),
    ("visual box without size", URDF_ONE_JOINT.format(extra="").replace(
        '<link name="b"/>', '<link name="b"><visual><geometry><box/></geometry></visual></link>'
    ).encode(), ""),
    ("calibration not a number", URDF_ONE_JOINT.format(extra="").replace(
        "</joint>", '<calibration rising="q"/></joint>').encode(), ""),
    ("four-number mesh scale", URDF_ONE_JOINT.format(extra="").replace(
        '<link name="b"/>', '<link name="b"><visual><geometry><mesh filename="none.stl" scale="1 1 1 1"/>'
        "</geometry></visual></link>").encode(), "scale: 4 numbers"),
]


def test_tolerated_files_load(tmp_path: Path) -> None:
    argvs = [["analyze", _write(tmp_path, f"t{i}.urdf", text)] for i, (_, text, _) in enumerate(TOLERATED)]
    for (name, _, expected), result in zip(TOLERATED, storm_batch(argvs), strict=True):
        assert result.returncode == 0, (name, result.stderr)
        assert "1 DOF" in result.stdout or "DOF 1" in result.stdout, (name, result.stdout)
        if expected:
            assert expected in result.stderr, (name, result.stderr)
            assert all(line.startswith("storm: warning: ") for line in result.stderr.splitlines())
        else:
            assert result.stderr == "", (name, result.stderr)


def test_csv_text_cells_cannot_run_as_spreadsheet_formulas(tmp_path: Path) -> None:
    """Leg names that begin like formulas are written with a leading ``'``; numbers (-0.5) stay numbers."""
    import csv

    evil = {"leg1": '=HYPERLINK("http://example.invalid")', "leg2": "-2+3"}
    text = FOUR_BAR.read_text(encoding="utf-8")
    for old, new in evil.items():
        text = text.replace(f'<leg name="{old}">', f'<leg name="{new.replace(chr(34), "&quot;")}">')
    out = tmp_path / "four-bar.csv"
    result = storm("analyze", _write(tmp_path, "evil.xml", text), "--csv", str(out))
    assert result.returncode == 0, result.stderr
    with open(out, newline="", encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    assert {r["leg"] for r in rows} >= {"'" + v for v in evil.values()}
    for row in rows:
        for column in ("system", "leg", "kind", "text"):
            assert not row[column].startswith(("=", "+", "-", "@", "\t", "\r")), row
    negative = [r[c] for r in rows for c in sc.io.CSV_COLUMNS[4:16] if r[c].startswith("-")]
    assert negative and all(isinstance(float(x), float) for x in negative)  # still plain numbers


def test_validate_reports_a_run_too_short_to_decide_as_inconclusive_exit_3(tmp_path: Path) -> None:
    out = tmp_path / "v.json"
    result = storm("validate", "four-bar", "--seconds", "1e-9", "--seeds", "1", "--json", str(out))
    assert result.returncode == 3, (result.stdout, result.stderr)
    assert result.stdout.startswith("four-bar: INCONCLUSIVE"), result.stdout
    assert "DISAGREES" not in result.stdout and "[FAIL]" not in result.stdout, result.stdout
    assert "[n/a ] span" in result.stdout and "inconclusive: " in result.stdout
    import json

    (data,) = json.loads(out.read_text(encoding="utf-8"))
    assert data["verdict"] == "INCONCLUSIVE" and data["passed"] is False
    assert {c["name"] for c in data["checks"] if not c["decided"]} >= {"span", "freedoms"}
    assert "3 inconclusive" in storm("validate", "--help").stdout
