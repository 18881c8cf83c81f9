"""A MuJoCo model read as a graph of rigid links and joints at a state (rules 1-3 of
:mod:`storm_sim.model._from_mujoco`): links (union-find over bodies: joint-less bodies and welds merge),
each body's joints rebuilt from the simulated screws, the active equalities (helical pairs, locked joints,
connects, joint-rate couplings), and the loop closures' gaps at the state (closed on request)."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from storm_core import Coupling, Joint, JointGraph
from storm_core.mechanism import GAP_TOL, GraphEdge, LoopGap
from storm_core.tolerances import CLOSE_SOLVE_TOL, DIRECTION_TOL
from storm_sim.readouts._readouts import joint_screws

#: Two axes count as the same line direction when the sine of their angle is below this.
PARALLEL_SINE = DIRECTION_TOL
_HINGE = int(mujoco.mjtJoint.mjJNT_HINGE)
_SLIDE = int(mujoco.mjtJoint.mjJNT_SLIDE)
_BALL = int(mujoco.mjtJoint.mjJNT_BALL)
_FREE = int(mujoco.mjtJoint.mjJNT_FREE)


def object_name(model: mujoco.MjModel, obj: mujoco.mjtObj, i: int, prefix: str) -> str:
    return mujoco.mj_id2name(model, obj, i) or f"{prefix}{i}"


def model_name(model: mujoco.MjModel) -> str:
    """The ``<mujoco model="...">`` name (the first entry of ``model.names``)."""
    raw = bytes(model.names)
    return raw.split(b"\0", 1)[0].decode("utf-8", "replace")


@dataclass
class Edge:
    """Joints between two links: ``a`` (the MuJoCo parent side) to ``b`` (the child side)."""

    a: int
    b: int
    joints: list[Joint]
    what: str
    body: int = -1  # the MuJoCo body the joints are in (-1: a connect)


class Links:
    """Union-find over bodies: the rigid links."""

    def __init__(self, n: int) -> None:
        self.parent = list(range(n))

    def find(self, i: int) -> int:
        while self.parent[i] != i:
            self.parent[i] = self.parent[self.parent[i]]
            i = self.parent[i]
        return i

    def union(self, i: int, j: int) -> None:
        ri, rj = self.find(i), self.find(j)
        if ri != rj:
            # keep the world (body 0) and lower ids as representatives
            lo, hi = min(ri, rj), max(ri, rj)
            self.parent[hi] = lo


def _body_joints(model: mujoco.MjModel, data: mujoco.MjData, body: int, helical: dict[int, tuple[int, float]],
                 locked: set[int], actuated: set[int]) -> list[Joint]:
    """The storm joints of one body at the current state, in MuJoCo's joint order."""
    out: list[Joint] = []
    start, count = int(model.body_jntadr[body]), int(model.body_jntnum[body])
    partner_of = {s: h for h, (s, _) in helical.items()}
    for jid in range(start, start + count):
        if jid in locked or jid in partner_of:
            continue
        name = object_name(model, mujoco.mjtObj.mjOBJ_JOINT, jid, "joint")
        jtype = int(model.jnt_type[jid])
        anchor = np.array(data.xanchor[jid])
        act = jid in actuated
        limits = None
        if bool(model.jnt_limited[jid]) and jtype in (_HINGE, _SLIDE):  # relative to the state's value
            at = float(data.qpos[int(model.jnt_qposadr[jid])])
            limits = tuple(float(x) - at for x in model.jnt_range[jid])
        screw = joint_screws(model, data, jid).twists
        if jtype == _HINGE:
            axis = screw[0, :3]
            if jid in helical:
                _, pitch = helical[jid]
                out.append(Joint.helical(anchor, axis, pitch, name=name, actuated=act, limits=limits))
            else:
                out.append(Joint.revolute(anchor, axis, name=name, actuated=act, limits=limits))
        elif jtype == _SLIDE:
            out.append(Joint.prismatic(anchor, screw[0, 3:], name=name, actuated=act, limits=limits))
        elif jtype == _BALL:
            out.append(Joint.spherical(anchor, name=name))
        else:  # free: translations along the world axes, then the rotations about the body origin
            origin = np.array(data.xpos[body])
            out.extend(Joint.prismatic(origin, np.eye(3)[k], name=f"{name}.{axis}")
                       for k, axis in enumerate("xyz"))
            out.append(Joint.spherical(origin, name=f"{name}.S"))
    return out


_Connect = tuple[int, int, np.ndarray, str]


