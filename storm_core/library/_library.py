"""The library of mechanisms (STORM Sec. II, "library of mechanisms"; Sec. III case studies).

A :class:`Library` maps names to :class:`MechanismEntry` values: a builder (keyword parameters with
defaults, returning a :class:`Mechanism` whose reference configuration closes), a description, the
literature source, tags, and the literature values the screw analysis must reproduce
(:class:`Expected`: DOF, motion type, the CGK count and whether it is wrong, constraint orders, and
the :class:`SingularCase` geometries where the DOF changes). Like dm_control's ``TaggedTasks``, the
registry refuses a second entry under a name already taken, and :meth:`Library.get` names the known
models when asked for an unknown one. ``LIBRARY`` holds the registered models; the XML files in
``assets/mechanisms/<name>.xml`` are written from it.

Counting conventions (those of :func:`storm_core.analyze`): ``dof`` is the order of the platform
twist system (serial: of the chain's twist system), ``leg_constraints`` the orders of the leg
constraint wrench systems, ``platform_constraints`` the order of their span (``= 6 − dof``),
``redundant_constraints = Σ leg − platform``, ``mobility`` the joint-space DOF, and
``cgk = 6 (n_links − 1 − n_joints) + Σ f_i`` with ``n_links`` counting the base, the platform and
every link inside the legs and sub-loops; ``cgk_in_space`` is the count with λ = 3 for planar and
spherical mechanisms.
"""

from __future__ import annotations

import inspect
import math
import re
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from storm_core.library import _library_models as models
from storm_core.mechanism._mechanism import Mechanism

Builder = Callable[..., Mechanism]

_NAME = re.compile(r"^[a-z0-9][a-z0-9-]*$")
_MOTION = re.compile(r"^(?:([1-6])T)?(?:([1-6])R)?$")
SPACES: tuple[str, ...] = ("spatial", "planar", "spherical")


def motion_counts(motion_type: str) -> tuple[int, int]:
    """``(translations, rotations)`` of a motion type ``"nTmR"`` (``"0"``: rigid)."""
    if motion_type == "0":
        return 0, 0
    m = _MOTION.match(motion_type) if isinstance(motion_type, str) else None
    if not motion_type or m is None:
        raise ValueError(f"motion_type: expected 'nTmR' ('3T', '1T2R', ...) or '0', got {motion_type!r}")
    return int(m.group(1) or 0), int(m.group(2) or 0)


def _frozen(params: Mapping[str, Any] | None) -> Mapping[str, Any]:
    return MappingProxyType(dict(params or {}))


@dataclass(frozen=True)
class SingularCase:
    """A named geometry of a registered model where the DOF differs from the entry's.

    ``params``: builder parameters (over the defaults) giving the configuration; ``dof``,
    ``motion_type``, ``platform_constraints``, ``redundant_constraints``: its literature values;
    ``constraint_singular``: the DOF also differs from nearby closed configurations of the same
    mechanism (a constraint singularity, Zlatanov, Bonev & Gosselin 2002), rather than belonging to
    a different design.
    """

    name: str
    description: str
    params: Mapping[str, Any]
    dof: int
    motion_type: str
    platform_constraints: int
    redundant_constraints: int
    constraint_singular: bool

    def __post_init__(self) -> None:
        object.__setattr__(self, "params", _frozen(self.params))
        t, r = motion_counts(self.motion_type)
        if t + r != self.dof or self.dof != 6 - self.platform_constraints:
            raise ValueError(f"singular case {self.name!r}: motion type {self.motion_type!r}, dof {self.dof} "
                             f"and {self.platform_constraints} platform constraints do not agree")


