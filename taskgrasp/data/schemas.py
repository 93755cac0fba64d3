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
