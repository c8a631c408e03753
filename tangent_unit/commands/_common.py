"""Arguments and output helpers shared by the subcommands."""

import json
from models.config import Config, PRESETS, preset
from models.files import atomic_write

__all__ = ["add_config_argument", "config_from_args", "resolve_config", "atomic_write",
           "print_json"]


def add_config_argument(parser, *, default="paper"):
    parser.add_argument(
        "--config", default=default, metavar="NAME|FILE.json",
        help=f"a preset ({', '.join(PRESETS)}) or a configuration JSON file (default: {default})")


def config_from_args(args):
    """The Config named by ``--config``: a preset name, or a path to a JSON file."""
    return resolve_config(args.config, args._parser)


def resolve_config(name, parser):
    """A preset name or a JSON file's path to a Config; a bad one is a usage error (exit 2)."""
    if name.endswith(".json"):
        try:
            with open(name, encoding="utf-8") as file:
                text = file.read()
        except OSError as error:
            parser.error(f"cannot read configuration file {name!r}: {error.strerror}")
        return Config.from_json(text)
    try:
        return preset(name)
    except ValueError as error:
        parser.error(str(error))


def print_json(data):
    print(json.dumps(data, indent=2))