@dataclass(frozen=True)
class Expected:
    """Literature values of a model at its default geometry (see the module docstring for the counts)."""

    dof: int
    motion_type: str
    cgk: int
    mobility: int
    leg_constraints: tuple[int, ...]
    platform_constraints: int
    redundant_constraints: int
    space: str = "spatial"
    cgk_in_space: int | None = None
    end_effector_dof: int | None = None
    end_effector_motion_type: str | None = None
    singular: tuple[SingularCase, ...] = ()

    def __post_init__(self) -> None:
        t, r = motion_counts(self.motion_type)
        if t + r != self.dof:
            raise ValueError(f"motion_type: {self.motion_type!r} has {t + r} freedoms, dof is {self.dof}")
        if self.dof != 6 - self.platform_constraints:
            raise ValueError(f"platform_constraints: {self.platform_constraints} leave "
                             f"{6 - self.platform_constraints} freedoms, dof is {self.dof}")
        legs = tuple(int(x) for x in self.leg_constraints)
        if sum(legs) - self.platform_constraints != self.redundant_constraints:
            raise ValueError(f"redundant_constraints: Σ leg constraints {sum(legs)} − platform "
                             f"{self.platform_constraints} != {self.redundant_constraints}")
        if self.space not in SPACES:
            raise ValueError(f"space: must be one of {', '.join(SPACES)}, got {self.space!r}")
        if (self.cgk_in_space is None) != (self.space == "spatial"):
            raise ValueError("cgk_in_space: give it exactly for planar and spherical mechanisms")
        object.__setattr__(self, "leg_constraints", legs)
        object.__setattr__(self, "singular", tuple(self.singular))
        if self.end_effector_dof is None:
            object.__setattr__(self, "end_effector_dof", self.dof)
        if self.end_effector_motion_type is None:
            object.__setattr__(self, "end_effector_motion_type", self.motion_type)
        motion_counts(str(self.end_effector_motion_type))

    @property
    def cgk_disagrees(self) -> bool:
        """The spatial CGK count is wrong: it differs from the joint-space mobility."""
        return self.cgk != self.mobility


@dataclass(frozen=True)
class MechanismEntry:
    """One registered model: ``name``, ``description``, literature ``source``, ``tags`` (e.g. "paper",
    "cable", "closed-loop", "hybrid"), its ``builder`` and the ``expected`` literature values."""

    name: str
    description: str
    source: str
    tags: tuple[str, ...]
    builder: Builder = field(repr=False)
    expected: Expected

    @property
    def singular(self) -> tuple[SingularCase, ...]:
        """The named geometries where the DOF changes (``expected.singular``)."""
        return self.expected.singular

    @property
    def parameters(self) -> Mapping[str, Any]:
        """The builder's keyword parameters and their defaults."""
        sig = inspect.signature(self.builder)
        empty = inspect.Parameter.empty
        return _frozen({k: p.default for k, p in sig.parameters.items() if p.default is not empty})

    def build(self, **params: Any) -> Mechanism:
        """The mechanism, with ``params`` replacing builder defaults (unknown names: ``ValueError``)."""
        unknown = sorted(set(params) - set(self.parameters))
        if unknown:
            known = ", ".join(self.parameters) or "none"
            raise ValueError(f"mechanism {self.name!r}: unknown parameter(s) {', '.join(unknown)} "
                             f"(parameters: {known})")
        return self.builder(**params)

    def singular_case(self, name: str) -> SingularCase:
        """The singular case called ``name``."""
        for case in self.singular:
            if case.name == name:
                return case
        known = ", ".join(c.name for c in self.singular) or "none"
        raise ValueError(f"mechanism {self.name!r}: no singular case {name!r} (cases: {known})")


