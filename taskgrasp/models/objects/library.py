"""The built-in object library: procedural daily objects, task tools and robustness primitives.

Every object is built by taskgrasp with trimesh from the dimensions written in its builder
(metres, stated in its ``description``) and unioned into one watertight solid (manifold3d).
Masses are the published YCB values where the YCB set has the object (Calli et al., "The YCB
object and model set", 2015; list in ``../shared/reference/MODELS.md``, :data:`YCB_MASSES`),
otherwise ``density x volume`` with the density stated in :data:`DENSITIES` (assumed values,
effective densities for hollow objects, marked as such).

The daily objects are the dissertation's Table 4 (section 6.4.2; the table lists "Bucket"
twice, as no. 4 and no. 15, so it names 19 distinct objects), the task tools are the objects of
the dissertation's task examples, the primitives are the five objects of the robustness study
(section 6.4.4: sphere, box, cylinder, torus, cone).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache

import numpy as np
import trimesh

from . import shapes
from .model import ObjectModel, make_object_model
from .shapes import Box

YCB_CITATION = (
    "YCB object set published mass (Calli et al. 2015, as listed in shared/reference/MODELS.md)"
)

#: Published YCB masses (kg) used as they are (``shared/reference/MODELS.md``).
YCB_MASSES: dict[str, tuple[str, float]] = {
    "banana": ("banana", 0.066),
    "mug": ("mug", 0.118),
    "hammer": ("hammer", 0.665),
    "kitchen_knife": ("knife", 0.031),
    "frying_pan": ("skillet", 0.950),
    "screwdriver": ("phillips screwdriver", 0.097),
    "power_drill": ("power drill", 0.895),
    "spoon": ("spoon", 0.030),
}

#: Densities (kg/m^3) of objects without a YCB mass: (value, reason). Assumed, not measured.
DENSITIES: dict[str, tuple[float, str]] = {
    "beer_bottle": (1000.0, "filled bottle ~ water (assumed)"),
    "square_bowl": (2300.0, "ceramic (assumed)"),
    "bucket": (905.0, "polypropylene (assumed)"),
    "clothes_iron": (1000.0, "effective: steel sole plate + hollow housing (assumed)"),
    "headphones": (450.0, "effective: hollow plastic band and cups (assumed)"),
    "hair_brush": (700.0, "effective: plastic handle, bristle head (assumed)"),
    "dust_pan": (905.0, "polypropylene (assumed)"),
    "telephone_handset": (600.0, "effective: hollow plastic shell (assumed)"),
    "light_bulb": (250.0, "effective: thin glass bulb + brass base, ~30 g for an A19 (assumed)"),
    "cup": (1050.0, "polystyrene (assumed); YCB cups weigh 0.013-0.038 kg"),
    "onion": (1000.0, "fresh produce ~ water (assumed)"),
    "pencil": (650.0, "cedar wood + graphite (assumed)"),
    "computer_mouse": (800.0, "effective: plastic shell + electronics (assumed)"),
    "power_adapter": (1500.0, "effective: plastic case + transformer (assumed)"),
    "tote_tool": (905.0, "polypropylene (assumed)"),
    "plate": (2300.0, "ceramic/porcelain (assumed); a 26 cm dinner plate weighs ~0.5 kg"),
    "sphere": (1000.0, "test density (robustness primitives)"),
    "box": (1000.0, "test density (robustness primitives)"),
    "cylinder": (1000.0, "test density (robustness primitives)"),
    "torus": (1000.0, "test density (robustness primitives)"),
    "cone": (1000.0, "test density (robustness primitives)"),
}

TABLE4: tuple[str, ...] = (
    "banana",
    "beer_bottle",
    "square_bowl",
    "bucket",
    "clothes_iron",
    "headphones",
    "hair_brush",
    "hammer",
    "kitchen_knife",
    "mug",
    "dust_pan",
    "frying_pan",
    "screwdriver",
    "telephone_handset",
    "light_bulb",
    "cup",
    "power_drill",
    "onion",
    "spoon",
)
#: Row numbers of the dissertation's Table 4 (Bucket is rows 4 and 15).
TABLE4_NUMBERS: dict[str, tuple[int, ...]] = {
    name: ((4, 15) if name == "bucket" else (k + 1 if k < 14 else k + 2,))
    for k, name in enumerate(TABLE4)
}
TASK_TOOLS: tuple[str, ...] = ("pencil", "computer_mouse", "power_adapter", "tote_tool", "plate")
PRIMITIVES: tuple[str, ...] = ("sphere", "box", "cylinder", "torus", "cone")


@dataclass
class Built:
    """What a builder returns (design frame, metres)."""

    mesh: trimesh.Trimesh
    parts: list[trimesh.Trimesh]
    description: str
    regions: dict[str, Box] = field(default_factory=dict)


# ---------------------------------------------------------------- daily objects (Table 4)
def _banana() -> Built:
    u = np.linspace(0, 1, 41)
    angle = -0.95 + 1.9 * u  # arc of radius 0.10 m: centreline length 0.19 m
    line = np.stack([0.10 * np.sin(angle), np.zeros_like(u), -0.10 * np.cos(angle)], axis=1)
    radii = 0.004 + 0.014 * np.sin(np.pi * u) ** 0.6
    mesh, parts = shapes.tube(line, radii, (0, 1, 0))
    return Built(
        mesh, parts, "curved tube, centreline arc r 0.10 m x 1.9 rad (0.19 m), max dia 0.036 m"
    )


def _beer_bottle() -> Built:
    profile = [
        (0, 0), (0.031, 0), (0.031, 0.150), (0.027, 0.168), (0.015, 0.190),
        (0.0125, 0.215), (0.0135, 0.218), (0.0135, 0.225), (0, 0.225),
    ]  # fmt: skip
    mesh = shapes.revolve(profile)
    body = shapes.cylinder(0.031, 0.150, centre=(0, 0, 0.075), sections=64)
    parts = [body, shapes.revolve(profile[2:5] + [(0, 0.190), (0, 0.150)], 32),
             shapes.cylinder(0.0135, 0.035, centre=(0, 0, 0.2075), sections=32)]  # fmt: skip
    return Built(
        mesh,
        [p.convex_hull for p in parts],
        "revolved bottle, dia 0.062 m, height 0.225 m, neck dia 0.025 m",
        {"body": ((-0.032, -0.032, 0.01), (0.032, 0.032, 0.150)),
         "neck": ((-0.016, -0.016, 0.185), (0.016, 0.016, 0.226))},
    )  # fmt: skip


def _square_bowl() -> Built:
    w, h, t = 0.16, 0.06, 0.005
    blocks = [
        shapes.box((w, w, t), (0, 0, t / 2)),
        shapes.box((t, w, h), ((w - t) / 2, 0, h / 2)),
        shapes.box((t, w, h), (-(w - t) / 2, 0, h / 2)),
        shapes.box((w - 2 * t, t, h), (0, (w - t) / 2, h / 2)),
        shapes.box((w - 2 * t, t, h), (0, -(w - t) / 2, h / 2)),
    ]
    return Built(
        shapes.union(blocks),
        blocks,
        "square bowl 0.16 x 0.16 x 0.06 m, walls and floor 5 mm",
        {"rim": ((-0.081, -0.081, h - 0.012), (0.081, 0.081, h + 0.001))},
    )


def _bucket() -> Built:
    outer = [(0, 0), (0.110, 0), (0.140, 0.250)]
    inner = [(0, 0.003), (0.1072, 0.003), (0.137, 0.250)]
    body, parts = shapes.revolved_shell(outer, inner)
    line = shapes.arc(0.1385, -0.08, np.pi + 0.08, 49, centre=(0, 0, 0.250))
    handle, hparts = shapes.tube(line, 0.003, (0, 1, 0), sections=16)
    return Built(
        shapes.union([body, handle]),
        parts + hparts,
        "bucket: frustum dia 0.22 -> 0.28 m, height 0.25 m, wall 3 mm, wire handle r 0.139 m",
        {"handle": ((-0.05, -0.005, 0.36), (0.05, 0.005, 0.395)),
         "rim": ((-0.142, -0.142, 0.22), (0.142, 0.142, 0.251))},
    )  # fmt: skip


def _clothes_iron() -> Built:
    poly = np.array([(-0.12, -0.055), (0.06, -0.055), (0.13, 0.0), (0.06, 0.055), (-0.12, 0.055)])
    sole = shapes.hull([(x, y, z) for x, y in poly for z in (0.0, 0.025)])
    body = shapes.hull(
        [(0.85 * x, 0.85 * y, 0.025) for x, y in poly]
        + [(0.6 * x - 0.02, 0.6 * y, 0.07) for x, y in poly]
    )
    grip = shapes.box((0.14, 0.026, 0.026), (-0.02, 0, 0.135))
    post_f = shapes.box((0.025, 0.022, 0.08), (0.04, 0, 0.1))
    post_r = shapes.box((0.025, 0.022, 0.08), (-0.08, 0, 0.1))
    blocks = [sole, body, grip, post_f, post_r]
    return Built(
        shapes.union(blocks),
        blocks,
        "iron: pointed sole 0.25 x 0.11 x 0.025 m, housing to 0.07 m, grip bar 0.14 m at 0.135 m",
        {"handle": shapes.bounds(grip)},
    )


def _headphones() -> Built:
    line = shapes.arc(0.085, -0.35, np.pi + 0.35, 41)
    band, bparts = shapes.tube(line, 0.010, (0, 1, 0), sections=20)
    cups = [shapes.cylinder(0.040, 0.030, "x", (s * 0.085, 0, -0.035), 48) for s in (1, -1)]
    return Built(
        shapes.union([band, *cups]),
        bparts + cups,
        "headphones: band arc r 0.085 m, tube dia 0.02 m; ear cups dia 0.08 x 0.03 m",
        {"band": ((-0.06, -0.011, 0.055), (0.06, 0.011, 0.096)),
         "cups": ((-0.101, -0.041, -0.076), (0.101, 0.041, 0.006))},
    )  # fmt: skip


def _hair_brush() -> Built:
    handle = shapes.cylinder(0.013, 0.14, "x", (-0.06, 0, 0), 32)
    head = shapes.ellipsoid((0.05, 0.035, 0.014), (0.05, 0, 0))
    return Built(
        shapes.union([handle, head]),
        [handle, head],
        "hair brush: handle dia 0.026 x 0.14 m, ellipsoid head 0.10 x 0.07 x 0.028 m",
        {"handle": shapes.bounds(shapes.box((0.12, 0.03, 0.03), (-0.07, 0, 0)))},
    )


def _hammer() -> Built:
    handle = shapes.cylinder(0.015, 0.30, "x", (0.15, 0, 0), 32)
    head = shapes.box((0.03, 0.13, 0.03), (0.30, 0.01, 0))
    return Built(
        shapes.union([handle, head]),
        [handle, head],
        "hammer: handle dia 0.030 x 0.30 m, head 0.13 x 0.03 x 0.03 m",
        {"handle": ((0.0, -0.016, -0.016), (0.24, 0.016, 0.016))},
    )


def _kitchen_knife() -> Built:
    handle = shapes.box((0.10, 0.020, 0.016), (-0.05, 0, 0))
    blade = shapes.hull(
        [(x, y, z) for x, y in ((0.0, -0.010), (0.0, 0.011)) for z in (-0.00075, 0.00075)]
        + [(0.09, -0.006, z) for z in (-0.0005, 0.0005)]
        + [(0.115, 0.010, z) for z in (-0.0003, 0.0003)]
        + [(0.09, 0.011, z) for z in (-0.0005, 0.0005)]
    )
    return Built(
        shapes.union([handle, blade]),
        [handle, blade],
        "knife: handle 0.10 x 0.020 x 0.016 m, blade 0.115 x 0.021 m x 1.5 mm (0.215 m total)",
        {"handle": shapes.bounds(handle)},
    )


def _mug() -> Built:
    outer = [(0, 0), (0.040, 0), (0.040, 0.082)]
    inner = [(0, 0.006), (0.036, 0.006), (0.036, 0.082)]
    body, parts = shapes.revolved_shell(outer, inner)
    line = shapes.arc(0.026, -np.pi / 2 - 0.1, np.pi / 2 + 0.1, 31, centre=(0.040, 0, 0.041))
    handle, hparts = shapes.tube(line, 0.005, (0, 1, 0), sections=16)
    return Built(
        shapes.union([body, handle]),
        parts + hparts,
        "mug: dia 0.080 x 0.082 m, wall 4 mm, ring handle r 0.026 m, wire dia 0.010 m",
        {"handle": ((0.052, -0.006, 0.01), (0.072, 0.006, 0.072)),
         "body": ((-0.041, -0.041, 0.01), (0.041, 0.041, 0.075))},
    )  # fmt: skip


def _dust_pan() -> Built:
    t, w, d, h = 0.002, 0.24, 0.22, 0.05
    blocks = [
        shapes.box((d, w, t), (0, 0, t / 2)),
        shapes.box((t, w, h), (-d / 2 + t / 2, 0, h / 2)),
        shapes.box((d, t, h), (0, w / 2 - t / 2, h / 2)),
        shapes.box((d, t, h), (0, -w / 2 + t / 2, h / 2)),
    ]
    handle = shapes.cylinder(0.012, 0.15, "x", (-d / 2 - 0.07, 0, 0.03), 32)
    return Built(
        shapes.union([*blocks, handle]),
        [*blocks, handle],
        "dust pan: floor 0.22 x 0.24 m, walls 0.05 m, 2 mm; handle dia 0.024 x 0.15 m",
        {"handle": shapes.bounds(shapes.cylinder(0.012, 0.13, "x", (-d / 2 - 0.08, 0, 0.03)))},
    )


def _frying_pan() -> Built:
    outer = [(0, 0), (0.115, 0), (0.130, 0.045)]
    inner = [(0, 0.004), (0.1115, 0.004), (0.126, 0.045)]
    body, parts = shapes.revolved_shell(outer, inner)
    handle = shapes.box((0.20, 0.030, 0.015), (0.225, 0, 0.035))
    return Built(
        shapes.union([body, handle]),
        [*parts, handle],
        "frying pan: dia 0.26 m, depth 0.045 m, 4 mm; handle 0.20 x 0.030 x 0.015 m",
        {"handle": ((0.15, -0.016, 0.026), (0.326, 0.016, 0.044))},
    )


def _screwdriver() -> Built:
    handle = shapes.cylinder(0.016, 0.10, "x", (-0.05, 0, 0), 32)
    shaft = shapes.cylinder(0.003, 0.122, "x", (0.056, 0, 0), 16)
    return Built(
        shapes.union([handle, shaft]),
        [handle, shaft],
        "screwdriver: handle dia 0.032 x 0.10 m, shaft dia 0.006 x 0.117 m",
        {"handle": shapes.bounds(handle)},
    )


def _telephone_handset() -> Built:
    bar = shapes.box((0.13, 0.035, 0.025), (0, 0, 0))
    ear = shapes.box((0.05, 0.05, 0.035), (0.085, 0, 0.01))
    mouth = shapes.box((0.05, 0.05, 0.035), (-0.085, 0, 0.01))
    return Built(
        shapes.union([bar, ear, mouth]),
        [bar, ear, mouth],
        "handset: grip 0.13 x 0.035 x 0.025 m, ear/mouth pieces 0.05 x 0.05 x 0.035 m (0.22 m)",
        {"handle": shapes.bounds(shapes.box((0.11, 0.035, 0.025)))},
    )


def _light_bulb() -> Built:
    a = np.linspace(-np.arcsin(0.023 / 0.03), np.pi / 2, 16)
    arc = [(0.03 * np.cos(t), 0.078 + 0.03 * np.sin(t)) for t in a]
    profile = [(0, 0), (0.006, 0), (0.013, 0.004), (0.013, 0.028), *arc]
    profile[-1] = (0.0, 0.108)
    mesh = shapes.revolve(profile)
    base = shapes.revolve([(0, 0), (0.006, 0), (0.013, 0.004), (0.013, 0.028), (0, 0.028)], 32)
    glass = shapes.revolve([(0, 0.028), (0.013, 0.028), *arc[:-1], (0, 0.108)], 32)
    return Built(
        mesh,
        [base.convex_hull, glass.convex_hull],
        "light bulb (A19-like): glass dia 0.060 m, screw base dia 0.026 m, height 0.108 m",
        {"glass": ((-0.031, -0.031, 0.06), (0.031, 0.031, 0.109))},
    )


def _cup() -> Built:
    outer = [(0, 0), (0.028, 0), (0.040, 0.095)]
    inner = [(0, 0.0015), (0.0267, 0.0015), (0.0385, 0.095)]
    mesh, parts = shapes.revolved_shell(outer, inner)
    return Built(
        mesh,
        parts,
        "cup: frustum dia 0.056 -> 0.080 m, height 0.095 m, wall 1.5 mm",
        {"body": ((-0.041, -0.041, 0.02), (0.041, 0.041, 0.09))},
    )


def _power_drill() -> Built:
    motor = shapes.cylinder(0.032, 0.17, "x", (0.0, 0, 0.16), 48)
    chuck = shapes.cylinder(0.018, 0.045, "x", (0.105, 0, 0.16), 32)
    grip = shapes.box((0.045, 0.036, 0.12), (-0.03, 0, 0.09))
    battery = shapes.box((0.11, 0.065, 0.04), (-0.02, 0, 0.02))
    return Built(
        shapes.union([motor, chuck, grip, battery]),
        [motor, chuck, grip, battery],
        "drill: housing dia 0.064 x 0.17 m, grip 0.045 x 0.036 x 0.12 m, battery 0.11 m",
        {"handle": ((-0.053, -0.019, 0.045), (-0.007, 0.019, 0.125))},
    )


def _onion() -> Built:
    bulb = shapes.ellipsoid((0.035, 0.035, 0.032))
    top = trimesh.creation.cone(0.008, 0.016, sections=24, transform=shapes.at(0, 0, 0.029))
    return Built(
        shapes.union([bulb, top]),
        [bulb, top],
        "onion: ellipsoid dia 0.070 x 0.064 m with a 0.016 m neck",
        {"bulb": ((-0.036, -0.036, -0.033), (0.036, 0.036, 0.02))},
    )


def _spoon() -> Built:
    handle = shapes.box((0.135, 0.012, 0.003), (-0.0675, 0, 0))
    bowl = shapes.ellipsoid((0.030, 0.020, 0.006), (0.028, 0, 0))
    return Built(
        shapes.union([handle, bowl]),
        [handle, bowl],
        "spoon: handle 0.135 x 0.012 x 0.003 m, bowl 0.060 x 0.040 x 0.012 m",
        {"handle": shapes.bounds(shapes.box((0.125, 0.012, 0.003), (-0.0725, 0, 0)))},
    )


# ---------------------------------------------------------------- task tools
def _pencil() -> Built:
    body = shapes.cylinder(0.0037, 0.160, "x", (0, 0, 0), 6)
    tip = trimesh.creation.cone(
        0.0037, 0.016, sections=6, transform=shapes.at(0.080, 0, 0) @ shapes.AXIS_ROT["x"]
    )
    return Built(
        shapes.union([body, tip]),
        [body, tip],
        "pencil: hexagonal, across corners 0.0074 m, body 0.16 m + 0.016 m tip",
        {"body": ((-0.08, -0.004, -0.004), (0.07, 0.004, 0.004))},
    )


def _computer_mouse() -> Built:
    shell = shapes.ellipsoid((0.055, 0.031, 0.028), (0, 0, 0.0))
    cut = shapes.box((0.12, 0.07, 0.04), (0, 0, 0.015))
    mesh = trimesh.boolean.intersection([shell, cut], engine="manifold")
    return Built(
        mesh,
        [mesh.convex_hull],
        "mouse: ellipsoid 0.110 x 0.062 m, height 0.033 m, flat base",
        {"top": ((-0.056, -0.032, 0.012), (0.056, 0.032, 0.029))},
    )


def _power_adapter() -> Built:
    case = shapes.box((0.065, 0.045, 0.030))
    prongs = [shapes.box((0.018, 0.0015, 0.0065), (0.0415, s * 0.0063, 0)) for s in (1, -1)]
    return Built(
        shapes.union([case, *prongs]),
        [case, *prongs],
        "adapter: case 0.065 x 0.045 x 0.030 m, two prongs 0.016 m",
        {"case": shapes.bounds(case)},
    )


def _tote_tool() -> Built:
    lx, ly, h, t = 0.36, 0.22, 0.10, 0.005
    blocks = [
        shapes.box((lx, ly, t), (0, 0, t / 2)),
        shapes.box((t, ly, h), ((lx - t) / 2, 0, h / 2)),
        shapes.box((t, ly, h), (-(lx - t) / 2, 0, h / 2)),
        shapes.box((lx - 2 * t, t, h), (0, (ly - t) / 2, h / 2)),
        shapes.box((lx - 2 * t, t, h), (0, -(ly - t) / 2, h / 2)),
        shapes.box((lx - 2 * t, t, h), (0, 0, h / 2)),  # divider under the handle
    ]
    posts = [shapes.box((0.012, 0.03, 0.115), (s * 0.16, 0, 0.1475)) for s in (1, -1)]
    bar = shapes.cylinder(0.0125, 0.31, "x", (0, 0, 0.195), 48)
    return Built(
        shapes.union([*blocks, *posts, bar]),
        [*blocks, *posts, bar],
        "tote: tray 0.36 x 0.22 x 0.10 m, 5 mm walls, divider; handle bar dia 0.025 x 0.30 m "
        "at 0.195 m on two posts",
        {"handle": ((-0.145, -0.013, 0.1815), (0.145, 0.013, 0.2085))},
    )


def _plate() -> Built:
    # underside (foot disc r 0.06 m, then the well rising to the rim) and the top surface,
    # 4-4.5 mm ceramic wall; 12 wedges per wall segment keep the convex parts few (pybullet)
    outer = [(0, 0), (0.060, 0), (0.105, 0.010), (0.130, 0.015)]
    inner = [(0, 0.004), (0.0585, 0.004), (0.1035, 0.0143), (0.130, 0.019)]
    mesh, parts = shapes.revolved_shell(outer, inner, part_sections=12)
    return Built(
        mesh,
        parts,
        "dinner plate: dia 0.26 m, height 0.019 m, flat foot dia 0.12 m, wall 4 mm",
        {"rim": ((-0.131, -0.131, 0.012), (0.131, 0.131, 0.020))},
    )


# ---------------------------------------------------------------- robustness primitives
def _sphere() -> Built:
    m = trimesh.creation.icosphere(subdivisions=4, radius=0.04)
    return Built(m, [m], "sphere r 0.04 m", {"all": shapes.bounds(m)})


def _box_primitive() -> Built:
    m = shapes.box((0.08, 0.06, 0.04))
    return Built(m, [m], "box 0.08 x 0.06 x 0.04 m", {"all": shapes.bounds(m)})


def _cylinder_primitive() -> Built:
    m = shapes.cylinder(0.03, 0.10, sections=128)
    return Built(m, [m], "cylinder r 0.03 m, height 0.10 m", {"all": shapes.bounds(m)})


def _torus() -> Built:
    m = trimesh.creation.torus(0.05, 0.015, major_sections=128, minor_sections=48)
    line = shapes.arc(0.05, 0, 2 * np.pi, 33, plane="xy")
    parts = [shapes.hull(np.vstack([_ring(p) for p in line[i : i + 2]])) for i in range(32)]
    return Built(m, parts, "torus R 0.05 m, r 0.015 m", {"all": shapes.bounds(m)})


def _ring(p, r=0.015, n=16):
    radial = p / np.linalg.norm(p)
    theta = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return p + r * (np.cos(theta)[:, None] * radial + np.sin(theta)[:, None] * (0, 0, 1))


def _cone() -> Built:
    m = trimesh.creation.cone(0.04, 0.10, sections=128)
    return Built(m, [m], "cone r 0.04 m, height 0.10 m (base at z = 0)", {"all": shapes.bounds(m)})


#: Builders by object name (design frame).
BUILDERS: dict[str, Callable[[], Built]] = {
    "banana": _banana,
    "beer_bottle": _beer_bottle,
    "square_bowl": _square_bowl,
    "bucket": _bucket,
    "clothes_iron": _clothes_iron,
    "headphones": _headphones,
    "hair_brush": _hair_brush,
    "hammer": _hammer,
    "kitchen_knife": _kitchen_knife,
    "mug": _mug,
    "dust_pan": _dust_pan,
    "frying_pan": _frying_pan,
    "screwdriver": _screwdriver,
    "telephone_handset": _telephone_handset,
    "light_bulb": _light_bulb,
    "cup": _cup,
    "power_drill": _power_drill,
    "onion": _onion,
    "spoon": _spoon,
    "pencil": _pencil,
    "computer_mouse": _computer_mouse,
    "power_adapter": _power_adapter,
    "tote_tool": _tote_tool,
    "plate": _plate,
    "sphere": _sphere,
    "box": _box_primitive,
    "cylinder": _cylinder_primitive,
    "torus": _torus,
    "cone": _cone,
}


def category(name: str) -> str:
    """``table4``, ``task_tool`` or ``primitive``."""
    if name in TABLE4:
        return "table4"
    return "task_tool" if name in TASK_TOOLS else "primitive"


def build_object(name: str) -> ObjectModel:
    """Build the library object ``name`` (see :data:`BUILDERS`) as an :class:`ObjectModel`."""
    if name not in BUILDERS:
        raise KeyError(f"object {name!r} is not in the library; known: {', '.join(BUILDERS)}")
    built = BUILDERS[name]()
    if name in YCB_MASSES:
        ycb_name, mass = YCB_MASSES[name]
        kwargs = {"mass": mass, "mass_source": f"{YCB_CITATION}: {ycb_name} {mass} kg"}
    else:
        density, why = DENSITIES[name]
        kwargs = {"density": density, "mass_source": f"density {density:g} kg/m^3 x volume: {why}"}
    model = make_object_model(
        name,
        built.mesh,
        source="procedural",
        parts=built.parts,
        description=built.description,
        regions=dict(built.regions),
        **kwargs,
    )
    return model


@cache
def get_object(name: str) -> ObjectModel:
    """The library object ``name``, built once per process (treat it as read-only)."""
    return build_object(name)
