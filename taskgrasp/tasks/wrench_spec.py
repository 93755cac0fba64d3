"""Tasks given as a wrench specification: a task wrench cluster (TWC) for any object.

A demonstrated task (``conf/task``) belongs to the library tool it was simulated with. A
**wrench specification** instead states the wrenches themselves, so it applies to any
:class:`~taskgrasp.models.objects.ObjectModel` (a library object or an imported mesh): the
tool's weight over a range of orientations, a push or pull force, a torque, a contact force
inside a friction cone. :func:`wrench_task` draws an ``(n, 6)`` TWC from it for one object.
The rows are **specified**, neither recorded nor simulated (:data:`SOURCE`).

Sign and frame (as every TWC, :mod:`taskgrasp.tasks.twc`): a row ``[fx, fy, fz, tx, ty, tz]``
(N, N m) is the wrench applied **to the tool** by everything but the hand (the environment's
contacts and gravity), in the object frame (COM origin, principal axes), torque about the COM.
The grasp must supply the opposite (``TaskWrenches.from_twc`` negates the rows once). So a
``force`` is what the *environment* does to the tool: pushing a tool's tip against a wall meets
a reaction pointing back into the tool.

YAML format (``conf/task_wrench/<name>.yaml``, read by :func:`load_wrench_spec`)::

    description: push with the tool's +long end, holding it between pushes
    frame: file                  # default frame of every component: file | object
    components:                  # a mixture: each row comes from one component
      - type: force
        frequency: 3             # relative frequency (> 0): 3 of every 4 rows
        direction: -long         # direction of the force on the tool
        point: end:+long         # where it acts (torque = r x f about the COM)
        magnitude: {normal: [10.0, 3.0]}   # N: mean, sd (clipped at >= 0)
        with_weight: true        # add the tool's weight, oriented as the weight component
      - type: weight
        frequency: 1
        up: +z                   # the tool's nominal "up" axis (vertical at tilt 0)
        tilt_deg: [0, 30]        # tilt of that axis away from the world vertical

Component types and their keys (``frequency`` required, ``frame`` optional in all):

``weight``
    The tool's weight ``m g`` at the COM (zero torque about it). ``up`` (axis, default ``+z``)
    is the tool axis that points up when the tool is held at tilt 0 (for ``frame: file`` and
    ``up: +z``, the tool as modelled in its file). ``tilt_deg: [lo, hi]`` (or one number ``hi``
    for ``[0, hi]``; default 0) tilts it from the world vertical, uniformly over the directions
    of that spherical zone (``cos(tilt)`` uniform) and over all azimuths (the rotation about the
    vertical does not change the weight). ``g`` (m/s^2, default 9.81).
``force``
    ``direction`` (axis), ``magnitude`` (N), ``point`` (default ``com``), ``bidirectional``
    (default false: if true each row flips the sign with probability 1/2, a push-pull),
    ``with_weight``.
``torque``
    A pure couple: ``axis``, ``magnitude`` (N m), ``bidirectional``, ``with_weight``.
``contact_cone``
    A contact force inside the friction cone about ``direction`` (the contact normal pointing
    into the tool): ``half_angle_deg`` in [0, 90) or ``mu`` (half-angle ``atan(mu)``),
    directions uniform over the cone's solid angle; ``magnitude`` (N), ``point``,
    ``with_weight``.

Values:

- **axis** (``up``, ``direction``, ``axis``): ``[x, y, z]`` (normalised) or ``+x -x +y -y +z
  -z`` in the component's frame, or ``long``, ``mid``, ``short`` (with an optional sign): the
  object-frame axes of largest, middle and smallest extent (``ObjectModel.dimensions``), in
  whatever frame.
- **point**: ``[x, y, z]`` (m) in the component's frame, ``com``, or ``end:<axis>``: the point
  on that axis through the COM at the surface's extreme along it (the tip of a long tool for
  ``end:+long``). A point more than 1.25 x the object's characteristic length from its COM is
  refused (not on the tool).
- **magnitude**: a number (constant), ``[lo, hi]`` or ``{uniform: [lo, hi]}`` with
  ``0 <= lo <= hi``, or ``{normal: [mean, sd]}`` (``sd >= 0``; draws clipped at 0).
- **frame**: ``file`` (default: the mesh file's frame of an imported object, the design frame
  of a library object; what a user knows) or ``object`` (the principal-axes frame). With
  ``p_file = T_design_object @ p_object``, points map by the inverse transform and axes by the
  inverse rotation.
- **with_weight**: ``false`` (default), ``true`` (the orientation of the spec's first
  ``weight`` component), or a mapping of weight keys (``up``, ``tilt_deg``, ``g``, ``frame``).

Every key is checked when the spec is read: an unknown key, a bad range or an unknown frame is a
one-line :class:`WrenchSpecError` naming the key and the fix.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from taskgrasp import paths

from .spec import TaskSpecError

__all__ = [
    "COMPONENTS",
    "FRAMES",
    "SOURCE",
    "ContactConeComponent",
    "ForceComponent",
    "Magnitude",
    "TorqueComponent",
    "WeightComponent",
    "WrenchSpec",
    "WrenchSpecError",
    "load_wrench_spec",
    "resolve_axis",
    "resolve_point",
    "sample_wrench_spec",
    "wrench_spec_names",
    "wrench_spec_ref",
    "wrench_task",
]

#: Data source of a TWC drawn from a wrench specification (neither recorded nor simulated).
SOURCE = "specified"
#: Prefix of a task argument that names a wrench spec: ``task=wrench:<name|path>``.
WRENCH_PREFIX = "wrench:"
#: Frames a point or axis may be given in.
FRAMES = ("file", "object")
#: Standard gravity used by the project's simulations, m/s^2.
G = 9.81
#: A point farther than this times the characteristic length from the COM is not on the tool.
POINT_REACH = 1.25

_SIGNED = {"+x": (0, 1.0), "-x": (0, -1.0), "+y": (1, 1.0), "-y": (1, -1.0), "+z": (2, 1.0),
           "-z": (2, -1.0), "x": (0, 1.0), "y": (1, 1.0), "z": (2, 1.0)}  # fmt: skip
_EXTENT = ("long", "mid", "short")


class WrenchSpecError(TaskSpecError):
    """A wrench specification with an unknown key, a bad value or range, or an unknown frame."""


# ----------------------------------------------------------------------------- small parsers
def _where(ctx: str, key: str) -> str:
    return f"{ctx}: {key!r}"


def _float(value, ctx: str, key: str) -> float:
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise WrenchSpecError(f"{_where(ctx, key)} must be a number; found {value!r}") from None
    if not np.isfinite(out):
        raise WrenchSpecError(f"{_where(ctx, key)} must be finite; found {value!r}")
    return out


def _pair(value, ctx: str, key: str) -> tuple[float, float]:
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 2:
        raise WrenchSpecError(f"{_where(ctx, key)} must be a pair [a, b]; found {value!r}")
    return _float(value[0], ctx, key), _float(value[1], ctx, key)


def _vector(value, ctx: str, key: str) -> tuple[float, float, float]:
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 3:
        raise WrenchSpecError(f"{_where(ctx, key)} must be [x, y, z]; found {value!r}")
    return tuple(_float(v, ctx, key) for v in value)


def _frame(value, ctx: str) -> str:
    if value not in FRAMES:
        raise WrenchSpecError(
            f"{_where(ctx, 'frame')} is {value!r}; expected one of {', '.join(FRAMES)} (file = "
            "the mesh file's coordinates, object = the principal-axes frame)"
        )
    return str(value)


def _axis(value, ctx: str, key: str):
    """An axis as written: a signed name (str) or a non-zero vector (tuple)."""
    if isinstance(value, str):
        name = value.strip()
        bare = name[1:] if name[:1] in "+-" else name
        if name in _SIGNED or bare in _EXTENT:
            return name
        raise WrenchSpecError(
            f"{_where(ctx, key)} is {value!r}; expected [x, y, z], one of +x -x +y -y +z -z, or "
            "long / mid / short with an optional sign (e.g. -long)"
        )
    vec = _vector(value, ctx, key)
    if np.linalg.norm(vec) < 1e-12:
        raise WrenchSpecError(f"{_where(ctx, key)} is the zero vector; give a direction")
    return vec


def _point(value, ctx: str, key: str = "point"):
    """A point as written: ``"com"``, ``("end", axis)`` or a vector (tuple)."""
    if value is None or value == "com":
        return "com"
    if isinstance(value, str):
        if value.startswith("end:"):
            return ("end", _axis(value[4:], ctx, key))
        raise WrenchSpecError(
            f"{_where(ctx, key)} is {value!r}; expected [x, y, z] (m), com, or end:<axis> "
            "(e.g. end:+long)"
        )
    return _vector(value, ctx, key)


def _bool(value, ctx: str, key: str) -> bool:
    if not isinstance(value, bool):
        raise WrenchSpecError(f"{_where(ctx, key)} must be true or false; found {value!r}")
    return value


def _check_keys(data: dict, allowed: set, ctx: str, required: tuple = ()) -> None:
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise WrenchSpecError(
            f"{ctx}: unknown key {unknown[0]!r}; allowed keys: {', '.join(sorted(allowed))}"
        )
    missing = [k for k in required if k not in data]
    if missing:
        raise WrenchSpecError(f"{ctx}: missing key {missing[0]!r}; required: {', '.join(required)}")


# ------------------------------------------------------------------ resolving on an object
def _rotation(obj) -> np.ndarray:
    return np.asarray(obj.T_design_object, float)[:3, :3]


def resolve_axis(axis, frame: str, obj) -> np.ndarray:
    """A parsed axis as an object-frame unit vector (3,) of ``obj``."""
    if isinstance(axis, str):
        sign = -1.0 if axis.startswith("-") else 1.0
        name = axis.lstrip("+-")
        if name in _EXTENT:
            order = np.argsort(-np.asarray(obj.dimensions, float), kind="stable")
            return sign * np.eye(3)[order[_EXTENT.index(name)]]
        index, sign = _SIGNED[axis]
        v = sign * np.eye(3)[index]
    else:
        v = np.asarray(axis, float)
        v = v / np.linalg.norm(v)
    return _rotation(obj).T @ v if frame == "file" else v


def resolve_point(point, frame: str, obj, ctx: str = "point") -> np.ndarray:
    """A parsed point as object-frame coordinates (3,) of ``obj``, m."""
    if point == "com":
        return np.zeros(3)
    if isinstance(point, tuple) and point[0] == "end":
        a = resolve_axis(point[1], frame, obj)
        return a * float((np.asarray(obj.mesh.vertices) @ a).max())
    p = np.asarray(point, float)
    p = obj.to_object(p[None])[0] if frame == "file" else p
    reach = POINT_REACH * float(obj.characteristic_length)
    if np.linalg.norm(p) > reach:
        raise WrenchSpecError(
            f"{ctx}: {list(point)} ({frame} frame) is {np.linalg.norm(p):.3g} m from the COM of "
            f"{obj.name!r}, beyond {reach:.3g} m (1.25 x its characteristic length); expected a "
            "point on the tool in metres (check the frame and the units)"
        )
    return p


def _cap_directions(axis: np.ndarray, lo: float, hi: float, rng, n: int) -> np.ndarray:
    """``n`` unit vectors at angles in [lo, hi] (rad) from ``axis``, uniform over the zone's
    solid angle (cos of the angle uniform) and over azimuth."""
    axis = axis / np.linalg.norm(axis)
    helper = np.eye(3)[np.argmin(np.abs(axis))]
    e1 = np.cross(axis, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    cos_t = rng.uniform(np.cos(hi), np.cos(lo), n)
    sin_t = np.sqrt(np.clip(1.0 - cos_t**2, 0.0, None))
    phi = rng.uniform(0.0, 2.0 * np.pi, n)
    radial = np.cos(phi)[:, None] * e1 + np.sin(phi)[:, None] * e2
    return cos_t[:, None] * axis + sin_t[:, None] * radial


# ------------------------------------------------------------------------------ components
@dataclass(frozen=True)
class Magnitude:
    """A magnitude distribution: ``constant`` (a), ``uniform`` [a, b], or ``normal`` (mean a,
    sd b) clipped at 0."""

    kind: str
    a: float
    b: float = 0.0

    @classmethod
    def parse(cls, value, ctx: str, key: str = "magnitude") -> Magnitude:
        if isinstance(value, dict):
            if len(value) != 1 or next(iter(value)) not in ("uniform", "normal", "constant"):
                raise WrenchSpecError(
                    f"{_where(ctx, key)} is {value!r}; expected one of {{uniform: [lo, hi]}}, "
                    "{normal: [mean, sd]}, {constant: x}, [lo, hi] or a number"
                )
            kind, arg = next(iter(value.items()))
        elif isinstance(value, (list, tuple)):
            kind, arg = "uniform", value
        else:
            kind, arg = "constant", value
        if kind == "constant":
            a = _float(arg, ctx, key)
            if a < 0:
                raise WrenchSpecError(
                    f"{_where(ctx, key)} is {a} < 0; give a magnitude >= 0 and flip the direction"
                )
            return cls("constant", a)
        a, b = _pair(arg, ctx, f"{key}.{kind}")
        if kind == "uniform" and not 0 <= a <= b:
            raise WrenchSpecError(
                f"{_where(ctx, key + '.uniform')} is [{a}, {b}]; expected 0 <= lo <= hi (flip the "
                "direction for a negative magnitude)"
            )
        if kind == "normal" and b < 0:
            raise WrenchSpecError(f"{_where(ctx, key + '.normal')}: sd {b} < 0; expected sd >= 0")
        return cls(kind, a, b)

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` magnitudes (n,), all >= 0."""
        if self.kind == "constant":
            return np.full(n, self.a)
        if self.kind == "uniform":
            return rng.uniform(self.a, self.b, n)
        return np.maximum(rng.normal(self.a, self.b, n), 0.0)