class Library:
    """A registry of mechanisms; names are unique (lower case, digits and '-', filename-safe)."""

    def __init__(self) -> None:
        self._entries: dict[str, MechanismEntry] = {}

    def register(self, name: str, builder: Builder, *, description: str, source: str,
                 tags: tuple[str, ...] | list[str] = (), expected: Expected) -> MechanismEntry:
        """Add a model; a name already registered raises ``ValueError``."""
        if not isinstance(name, str) or not _NAME.match(name):
            raise ValueError(f"name: expected lower-case letters, digits and '-', got {name!r}")
        if name in self._entries:
            raise ValueError(f"name: a mechanism {name!r} is already registered")
        if not callable(builder):
            raise ValueError(f"builder: mechanism {name!r}: expected a callable returning a Mechanism")
        for what, text in (("description", description), ("source", source)):
            if not isinstance(text, str) or not text.strip():
                raise ValueError(f"{what}: mechanism {name!r}: needs a non-empty text")
        tag_tuple = tuple(tags)
        for t in tag_tuple:
            if not isinstance(t, str) or not _NAME.match(t):
                raise ValueError(f"tags: mechanism {name!r}: bad tag {t!r} (lower case, digits, '-')")
        if not isinstance(expected, Expected):
            raise ValueError(f"expected: mechanism {name!r}: needs Expected, got {type(expected).__name__}")
        entry = MechanismEntry(name, description, source, tag_tuple, builder, expected)
        params = entry.parameters
        for case in expected.singular:
            bad = sorted(set(case.params) - set(params))
            if bad:
                raise ValueError(f"expected: mechanism {name!r}: singular case {case.name!r} sets unknown "
                                 f"parameter(s) {', '.join(bad)}")
        self._entries[name] = entry
        return entry

    def add(self, name: str, *, description: str, source: str, tags: tuple[str, ...] | list[str] = (),
            expected: Expected) -> Callable[[Builder], Builder]:
        """Decorator form of :meth:`register` (returns the builder unchanged)."""
        def deco(builder: Builder) -> Builder:
            self.register(name, builder, description=description, source=source, tags=tags, expected=expected)
            return builder
        return deco

    def names(self, tag: str | None = None) -> tuple[str, ...]:
        """Registered names in registration order (only those with ``tag`` if given)."""
        return tuple(n for n, e in self._entries.items() if tag is None or tag in e.tags)

    def tags(self) -> tuple[str, ...]:
        """Every tag in use, sorted."""
        return tuple(sorted({t for e in self._entries.values() for t in e.tags}))

    def get(self, name: str) -> MechanismEntry:
        """The entry called ``name``; an unknown name raises ``ValueError`` listing the known ones."""
        try:
            return self._entries[name]
        except (KeyError, TypeError):
            known = ", ".join(self._entries)
            raise ValueError(f"name: unknown mechanism {name!r} (known: {known})") from None

    def build(self, name: str, **params: Any) -> Mechanism:
        """Build the model called ``name`` with ``params`` over its builder defaults."""
        return self.get(name).build(**params)

    def __getitem__(self, name: str) -> MechanismEntry:
        return self.get(name)

    def __contains__(self, name: object) -> bool:
        return name in self._entries

    def __iter__(self) -> Iterator[MechanismEntry]:
        return iter(tuple(self._entries.values()))

    def __len__(self) -> int:
        return len(self._entries)


