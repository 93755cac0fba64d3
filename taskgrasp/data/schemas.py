"""Arrow schemas of taskgrasp's datasets.

A schema is the contract of a dataset: the store rejects a table whose column names, types or
fixed vector lengths differ from the schema registered for the dataset's name.
"""

from __future__ import annotations

import pyarrow as pa

#: Sensor order of the 14-sensor 5DT Data Glove 14 Ultra (5DT SDK order): MP ("near") and PIP
#: ("far") flexure of the five fingers and the four abduction sensors between adjacent fingers.
#: Values are 0 (open) .. 1 (closed).
GLOVE_SENSORS: tuple[str, ...] = (
    "thumb_mp",
    "thumb_ip",
    "thumb_index_abd",
    "index_mp",
    "index_pip",
    "index_middle_abd",
    "middle_mp",
    "middle_pip",
    "middle_ring_abd",
    "ring_mp",
    "ring_pip",
    "ring_little_abd",
    "little_mp",
    "little_pip",
)
GLOVE_N_SENSORS = len(GLOVE_SENSORS)

#: The twelve human grasp types of the dissertation (Fig. 41, after Cutkosky's taxonomy).
GRASP_TYPES: tuple[str, ...] = (
    "large_wrap",
    "medium_wrap",
    "small_wrap",
    "adducted_thumb",
    "power_sphere",
    "precision_sphere",
    "tripod",
    "lateral_pinch",
    "four_finger_thumb",
    "three_finger_thumb",
    "two_finger_thumb",
    "one_finger_thumb",
)

#: One row per glove frame. A trajectory is the rows sharing ``trajectory_id``, ordered by
#: ``frame``; ``time_s`` is seconds since the trajectory's first frame.
GLOVE_TRAJECTORIES = pa.schema(
    [
        pa.field("trajectory_id", pa.string(), nullable=False),
        pa.field("subject", pa.string(), nullable=False),
        pa.field("object", pa.string(), nullable=False),
        pa.field("grasp_type", pa.string(), nullable=False),
        pa.field("trial", pa.int16(), nullable=False),
        pa.field("frame", pa.int32(), nullable=False),
        pa.field("time_s", pa.float64(), nullable=False),
        pa.field("sensors", pa.list_(pa.float32(), GLOVE_N_SENSORS), nullable=False),
    ]
)

#: Registered schemas by dataset kind. A dataset's ``info.json`` names its kind.
SCHEMAS: dict[str, pa.Schema] = {"glove_trajectories": GLOVE_TRAJECTORIES}

#: One row per object of the library (``taskgrasp.models.objects``), object frame: COM origin,
#: principal axes. ``dimensions`` (m) are the object-frame box extents; ``inertia`` is the
#: row-major 3x3 tensor at the COM (kg m^2); ``characteristic_length`` (m) is the largest
#: COM-to-surface distance.
OBJECT_SET = pa.schema(
    [
        pa.field("name", pa.string(), nullable=False),
        pa.field("category", pa.string(), nullable=False),
        pa.field("dimensions", pa.list_(pa.float64(), 3), nullable=False),
        pa.field("mass", pa.float64(), nullable=False),
        pa.field("volume", pa.float64(), nullable=False),
        pa.field("density", pa.float64(), nullable=False),
        pa.field("inertia", pa.list_(pa.float64(), 9), nullable=False),
        pa.field("characteristic_length", pa.float64(), nullable=False),
        pa.field("n_faces", pa.int64(), nullable=False),
        pa.field("n_parts", pa.int64(), nullable=False),
        pa.field("source", pa.string(), nullable=False),
        pa.field("mass_source", pa.string(), nullable=False),
        pa.field("description", pa.string(), nullable=False),
    ]
)

#: One row per thumb placement label, object frame (metres): a surface point, its outward unit
#: normal and the unit thumb direction along an object axis (``axis``: +x / +y / +z).
#: ``source`` is ``labelled`` (a point of a labelled region) or ``demonstrated``.
THUMB_PLACEMENTS = pa.schema(
    [
        pa.field("object", pa.string(), nullable=False),
        pa.field("label_id", pa.int32(), nullable=False),
        pa.field("position", pa.list_(pa.float64(), 3), nullable=False),
        pa.field("normal", pa.list_(pa.float64(), 3), nullable=False),
        pa.field("direction", pa.list_(pa.float64(), 3), nullable=False),
        pa.field("axis", pa.string(), nullable=False),
        pa.field("region", pa.string(), nullable=False),
        pa.field("source", pa.string(), nullable=False),
    ]
)

