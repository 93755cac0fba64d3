"""The layout of a glove dataset: its sensor names and groups, IMUs, sessions and label kind.

A glove dataset declares its own channels. The built-in synthetic set (kind
``glove_trajectories``, schema :data:`~taskgrasp.data.schemas.GLOVE_TRAJECTORIES`) is one
instance: the 14 sensors of :data:`~taskgrasp.data.schemas.GLOVE_SENSORS`, grasp-type labels,
no session and no IMU. An imported recording set (kind ``glove_recordings``) has the schema
:func:`glove_recordings_schema` of its :class:`GloveLayout`: the fixed-size list length of
``sensors`` is the dataset's own sensor count, ``session`` is a column, the IMU quaternions
(if any) are the column ``imu``, and the layout itself is stored as JSON in the schema's
metadata under :data:`LAYOUT_KEY`, so it travels inside every Parquet file (and so under the
files' checksums) and is read back by :meth:`GloveLayout.from_schema`.

    layout = GloveLayout(sensors=("thumb_bend", ...), groups={"bend": (...)}, imu=("hand",),
                         label_kind="object")
    schema = glove_recordings_schema(layout)
    GloveLayout.from_schema(schema) == layout
"""

from __future__ import annotations

import json
import re
from collections.abc import Mapping
from dataclasses import dataclass, field

import pyarrow as pa

from .schemas import GLOVE_SENSORS

__all__ = [
    "GLOVE_KINDS",
    "LABEL_KINDS",
    "LAYOUT_KEY",
    "SYNTHETIC_LAYOUT",
    "GloveLayout",
    "glove_recordings_schema",
]

#: Schema metadata key of the layout (JSON).
LAYOUT_KEY = b"taskgrasp.glove_layout"

#: Dataset kinds that hold glove frames.
GLOVE_KINDS = ("glove_trajectories", "glove_recordings")

#: What a recording's class label names: the table column that holds it.
LABEL_KINDS = ("grasp_type", "object")

#: Channel and IMU names: what a dataset name may be (lower case, digits, "_").
NAME_PATTERN = re.compile(r"[a-z][a-z0-9_]{0,63}")

#: Components of one IMU's orientation quaternion, in the order stored in ``imu``.
QUATERNION = ("w", "x", "y", "z")


