"""The field checks that every frozen configuration dataclass makes (formula (9)'s
:class:`~models.config.Config` and the baseline's :class:`~models.families.classic.config.ClassicConfig`),
with one wording of their errors."""

from tangent_unit.registry import did_you_mean

from .fixed import FixedFormat

__all__ = ["did_you_mean", "check_name", "coerce_formats", "check_choices"]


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
