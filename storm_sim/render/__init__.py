"""Off-screen rendering, screw overlays (STORM Table I), stills and videos.

Overlays are drawn by one scene callback ``(model, data, scene) -> None`` (:class:`ScrewOverlayCallback`),
so rendering never touches the screw math. The OpenGL backend (``MUJOCO_GL``) is chosen by
:func:`select_backend` before MuJoCo is first imported.

Names are imported on first use (:mod:`storm_sim._lazy`): importing this package loads no MuJoCo.
"""

from typing import TYPE_CHECKING

from storm_sim._lazy import lazy_exports

if TYPE_CHECKING:
    from storm_sim.render._foreign import RobotRender as RobotRender
    from storm_sim.render._foreign import render_robot_file as render_robot_file
    from storm_sim.render._framing import fit_camera as fit_camera
    from storm_sim.render._gl import RenderBackendError as RenderBackendError
    from storm_sim.render._gl import active_backend as active_backend
    from storm_sim.render._gl import select_backend as select_backend
    from storm_sim.render._legend import TABLE_I as TABLE_I
    from storm_sim.render._legend import draw_legend as draw_legend
    from storm_sim.render._legend import legend_entries as legend_entries
    from storm_sim.render._overlay import build_primitives as build_primitives
    from storm_sim.render._overlay_pencils import PencilOverlay as PencilOverlay
    from storm_sim.render._overlay_planes import PlaneOverlay as PlaneOverlay
    from storm_sim.render._overlay_screws import ScrewOverlay as ScrewOverlay
    from storm_sim.render._overlay_style import OverlayStyle as OverlayStyle
    from storm_sim.render._plots import Plot as Plot
    from storm_sim.render._plots import Series as Series
    from storm_sim.render._plots import write_plot as write_plot
    from storm_sim.render._primitives import GeomType as GeomType
    from storm_sim.render._primitives import Primitives as Primitives
    from storm_sim.render._render import OverlayRenderer as OverlayRenderer
    from storm_sim.render._render import RenderQuality as RenderQuality
    from storm_sim.render._render import SceneOverflowError as SceneOverflowError
    from storm_sim.render._render import ScrewOverlayCallback as ScrewOverlayCallback
    from storm_sim.render._render import frame_camera as frame_camera
    from storm_sim.render._render import render_still as render_still
    from storm_sim.render._render import screw_overlay_callback as screw_overlay_callback
    from storm_sim.render._render import write_png as write_png
    from storm_sim.render._render import write_primitives as write_primitives
    from storm_sim.render._scene_callback import RECLOSE_TOL as RECLOSE_TOL
    from storm_sim.render._scene_callback import GhostStates as GhostStates
    from storm_sim.render._scene_callback import MechanismScene as MechanismScene
    from storm_sim.render._scene_camera import parse_camera as parse_camera
    from storm_sim.render._scene_camera import scene_camera as scene_camera
    from storm_sim.render._scene_overlays import SceneOptions as SceneOptions
    from storm_sim.render._scene_overlays import analysis_overlays as analysis_overlays
    from storm_sim.render._scene_overlays import joint_planes as joint_planes
    from storm_sim.render._scenes import SceneVideo as SceneVideo
    from storm_sim.render._scenes import instantaneous_motion as instantaneous_motion
    from storm_sim.render._scenes import render_mechanism as render_mechanism
    from storm_sim.render._scenes import replay_video as replay_video
    from storm_sim.render._scenes import simulate_video as simulate_video
    from storm_sim.render._video import VideoInfo as VideoInfo
    from storm_sim.render._video import render_video as render_video

#: Public name -> the private module it lives in.
_EXPORTS: dict[str, str] = {
    "RenderBackendError": "storm_sim.render._gl",
    "active_backend": "storm_sim.render._gl",
    "select_backend": "storm_sim.render._gl",
    "GeomType": "storm_sim.render._primitives",
    "OverlayStyle": "storm_sim.render._overlay_style",
    "PencilOverlay": "storm_sim.render._overlay_pencils",
    "PlaneOverlay": "storm_sim.render._overlay_planes",
    "Primitives": "storm_sim.render._primitives",
    "ScrewOverlay": "storm_sim.render._overlay_screws",
    "build_primitives": "storm_sim.render._overlay",
    "OverlayRenderer": "storm_sim.render._render",
    "RenderQuality": "storm_sim.render._render",
    "SceneOverflowError": "storm_sim.render._render",
    "ScrewOverlayCallback": "storm_sim.render._render",
    "frame_camera": "storm_sim.render._render",
    "render_still": "storm_sim.render._render",
    "screw_overlay_callback": "storm_sim.render._render",
    "write_png": "storm_sim.render._render",
    "write_primitives": "storm_sim.render._render",
    "fit_camera": "storm_sim.render._framing",
    "TABLE_I": "storm_sim.render._legend",
    "draw_legend": "storm_sim.render._legend",
    "legend_entries": "storm_sim.render._legend",
    "RECLOSE_TOL": "storm_sim.render._scene_callback",
    "GhostStates": "storm_sim.render._scene_callback",
    "MechanismScene": "storm_sim.render._scene_callback",
    "SceneOptions": "storm_sim.render._scene_overlays",
    "SceneVideo": "storm_sim.render._scenes",
    "analysis_overlays": "storm_sim.render._scene_overlays",
    "instantaneous_motion": "storm_sim.render._scenes",
    "joint_planes": "storm_sim.render._scene_overlays",
    "parse_camera": "storm_sim.render._scene_camera",
    "render_mechanism": "storm_sim.render._scenes",
    "replay_video": "storm_sim.render._scenes",
    "scene_camera": "storm_sim.render._scene_camera",
    "simulate_video": "storm_sim.render._scenes",
    "VideoInfo": "storm_sim.render._video",
    "render_video": "storm_sim.render._video",
    "RobotRender": "storm_sim.render._foreign",
    "render_robot_file": "storm_sim.render._foreign",
    "Plot": "storm_sim.render._plots",
    "Series": "storm_sim.render._plots",
    "write_plot": "storm_sim.render._plots",
}

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
__all__ = list(_EXPORTS)
