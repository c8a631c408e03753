"""The ``tangent-unit`` application: the command line over :mod:`models`, :mod:`rtl` and
:mod:`sim`."""