SCHEMAS["object_set"] = OBJECT_SET
SCHEMAS["thumb_placements"] = THUMB_PLACEMENTS

#: The columns that identify a 100 Hz record of a demonstration (TWC and TMS share them).
_DEMONSTRATION_KEYS = [
    pa.field("task", pa.string(), nullable=False),
    pa.field("tool", pa.string(), nullable=False),
    pa.field("demonstrator", pa.string(), nullable=False),
    pa.field("trial", pa.int16(), nullable=False),
    pa.field("step", pa.int32(), nullable=False),
    pa.field("time_s", pa.float64(), nullable=False),
]

#: Task wrench clusters (issue #5, eq. 3.5): one row per 100 Hz record of a simulated (or
#: recorded) demonstration. Wrenches ``[fx, fy, fz, tx, ty, tz]`` (N, N m) in the tool (object)
#: frame, torque about the tool's centre of mass, applied TO the tool by everything but the
#: hand: ``wrench = contact_wrench + noncontact_wrench`` (gravity in the tool frame and the
#: d'Alembert inertial terms). See datasets/twc/README.md.
TWC = pa.schema(
    [
        *_DEMONSTRATION_KEYS,
        pa.field("wrench", pa.list_(pa.float64(), 6), nullable=False),
        pa.field("contact_wrench", pa.list_(pa.float64(), 6), nullable=False),
        pa.field("noncontact_wrench", pa.list_(pa.float64(), 6), nullable=False),
        pa.field("n_contacts", pa.int16(), nullable=False),
    ]
)

#: Task motion sequences (issue #5, eq. 3.6): the tool's pose, velocity and acceleration in the
#: task frame (z up, origin at the task's reference point), one row per 100 Hz record.
#: ``quaternion`` is scalar-last (x, y, z, w) of R_task_tool; velocities and accelerations are
#: of the COM (m/s, m/s^2) and angular (rad/s, rad/s^2), task-frame components.
TMS = pa.schema(
    [
        *_DEMONSTRATION_KEYS,
        pa.field("position", pa.list_(pa.float64(), 3), nullable=False),
        pa.field("quaternion", pa.list_(pa.float64(), 4), nullable=False),
        pa.field("velocity", pa.list_(pa.float64(), 3), nullable=False),
        pa.field("angular_velocity", pa.list_(pa.float64(), 3), nullable=False),
        pa.field("acceleration", pa.list_(pa.float64(), 3), nullable=False),
        pa.field("angular_acceleration", pa.list_(pa.float64(), 3), nullable=False),
    ]
)

SCHEMAS["twc"] = TWC
SCHEMAS["tms"] = TMS

_VEC3 = pa.list_(pa.float64(), 3)
_TRI = pa.list_(pa.int32(), 3)

#: An imported object (issue #15), dataset ``object_<name>``: one row. The original file's
#: bytes and sha256 (``extra_files``: the meshes a URDF references, by path relative to it),
#: the units and the watertight surface and convex collision parts in the *file frame* after
#: unit scaling (metres; a URDF's link frame), ``T_file_object`` (row-major 4 x 4, the object
#: frame in the file frame), mass (kg), inertia (kg m^2, object frame, about the COM, row-major),
#: where the mass came from, how the collision parts were made (``decomposition``:
#: ``coacd`` | ``vhacd`` | ``hull`` | ``file_parts`` | ``given``, parameters as JSON) and
#: ``mesh_digest`` (``sha256:<hex>`` of the file, or of the list of files for a URDF).
IMPORTED_OBJECT = pa.schema(
    [
        pa.field("name", pa.string(), nullable=False),
        pa.field("file_name", pa.string(), nullable=False),
        pa.field("file_format", pa.string(), nullable=False),
        pa.field("file_bytes", pa.binary(), nullable=False),
        pa.field("file_sha256", pa.string(), nullable=False),
        pa.field(
            "extra_files",
            pa.list_(
                pa.struct(
                    [
                        pa.field("name", pa.string(), nullable=False),
                        pa.field("bytes", pa.binary(), nullable=False),
                        pa.field("sha256", pa.string(), nullable=False),
                    ]
                )
            ),
            nullable=False,
        ),
        pa.field("mesh_digest", pa.string(), nullable=False),
        pa.field("original_path", pa.string(), nullable=False),
        pa.field("units", pa.string(), nullable=False),
        pa.field("surface_vertices", pa.list_(_VEC3), nullable=False),
        pa.field("surface_faces", pa.list_(_TRI), nullable=False),
        pa.field("part_vertices", pa.list_(pa.list_(_VEC3)), nullable=False),
        pa.field("part_faces", pa.list_(pa.list_(_TRI)), nullable=False),
        pa.field("T_file_object", pa.list_(pa.float64(), 16), nullable=False),
        pa.field("mass", pa.float64(), nullable=False),
        pa.field("inertia", pa.list_(pa.float64(), 9), nullable=False),
        pa.field("mass_source", pa.string(), nullable=False),
        pa.field("decomposition", pa.string(), nullable=False),
        pa.field("decomposition_params", pa.string(), nullable=False),
        pa.field("hull_excess", pa.float64(), nullable=False),
        pa.field("import_info", pa.string(), nullable=False),
        pa.field("licence", pa.string(), nullable=True),
        pa.field("description", pa.string(), nullable=False),
    ]
)

