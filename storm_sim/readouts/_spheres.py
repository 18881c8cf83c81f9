"""Spherical joints read in closed form, all at once: the fast path of :class:`MechanismReader`.

For spherical joints with orthonormal step axes whose child bodies are not turned at the reference (the
library's S joints: a ball or a loop-closing connect), a step's angles and rates come from one gather of
the parent and child rotations (``xmat``) and angular velocities (``cvel``) and a fixed list of numpy calls
on preallocated buffers, whatever the number of joints.

Conventions as :func:`storm_sim.model.spherical_angles`: the relative rotation ``R = R_pᵀ R_c`` (child in
parent frame) is ``R = Π_s Rot(a_s, θ_s)`` over the three steps; with ``B`` the step axes as columns (the
last flipped by ``f = ±1`` to make it right-handed) ``Bᵀ R B = Rx(t₁) Ry(t₂) Rz(t₃)`` (Tait-Bryan x-y-z),
``θ = (t₁, t₂, f t₃)``, of the two solutions the one nearer the hint, each angle within ``π`` of it.
The rates: the relative angular velocity in ``B`` axes ``ω_B = (R_p B)ᵀ (ω_c − ω_p)`` equals
``e₁ ṫ₁ + Rx(t₁) e₂ ṫ₂ + Rx(t₁) Ry(t₂) e₃ ṫ₃``, so ``ṫ₂ = c₁ ω_y + s₁ ω_z``,
``ṫ₃ = (c₁ ω_z − s₁ ω_y) / c₂`` and ``ṫ₁ = ω_x − s₂ ṫ₃`` (``cᵢ, sᵢ`` the cosine and sine of ``tᵢ``).
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]

_TWO_PI = 2.0 * math.pi
# t₁ = atan2(−m₅, m₈), t₂ = atan2(m₂, hypot(m₅, m₈)), t₃ = atan2(−m₁, m₀) of the flat m = Bᵀ R B
_Y, _Y_SIGN = np.array([5, 2, 1]), np.array([-1.0, 1.0, -1.0])
_X = np.array([8, 8, 0])  # the middle one is overwritten by the hypotenuse


class OrthoSpheres:
    """Closed-form angles and rates of ``n`` spherical joints (see the module).

    ``parents``/``children``: body ids (0 the world); ``basis (n, 3, 3)``: the step axes as columns, the last
    times ``flip (n,)``; ``rows (n, 3)``: the mechanism coordinate of each step (step order).

    The products with the rotations are batched numpy calls into preallocated buffers; the angles and
    rates of each joint (a few dozen scalar operations) are then Python float arithmetic, which costs
    less than the same operations as numpy calls on arrays of a handful of elements.
    """

    def __init__(self, parents: IntArray, children: IntArray, basis: FloatArray, flip: FloatArray,
                 rows: IntArray) -> None:
        n = int(parents.size)
        self.n = n
        self.rows = np.asarray(rows, np.int64).reshape(n, 3)
        self._flat_rows = self.rows.reshape(-1)
        self._bodies = np.concatenate([parents, children]).astype(np.int64)
        self._basis = np.concatenate([basis, basis])  # (2n, 3, 3): parents, then children
        self._flips = [float(f) for f in np.asarray(flip, dtype=float).reshape(n)]
        self._rot = np.empty((2 * n, 9))
        self._vel = np.empty((2 * n, 6))
        self._rb = np.empty((2 * n, 3, 3))
        self._right = np.empty((n, 3, 4))  # [R_c B | ω_c − ω_p]
        self._out = np.empty((n, 3, 4))  # (R_p B)ᵀ [R_c B | ω_c − ω_p] = [Bᵀ R B | ω_B]

    def read(self, xmat: FloatArray, cvel: FloatArray, hint: FloatArray | None, q: FloatArray,
             qd: FloatArray) -> None:
        """Write the joints' angles into ``q`` and their rates into ``qd`` (mechanism coordinates) from
        MuJoCo's ``xmat (nbody, 9)`` and ``cvel (nbody, 6)``; angles nearest ``hint (nq,)`` (else the
        principal solution, each angle in ``[−π, π)``)."""
        n, rb, right = self.n, self._rb, self._right
        np.take(xmat, self._bodies, axis=0, out=self._rot, mode="clip")  # valid body ids
        np.take(cvel, self._bodies, axis=0, out=self._vel, mode="clip")
        np.matmul(self._rot.reshape(2 * n, 3, 3), self._basis, out=rb)  # R_p B, R_c B
        right[:, :, :3] = rb[n:]
        np.subtract(self._vel[n:, :3], self._vel[:n, :3], out=right[:, :, 3])  # ω_c − ω_p (world)
        np.matmul(rb[:n].transpose(0, 2, 1), right, out=self._out)
        hints = [0.0] * (3 * n) if hint is None else hint[self._flat_rows].tolist()
        angles: list[float] = []
        rates: list[float] = []
        for ((m0, m1, m2, w0), (_, _, m5, w1), (_, _, m8, w2)), flip, h0, h1, h2 in zip(
                self._out.tolist(), self._flips, hints[0::3], hints[1::3], hints[2::3], strict=True):
            t1, t2, t3 = math.atan2(-m5, m8), math.atan2(m2, math.hypot(m5, m8)), math.atan2(-m1, m0)
            # the two solutions, each angle within π of the hint
            a0 = h0 + (t1 - h0 + math.pi) % _TWO_PI - math.pi
            a1 = h1 + (t2 - h1 + math.pi) % _TWO_PI - math.pi
            a2 = h2 + (flip * t3 - h2 + math.pi) % _TWO_PI - math.pi
            if hint is not None:
                b0 = h0 + (t1 + math.pi - h0 + math.pi) % _TWO_PI - math.pi
                b1 = h1 + (math.pi - t2 - h1 + math.pi) % _TWO_PI - math.pi
                b2 = h2 + (flip * (t3 + math.pi) - h2 + math.pi) % _TWO_PI - math.pi
                if ((b0 - h0) ** 2 + (b1 - h1) ** 2 + (b2 - h2) ** 2
                        < (a0 - h0) ** 2 + (a1 - h1) ** 2 + (a2 - h2) ** 2):
                    a0, a1, a2 = b0, b1, b2
            c1, s1, c2, s2 = math.cos(a0), math.sin(a0), math.cos(a1), math.sin(a1)
            u = (c1 * w2 - s1 * w1) / c2  # ṫ₃
            angles += (a0, a1, a2)
            rates += (w0 - s2 * u, c1 * w1 + s1 * w2, flip * u)
        q[self._flat_rows] = angles
        qd[self._flat_rows] = rates


__all__ = ["OrthoSpheres"]
