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
from storm_core.library._library_models import DEPLOY_DEPLOYED, DEPLOY_FOLDED

__all__ = [
    # the registry
    "LIBRARY", "Expected", "Library", "MechanismEntry", "SingularCase", "library_names", "load_mechanism",
    # parameters of the registered models
    "DEPLOY_DEPLOYED", "DEPLOY_FOLDED",
    # the paper's worked examples
    "WorkedExample", "worked_examples", "worked_examples_report",
]