@dataclass(frozen=True)
class GloveLayout:
    """The channels and labels of one glove dataset.

    Parameters
    ----------
    sensors : tuple of str
        Names of the ``d`` sensor channels, in the order of the ``sensors`` vector (unique;
        lower case letters, digits and ``_``). Values are scaled to 0..1.
    groups : mapping of str to tuple of str, optional
        Named groups of sensors (e.g. ``bend``, ``abduction``, ``pressure``); every member is
        one of ``sensors``. Informative: figures and screening reports use them.
    imu : tuple of str, optional
        Names of the IMUs. IMU ``j``'s orientation quaternion (w, x, y, z) is
        ``imu[4 j : 4 j + 4]`` of the ``imu`` column. Empty: no ``imu`` column.
    label_kind : {"grasp_type", "object"}
        What the class label is, and so which column recognition reads as the class.
    """

    sensors: tuple[str, ...]
    groups: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    imu: tuple[str, ...] = ()
    label_kind: str = "grasp_type"

    def __post_init__(self) -> None:
        object.__setattr__(self, "sensors", tuple(str(s) for s in self.sensors))
        object.__setattr__(self, "imu", tuple(str(s) for s in self.imu))
        groups = {str(g): tuple(str(s) for s in members) for g, members in self.groups.items()}
        object.__setattr__(self, "groups", groups)
        if not self.sensors:
            raise ValueError("a glove layout needs at least one sensor name")
        for what, names in (("sensor", self.sensors), ("IMU", self.imu)):
            bad = [n for n in names if not NAME_PATTERN.fullmatch(n)]
            if bad:
                raise ValueError(
                    f"{what} names must be lower case letters, digits and '_' (starting with a "
                    f"letter); got {bad}. Rename them in --columns"
                )
            dup = sorted({n for n in names if names.count(n) > 1})
            if dup:
                raise ValueError(f"{what} names must be unique; {dup} occur more than once")
        for g, members in groups.items():
            unknown = [m for m in members if m not in self.sensors]
            if unknown:
                raise ValueError(f"sensor group {g!r} names {unknown}, which are not sensors")
        if self.label_kind not in LABEL_KINDS:
            raise ValueError(
                f"label kind must be one of {', '.join(LABEL_KINDS)}; got {self.label_kind!r}"
            )

    @property
    def n_sensors(self) -> int:
        """Number of sensor channels ``d``."""
        return len(self.sensors)

    @property
    def imu_channels(self) -> tuple[str, ...]:
        """Names of the ``4 n_imu`` IMU components, e.g. ``hand_qw``, in ``imu`` order."""
        return tuple(f"{name}_q{c}" for name in self.imu for c in QUATERNION)

    def to_json(self) -> str:
        """The layout as a JSON object (the schema metadata value)."""
        return json.dumps(
            {
                "sensors": list(self.sensors),
                "groups": {g: list(m) for g, m in self.groups.items()},
                "imu": list(self.imu),
                "label_kind": self.label_kind,
            },
            sort_keys=True,
        )

    @classmethod
    def from_json(cls, text: str | bytes) -> GloveLayout:
        """Inverse of :meth:`to_json`."""
        body = json.loads(text)
        if not isinstance(body, dict) or "sensors" not in body:
            raise ValueError(f"a glove layout is a JSON object with 'sensors'; got {text!r:.80}")
        return cls(
            sensors=tuple(body["sensors"]),
            groups=body.get("groups") or {},
            imu=tuple(body.get("imu") or ()),
            label_kind=body.get("label_kind", "grasp_type"),
        )

    @classmethod
    def from_schema(cls, schema: pa.Schema) -> GloveLayout:
        """The layout of a glove table's schema: its metadata's, else the synthetic glove's
        when ``sensors`` has 14 channels, else channels named ``ch0 ..``.

        Raises
        ------
        ValueError
            If the schema has no ``sensors`` column.
        """
        meta = schema.metadata or {}
        if LAYOUT_KEY in meta:
            return cls.from_json(meta[LAYOUT_KEY])
        if "sensors" not in schema.names:
            raise ValueError(f"a glove table has a 'sensors' column; this one has {schema.names}")
        width = getattr(schema.field("sensors").type, "list_size", None)
        if width == len(GLOVE_SENSORS):
            return SYNTHETIC_LAYOUT
        if not width or width < 1:
            raise ValueError("the table's 'sensors' column is not a fixed-size list")
        return cls(sensors=tuple(f"ch{i}" for i in range(width)))


#: The built-in synthetic glove (5DT Data Glove 14 Ultra, grasp-type labels).
SYNTHETIC_LAYOUT = GloveLayout(
    sensors=GLOVE_SENSORS,
    groups={
        "bend": tuple(s for s in GLOVE_SENSORS if not s.endswith("_abd")),
        "abduction": tuple(s for s in GLOVE_SENSORS if s.endswith("_abd")),
    },
)


def glove_recordings_schema(layout: GloveLayout) -> pa.Schema:
    """The schema of a ``glove_recordings`` dataset with ``layout``.

    The columns of :data:`~taskgrasp.data.schemas.GLOVE_TRAJECTORIES` (``sensors`` of the
    layout's length) plus ``session`` (str) after ``subject``, and ``imu`` (fixed-size list of
    ``4 n_imu`` float32 quaternion components) when the layout has IMUs; the layout as JSON
    in the metadata under :data:`LAYOUT_KEY`. For ``label_kind="object"`` the class is the
    ``object`` column and ``grasp_type`` holds ``""`` where the recording names none.
    """
    fields = [
        pa.field("trajectory_id", pa.string(), nullable=False),
        pa.field("subject", pa.string(), nullable=False),
        pa.field("session", pa.string(), nullable=False),
        pa.field("object", pa.string(), nullable=False),
        pa.field("grasp_type", pa.string(), nullable=False),
        pa.field("trial", pa.int16(), nullable=False),
        pa.field("frame", pa.int32(), nullable=False),
        pa.field("time_s", pa.float64(), nullable=False),
        pa.field("sensors", pa.list_(pa.float32(), layout.n_sensors), nullable=False),
    ]
    if layout.imu:
        fields.append(pa.field("imu", pa.list_(pa.float32(), 4 * len(layout.imu)), nullable=False))
    return pa.schema(fields, metadata={LAYOUT_KEY: layout.to_json().encode()})