def _default_library() -> Library:
    """The registered models. Each count is derived in the comment above it (and again, from the
    literature, in tests/test_library.py)."""
    lib = Library()
    pi = math.pi

    # Fig. 4: 4 links, 4 R: spatial CGK 6(4-1-4)+4 = -2, planar 3(4-1-4)+4 = 1. Each 2R leg: 2 twists,
    # 4 constraints; their span: couples x, y, force z and the forces along AB and DC = 5 → DOF 1 (the
    # rotation about the instant centre AB ∩ DC), redundant 4 + 4 − 5 = 3.
    lib.register(
        "four-bar", models.four_bar,
        description="Planar four-bar crank-rocker analysed as two 2R legs to the coupler (Fig. 4).",
        source="STORM paper, Sec. III-A, Fig. 4",
        tags=("paper", "closed-loop", "loop", "planar", "overconstrained"),
        expected=Expected(dof=1, motion_type="1R", cgk=-2, mobility=1, leg_constraints=(4, 4),
                          platform_constraints=5, redundant_constraints=3, space="planar", cgk_in_space=1,
                          singular=(
            # change-point lengths (0.12 + 0.40 = 0.36 + 0.16) at crank angle π: A, B, C, D on the x axis;
            # both legs span {rotation z, translation y} → platform twists 2 (1T1R), constraints 4,
            # redundant 4.
            SingularCase("flat", "change-point four-bar at crank angle π: all four joints on one line",
                         {"ground": 0.40, "crank": 0.12, "coupler": 0.36, "rocker": 0.16, "crank_angle": pi},
                         dof=2, motion_type="1T1R", platform_constraints=4, redundant_constraints=4,
                         constraint_singular=True),)))

    # Figs. 5-6, the deploying design (its docstring): 13 links (base, bar, 3 × (2 cranks + coupler), 2
    # swivels of the vertical R joints), 17 joints (12 R in the parallelograms, 2 R, 2 C, 1 P), Σf = 19: CGK
    # 6(13-1-17)+19 = -11. Legs 1, 2: 2-systems of constraints (couple about x_i, force along the crank),
    # leg 3: a 4-system (three couples, force along z × d); equal elevations: platform constraints 5,
    # redundant 3; the crank-2 elevation changed: the three force directions independent, DOF 0.
    lib.register(
        "deployable-four-bar", models.deployable_four_bar,
        description="Threefold deployable four-bar: three parallelogram crank units carrying a horizontal "
                    "bar, one actuator; deploys (1T) with equal crank elevations, locks with unequal ones "
                    "(Figs. 5-6).",
        source="STORM paper, Sec. III-B, Figs. 5-6 (ref. [33]); geometry designed from the text",
        tags=("paper", "closed-loop", "parallel", "overconstrained"),
        expected=Expected(dof=1, motion_type="1T", cgk=-11, mobility=1, leg_constraints=(2, 2, 4),
                          platform_constraints=5, redundant_constraints=3, singular=(
            SingularCase("unequal-elevations", "crank 2 at 120° (cranks 1, 3 at 150°): the crank forces of "
                         "legs 1, 2 and leg 3's force along z × d are independent",
                         {"elevations": (5 * pi / 6, 2 * pi / 3, 5 * pi / 6)},
                         dof=0, motion_type="0", platform_constraints=6, redundant_constraints=2,
                         constraint_singular=False),)))

    # Fig. 5 read literally: 11 links (base, bar, 3 × (2 cranks + coupler)), 15 joints (3 × 4 R in the
    # parallelograms, 2 R, 1 S), Σf = 17: CGK 6(11-1-15)+17 = -13. Legs 1, 2: 2-systems of freedoms (4
    # constraints), leg 3: a 4-system (2 constraints); equal elevations: one common screw → platform
    # constraints 5, redundant 5. Mobile to first order only.
    lib.register(
        "deployable-four-bar-first-order", models.deployable_four_bar_first_order,
        description="The deployable four-bar read literally from Sec. III-B (vertical R joints on the "
                    "couplers, S on the third): mobile only with equal crank elevations, and then to first "
                    "order only.",
        source="STORM paper, Sec. III-B, Fig. 5 (ref. [33]), reconstructed from the text",
        tags=("paper-variant", "closed-loop", "parallel", "overconstrained", "first-order"),
        expected=Expected(dof=1, motion_type="1R", cgk=-13, mobility=1, leg_constraints=(4, 4, 2),
                          platform_constraints=5, redundant_constraints=5, singular=(
            SingularCase("unequal-elevations", "crank 2 raised to 60° (cranks 1, 3 at 45°): the two "
                         "2-systems of legs 1 and 2 no longer meet", {"elevations": (pi / 4, pi / 3, pi / 4)},
                         dof=0, motion_type="0", platform_constraints=6, redundant_constraints=4,
                         constraint_singular=False),
            SingularCase("unequal-third-elevation", "crank 3 raised to 60° (cranks 1, 2 at 45°): leg 3 "
                         "misses the screw common to legs 1 and 2", {"elevations": (pi / 4, pi / 4, pi / 3)},
                         dof=0, motion_type="0", platform_constraints=6, redundant_constraints=4,
                         constraint_singular=False))))

    # Figs. 7-8: RRPR legs: force along y through A_i and couple about z (2 each), the SPR leg: force through
    # B_3 along x (1). The two RRPR systems coincide: platform constraints 3, DOF 3 (1T2R), redundant 2.
    # Parallel module: 10 links, 11 joints, Σf 13 → CGK 1 (2 below its mobility 3); the S-R wrist adds 2
    # links, 2 joints, 4 freedoms: CGK 5, mobility 7, end effector 6 (3T3R).
    lib.register(
        "exechon", models.exechon,
        description="Exechon parallel module (2 RRPR + 1 SPR legs, 1T2R) carrying a spherical-revolute "
                    "wrist.",
        source="STORM paper, Sec. III-C, Figs. 7-8; Zoppi, Zlatanov & Molfino 2006 (MMT 41(11))",
        tags=("paper", "closed-loop", "hybrid", "overconstrained"),
        expected=Expected(dof=3, motion_type="1T2R", cgk=5, mobility=7, leg_constraints=(2, 2, 1),
                          platform_constraints=3, redundant_constraints=2, end_effector_dof=6,
                          end_effector_motion_type="3T3R"))

    # Fig. 9a, c: two parallel R: twists rank 2 (1T1R), constraints 4; serial CGK = Σf = 2 (planar too).
    lib.register(
        "cable-2r", models.cable_2r,
        description="Planar 2R multi-link cable-driven chain with four cables (Fig. 9a, c).",
        source="STORM paper, Sec. III-D, Fig. 9a, c; Mustafa & Agrawal 2012 (T-RO 28(1))",
        tags=("paper", "cable", "serial", "planar"),
        expected=Expected(dof=2, motion_type="1T1R", cgk=2, mobility=2, leg_constraints=(4,),
                          platform_constraints=4, redundant_constraints=0, space="planar", cgk_in_space=2))

    # Fig. 9b: three parallel R, not collinear: twists rank 3 (2T1R), constraints 3 (couples x, y, force z).
    lib.register(
        "cable-3r", models.cable_3r,
        description="Planar 3R multi-link cable-driven chain with five cables (Fig. 9b).",
        source="STORM paper, Sec. III-D, Fig. 9b; Mustafa & Agrawal 2012 (T-RO 28(1))",
        tags=("paper", "cable", "serial", "planar"),
        expected=Expected(dof=3, motion_type="2T1R", cgk=3, mobility=3, leg_constraints=(3,),
                          platform_constraints=3, redundant_constraints=0, space="planar", cgk_in_space=3))

    # RPS leg: 5 freedoms, 1 constraint (force through S parallel to R); 3 of them: 1T2R. 8 links, 9 joints,
    # Σf 15 → CGK 3.
    lib.register(
        "3-rps", models.three_rps,
        description="3-RPS in-parallel platform: translation along z and two rotations (1T2R).",
        source="Hunt 1983 (J. Mech. Trans. Autom. Des. 105(4))",
        tags=("textbook", "closed-loop", "parallel"),
        expected=Expected(dof=3, motion_type="1T2R", cgk=3, mobility=3, leg_constraints=(1, 1, 1),
                          platform_constraints=3, redundant_constraints=0))

    lib.register(
        "3-prs", models.three_prs,
        description="3-PRS platform with vertical actuated slides (1T2R).",
        source="Carretero, Podhorodeski, Nahon & Gosselin 2000 (J. Mech. Des. 122(1)); Tsai 1999",
        tags=("textbook", "closed-loop", "parallel"),
        expected=Expected(dof=3, motion_type="1T2R", cgk=3, mobility=3, leg_constraints=(1, 1, 1),
                          platform_constraints=3, redundant_constraints=0))

    # UPU leg: 5 freedoms, a constraint couple; three independent couples → 3T. CGK 3. Equal radii: the three
    # couples are all vertical → 1 platform constraint, DOF 5 (3T2R), redundant 2.
    lib.register(
        "3-upu", models.three_upu,
        description="Tsai's 3-UPU translational parallel manipulator (3T); equal radii: constraint singular.",
        source="Tsai 1996; Tsai & Joshi 2000 (J. Mech. Des. 122(4)); Zlatanov, Bonev & Gosselin 2002 (ICRA)",
        tags=("textbook", "closed-loop", "parallel"),
        expected=Expected(dof=3, motion_type="3T", cgk=3, mobility=3, leg_constraints=(1, 1, 1),
                          platform_constraints=3, redundant_constraints=0, singular=(
            SingularCase("equal-radii", "platform radius = base radius: parallel vertical legs, the three "
                         "constraint couples coincide", {"platform_radius": 0.30}, dof=5, motion_type="3T2R",
                         platform_constraints=1, redundant_constraints=2, constraint_singular=True),)))

    # Delta leg R-R-Pa-R: 4 twists (rotation about u_i, two translations, the Pa translation), 2 constraint
    # couples normal to u_i; three legs → 3 couples, 3T, redundant 3. 17 links, 21 R → CGK 6(17-1-21)+21 = -9.
    lib.register(
        "delta", models.delta,
        description="Clavel's Delta robot with its parallelograms as four-R sub-loops (3T).",
        source="Clavel 1988 (Proc. 18th ISIR)",
        tags=("textbook", "closed-loop", "parallel", "overconstrained"),
        expected=Expected(dof=3, motion_type="3T", cgk=-9, mobility=3, leg_constraints=(2, 2, 2),
                          platform_constraints=3, redundant_constraints=3))

    # Each RRR leg with concurrent axes: 3 forces through O; all legs the same → 3R, redundant 6.
    # CGK 6(8-1-9)+9 = -3 (spherical λ = 3: 3).
    lib.register(
        "3-rrr-spherical", models.spherical_3rrr,
        description="Spherical 3-RRR (Agile Eye design): three rotations about the common centre.",
        source="Gosselin & Angeles 1989 (J. Mech. Trans. Autom. Des. 111(2)); Gosselin & Hamel 1994 (ICRA)",
        tags=("textbook", "closed-loop", "parallel", "spherical", "overconstrained"),
        expected=Expected(dof=3, motion_type="3R", cgk=-3, mobility=3, leg_constraints=(3, 3, 3),
                          platform_constraints=3, redundant_constraints=6, space="spherical", cgk_in_space=3))

    # Each planar RRR leg: couples x, y and the force along z (3); all the same → 2T1R, redundant 6. CGK -3
    # (planar: 3).
    lib.register(
        "3-rrr-planar", models.planar_3rrr,
        description="Planar 3-RRR parallel manipulator (2T1R).",
        source="Gosselin & Angeles 1988 (J. Mech. Trans. Autom. Des. 110(1))",
        tags=("textbook", "closed-loop", "parallel", "planar", "overconstrained"),
        expected=Expected(dof=3, motion_type="2T1R", cgk=-3, mobility=3, leg_constraints=(3, 3, 3),
                          platform_constraints=3, redundant_constraints=6, space="planar", cgk_in_space=3))

    # 4 R on skew axes: CGK -2, yet the four axes are linearly dependent → DOF 1 (a screw motion), each 2R leg
    # 4 constraints, span 5, redundant 3.
    lib.register(
        "bennett", models.bennett,
        description="Bennett's spatial 4R linkage (a skew isogram): mobile although CGK gives -2.",
        source="Bennett 1903 (Engineering 76)",
        tags=("textbook", "closed-loop", "loop", "overconstrained"),
        expected=Expected(dof=1, motion_type="1R", cgk=-2, mobility=1, leg_constraints=(4, 4),
                          platform_constraints=5, redundant_constraints=3))

    # Two 3R chains of parallel axes (x and y): 3 constraints each (force along the axes, couples normal to
    # them), span 5 → 1T along z, redundant 1. 6 links, 6 R → CGK 6(6-1-6)+6 = 0.
    lib.register(
        "sarrus", models.sarrus,
        description="Sarrus linkage: two hinged 3R chains give the top plate a straight-line translation.",
        source="Sarrus 1853 (C. R. Acad. Sci. Paris 36)",
        tags=("textbook", "closed-loop", "parallel", "overconstrained"),
        expected=Expected(dof=1, motion_type="1T", cgk=0, mobility=1, leg_constraints=(3, 3),
                          platform_constraints=5, redundant_constraints=1))

    # UPS legs: 6 freedoms, no constraint → 6 DOF. 14 links, 18 joints, Σf 36 → CGK 6.
    lib.register(
        "gough-stewart", models.gough_stewart,
        description="Gough-Stewart platform, 6-UPS (3T3R).",
        source="Merlet 2006, Parallel Robots (2nd ed.), Springer",
        tags=("textbook", "closed-loop", "parallel"),
        expected=Expected(dof=6, motion_type="3T3R", cgk=6, mobility=6, leg_constraints=(0,) * 6,
                          platform_constraints=0, redundant_constraints=0))

    lib.register(
        "6r-arm", models.arm_6r,
        description="Anthropomorphic 6R arm with a spherical wrist (PUMA-like), non-singular pose (3T3R).",
        source="Siciliano, Sciavicco, Villani & Oriolo 2009, Robotics, Sec. 2.9.7",
        tags=("textbook", "serial"),
        expected=Expected(dof=6, motion_type="3T3R", cgk=6, mobility=6, leg_constraints=(0,),
                          platform_constraints=0, redundant_constraints=0))
    return lib


#: The registered mechanisms.
LIBRARY = _default_library()


def library_names(tag: str | None = None) -> tuple[str, ...]:
    """Names of the registered mechanisms (those with ``tag`` if given)."""
    return LIBRARY.names(tag)


def load_mechanism(name: str, **params: Any) -> Mechanism:
    """Build the registered mechanism ``name`` (``params`` over the builder defaults)."""
    return LIBRARY.build(name, **params)