def _equalities(model: mujoco.MjModel, data: mujoco.MjData, links: Links, where: str
                ) -> tuple[dict[int, tuple[int, float]], set[int], list[_Connect], list[Coupling]]:
    """Read the active equalities: helical couplings (hinge -> (slide, pitch)), locked joints, connects
    (body1, body2, world anchor, name), joint-rate couplings (other joint equalities, fixed-tendon
    equalities); welds are merged into ``links``."""
    helical: dict[int, tuple[int, float]] = {}
    locked: set[int] = set()
    connects: list[_Connect] = []
    coupled: list[tuple[dict[int, float], str]] = []
    active = np.asarray(data.eq_active, bool)
    for i in range(model.neq):
        if not active[i]:
            continue
        etype = int(model.eq_type[i])
        ename = object_name(model, mujoco.mjtObj.mjOBJ_EQUALITY, i, "equality")
        label = f"{where}: equality {ename!r}"
        o1, o2 = int(model.eq_obj1id[i]), int(model.eq_obj2id[i])
        sites = int(model.eq_objtype[i]) == int(mujoco.mjtObj.mjOBJ_SITE)
        if etype == int(mujoco.mjtEq.mjEQ_WELD):
            b1 = int(model.site_bodyid[o1]) if sites else o1
            b2 = int(model.site_bodyid[o2]) if sites else o2
            links.union(b1, b2)
        elif etype == int(mujoco.mjtEq.mjEQ_CONNECT):
            if sites:
                b1, b2 = int(model.site_bodyid[o1]), int(model.site_bodyid[o2])
                anchor = np.array(data.site_xpos[o1])
            else:
                b1, b2 = o1, o2
                anchor = data.xpos[b1] + data.xmat[b1].reshape(3, 3) @ model.eq_data[i, 0:3]
            connects.append((b1, b2, np.array(anchor), ename))
        elif etype == int(mujoco.mjtEq.mjEQ_JOINT):
            coef = np.array(model.eq_data[i, 0:5])
            if o2 < 0:
                locked.add(o1)
                continue
            if _helical(model, data, o1, o2, coef, helical):
                continue
            x = float(data.qpos[model.jnt_qposadr[o2]] - model.qpos0[model.jnt_qposadr[o2]])
            coupled.append(({o1: 1.0, o2: -_slope(coef, x)}, f"{label} (<joint>, polycoef)"))
        elif etype == int(mujoco.mjtEq.mjEQ_TENDON):
            coef = np.array(model.eq_data[i, 0:5])
            row = _fixed_tendon(model, o1, label)
            if o2 >= 0:
                other = _fixed_tendon(model, o2, label)
                x = sum(c * float(data.qpos[model.jnt_qposadr[j]]) for j, c in other.items())
                slope = _slope(coef, x - float(model.tendon_length0[o2]))
                for j, c in other.items():
                    row[j] = row.get(j, 0.0) - slope * c
            coupled.append((row, f"{label} (<tendon>)"))
        else:
            kind = mujoco.mjtEq(etype).name.removeprefix("mjEQ_").lower()
            raise ValueError(f"{label}: a {kind} equality is not supported (connect, weld, joint and "
                             "fixed-tendon equalities are)")
    couplings = []
    partners = {slide for slide, _ in helical.values()}
    for row, at in coupled:
        terms = tuple((object_name(model, mujoco.mjtObj.mjOBJ_JOINT, j, "joint"), c) for j, c in row.items()
                      if j not in locked and c != 0.0)
        if partners & set(row):
            raise ValueError(f"{at}: couples the slide of a helical joint (not supported)")
        if terms:
            couplings.append(Coupling(terms, name=at.split("'")[1] if "'" in at else "", where=at))
    return helical, locked, connects, couplings


def loop_gaps(model: mujoco.MjModel, data: mujoco.MjData) -> list[LoopGap]:
    """The gap of every active connect and weld equality (the loop closures of the model) at the state of
    ``data``: distance (m) and, for a weld, angle (rad) between the two sides (MuJoCo's constraint
    violation; zero at ``qpos0``, where the compiler takes the closures as assembled)."""
    mujoco.mj_fwdPosition(model, data)
    n = int(data.nefc)
    kinds = {int(mujoco.mjtEq.mjEQ_CONNECT): "connect", int(mujoco.mjtEq.mjEQ_WELD): "weld"}
    rows: dict[int, list[int]] = {}
    for r in range(n):
        if int(data.efc_type[r]) == int(mujoco.mjtConstraint.mjCNSTR_EQUALITY):
            rows.setdefault(int(data.efc_id[r]), []).append(r)
    out = []
    for i, rs in rows.items():
        if int(model.eq_type[i]) not in kinds:
            continue
        pos = np.array(data.efc_pos[rs])
        name = object_name(model, mujoco.mjtObj.mjOBJ_EQUALITY, i, "equality")
        at = f"equality {name!r} ({kinds[int(model.eq_type[i])]})"
        out.append(LoopGap(name, at, float(np.linalg.norm(pos[:3])), float(np.linalg.norm(pos[3:6]))))
    return out


