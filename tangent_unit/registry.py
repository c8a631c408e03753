"""Named things of one kind (presets, targets, boards, scenes, datapath families, scene
formats): one lookup, one "did you mean", one message shape.

>>> colours = Registry("colour", {"red": 1, "green": 2})
>>> colours.lookup("green")
2
>>> colours.lookup("gren")
Traceback (most recent call last):
...
tangent_unit.models.errors.UnknownName: unknown colour 'gren'; expected one of red, green; did you mean 'green'?

A registry may be filled on first use (``loader``), so that importing the module that holds
it builds nothing: the command line's start-up pays only for what a command asks for.
"""

import difflib
from collections.abc import Mapping

__all__ = ["Registry", "did_you_mean"]


def did_you_mean(value, choices):
    """``"; did you mean 'X'?"`` for the closest of ``choices``, or ``""``.

    A choice that contains ``value`` (``"up5k"`` in ``"ice40-up5k"``; three characters or
    more) counts as closest; otherwise :func:`difflib.get_close_matches` decides.

    >>> did_you_mean("up5k", ["ecp5-25k", "ice40-up5k"])
    "; did you mean 'ice40-up5k'?"
    >>> did_you_mean("x", ["axis", "y"])
    ''
    >>> did_you_mean("zzz", ["paper", "floor"])
    ''
    """
    choices = [str(c) for c in choices]
    text = str(value)
    close = ([c for c in choices if len(text) >= 3 and text in c]
             or difflib.get_close_matches(text, choices, n=1))
    return f"; did you mean {close[0]!r}?" if close else ""


class Registry(Mapping):
    """An ordered, read-only mapping from names to things of one ``kind``.

    Parameters
    ----------
    kind : str
        What an entry is, in the error message (``"configuration"``, ``"target"``).
    entries : mapping, optional
        The entries, in the order the help texts list them.
    loader : callable, optional
        Instead of ``entries``: called once, on first use, and returns them.
    each : bool
        Each entry is a function of no arguments that makes the thing, called when the
        entry is first looked up (the names are known without making any).
    """

    def __init__(self, kind, entries=None, *, loader=None, each=False):
        if (entries is None) == (loader is None):
            raise TypeError("a Registry takes entries or a loader, one of them")
        self.kind = kind
        self._entries = None if entries is None else dict(entries)
        self._loader = loader
        self._made = {} if each else None

    @property
    def _items(self):
        if self._entries is None:
            self._entries = dict(self._loader())
        return self._entries

    def __getitem__(self, name):
        value = self._items[name]
        if self._made is None:
            return value
        if name not in self._made:
            self._made[name] = value()
        return self._made[name]

    def __iter__(self):
        return iter(self._items)

    def __len__(self):
        return len(self._items)

    def __repr__(self):
        return f"Registry({self.kind!r}, {list(self._items)!r})"

    def register(self, name, value):
        """Add ``value`` under ``name``: a plug-in registering itself when its module loads.
        A second plug-in of another kind under the same name is refused."""
        items = self._items
        if name in items and type(items[name]) is not type(value):
            raise ValueError(f"{self.kind} {name!r} is registered twice")
        items[name] = value
        return value

    def unknown(self, name, *, alternatives=""):
        """The one-line error for a ``name`` that is not here (``alternatives``: what else
        would have been accepted, e.g. ``"a glTF file (.glb or .gltf)"``)."""
        from .models.errors import UnknownName
        names = ", ".join(self._items)
        also = f" or {alternatives}" if alternatives else ""
        return UnknownName(f"unknown {self.kind} {name!r}; expected one of {names}{also}"
                           + did_you_mean(name, self._items))

    def lookup(self, name, *, alternatives=""):
        """The entry called ``name``, or :class:`~tangent_unit.models.errors.UnknownName` (a
        UserError, a ValueError) naming it, the names there are and the closest one."""
        try:
            self._items[name]
        except (KeyError, TypeError):
            raise self.unknown(name, alternatives=alternatives) from None
        return self[name]
