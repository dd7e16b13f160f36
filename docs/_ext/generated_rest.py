"""The base of the directives that write reST generated from the code (``cli-reference``,
``validation-table``): a subclass returns the reST lines, the base parses them in place.

Subclasses set ``match_titles = True`` when their lines hold section titles (they are parsed
into a section then, and its children returned).
"""

from __future__ import annotations

from docutils import nodes
from docutils.parsers.rst import Directive
from docutils.statemachine import StringList


class GeneratedRest(Directive):
    """A directive whose content is reST lines built by :meth:`rest_lines`."""

    match_titles = False
    """Whether the generated lines hold section titles."""

    def rest_lines(self) -> list[str]:
        """The reST to insert.

        Returns
        -------
        list of str
        """
        raise NotImplementedError

    def run(self):
        """Parse the generated lines where the directive stands.

        Returns
        -------
        list of docutils.nodes.Node
        """
        lines = self.rest_lines()
        if self.match_titles:
            container = nodes.section()
            container.document = self.state.document
        else:
            container = nodes.container()
        self.state.nested_parse(StringList(lines, source=self.name), self.content_offset,
                                container, match_titles=self.match_titles)
        return container.children


def register(app, name: str, directive) -> dict:
    """Add a directive to Sphinx; the extension metadata its ``setup`` returns.

    Parameters
    ----------
    app : sphinx.application.Sphinx
    name : str
        The directive's name in reST.
    directive : type
        A :class:`GeneratedRest` subclass.

    Returns
    -------
    dict
        Extension metadata (safe for parallel reading and writing).
    """
    app.add_directive(name, directive)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
