"""Building blocks of the scenario schema: strict scalar types, the field helper that records a
key's unit, range and description (the docs are generated from these), the section base
model, and sections generated from a ``Params`` dataclass (sensors, plant).

A section generated from a Params dataclass (:func:`params_section`) has one key per field, at
the boundary (``*_rad`` fields as ``*_deg`` keys), with the dataclass's default, unit, range and
description (:func:`yak54sim.core.params.describe`); its values are checked by the one parameter
pipeline (:func:`yak54sim.core.params.apply_overrides`), so a key is accepted or rejected exactly
as the
dataclass itself would.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Annotated, Any, ClassVar

from pydantic import AllowInfNan, BaseModel, ConfigDict, Field, Strict, create_model
from pydantic import model_validator as _model_validator

from yak54sim.core.params import ParamError, apply_overrides, boundary_values, describe, field_specs
from yak54sim.sim.scenario.errors import Problem

Float = Annotated[float, Strict(), AllowInfNan(False)]
Int = Annotated[int, Strict()]
Bool = Annotated[bool, Strict()]
Str = Annotated[str, Strict()]
MAX_DURATION_S = 7200.0
"""Longest run a scenario may ask for (s)."""
MAX_NE_M = 1e5
"""Largest distance north or east of home (m) of a position a scenario gives: the initial
position and every mission coordinate (waypoints, orbit and racetrack centres)."""

Coordinate = Annotated[float, Strict(), AllowInfNan(False), Field(ge=-MAX_NE_M, le=MAX_NE_M)]
"""A north or east coordinate from home (m), within +-:data:`MAX_NE_M`."""
Point = tuple[Coordinate, Coordinate]


def spec_field(
    default: Any,
    unit: str,
    description: str,
    *,
    ge: float | None = None,
    le: float | None = None,
    gt: float | None = None,
    lt: float | None = None,
    **kwargs: Any,
) -> Any:
    """A schema field with its unit, range and description (the docs are generated from these)."""
    extra = {"unit": unit, **kwargs.pop("json_schema_extra", {})}
    if "default_factory" in kwargs:
        return Field(
            description=description, ge=ge, le=le, gt=gt, lt=lt, json_schema_extra=extra, **kwargs
        )
    return Field(
        default,
        description=description,
        ge=ge,
        le=le,
        gt=gt,
        lt=lt,
        json_schema_extra=extra,
        **kwargs,
    )


class Section(BaseModel):
    """Base of every scenario section: unknown keys are errors, values are frozen."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class ParamsSection(Section):
    """Base of the sections generated from a Params dataclass (:func:`params_section`)."""

    PARAMS: ClassVar[type]
    """The Params dataclass the section holds (SI)."""
    WHAT: ClassVar[str]
    """How the dataclass's errors name it (``AHRS``, ``plant`` ...)."""
    NULLABLE: ClassVar[frozenset[str]] = frozenset()
    """Keys whose default is ``null``: the value of the record :meth:`to_params` starts from
    (the plant's: the flown airframe's, ``Airframe.default_plant``)."""

    @_model_validator(mode="before")
    @classmethod
    def _check(cls, data: Any) -> Any:
        """Check the given keys through yak54sim.core.params; store floats as floats."""
        if not isinstance(data, Mapping):
            return data
        given = {
            k: v
            for k, v in data.items()
            if isinstance(k, str)
            and k in cls.model_fields
            and not (v is None and k in cls.NULLABLE)
        }
        try:
            apply_overrides(cls.PARAMS(), given, cls.WHAT)
        except ParamError as exc:
            raise Problem.from_param((), exc) from None
        kinds = {s.key: s.kind for s in field_specs(cls.PARAMS)}
        out = dict(data)
        for key, value in given.items():
            if kinds[key] == "float" and isinstance(value, int) and not isinstance(value, bool):
                out[key] = float(value)
        return out

    def to_params(self, base: Any = None) -> Any:
        """The SI Params record (``*_deg`` keys converted to the ``*_rad`` fields): ``base``
        (default: the dataclass's defaults) with every key given, a ``null`` of a
        :attr:`NULLABLE` key keeping ``base``'s value."""
        values = {
            k: v for k, v in self.model_dump().items() if not (v is None and k in self.NULLABLE)
        }
        return apply_overrides(self.PARAMS() if base is None else base, values, self.WHAT)


def params_section(
    params_cls: type, what: str, doc: str, nullable: Mapping[str, str] | None = None
) -> type[ParamsSection]:
    """A schema section generated from the Params dataclass ``params_cls`` (boundary units):
    key, default, unit, range and description of every field from its metadata. The fields
    named in ``nullable`` (field name -> what ``null`` means, appended to the description)
    default to ``null``, resolved by the caller's ``to_params(base)``."""
    nullable = dict(nullable or {})
    defaults = boundary_values(params_cls())
    names = {s.name: s.key for s in field_specs(params_cls)}
    null_keys = frozenset(names[n] for n in nullable)
    fields: dict[str, Any] = {}
    for row in describe(params_cls):
        null = nullable.get(row.name)
        fields[row.key] = (
            Any,
            spec_field(
                None if null is not None else defaults[row.key],
                row.unit,
                row.description if null is None else f"{row.description}; null: {null}",
                json_schema_extra={
                    "type": row.type if null is None else f"{row.type} (optional)",
                    "range": row.range,
                },
            ),
        )
    model = create_model(  # type: ignore[call-overload]
        params_cls.__name__.replace("Params", "Spec"),
        __base__=ParamsSection,
        __doc__=doc,
        **fields,
    )
    model.PARAMS = params_cls
    model.WHAT = what
    model.NULLABLE = null_keys
    return model