def close_loops(model: mujoco.MjModel, data: mujoco.MjData, tol: float = CLOSE_SOLVE_TOL,
                max_iter: int = 50) -> float:
    """Move ``data.qpos`` to the nearest state where every active equality holds (Gauss-Newton on
    MuJoCo's equality rows: ``Δq = −J⁺ r``); returns the largest residual left."""
    err = 0.0
    for _ in range(max_iter):
        mujoco.mj_fwdPosition(model, data)
        rows = [r for r in range(int(data.nefc))
                if int(data.efc_type[r]) == int(mujoco.mjtConstraint.mjCNSTR_EQUALITY)]
        if not rows:
            return 0.0
        jac = np.zeros((int(data.nefc), model.nv))
        if mujoco.mj_isSparse(model):
            mujoco.mju_sparse2dense(jac, data.efc_J, data.efc_J_rownnz, data.efc_J_rowadr, data.efc_J_colind)
        else:
            jac[:] = np.asarray(data.efc_J[: int(data.nefc) * model.nv]).reshape(-1, model.nv)
        r = np.array(data.efc_pos[rows])
        err = float(np.max(np.abs(r)))
        if err <= tol:
            break
        dq = -np.linalg.lstsq(jac[rows], r, rcond=None)[0]
        mujoco.mj_integratePos(model, data.qpos, dq, 1.0)
    mujoco.mj_kinematics(model, data)
    return err


def _assembled(model: mujoco.MjModel, data: mujoco.MjData, where: str, close: bool) -> None:
    """Refuse a state whose loop closures are open (naming the first and its gap), or close them."""
    open_ = [g for g in loop_gaps(model, data) if max(g.distance, g.angle) > GAP_TOL]
    if not open_:
        return
    if not close:
        raise ValueError(f"{where}: {open_[0]} (not assembled at this state; close it first: close=True, "
                         "storm analyze --close)")
    err = close_loops(model, data)
    if err > GAP_TOL:
        raise ValueError(f"{where}: {open_[0]}: the loops cannot be closed from this state (residual "
                         f"{err:.3e} after closing)")


def _slope(coef: np.ndarray, x: float) -> float:
    """``p'(x)`` of ``p(x) = a0 + a1 x + a2 x² + a3 x³ + a4 x⁴`` (MuJoCo's ``polycoef``)."""
    return float(coef[1] + 2 * coef[2] * x + 3 * coef[3] * x**2 + 4 * coef[4] * x**3)


def _helical(model: mujoco.MjModel, data: mujoco.MjData, o1: int, o2: int, coef: np.ndarray,
             helical: dict[int, tuple[int, float]]) -> bool:
    """A hinge and a slide of one body on one axis, linearly coupled: one helical joint (recorded)."""
    t1, t2 = int(model.jnt_type[o1]), int(model.jnt_type[o2])
    same_body = int(model.jnt_bodyid[o1]) == int(model.jnt_bodyid[o2])
    a1, a2 = np.array(data.xaxis[o1]), np.array(data.xaxis[o2])
    parallel = float(np.linalg.norm(np.cross(a1, a2))) < PARALLEL_SINE
    linear = bool(np.all(coef[2:] == 0.0)) and coef[1] != 0.0
    if not (same_body and parallel and linear and {t1, t2} == {_HINGE, _SLIDE}):
        return False
    sign = float(np.sign(a1 @ a2))
    if t1 == _SLIDE:  # slide = c · hinge
        hinge, slide, pitch = o2, o1, float(coef[1]) * sign
    else:  # hinge = c · slide  ->  slide = hinge / c
        hinge, slide, pitch = o1, o2, sign / float(coef[1])
    helical[hinge] = (slide, pitch)
    return True


