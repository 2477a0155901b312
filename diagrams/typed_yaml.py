"""Frozen dataclasses read and written with ``pydrake.common.yaml``'s typed loader.

Drake's ``yaml_load_typed`` fills a schema by setting attributes, which a frozen dataclass
refuses. :func:`load_typed` and :func:`dump_typed` go through a mutable twin of the schema
(the same fields, nested frozen dataclasses twinned too), so our frozen parameter classes
(``WalkParameters``, ``BalanceGains``, ...) are read from YAML as themselves, unknown keys and
wrong types refused by Drake's loader. :func:`dump_typed` writes a ``None`` field as ``null``,
where Drake's dumper leaves it out (which would read back as the field's default).
"""

import dataclasses
import functools
import operator
import types
import typing

import yaml
from pydrake.common.yaml import yaml_dump_typed, yaml_load_data, yaml_load_typed

__all__ = ["as_lists", "dump_typed", "load_typed", "to_twin"]

_UNIONS = (typing.Union, types.UnionType)


#: ``typing.Union[X, Y]`` and ``X | Y``.
_UNIONS = (typing.Union, types.UnionType)


@functools.cache
def _twin(schema):
    """The mutable dataclass with ``schema``'s fields (nested dataclasses twinned)."""
    if not (dataclasses.is_dataclass(schema) and schema.__dataclass_params__.frozen):
        return schema
    hints = typing.get_type_hints(schema)
    fields = []
    for field in dataclasses.fields(schema):
        kind = _twin_type(hints[field.name])
        if field.default is not dataclasses.MISSING:
            default = dataclasses.field(default_factory=functools.partial(
                to_twin, field.default)) if dataclasses.is_dataclass(field.default) else \
                dataclasses.field(default=field.default)
        elif field.default_factory is not dataclasses.MISSING:
            default = dataclasses.field(default_factory=functools.partial(
                _twin_of_factory, field.default_factory))
        else:
            default = dataclasses.field()
        fields.append((field.name, kind, default))
    return dataclasses.make_dataclass(schema.__name__, fields)


def _twin_of_factory(factory):
    return to_twin(factory())


def _twin_type(kind):
    origin = typing.get_origin(kind)
    if origin is None:
        return _twin(kind) if dataclasses.is_dataclass(kind) else kind
    args = tuple(_twin_type(a) for a in typing.get_args(kind))
    if origin in _UNIONS:
        return functools.reduce(operator.or_, args)
    return origin[args] if origin in (list, dict) else kind


def to_twin(value):
    """``value`` (a frozen dataclass, or anything else) as its mutable twin."""
    if not (dataclasses.is_dataclass(value) and type(value).__dataclass_params__.frozen):
        return value
    twin = _twin(type(value))
    return twin(**{f.name: _convert(getattr(value, f.name), to_twin)
                   for f in dataclasses.fields(value)})


def _from_twin(value, schema):
    if not dataclasses.is_dataclass(schema):
        return value
    hints = typing.get_type_hints(schema)
    out = {}
    for field in dataclasses.fields(schema):
        item = getattr(value, field.name)
        kind = _dataclass_in(hints[field.name])
        if kind is not None and item is not None:
            item = _from_twin(item, kind)
        out[field.name] = item
    return schema(**out)


def _dataclass_in(kind):
    """The dataclass ``kind`` is, or is ``Optional`` of; else ``None``."""
    if dataclasses.is_dataclass(kind):
        return kind
    if typing.get_origin(kind) in _UNIONS:
        inner = [a for a in typing.get_args(kind) if a is not type(None)]
        if len(inner) == 1 and dataclasses.is_dataclass(inner[0]):
            return inner[0]
    return None


def _convert(item, convert):
    if isinstance(item, list):
        return [convert(x) for x in item]
    if isinstance(item, dict):
        return {k: convert(x) for k, x in item.items()}
    return convert(item)


def load_typed(schema, data, defaults=None):
    """``data`` (YAML text) read as ``schema`` on top of ``defaults`` (a ``schema`` instance).

    Raises
    ------
    ValueError
        For an unknown key or a value of the wrong type (Drake's message).
    """
    twin = _twin(schema)
    try:
        loaded = yaml_load_typed(schema=twin, data=data,
                                 defaults=None if defaults is None else to_twin(defaults))
    except (RuntimeError, ValueError, TypeError) as error:
        raise ValueError(str(error).splitlines()[0]) from None
    return _from_twin(loaded, schema) if twin is not schema else loaded


def dump_typed(value, child_name=None):
    """YAML text of ``value`` (a dataclass instance, frozen or not) that reads back as
    ``value``: an ``Optional`` field holding ``None`` is written ``null``. Drake's
    ``yaml_dump_typed`` leaves such a field out, and a field left out reads back as its
    default (``NaoOptions(feedback_period=None)`` would come back with 0.01 s)."""
    twin = to_twin(value)
    text = yaml_dump_typed(twin, child_name=child_name)
    if not _has_none(twin):
        return text
    root = yaml_load_data(text, private=True)
    if child_name is None:
        root = _with_nulls(twin, root)
    else:
        root[child_name] = _with_nulls(twin, root[child_name])
    return yaml.dump(root, Dumper=_Dumper, default_flow_style=None, sort_keys=False)


def _has_none(value):
    """Whether a dataclass field anywhere in ``value`` is ``None``."""
    if dataclasses.is_dataclass(value):
        return any(getattr(value, f.name) is None or _has_none(getattr(value, f.name))
                   for f in dataclasses.fields(value))
    if isinstance(value, (list, tuple)):
        return any(_has_none(x) for x in value)
    if isinstance(value, dict):
        return any(_has_none(x) for x in value.values())
    return False


def _with_nulls(value, data):
    """``data`` (the plain YAML of ``value``) with every field of ``value`` that Drake's
    dumper left out, ``None``, put back as ``None``, in the fields' order."""
    if dataclasses.is_dataclass(value) and isinstance(data, dict):
        out = {"_tag": data["_tag"]} if "_tag" in data else {}
        for field in dataclasses.fields(value):
            item = getattr(value, field.name)
            if field.name in data:
                out[field.name] = _with_nulls(item, data[field.name])
            elif item is None:
                out[field.name] = None
        return out
    if isinstance(value, (list, tuple)) and isinstance(data, list):
        return [_with_nulls(v, d) for v, d in zip(value, data)]
    if isinstance(value, dict) and isinstance(data, dict):
        return {k: _with_nulls(value[k], d) if k in value else d for k, d in data.items()}
    return data


class _Dumper(yaml.SafeDumper):
    """Drake's YAML layout (``yaml_dump_typed``): scalar lists on one line, maps over lines
    (an empty one as ``{}``), a ``_tag`` entry as the map's tag."""

    def represent_tagged(self, data):
        if "_tag" in data:
            return self.represent_mapping(data["_tag"],
                                          {k: v for k, v in data.items() if k != "_tag"})
        return self.represent_dict(data)

    def serialize_node(self, node, parent, index):
        if isinstance(node, yaml.MappingNode):
            node.flow_style = len(node.value) == 0
        return super().serialize_node(node, parent, index)


_Dumper.add_representer(dict, _Dumper.represent_tagged)


def as_lists(values, where):
    """A ``{name: number or list}`` mapping (as read from YAML) with every value a list, for
    a ``dict[str, list[float]]`` field (a scalar gain may be written as a number)."""
    if values is None:
        return {}
    if not isinstance(values, dict):
        raise ValueError(f"{where} must be a mapping of names to numbers or lists, got "
                         f"{values!r}")
    return {name: value if isinstance(value, list) else [value]
            for name, value in values.items()}
