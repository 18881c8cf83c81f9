"""The library of registered mechanisms and the paper's worked examples."""

from storm_core.library._examples import WorkedExample, worked_examples, worked_examples_report
from storm_core.library._library import (
    LIBRARY,
    Expected,
    Library,
    MechanismEntry,
    SingularCase,
    library_names,
    load_mechanism,
)
from storm_core.library._models_paper import DEPLOY_DEPLOYED, DEPLOY_FOLDED
from storm_core.library._parameters import DesignParameter, ParametricModel

# the models register themselves in LIBRARY beside their builders, in this order
from storm_core.library import _models_paper, _models_textbook  # noqa: F401  isort: skip

__all__ = [
    # the registry
    "LIBRARY", "Expected", "Library", "MechanismEntry", "SingularCase", "library_names", "load_mechanism",
    # parameters of the registered models; design parameters (what a sweep varies)
    "DEPLOY_DEPLOYED", "DEPLOY_FOLDED", "DesignParameter", "ParametricModel",
    # the paper's worked examples
    "WorkedExample", "worked_examples", "worked_examples_report",
]
