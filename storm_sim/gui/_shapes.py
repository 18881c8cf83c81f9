"""The links as triangle meshes: each visible geom of the MuJoCo model the renderer draws (capsules,
cylinders, boxes, spheres, ellipsoids or the file's meshes), in its geom frame, and the geoms' world poses
at a state. Plain NumPy and MuJoCo; no browser."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]

#: MuJoCo's visible geom groups by default (0, 1, 2): the renderer draws these.
VISIBLE_GROUPS = 3
#: Segments around a round shape (capsules, cylinders, spheres).
ROUND_SEGMENTS = 16


@dataclass(frozen=True)
class GeomMesh:
    """One visible geom as a mesh in its own frame: ``vertices (n, 3)``, ``faces (m, 3)``, ``rgba`` in
    [0, 1], ``geom`` its index in the MuJoCo model, ``moving``: on a link other than the world."""

    geom: int
    vertices: FloatArray
    faces: IntArray
    rgba: tuple[float, float, float, float]
    moving: bool


def _ring(radius: float, z: float, n: int) -> FloatArray:
    t = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    return np.stack([radius * np.cos(t), radius * np.sin(t), np.full(n, z)], axis=1)


def _lathe(profile: list[tuple[float, float]], n: int = ROUND_SEGMENTS) -> tuple[FloatArray, IntArray]:
    """A closed surface of revolution about z through the ``(radius, z)`` points of ``profile`` (first and
    last radius 0: the poles), as vertices and outward faces."""
    rings = [_ring(r, z, n) if r > 0.0 else np.array([[0.0, 0.0, z]]) for r, z in profile]
    verts = np.concatenate(rings)
    starts = np.cumsum([0] + [len(r) for r in rings])
    faces: list[list[int]] = []
    for k in range(len(rings) - 1):
        a, b = starts[k], starts[k + 1]
        na, nb = len(rings[k]), len(rings[k + 1])
        for i in range(n):
            j = (i + 1) % n
            if na == 1:
                faces.append([a, b + j, b + i])
            elif nb == 1:
                faces.append([a + i, a + j, b])
            else:
                faces.append([a + i, a + j, b + j])
                faces.append([a + i, b + j, b + i])
    f = np.array(faces, np.int64)
    return verts, f[:, ::-1] if profile[0][1] < profile[-1][1] else f


def _capsule(radius: float, half: float) -> tuple[FloatArray, IntArray]:
    angles = np.linspace(0.0, np.pi / 2.0, 5)
    bottom = [(radius * np.sin(a), -half - radius * np.cos(a)) for a in angles]
    top = [(radius * np.cos(a), half + radius * np.sin(a)) for a in angles]
    return _lathe(bottom + top)


def _cylinder(radius: float, half: float) -> tuple[FloatArray, IntArray]:
    return _lathe([(0.0, -half), (radius, -half), (radius, half), (0.0, half)])


def _sphere(radii: FloatArray) -> tuple[FloatArray, IntArray]:
    angles = np.linspace(0.0, np.pi, 9)
    verts, faces = _lathe([(float(np.sin(a)), float(-np.cos(a))) for a in angles])
    return verts * radii, faces


def _box(half: FloatArray) -> tuple[FloatArray, IntArray]:
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float) * half
    faces = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                      [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]], np.int64)
    return corners, faces


def _geom_shape(model: mujoco.MjModel, i: int) -> tuple[FloatArray, IntArray] | None:
    kind = int(model.geom_type[i])
    size = np.array(model.geom_size[i], dtype=float)
    g = mujoco.mjtGeom
    if kind == int(g.mjGEOM_CAPSULE):
        return _capsule(size[0], size[1])
    if kind == int(g.mjGEOM_CYLINDER):
        return _cylinder(size[0], size[1])
    if kind == int(g.mjGEOM_SPHERE):
        return _sphere(np.full(3, size[0]))
    if kind == int(g.mjGEOM_ELLIPSOID):
        return _sphere(size)
    if kind == int(g.mjGEOM_BOX):
        return _box(size)
    if kind == int(g.mjGEOM_MESH):
        m = int(model.geom_dataid[i])
        v0, nv = int(model.mesh_vertadr[m]), int(model.mesh_vertnum[m])
        f0, nf = int(model.mesh_faceadr[m]), int(model.mesh_facenum[m])
        return (np.array(model.mesh_vert[v0:v0 + nv], dtype=float),
                np.array(model.mesh_face[f0:f0 + nf], dtype=np.int64))
    return None  # planes, height fields: not part of a mechanism's links


def geom_meshes(model: mujoco.MjModel) -> list[GeomMesh]:
    """The visible geoms of ``model`` (groups 0-2, not fully transparent) as meshes in their frames."""
    out = []
    for i in range(model.ngeom):
        mat = int(model.geom_matid[i])
        rgba = model.mat_rgba[mat] if mat >= 0 else model.geom_rgba[i]
        if int(model.geom_group[i]) >= VISIBLE_GROUPS or float(rgba[3]) <= 0.0:
            continue
        shape = _geom_shape(model, i)
        if shape is None:
            continue
        r, g, b, a = (float(x) for x in rgba)
        out.append(GeomMesh(i, shape[0], shape[1], (r, g, b, a), int(model.geom_bodyid[i]) != 0))
    return out


def geom_poses(model: mujoco.MjModel, data: mujoco.MjData, geoms: list[int]) -> tuple[FloatArray, FloatArray]:
    """World positions ``(n, 3)`` and orientations as quaternions ``(n, 4)`` (w, x, y, z) of the ``geoms``
    at the state of ``data`` (after ``mj_kinematics``)."""
    idx = np.array(geoms, np.int64)
    pos = np.array(data.geom_xpos[idx], dtype=float)
    quat = np.empty((idx.size, 4))
    for k, i in enumerate(idx):
        mujoco.mju_mat2Quat(quat[k], data.geom_xmat[i])
    return pos, quat
