"""Arguments and output helpers shared by the subcommands."""

import json
import os
import tempfile

from models.config import Config, PRESETS, preset

__all__ = ["add_config_argument", "config_from_args", "atomic_write", "print_json"]


def add_config_argument(parser, *, default="paper"):
    parser.add_argument(
        "--config", default=default, metavar="NAME|FILE.json",
        help=f"a preset ({', '.join(PRESETS)}) or a configuration JSON file (default: {default})")


def config_from_args(args):
    """The Config named by ``--config``: a preset name, or a path to a JSON file."""
    name = args.config
    if name.endswith(".json"):
        try:
            with open(name, encoding="utf-8") as file:
                text = file.read()
        except OSError as error:
            args._parser.error(f"cannot read configuration file {name!r}: {error.strerror}")
        return Config.from_json(text)
    try:
        return preset(name)
    except ValueError as error:
        args._parser.error(str(error))


def atomic_write(path, data):
    """Write ``data`` (str or bytes) to ``path`` through a temporary file and a rename, so an
    interrupted run never leaves a half-written file."""
    directory = os.path.dirname(os.path.abspath(path))
    mode = "wb" if isinstance(data, bytes) else "w"
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", dir=directory)
    try:
        with os.fdopen(fd, mode, **({} if mode == "wb" else {"encoding": "utf-8"})) as file:
            file.write(data)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def print_json(data):
    print(json.dumps(data, indent=2))
