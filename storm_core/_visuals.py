"""Link visuals: mesh files attached to the links of a mechanism (STL through trimesh; Sec. II).

The :class:`~storm_core.Mechanism` holds kinematics only, so the importers return the meshes
beside it, as a :data:`LinkVisuals` mapping from the mechanism's link name (an entry of
``mechanism.link_names``) to the visuals of that link. A visual's ``pose`` places the mesh
in the world at the reference configuration: a mesh vertex ``v`` is at ``pose · (scale ∘ v)``;
at a configuration ``q`` the link's displacement (``mechanism.link_displacements(q)``) moves it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ._validate import FloatArray, as_float_array


@dataclass(frozen=True)
class Visual:
    """A mesh file on a link: ``mesh`` (path as written in the source file, or resolved),
    ``scale (3,)``, ``pose (4, 4)`` world pose of the mesh frame at the reference configuration,
    ``source_link`` (the link's name in the imported file)."""

    mesh: str
    scale: FloatArray
    pose: FloatArray
    source_link: str = ""

    def __post_init__(self) -> None:
        label = f"visual {self.mesh!r}"
        scale = np.array(as_float_array(self.scale, f"{label}: scale"))
        if scale.shape != (3,):
            raise ValueError(f"{label}: scale: expected 3 numbers, got shape {scale.shape}")
        pose = np.array(as_float_array(self.pose, f"{label}: pose"))
        if pose.shape != (4, 4):
            raise ValueError(f"{label}: pose: expected a 4x4 matrix, got shape {pose.shape}")
        rot = pose[:3, :3]
        if not np.allclose(rot @ rot.T, np.eye(3), atol=1e-9) or np.linalg.det(rot) < 0 or \
                not np.array_equal(pose[3], [0.0, 0.0, 0.0, 1.0]):
            raise ValueError(f"{label}: pose: not a rigid transform")
        for arr in (scale, pose):
            arr.setflags(write=False)
        object.__setattr__(self, "scale", scale)
        object.__setattr__(self, "pose", pose)

    def vertices(self, vertices: npt.ArrayLike, displacement: npt.ArrayLike | None = None) -> FloatArray:
        """World points ``(..., V, 3)`` of mesh ``vertices (V, 3)``, moved by ``displacement (..., 4, 4)``."""
        v = np.asarray(vertices, dtype=float) * self.scale
        g = self.pose if displacement is None else np.asarray(displacement, dtype=float) @ self.pose
        out: FloatArray = np.einsum("...ij,vj->...vi", g[..., :3, :3], v) + g[..., None, :3, 3]
        return out


#: Visuals per mechanism link name.
LinkVisuals = Mapping[str, tuple[Visual, ...]]

__all__ = ["LinkVisuals", "Visual"]
