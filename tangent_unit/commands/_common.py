"""Arguments and output helpers shared by the subcommands."""

import argparse
import json
import os

from tangent_unit.models.families.classic.config import CLASSIC_PRESETS, names_the_baseline
from tangent_unit.models.config import CLOSED_SUFFIX, Config, PRESETS, preset, preset_names
from tangent_unit.models.errors import UserError
from tangent_unit.models.files import atomic_write

__all__ = ["add_config_argument", "config_from_args", "resolve_config", "refuse_together",
           "atomic_write", "print_json", "seed"]


class _ConfigAction(argparse.Action):
    """Stores ``--config`` and notes that it was given (its default cannot tell)."""

    def __call__(self, parser, namespace, values, option_string=None):
        setattr(namespace, self.dest, values)
        namespace._config_given = True


def seed(text):
    """An argparse type: a random generator's seed, a non-negative integer."""
    import argparse
    try:
        value = int(text)
    except ValueError:
        value = -1
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be a non-negative integer, not {text!r}")
    return value


def add_config_argument(parser, *, default="paper", baseline=False, default_help=None,
                        baseline_only=False):
    """``--config``; with ``baseline``, the classic baseline's configurations
    (:data:`models.families.classic.config.CLASSIC_PRESETS`) are accepted too, with
    ``baseline_only`` they alone (the help lists what the command takes, nothing it refuses);
    ``default_help`` says what the default is where it is not a name."""
    if baseline_only:
        parser.add_argument(
            "--config", default=default, metavar="NAME", action=_ConfigAction,
            help=f"a baseline configuration ({', '.join(CLASSIC_PRESETS)}) (default: "
                 f"{default_help or default})")
        parser.set_defaults(_config_given=False, _baseline=True, _baseline_only=True)
        return
    names = ", ".join([*PRESETS, *(CLASSIC_PRESETS if baseline else ())])
    parser.add_argument(
        "--config", default=default, metavar="NAME|FILE.json", action=_ConfigAction,
        help=f"a preset ({names}; each preset's timing-closed form as NAME{CLOSED_SUFFIX}, "
             f"`tangent-unit config --list` lists them) or a configuration JSON file "
             f"(default: {default_help or default})")
    parser.set_defaults(_config_given=False, _baseline=baseline, _baseline_only=False)


def config_from_args(args):
    """The Config named by ``--config``: a preset name, or a path to a JSON file."""
    return resolve_config(args.config, args._parser, baseline=args._baseline,
                          baseline_only=args._baseline_only)


def _is_baseline_file(text):
    """Whether a configuration file's text is a baseline configuration's (not JSON, or not
    an object: no; :meth:`Config.from_json` then says what is wrong)."""
    try:
        data = json.loads(text)
    except (ValueError, RecursionError):
        return False
    return names_the_baseline(data)


def _wrong_kind(name, text, *, baseline, baseline_only):
    """The refusal of a configuration file this command cannot take for its kind, or None."""
    names = ", ".join(CLASSIC_PRESETS)
    if _is_baseline_file(text):
        if baseline:
            return (f"{name}: a configuration of the classic baseline (`kind` 'classic'), "
                    f"which is taken by its name ({names}), not from a file")
        return (f"{name}: a configuration of the classic baseline (`kind` 'classic'), which "
                f"this command does not run (only the unit's own datapaths); `tangent-unit "
                f"baseline`, `verilog`, `simulate` and `synth` take the baseline's, by name "
                f"({names})")
    if baseline_only:
        return (f"{name}: a configuration of the unit's own datapath; this command takes the "
                f"classic baseline's only, by name ({names})")
    return None


def resolve_config(name, parser, *, baseline=False, baseline_only=False):
    """A preset name or a JSON file's path to a Config (with ``baseline``, a name of
    :data:`~models.families.classic.config.CLASSIC_PRESETS` to its ClassicConfig).

    An unknown preset name is a usage error (exit 2), with a hint where it names an existing
    file without ``.json``; a ``.json`` file that cannot be read or does not hold a valid
    configuration raises :class:`~models.errors.UserError` naming the file (exit 1), and so
    does a file of a kind the command does not take (the baseline's, which is taken by name;
    the unit's, where ``baseline_only``). A baseline name where the command runs formula (9)
    only is a usage error that says so.
    """
    if name in CLASSIC_PRESETS:
        if baseline:
            return CLASSIC_PRESETS[name]
        parser.error(f"{name!r} is the classic baseline, which this command does not run "
                     f"(only the unit's own datapaths); `tangent-unit baseline`, `verilog`, "
                     f"`simulate` and `synth` take it")
    if name.endswith(".json"):
        try:
            with open(name, encoding="utf-8") as file:
                text = file.read()
        except OSError as error:
            raise UserError(f"cannot read configuration file {name!r}: "
                            f"{error.strerror}") from None
        except UnicodeDecodeError as error:
            raise UserError(f"cannot read configuration file {name!r}: not UTF-8 text (byte "
                            f"0x{error.object[error.start]:02x} at offset {error.start})") from None
        wrong = _wrong_kind(name, text, baseline=baseline, baseline_only=baseline_only)
        if wrong:
            raise UserError(wrong)
        try:
            return _buildable(Config.from_json(text))
        except ValueError as error:     # from_json's JSON check, from_dict's UserErrors
            raise UserError(f"{name}: {error}") from None
    if name not in preset_names() and os.path.isfile(name):
        parser.error(f"{name!r} is not a preset name ({', '.join(PRESETS)}, each also as "
                     f"NAME{CLOSED_SUFFIX}); configuration files must end in .json")
    try:
        return preset(name)
    except ValueError as error:
        parser.error(str(error))


def _buildable(config):
    """``config``, refused (ValueError) where the RTL cannot build it: run-time skip on a
    schedule where it gains nothing is caught by the timing plan, not by the configuration's
    own checks (which know nothing of the RTL)."""
    if config.skip != "none":
        from tangent_unit.rtl._dataflow import plan
        plan(config)
    return config


def refuse_together(args, option, given, others):
    """A usage error where ``option`` is ``given`` with any of ``others``, each
    ``(option string, given)``; argparse's own wording for exclusive options."""
    if given:
        for other, other_given in others:
            if other_given:
                args._parser.error(f"argument {option}: not allowed with argument {other}")


def print_json(data):
    print(json.dumps(data, indent=2))
