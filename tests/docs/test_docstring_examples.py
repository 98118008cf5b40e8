"""The ``Examples`` sections of the docstrings run as written (doctest): what ``help()`` and
the API reference show a user must be true. They compute return maps on the quick grid, so
they run with the docs' examples in CI (``python -m pytest -m docs_examples``)."""

import doctest
import importlib
import pkgutil

import pytest

import slipgait

MODULES = [importlib.import_module(info.name)
           for info in pkgutil.walk_packages(slipgait.__path__, "slipgait.")
           if not info.name.endswith("__main__")]
EXAMPLES = [test for module in MODULES for test in doctest.DocTestFinder().find(module)
            if test.examples and test.name.startswith(module.__name__)]
STUDY_CALLS = ("step", "step_batch", "simulate", "compute_maps", "compute_regions",
               "symmetric_gaits", "plan_transition", "monte_carlo", "apex_step",
               "apex_fixed_points", "analyze_phase")
"""The functions a study calls first: each shows how in its docstring."""


def test_the_functions_a_study_calls_have_examples():
    documented = {test.name.rsplit(".", 1)[-1] for test in EXAMPLES}
    assert not set(STUDY_CALLS) - documented, set(STUDY_CALLS) - documented


@pytest.mark.docs_examples
@pytest.mark.parametrize("test", EXAMPLES, ids=lambda test: test.name)
def test_a_docstring_example_runs_as_written(test):
    report = []
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    runner.run(test, out=report.append)
    assert runner.failures == 0, "".join(report)