SCHEMAS["imported_object"] = IMPORTED_OBJECT

#: Planned grasps (issue #8): one row per kept grasp of one plan, best first (``rank`` 0).
#: Poses in the object frame (m, rad): ``T_object_wrist`` row-major 4 x 4; ``q_start``/``q``
#: the hand's joint vectors (length = the hand's joints); thumb coordinates ``label`` (-1 for
#: the unconstrained baseline), ``thumb_sign``, ``pitch``, ``flexion``, ``spread``; contacts on
#: the object with inward unit normals. ``coverage`` is Q(G, k0) (NaN without a task),
#: ``effort`` Q_e (NaN when not computed or unreachable). ``evaluation`` = the candidate's
#: position in the plan's evaluation order, ``evaluations`` = the plan's whole budget.
#: ``grasps`` 1.0.x: the object frame only (no file, digest or file frame recorded).
GRASPS_1_0 = pa.schema(
    [
        pa.field("object", pa.string(), nullable=False),
        pa.field("hand", pa.string(), nullable=False),
        pa.field("task", pa.string(), nullable=True),
        pa.field("grasp_type", pa.string(), nullable=True),
        pa.field("planner", pa.string(), nullable=False),
        pa.field("rank_by", pa.string(), nullable=False),
        pa.field("rank", pa.int32(), nullable=False),
        pa.field("label", pa.int32(), nullable=False),
        pa.field("thumb_sign", pa.int8(), nullable=False),
        pa.field("pitch", pa.float64(), nullable=False),
        pa.field("flexion", pa.float64(), nullable=False),
        pa.field("spread", pa.float64(), nullable=False),
        pa.field("T_object_wrist", pa.list_(pa.float64(), 16), nullable=False),
        pa.field("q_start", pa.list_(pa.float64()), nullable=False),
        pa.field("q", pa.list_(pa.float64()), nullable=False),
        pa.field("epsilon", pa.float64(), nullable=False),
        pa.field("volume", pa.float64(), nullable=False),
        pa.field("coverage", pa.float64(), nullable=False),
        pa.field("k0", pa.float64(), nullable=False),
        pa.field("effort", pa.float64(), nullable=False),
        pa.field("force_closure", pa.bool_(), nullable=False),
        pa.field("palm_contact", pa.bool_(), nullable=False),
        pa.field("contact_points", pa.list_(pa.list_(pa.float64(), 3)), nullable=False),
        pa.field("contact_normals", pa.list_(pa.list_(pa.float64(), 3)), nullable=False),
        pa.field("contact_links", pa.list_(pa.string()), nullable=False),
        pa.field("evaluation", pa.int32(), nullable=False),
        pa.field("evaluations", pa.int32(), nullable=False),
    ]
)

#: ``grasps`` 1.1.x: 1.0 plus what the grasps were planned on and the hand's joint names:
#: ``object_ref`` (``library:<name>`` or the stored object's ``object_<name>@1.0.N``),
#: ``mesh_digest`` (``sha256:<hex>`` of the mesh file, null for library objects), ``mesh_path``
#: (the file, null for library objects), ``T_file_object`` (row-major 4 x 4, metres:
#: ``p_file = T_file_object @ p_object``; the design frame of a library object) and
#: ``joint_names`` (the order of ``q_start`` and ``q``).
GRASPS = pa.schema(
    list(GRASPS_1_0)
    + [
        pa.field("object_ref", pa.string(), nullable=False),
        pa.field("mesh_digest", pa.string(), nullable=True),
        pa.field("mesh_path", pa.string(), nullable=True),
        pa.field("T_file_object", pa.list_(pa.float64(), 16), nullable=False),
        pa.field("joint_names", pa.list_(pa.string()), nullable=False),
    ]
)

