"""Sphinx directive ``validation-table``: what each model is tested against, read from the tests.

Each test module of the physics layers states in its docstring what it checks the code against
(a closed form, a conservation law, a second method, a published case). The directive reads
those docstrings (``ast``, the tests are not imported) and lays them out as one table per
folder of ``tests/``, so the validation page stays what the tests are::

    .. validation-table::
       :folders: lubricant pad bearing

Options
-------
folders : str
    Folders of ``tests/`` (space separated, searched recursively), in the order of the tables.
"""

from __future__ import annotations

from docutils.parsers.rst import directives

from generated_rest import GeneratedRest, register
from validation_rows import TESTS, escape_rest, module_summary, tests_under


class ValidationTable(GeneratedRest):
    """One list-table per folder: test module, what it checks, number of tests."""

    has_content = False
    option_spec = {"folders": directives.unchanged_required}

    def rest_lines(self) -> list[str]:
        """The tables.

        Returns
        -------
        list of str
        """
        lines: list[str] = []
        for folder in self.options["folders"].split():
            modules = tests_under(folder)
            if not modules:
                raise self.error(f"validation-table: no test module under tests/{folder}")
            lines += [f".. list-table:: tests/{folder}", "   :header-rows: 1",
                      "   :widths: 25 65 10", "",
                      "   * - test module", "     - checked against", "     - tests"]
            for path in modules:
                summary, n_tests = module_summary(path)
                rel = path.relative_to(TESTS).as_posix()
                lines += [f"   * - ``{rel}``", f"     - {escape_rest(summary) or '(no docstring)'}",
                          f"     - {n_tests}"]
            lines.append("")
        return lines


def setup(app):
    """Register the directive.

    Parameters
    ----------
    app : sphinx.application.Sphinx

    Returns
    -------
    dict
        Extension metadata.
    """
    return register(app, "validation-table", ValidationTable)
