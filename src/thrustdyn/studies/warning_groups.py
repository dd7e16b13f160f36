"""Design-check warnings grouped by kind: one line per kind of warning instead of one per point.

Warnings that differ only in their numbers are one kind: the numbers of the text are replaced
by placeholders, and the lines sharing that template are one group, shown with each number's
value or its range (min–max) over the group, the count of warnings and where they come from
(a study's points, a run's stages). ``thrustdyn study`` (studies.results.group_point_warnings),
the report of ``thrustdyn run`` and its console lines all group this way.

Each group is also framed by what its warning says (thrustdyn.pad.design_checks.finding_kind):
a number outside the model's validity range, or a state beyond a limit a bearing should not run
at.
"""

from __future__ import annotations

import re
from collections.abc import Hashable, Iterable
from dataclasses import dataclass

NUMBER = re.compile(r"(?<![\w.-])-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")
"""A number in a warning's text (not a digit inside a name such as ``bearing-1``)."""


@dataclass(frozen=True)
class WarningGroup:
    """Warnings of one kind (the same text up to its numbers).

    Attributes
    ----------
    text : str
        The warning with each number replaced by its value, or its range ``lo–hi`` over the
        group (ranges are per position in the text, each taken over every warning).
    count : int
        Warnings in the group (one per line given, repeats included).
    sources : tuple
        Where they come from (stage names, point indices), in first-occurrence order.
    kind : str
        ``thrustdyn.pad.design_checks.finding_kind`` of the warning: "validity", "limit" or
        "other".
    """

    text: str
    count: int
    sources: tuple
    kind: str

    def line(self, sources_text: str | None = None) -> str:
        """The group in one line: ``<count> × <text> (<sources>)``.

        Parameters
        ----------
        sources_text : str, optional
            How the sources are named (default: their names joined by commas; "": not
            named, no parenthesis).

        Returns
        -------
        str
        """
        where = sources_text if sources_text is not None else ", ".join(map(str, self.sources))
        times = f"{self.count} × " if self.count > 1 else ""
        return f"{times}{self.text}" + (f" ({where})" if where else "")


NAME = re.compile(r"^(?:[A-Za-z][\w.]*-\w+|direct|reverse)[,:;]?$")
"""A word that names a part rather than says what is found (``bearing-1``, ``decamillo-2``,
a side ``direct`` / ``reverse``): warnings that differ only in such words and in their numbers
are one kind when ``merge_names`` is given."""


def _template_key(template: str, merge_names: bool) -> tuple:
    words = template.split(" ")
    if not merge_names:
        return (template,)
    return tuple("\x01" if NAME.match(w) else w for w in words)


def _alternatives(words) -> str:
    """The words found at one place of a group's warnings: ``bearing-1/bearing-2:``."""
    found = list(dict.fromkeys(words))
    if len(found) == 1:
        return found[0]
    tail = found[0][-1] if all(w[-1] == found[0][-1] and w[-1] in ",:;" for w in found) else ""
    return "/".join(w[:len(w) - len(tail)] for w in found) + tail


def group_warnings(items: Iterable[tuple[Hashable, str]],
                   merge_names: bool = False) -> list[WarningGroup]:
    """Group (source, warning) pairs by kind: warnings equal up to their numbers are one group.

    Parameters
    ----------
    items : iterable of (hashable, str)
        Each warning with where it comes from (a stage name, a point index).
    merge_names : bool
        Also group warnings that differ only in the names of parts (:data:`NAME`: the
        bearing, the side); the group names each alternative, ``bearing-1/bearing-2``.

    Returns
    -------
    list of WarningGroup
        In the order each kind first occurs; in each, every number is its value when it is the
        same over the group, else its range ``min–max`` (as the warnings print it).
    """
    from thrustdyn.pad.design_checks import finding_kind

    groups: dict[tuple, tuple[list, list[list[str]], list[int], list[list[str]]]] = {}
    for source, line in items:
        template = NUMBER.sub("\x00", line)
        sources, numbers, count, words = groups.setdefault(
            _template_key(template, merge_names), ([], [], [0], []))
        if source not in sources:
            sources.append(source)
        numbers.append(NUMBER.findall(line))
        words.append(template.split(" "))
        count[0] += 1
    out = []
    for sources, numbers, count, words in groups.values():
        template = " ".join(_alternatives(col) for col in zip(*words))
        parts = iter(v[0] if len(v) == 1 else f"{v[0]}–{v[-1]}"
                     for v in (sorted(set(col), key=float) for col in zip(*numbers)))
        text = re.sub("\x00", lambda _: next(parts), template)
        out.append(WarningGroup(text, count[0], tuple(sources), finding_kind(text)))
    return out
