"""Options as fields of frozen dataclasses, each with its default, its check and a one-line doc:
the one source that the API's keywords, the CLI's flags and a configuration's keys read."""

from __future__ import annotations

import secrets
from dataclasses import MISSING, Field, field, fields, is_dataclass, replace

from .validate import check_count, check_seed


def option(default=None, doc: str = "", check=None, *, choices=None, factory=None):
    """A dataclass field with its one-line doc and its check, check(value, name) -> the value to
    keep (ValueError naming the option otherwise); choices: the values it may take (None too when
    that is the default); factory for a nested options object."""
    if choices is not None:
        check = one_of(choices, optional=default is None)
    metadata = {"doc": doc, "check": check, "choices": choices}
    if factory is not None:
        return field(default_factory=factory, metadata=metadata)
    return field(default=default, metadata=metadata)


def one_of(choices, optional: bool = False):
    """A check: the value is one of choices (or None, when optional)."""
    def check(value, name: str):
        if (value is None and optional) or value in choices:
            return value
        raise ValueError(f"{name} must be one of {tuple(choices)}, got {value!r}")
    return check


def optional(check):
    """A check that lets None through and checks anything else with check."""
    return lambda value, name: None if value is None else check(value, name)


def count_of_at_least(minimum: int):
    """A check: a whole number >= minimum."""
    return lambda value, name: check_count(value, name, minimum)


def seed_or_none(value, name: str) -> int | None:
    """A check: None (drawn later, once) or a seed in [0, 2**64)."""
    return None if value is None else check_seed(value)


def draw_seed() -> int:
    """A fresh random seed, the one way every entry point draws a seed it was not given."""
    return secrets.randbits(32)  # short enough to type back


def with_keywords(cls, options, **given):
    """options (default: cls()) with every given keyword that is not None: a function's keywords
    win over the same fields of its options object."""
    if options is None:
        options = cls()
    if not isinstance(options, cls):
        raise ValueError(f"options must be a camsync.{cls.__name__}, got {type(options).__name__}")
    return replace(options, **{name: value for name, value in given.items() if value is not None})


def checked(options, prefix: str = ""):
    """A copy of options with every field checked, nested options too (errors name the field by its
    path, e.g. walk.k_max)."""
    changes = {}
    for f in fields(options):
        value, name = getattr(options, f.name), prefix + f.name
        if is_dataclass(value):
            changes[f.name] = checked(value, name + ".")
        elif f.metadata.get("check") is not None:
            changes[f.name] = f.metadata["check"](value, name)
    return replace(options, **changes)


def check_fields(options, prefix: str = "") -> None:
    """Every field of options checked in place, without a copy (for __post_init__ of settings that
    hold no nested options)."""
    for f in fields(options):
        if f.metadata.get("check") is not None:
            f.metadata["check"](getattr(options, f.name), prefix + f.name)


def leaf_fields(cls, prefix: str = "") -> dict[str, Field]:
    """Every option of an options class by its path ("walk.beta0"), nested classes opened."""
    out = {}
    for f in fields(cls):
        nested = f.default_factory if f.default_factory is not MISSING else None
        if nested is not None and is_dataclass(nested):
            out.update(leaf_fields(nested, f"{prefix}{f.name}."))
        else:
            out[prefix + f.name] = f
    return out


def from_paths(cls, values: dict):
    """An options object from values by path ("walk.beta0": 2.0), nested options built alike;
    fields not given keep their defaults."""
    own, nested = {}, {}
    for path, value in values.items():
        head, _, rest = path.partition(".")
        if rest:
            nested.setdefault(head, {})[rest] = value
        else:
            own[head] = value
    kinds = {f.name: f.default_factory for f in fields(cls) if f.default_factory is not MISSING}
    own.update({name: from_paths(kinds[name], part) for name, part in nested.items()})
    return cls(**own)


def default_of(f: Field):
    return f.default if f.default is not MISSING else f.default_factory()


def doc_of(f: Field) -> str:
    return f.metadata.get("doc", "")


def choices_of(f: Field):
    return f.metadata.get("choices")
