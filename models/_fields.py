"""The field checks that every frozen configuration dataclass makes (formula (9)'s
:class:`~models.config.Config` and the baseline's :class:`~models.baseline.ClassicConfig`),
with one wording of their errors."""

import difflib

from .fixed import FixedFormat

__all__ = ["did_you_mean", "check_name", "coerce_formats", "check_choices"]


def did_you_mean(value, choices):
    """``"; did you mean 'X'?"`` for the closest of ``choices``, or ``""``."""
    close = difflib.get_close_matches(str(value), [str(c) for c in choices], n=1)
    return f"; did you mean {close[0]!r}?" if close else ""


def check_name(instance):
    if not isinstance(instance.name, str) or not instance.name:
        raise ValueError(f"`name` must be a non-empty string, not {instance.name!r}")


def coerce_formats(instance, names):
    """Turn each field of ``names`` given as text ("s1.14") into a :class:`FixedFormat` on the
    frozen ``instance``; refuse anything else."""
    for name in names:
        value = getattr(instance, name)
        if isinstance(value, str):
            try:
                object.__setattr__(instance, name, FixedFormat.parse(value))
            except ValueError as error:
                raise ValueError(f"`{name}`: {error}") from None
        elif not isinstance(value, FixedFormat):
            raise ValueError(f"`{name}` must be a fixed-point format such as 's1.14', "
                             f"not {value!r}")


def check_choices(instance, choices):
    """Each field named in ``choices`` (name -> allowed values) holds one of its values."""
    for name, allowed in choices.items():
        value = getattr(instance, name)
        if value not in allowed:
            raise ValueError(f"`{name}` must be one of {', '.join(map(repr, allowed))}, "
                             f"not {value!r}" + did_you_mean(value, allowed))