def _fixed_tendon(model: mujoco.MjModel, t: int, label: str) -> dict[int, float]:
    """Joint -> coefficient of a fixed tendon (its length is ``Σ c_j q_j``)."""
    adr, num = int(model.tendon_adr[t]), int(model.tendon_num[t])
    out: dict[int, float] = {}
    for k in range(adr, adr + num):
        if int(model.wrap_type[k]) != int(mujoco.mjtWrap.mjWRAP_JOINT):
            tname = object_name(model, mujoco.mjtObj.mjOBJ_TENDON, t, "tendon")
            raise ValueError(f"{label}: tendon {tname!r} is spatial; a tendon equality couples joints only "
                             "through fixed tendons")
        j = int(model.wrap_objid[k])
        out[j] = out.get(j, 0.0) + float(model.wrap_prm[k])
    return out


def _build_graph(model: mujoco.MjModel, data: mujoco.MjData, where: str
                 ) -> tuple[Links, list[Edge], list[Coupling]]:
    links = Links(model.nbody)
    for b in range(1, model.nbody):
        if int(model.body_jntnum[b]) == 0:
            links.union(b, int(model.body_parentid[b]))
    helical, locked, connects, couplings = _equalities(model, data, links, where)
    actuated = {int(model.actuator_trnid[k, 0]) for k in range(model.nu)
                if int(model.actuator_trntype[k]) == int(mujoco.mjtTrn.mjTRN_JOINT)}
    edges: list[Edge] = []
    for b in range(1, model.nbody):
        if int(model.body_jntnum[b]) == 0:
            continue
        a, c = links.find(int(model.body_parentid[b])), links.find(b)
        joints = _body_joints(model, data, b, helical, locked, actuated)
        if a == c or not joints:
            continue  # joints locked by a weld (or by joint equalities) do not move anything
        bname = object_name(model, mujoco.mjtObj.mjOBJ_BODY, b, "body")
        edges.append(Edge(a, c, joints, f"body {bname!r}", b))
    used = {j.name for e in edges for j in e.joints}
    for b1, b2, anchor, ename in connects:
        a, c = links.find(b1), links.find(b2)
        if a == c:
            continue
        name = ename if ename not in used else f"{ename}:S"
        used.add(name)
        edges.append(Edge(a, c, [Joint.spherical(anchor, name=name)], f"connect {ename!r}"))
    return links, edges, couplings


def graph_at(model: mujoco.MjModel, data: mujoco.MjData | None, close: bool
              ) -> tuple[str, mujoco.MjData, Links, list[Edge], list[Coupling]]:
    """The model's name for messages, the state (default ``qpos0``; kinematics run, loops checked or
    closed) and the graph of links, edges and couplings at it (shared by :func:`import_mujoco` and
    :func:`graph_from_mujoco`)."""
    where = f"model {model_name(model) or '(unnamed)'}"
    if data is None:
        data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    _assembled(model, data, where, close)
    links, edges, couplings = _build_graph(model, data, where)
    return where, data, links, edges, couplings


def graph_from_mujoco(model: mujoco.MjModel, data: mujoco.MjData | None = None, *,
                      close: bool = False) -> JointGraph:
    """The whole MuJoCo model at the state of ``data`` (default: ``qpos0``) as a
    :class:`storm_core.JointGraph`: links (rule 1; the world first), the joints of each body in order
    (a body with several joints gets intermediate bodies ``"<body>#<i>"``), connects as S joints, the
    joint-rate couplings of rule 2. For :func:`storm_core.analyze_graph`: the whole-body mobility, any
    body relative to any other, loops of any shape. Open loops: as :func:`mechanism_from_mujoco`."""
    where, data, links, edges, couplings = graph_at(model, data, close)
    base = links.find(0)

    def body(i: int) -> str:
        return "world" if i == base else object_name(model, mujoco.mjtObj.mjOBJ_BODY, i, "body")

    bodies = ["world"]
    out: list[GraphEdge] = []
    for e in edges:
        for n in (body(e.a), body(e.b)):
            if n not in bodies:
                bodies.append(n)
        chain = [body(e.a)] + [f"{body(e.b)}#{k + 1}" for k in range(len(e.joints) - 1)] + [body(e.b)]
        bodies.extend(chain[1:-1])
        out.extend(GraphEdge(j, chain[k], chain[k + 1], f"{where}: {e.what}") for k, j in enumerate(e.joints))
    return JointGraph(tuple(bodies), tuple(out), tuple(couplings), model_name(model))


__all__ = ["PARALLEL_SINE", "Edge", "Links", "close_loops", "graph_at", "graph_from_mujoco", "loop_gaps",
           "model_name", "object_name"]
