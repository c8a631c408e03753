"""The project's documentation: the pages, and in :mod:`docs.generators` the developer tools
that write their generated parts (not installed; run from the checkout's root, e.g. ``python
-m docs.generators.scenes > docs/scenes.md``, or all of them with ``python
docs/regenerate.py``)."""
