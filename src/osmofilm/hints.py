"""The 'did you mean' hint for a misspelt name, written once for every layer.

Parameters (:mod:`osmofilm.model.parameters`), scenarios (:mod:`osmofilm.study.scenarios`)
and command-line options (:mod:`osmofilm.cli`) all answer a name they do not know with
the closest one they do; this module imports nothing of the package, so any layer can
use it.
"""

from __future__ import annotations

import difflib
from typing import Iterable

__all__ = ["closest", "unknown_name_message"]


def closest(name: str, known: Iterable[str]) -> str | None:
    """The entry of ``known`` closest to ``name``, or None if none is close.

    Closeness is :func:`difflib.get_close_matches` with its default cutoff (0.6),
    so a name that resembles nothing gets no suggestion rather than a wild one.

    Parameters
    ----------
    name : str
        The name given (misspelt).
    known : iterable of str
        The valid names.

    Returns
    -------
    str or None
        The closest valid name.

    Examples
    --------
    >>> from osmofilm.hints import closest
    >>> closest("sofness", ["softness", "growth_rate"])
    'softness'
    >>> closest("--softnes", ["--softness", "--t-end"])
    '--softness'
    >>> closest("xyz", ["softness", "growth_rate"]) is None
    True
    """
    matches = difflib.get_close_matches(name, list(known), n=1)
    return matches[0] if matches else None


def unknown_name_message(kind: str, name: str, known: Iterable[str]) -> str:
    """ "unknown <kind> '<name>'; did you mean '<closest>'? (known: ...)".

    Parameters
    ----------
    kind : str
        What the name names ("parameter", "scenario", ...).
    name : str
        The name given.
    known : iterable of str
        The valid names, listed in the message in their order.

    Returns
    -------
    str
        The message; without the "did you mean" part when no name is close
        (:func:`closest`).

    Examples
    --------
    >>> from osmofilm.hints import unknown_name_message
    >>> unknown_name_message("scenario", "Fig3", ["fig2", "fig3"])
    "unknown scenario 'Fig3'; did you mean 'fig3'? (known: fig2, fig3)"
    >>> unknown_name_message("scenario", "xyz", ["fig2", "fig3"])
    "unknown scenario 'xyz' (known: fig2, fig3)"
    """
    known = [str(k) for k in known]
    close = closest(name, known)
    hint = f"; did you mean {close!r}?" if close is not None else ""
    return f"unknown {kind} {name!r}{hint} (known: {', '.join(known)})"
