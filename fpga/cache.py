"""The cache of synthesis results, so a benchmark (or a second ``tangent-unit synth``) reuses
a place-and-route run instead of repeating it.

A result is stored under the SHA-256 of its key (``fpga.flow._key``): a digest of the
exported Verilog and ROM contents (the hardware itself: the datapath can change under the same
configuration, and then the result must too; a configuration renamed, or given a field that
leaves the hardware as it was, keeps its results), the target, the seed, the tool versions and
the flow's version. Each file holds its key and is written atomically; a file whose key
differs, or that is not valid JSON, is a miss.

The project ships the results behind ``docs/fpga.md`` in :data:`SHIPPED_FILE` (written by
``docs/regenerate.py``), each with its key: where a run's key is one of them (the same
Verilog and ROM, target, seed and tool versions), that measured result is reused, so a
fresh checkout does not place and route again what the doc already measured.
"""

from functools import lru_cache
import hashlib
import json
import os

from tangent_unit.models.files import atomic_write

__all__ = ["CACHE_ENV", "SHIPPED_FILE", "default_cache_dir", "cache_file", "load_result",
           "store_result", "load_shipped", "shipped_text"]

#: The results shipped with the project: a JSON list of ``{"key", "result"}``.
SHIPPED_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "results.json")

#: The environment variable that moves the cache directory.
CACHE_ENV = "TANGENT_UNIT_CACHE"


def default_cache_dir():
    """``$TANGENT_UNIT_CACHE`` where it is set, else ``~/.cache/tangent-unit/synth``."""
    return os.environ.get(CACHE_ENV) or os.path.join(
        os.path.expanduser("~"), ".cache", "tangent-unit", "synth")


def _digest(key):
    return hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()


def cache_file(directory, key):
    """The path of ``key``'s file in ``directory``."""
    return os.path.join(directory, f"{_digest(key)[:32]}.json")


def load_result(directory, key):
    """The cached result of ``key``, or None."""
    try:
        with open(cache_file(directory, key), encoding="utf-8") as file:
            entry = json.load(file)
    except (OSError, json.JSONDecodeError):
        return None
    if not isinstance(entry, dict) or entry.get("key") != key:
        return None
    return entry.get("result")


def store_result(directory, key, result):
    """Store ``result`` under ``key`` (the directory is created if missing).

    Raises
    ------
    models.files.WriteError
        The directory cannot be written.
    """
    os.makedirs(directory, exist_ok=True)
    atomic_write(cache_file(directory, key),
                 json.dumps({"key": key, "result": result}, indent=1) + "\n")


@lru_cache(maxsize=4)
def _shipped(path):
    try:
        with open(path, encoding="utf-8") as file:
            entries = json.load(file)
    except (OSError, json.JSONDecodeError):
        return {}
    if not isinstance(entries, list):
        return {}
    return {_digest(e["key"]): e for e in entries
            if isinstance(e, dict) and "key" in e and "result" in e}


def load_shipped(key, path=SHIPPED_FILE):
    """The shipped result of ``key`` (see :data:`SHIPPED_FILE`), or None."""
    entry = _shipped(path).get(_digest(key))
    if entry is None or entry["key"] != key:
        return None
    return entry["result"]


def shipped_text(entries):
    """The text of :data:`SHIPPED_FILE` for ``(key, result)`` pairs, in a stable order."""
    rows = sorted(({"key": k, "result": r} for k, r in entries), key=lambda e: _digest(e["key"]))
    return json.dumps(rows, indent=0, sort_keys=True) + "\n"