SCHEMAS["grasps"] = GRASPS

#: ``survey_items`` 1.0.x: one row per grasp shown in a preference survey (dissertation 6.4.2,
#: Figs. 46-47). ``grasp_id`` is a random hex id (never derived from the planner or the source
#: row); ``page`` is ``<hand>:<object>`` (one survey page per object x hand); ``still_png`` is
#: the grasp rendered with every grasp's colours, camera and lighting; ``view_json`` the same
#: scene as triangle meshes in the object frame (metres) for the page's interactive viewer:
#: ``{"parts": [{"rgb": [r, g, b], "v": [[x, y, z], ...], "f": [[i, j, k], ...]}, ...]}``.
#: Nothing here names the planner: that is in the separate ``survey_key`` dataset.
SURVEY_ITEMS = pa.schema(
    [
        pa.field("grasp_id", pa.string(), nullable=False),
        pa.field("page", pa.string(), nullable=False),
        pa.field("hand", pa.string(), nullable=False),
        pa.field("object", pa.string(), nullable=False),
        pa.field("still_png", pa.binary(), nullable=False),
        pa.field("view_json", pa.string(), nullable=False),
    ]
)

#: ``survey_key`` 1.0.x: the planner behind each ``grasp_id`` of a ``survey_items`` version
#: (same name with ``_key``, same version): kept apart so that serving a survey never reads it.
#: ``source`` is the grasps version and ``source_rank`` the grasp's rank in it.
SURVEY_KEY = pa.schema(
    [
        pa.field("grasp_id", pa.string(), nullable=False),
        pa.field("page", pa.string(), nullable=False),
        pa.field("hand", pa.string(), nullable=False),
        pa.field("object", pa.string(), nullable=False),
        pa.field("planner", pa.string(), nullable=False),
        pa.field("source", pa.string(), nullable=False),
        pa.field("source_rank", pa.int32(), nullable=False),
        pa.field("epsilon", pa.float64(), nullable=False),
        pa.field("coverage", pa.float64(), nullable=False),
    ]
)

#: ``survey_responses`` 1.0.x: one row per participant x page x grasp shown. ``position`` is
#: the grasp's 0-based place on the page (left to right) out of ``n_positions``; ``selected``
#: whether the participant chose it ("select all grasps you would want a robot to use");
#: ``shown_at`` / ``submitted_at`` are UTC ISO 8601 times of the page; ``comment`` is the
#: participant's optional free text for the page; ``planner`` is joined from the key at export.
SURVEY_RESPONSES = pa.schema(
    [
        pa.field("survey", pa.string(), nullable=False),
        pa.field("participant", pa.string(), nullable=False),
        pa.field("page", pa.string(), nullable=False),
        pa.field("hand", pa.string(), nullable=False),
        pa.field("object", pa.string(), nullable=False),
        pa.field("grasp_id", pa.string(), nullable=False),
        pa.field("planner", pa.string(), nullable=False),
        pa.field("position", pa.int32(), nullable=False),
        pa.field("n_positions", pa.int32(), nullable=False),
        pa.field("selected", pa.bool_(), nullable=False),
        pa.field("shown_at", pa.string(), nullable=False),
        pa.field("submitted_at", pa.string(), nullable=False),
        pa.field("comment", pa.string(), nullable=True),
    ]
)

SCHEMAS["survey_items"] = SURVEY_ITEMS
SCHEMAS["survey_key"] = SURVEY_KEY
SCHEMAS["survey_responses"] = SURVEY_RESPONSES

#: Schemas of older ``(kind, major, minor)`` versions that this taskgrasp still reads (a
#: version is immutable, so it keeps the schema it was written with).
SCHEMA_HISTORY: dict[tuple[str, int, int], pa.Schema] = {("grasps", 1, 0): GRASPS_1_0}


def schema_for(kind: str, version) -> pa.Schema | None:
    """The schema a version of ``kind`` must have: its ``(major, minor)`` entry of
    :data:`SCHEMA_HISTORY`, else the current one of :data:`SCHEMAS` (None if unregistered)."""
    return SCHEMA_HISTORY.get((kind, version.major, version.minor), SCHEMAS.get(kind))
