"""The cable methods of :class:`storm_core.Mechanism`: thin calls into :mod:`storm_core.cables` (links
numbered as there: link 0 the base, link ``k`` moved by joint ``k``), imported when first used.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cached_property
from typing import TYPE_CHECKING, cast

import numpy.typing as npt

if TYPE_CHECKING:
    import storm_core.cables as cb
    from storm_core.mechanism import Mechanism


class CableMethods:
    """Mixed into :class:`storm_core.Mechanism`: the statics, force closure and tensions of a cable-driven
    serial chain, each in one call."""

    @cached_property
    def cable_layout(self) -> cb.CableLayout:
        """The part of the cable statics that does not change with ``q`` (computed once)."""
        from storm_core.cables import cable_layout

        mech = cast("Mechanism", self)
        return cable_layout(mech, mech._links[1])

    def cable_statics(self, q: npt.ArrayLike | None = None) -> cb.CableStatics:
        """Joint twists, cable end points and wrenches, and the structure matrix ``A`` (``τ = A t``) at ``q``
        (``(nq,)`` or a batch ``(..., nq)``; default: the reference): :func:`storm_core.cables.cable_statics`.
        """
        from storm_core.cables import cable_statics

        return cable_statics(cast("Mechanism", self), q)

    def force_closure(self, q: npt.ArrayLike | None = None, *, tension_bounds: Sequence[float] | None = None,
                      method: cb.ClosureMethod = "auto") -> cb.ForceClosure:
        """Force closure of the cable-driven chain at one configuration ``q`` (Mustafa & Agrawal 2012):
        :func:`storm_core.cables.force_closure` of :meth:`cable_statics`' structure matrix."""
        from storm_core.cables import chain_force_closure

        return chain_force_closure(cast("Mechanism", self), q, tension_bounds=tension_bounds, method=method)

    def force_closure_batch(self, qs: npt.ArrayLike, *, tension_bounds: Sequence[float] | None = None,
                            method: cb.ClosureMethod = "auto") -> cb.BatchForceClosure:
        """:meth:`force_closure` at configurations ``qs (N, nq)`` at once (no Python loop over N)."""
        from storm_core.cables import chain_force_closure_batch

        return chain_force_closure_batch(cast("Mechanism", self), qs, tension_bounds=tension_bounds,
                                         method=method)

    def tensions(self, wrench: npt.ArrayLike, link: npt.ArrayLike, q: npt.ArrayLike | None = None, *,
                 t_min: npt.ArrayLike = 0.0, t_max: npt.ArrayLike, method: cb.TensionMethod = "auto"
                 ) -> cb.TensionDistribution:
        """Cable tensions in ``[t_min, t_max]`` with the least total that hold the external ``wrench`` (world
        ``[f; m]``, moment about the origin) on link ``link`` (``1..n``) at ``q``; batches of wrenches,
        links and configurations broadcast: :func:`storm_core.cables.chain_tensions`."""
        from storm_core.cables import chain_tensions

        return chain_tensions(cast("Mechanism", self), wrench, link, q, t_min=t_min, t_max=t_max,
                              method=method)


__all__ = ["CableMethods"]