def _common(data: dict, ctx: str, default_frame: str) -> tuple[float, str]:
    freq = _float(data["frequency"], ctx, "frequency")
    if freq <= 0:
        raise WrenchSpecError(
            f"{_where(ctx, 'frequency')} is {freq}; expected > 0 (drop the component instead)"
        )
    return freq, _frame(data.get("frame", default_frame), ctx)


@dataclass(frozen=True)
class WeightComponent:
    """The tool's weight ``m g`` at the COM over a range of tilts of its ``up`` axis."""

    frequency: float
    frame: str
    up: Any = "+z"
    tilt_deg: tuple[float, float] = (0.0, 0.0)
    g: float = G

    KEYS = frozenset({"type", "frequency", "frame", "up", "tilt_deg", "g"})

    @classmethod
    def from_dict(cls, data: dict, ctx: str, default_frame: str, *, needs_frequency: bool = True):
        allowed = set(cls.KEYS) if needs_frequency else set(cls.KEYS) - {"type", "frequency"}
        _check_keys(data, allowed, ctx, ("frequency",) if needs_frequency else ())
        if needs_frequency:
            freq, frame = _common(data, ctx, default_frame)
        else:
            freq, frame = 1.0, _frame(data.get("frame", default_frame), ctx)
        tilt = data.get("tilt_deg", 0.0)
        lo, hi = (
            (0.0, _float(tilt, ctx, "tilt_deg"))
            if np.isscalar(tilt)
            else _pair(tilt, ctx, "tilt_deg")
        )
        if not 0 <= lo <= hi <= 180:
            raise WrenchSpecError(
                f"{_where(ctx, 'tilt_deg')} is [{lo}, {hi}]; expected 0 <= lo <= hi <= 180 degrees"
            )
        g = _float(data.get("g", G), ctx, "g")
        if g <= 0:
            raise WrenchSpecError(f"{_where(ctx, 'g')} is {g}; expected > 0 m/s^2")
        return cls(freq, frame, _axis(data.get("up", "+z"), ctx, "up"), (lo, hi), g)

    def sample(self, obj, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` weight wrenches (n, 6) on ``obj``: ``-m g u`` with ``u`` the world's up in the
        object frame, zero torque."""
        up = resolve_axis(self.up, self.frame, obj)
        lo, hi = np.deg2rad(self.tilt_deg)
        u = _cap_directions(up, lo, hi, rng, n)
        out = np.zeros((n, 6))
        out[:, :3] = -float(obj.mass) * self.g * u
        return out


def _with_weight(data: dict, ctx: str, default_frame: str):
    value = data.get("with_weight", False)
    if isinstance(value, bool):
        return value
    if isinstance(value, dict):
        return WeightComponent.from_dict(
            value, f"{ctx} with_weight", default_frame, needs_frequency=False
        )
    raise WrenchSpecError(
        f"{_where(ctx, 'with_weight')} is {value!r}; expected true, false or a mapping of weight "
        "keys (up, tilt_deg, g, frame)"
    )


@dataclass(frozen=True)
class ForceComponent:
    """A force along ``direction`` at ``point`` (torque ``r x f`` about the COM)."""

    frequency: float
    frame: str
    direction: Any
    magnitude: Magnitude
    point: Any = "com"
    bidirectional: bool = False
    with_weight: Any = False

    KEYS = frozenset({"type", "frequency", "frame", "direction", "magnitude", "point",
                      "bidirectional", "with_weight"})  # fmt: skip

    @classmethod
    def from_dict(cls, data: dict, ctx: str, default_frame: str):
        _check_keys(data, set(cls.KEYS), ctx, ("frequency", "direction", "magnitude"))
        freq, frame = _common(data, ctx, default_frame)
        return cls(freq, frame, _axis(data["direction"], ctx, "direction"),
                   Magnitude.parse(data["magnitude"], ctx), _point(data.get("point"), ctx),
                   _bool(data.get("bidirectional", False), ctx, "bidirectional"),
                   _with_weight(data, ctx, default_frame))  # fmt: skip

    def sample(self, obj, rng: np.random.Generator, n: int) -> np.ndarray:
        d = resolve_axis(self.direction, self.frame, obj)
        r = resolve_point(self.point, self.frame, obj)
        mag = self.magnitude.sample(rng, n)
        if self.bidirectional:
            mag = mag * rng.choice([-1.0, 1.0], n)
        f = mag[:, None] * d
        return np.hstack([f, np.cross(r, f)])


@dataclass(frozen=True)
class TorqueComponent:
    """A pure couple about ``axis``."""

    frequency: float
    frame: str
    axis: Any
    magnitude: Magnitude
    bidirectional: bool = False
    with_weight: Any = False

    KEYS = frozenset({"type", "frequency", "frame", "axis", "magnitude", "bidirectional",
                      "with_weight"})  # fmt: skip

    @classmethod
    def from_dict(cls, data: dict, ctx: str, default_frame: str):
        _check_keys(data, set(cls.KEYS), ctx, ("frequency", "axis", "magnitude"))
        freq, frame = _common(data, ctx, default_frame)
        return cls(freq, frame, _axis(data["axis"], ctx, "axis"),
                   Magnitude.parse(data["magnitude"], ctx),
                   _bool(data.get("bidirectional", False), ctx, "bidirectional"),
                   _with_weight(data, ctx, default_frame))  # fmt: skip

    def sample(self, obj, rng: np.random.Generator, n: int) -> np.ndarray:
        a = resolve_axis(self.axis, self.frame, obj)
        mag = self.magnitude.sample(rng, n)
        if self.bidirectional:
            mag = mag * rng.choice([-1.0, 1.0], n)
        return np.hstack([np.zeros((n, 3)), mag[:, None] * a])


@dataclass(frozen=True)
class ContactConeComponent:
    """A contact force at ``point`` inside the cone of ``half_angle`` about ``direction``."""

    frequency: float
    frame: str
    direction: Any
    half_angle_deg: float
    magnitude: Magnitude
    point: Any = "com"
    with_weight: Any = False

    KEYS = frozenset({"type", "frequency", "frame", "direction", "half_angle_deg", "mu",
                      "magnitude", "point", "with_weight"})  # fmt: skip

    @classmethod
    def from_dict(cls, data: dict, ctx: str, default_frame: str):
        _check_keys(data, set(cls.KEYS), ctx, ("frequency", "direction", "magnitude"))
        freq, frame = _common(data, ctx, default_frame)
        if ("half_angle_deg" in data) == ("mu" in data):
            raise WrenchSpecError(
                f"{ctx}: give exactly one of 'half_angle_deg' (degrees) and 'mu' (friction "
                "coefficient, half-angle atan(mu))"
            )
        if "mu" in data:
            mu = _float(data["mu"], ctx, "mu")
            if mu < 0:
                raise WrenchSpecError(f"{_where(ctx, 'mu')} is {mu}; expected >= 0")
            half = float(np.rad2deg(np.arctan(mu)))
        else:
            half = _float(data["half_angle_deg"], ctx, "half_angle_deg")
            if not 0 <= half < 90:
                raise WrenchSpecError(
                    f"{_where(ctx, 'half_angle_deg')} is {half}; expected 0 <= angle < 90 degrees"
                )
        return cls(freq, frame, _axis(data["direction"], ctx, "direction"), half,
                   Magnitude.parse(data["magnitude"], ctx), _point(data.get("point"), ctx),
                   _with_weight(data, ctx, default_frame))  # fmt: skip

    def sample(self, obj, rng: np.random.Generator, n: int) -> np.ndarray:
        d = resolve_axis(self.direction, self.frame, obj)
        r = resolve_point(self.point, self.frame, obj)
        u = _cap_directions(d, 0.0, np.deg2rad(self.half_angle_deg), rng, n)
        f = self.magnitude.sample(rng, n)[:, None] * u
        return np.hstack([f, np.cross(r, f)])


#: Component types by their YAML ``type``.
COMPONENTS: dict[str, type] = {
    "weight": WeightComponent,
    "force": ForceComponent,
    "torque": TorqueComponent,
    "contact_cone": ContactConeComponent,
}


# ------------------------------------------------------------------------------------ spec
@dataclass(frozen=True)
class WrenchSpec:
    """A task as a mixture of wrench components (see the module docstring for the YAML).

    Attributes
    ----------
    name : str
    components : tuple
        :data:`COMPONENTS` instances; each row of the TWC comes from component ``k`` with
        probability ``frequency[k] / sum(frequency)``.
    description : str
    frame : str
        Default frame of the components (``file`` or ``object``).
    source : str
        Always :data:`SOURCE` (``"specified"``).
    """

    name: str
    components: tuple
    description: str = ""
    frame: str = "file"
    source: str = field(default=SOURCE, init=False)

    KEYS = frozenset({"name", "description", "frame", "components"})

    @classmethod
    def from_dict(cls, data: dict[str, Any], name: str | None = None) -> WrenchSpec:
        """Validate a plain dict (the YAML's content); ``name`` defaults to ``data['name']``."""
        if not isinstance(data, dict):
            raise WrenchSpecError(
                f"wrench spec {name!r}: expected a mapping with 'components'; found {data!r}"
            )
        name = str(name or data.get("name") or "?")
        ctx = f"wrench spec {name!r}"
        _check_keys(data, set(cls.KEYS), ctx, ("components",))
        frame = _frame(data.get("frame", "file"), ctx)
        items = data["components"]
        if not isinstance(items, list) or not items:
            raise WrenchSpecError(
                f"{ctx}: 'components' must be a non-empty list of components (types: "
                f"{', '.join(COMPONENTS)})"
            )
        parsed = []
        for k, item in enumerate(items):
            where = f"{ctx} component {k}"
            if not isinstance(item, dict) or item.get("type") not in COMPONENTS:
                found = item.get("type") if isinstance(item, dict) else item
                raise WrenchSpecError(
                    f"{where}: 'type' is {found!r}; expected one of {', '.join(COMPONENTS)}"
                )
            parsed.append(
                COMPONENTS[item["type"]].from_dict(item, f"{where} ({item['type']})", frame)
            )
        weights = [c for c in parsed if isinstance(c, WeightComponent)]
        for k, c in enumerate(parsed):
            if getattr(c, "with_weight", False) is True:
                if not weights:
                    raise WrenchSpecError(
                        f"{ctx} component {k}: 'with_weight: true' needs a weight component for "
                        "the orientation; add one or give with_weight: {up: +z, tilt_deg: [0, 30]}"
                    )
                parsed[k] = replace(c, with_weight=weights[0])
        return cls(name, tuple(parsed), str(data.get("description", "")), frame)

    @property
    def probabilities(self) -> np.ndarray:
        """(k,) probability of each component."""
        f = np.array([c.frequency for c in self.components])
        return f / f.sum()


def _wrench_dir() -> Path:
    return paths.conf_dir() / "task_wrench"


def wrench_spec_names() -> list[str]:
    """The wrench specifications in ``conf/task_wrench/``."""
    return sorted(p.stem for p in _wrench_dir().glob("*.yaml"))


def wrench_spec_ref(task: str) -> str | None:
    """The spec name or path of a ``wrench:<name|path>`` task argument; ``None`` for any other
    task (a demonstrated task of the ``twc`` dataset)."""
    if not isinstance(task, str) or not task.startswith(WRENCH_PREFIX):
        return None
    ref = task[len(WRENCH_PREFIX) :].strip()
    if not ref:
        raise WrenchSpecError(
            f"task {task!r} names no wrench spec; expected wrench:<name> (one of "
            f"{', '.join(wrench_spec_names())}) or wrench:<path/to/spec.yaml>"
        )
    return ref


def load_wrench_spec(name_or_path: str | Path) -> WrenchSpec:
    """Read ``conf/task_wrench/<name>.yaml`` (or a YAML path) into a :class:`WrenchSpec`."""
    from omegaconf import OmegaConf

    path = Path(name_or_path)
    if path.suffix not in (".yaml", ".yml"):
        path = _wrench_dir() / f"{name_or_path}.yaml"
    if not path.is_file():
        raise WrenchSpecError(
            f"wrench spec {str(name_or_path)!r}: {path} does not exist; expected a YAML path or "
            f"one of {', '.join(wrench_spec_names())} (conf/task_wrench/)"
        )
    data = OmegaConf.to_container(OmegaConf.load(path), resolve=True)
    if not isinstance(data, dict):
        raise WrenchSpecError(f"wrench spec {path}: expected a mapping with 'components'")
    return WrenchSpec.from_dict(data, name=data.get("name") or path.stem)


def sample_wrench_spec(
    spec: WrenchSpec, obj, rng: np.random.Generator, n: int = 500
) -> tuple[np.ndarray, np.ndarray]:
    """Draw ``n`` TWC rows for ``obj`` and say which component each came from.

    Returns
    -------
    wrenches : (n, 6) array
        On the tool, object frame of ``obj``, N and N m about its COM.
    component : (n,) int array
        Index into ``spec.components`` of each row.
    """
    if not isinstance(n, (int, np.integer)) or n < 1:
        raise WrenchSpecError(f"wrench spec {spec.name!r}: n must be an integer >= 1; found {n!r}")
    which = rng.choice(len(spec.components), size=n, p=spec.probabilities)
    out = np.zeros((n, 6))
    for k, comp in enumerate(spec.components):
        rows = np.flatnonzero(which == k)
        if len(rows) == 0:
            continue
        out[rows] = comp.sample(obj, rng, len(rows))
        extra = getattr(comp, "with_weight", False)
        if extra:
            out[rows] += extra.sample(obj, rng, len(rows))
    return out, which


def wrench_task(spec: WrenchSpec | str | Path, obj, rng: np.random.Generator, n: int = 500):
    """The ``(n, 6)`` task wrench cluster of a wrench specification on any object.

    Parameters
    ----------
    spec : WrenchSpec, or a name / path for :func:`load_wrench_spec`
    obj : ObjectModel
    rng : numpy.random.Generator
    n : int
        Rows to draw.

    Returns
    -------
    (n, 6) array
        Wrenches applied **to the tool** by everything but the hand, object frame, N and N m
        about the COM; source :data:`SOURCE`. Feed them to ``TaskWrenches.from_twc(spec.name,
        w, obj.characteristic_length, f_max=..., source=SOURCE)``.
    """
    if not isinstance(spec, WrenchSpec):
        spec = load_wrench_spec(spec)
    return sample_wrench_spec(spec, obj, rng, n)[0]
