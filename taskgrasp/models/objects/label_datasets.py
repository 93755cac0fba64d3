"""Thumb labels as datasets: the ``thumb_placements`` table, and a labels version per object.

The library's labels are one recipe-built dataset (``thumb_placements``, one generator over
every object). A new object's labels (automatic, transferred, or from region specs) are
published on their own as ``thumb_placements_<object>`` (same schema and kind), at the next
free version ``1.0.N`` of that name, never overwriting one; the provenance says how they were
made (``config["method"]`` and its parameters: a transfer's source object and registration
residual).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pyarrow as pa

from taskgrasp import paths
from taskgrasp.data.manifest import Manifest, Provenance
from taskgrasp.data.refs import Version, check_name
from taskgrasp.data.schemas import THUMB_PLACEMENTS

from .label_transfer import LabelTransfer
from .labels import ThumbLabels

__all__ = [
    "LABEL_METHODS",
    "labels_dataset_name",
    "labels_table",
    "next_labels_version",
    "publish_labels",
    "transfer_config",
    "vectors",
]

#: How a published label set was made: ``config["method"]``.
LABEL_METHODS = ("auto", "transfer", "regions")


def vectors(rows, width: int) -> pa.FixedSizeListArray:
    """An Arrow ``fixed_size_list<float64>[width]`` column from (n, width) numbers."""
    flat = np.asarray(rows, dtype=np.float64).reshape(-1)
    return pa.FixedSizeListArray.from_arrays(pa.array(flat, pa.float64()), width)


def labels_table(labels: Sequence[ThumbLabels]) -> pa.Table:
    """Rows of the ``thumb_placements`` schema: each object's labels, ``label_id`` 0, 1, ...

    Parameters
    ----------
    labels : sequence of ThumbLabels
        One entry per object, in row order.

    Returns
    -------
    pyarrow.Table
        Schema :data:`taskgrasp.data.schemas.THUMB_PLACEMENTS`.
    """
    objects, ids, axes, regions, sources = [], [], [], [], []
    pos, nor, dirs = [np.zeros((0, 3))], [np.zeros((0, 3))], [np.zeros((0, 3))]
    for lab in labels:
        objects += [lab.object] * len(lab)
        ids += list(range(len(lab)))
        pos.append(np.reshape(lab.positions, (-1, 3)))
        nor.append(np.reshape(lab.normals, (-1, 3)))
        dirs.append(np.reshape(lab.directions, (-1, 3)))
        axes += [str(a) for a in lab.axes]
        regions += [str(r) for r in lab.regions]
        sources += [str(s) for s in lab.sources]
    columns = {
        "object": pa.array(objects, pa.string()),
        "label_id": pa.array(ids, pa.int32()),
        "position": vectors(np.vstack(pos), 3),
        "normal": vectors(np.vstack(nor), 3),
        "direction": vectors(np.vstack(dirs), 3),
        "axis": pa.array(axes, pa.string()),
        "region": pa.array(regions, pa.string()),
        "source": pa.array(sources, pa.string()),
    }
    return pa.Table.from_pydict(columns, schema=THUMB_PLACEMENTS)


def labels_dataset_name(object_name: str) -> str:
    """``thumb_placements_<object>``; a ValueError when that is not a valid dataset name."""
    name = f"thumb_placements_{object_name}"
    try:
        return check_name(name)
    except ValueError:
        raise ValueError(
            f"object name {object_name!r} cannot name a labels dataset ({name!r}); expected "
            "lower-case letters, digits and underscores. Import the object with such a name"
        ) from None


def next_labels_version(store, name: str) -> Version:
    """The next free ``1.0.N`` of dataset ``name`` in ``store`` (``1.0.0`` when it has none)."""
    used = [v for v in store.versions(name) if (v.major, v.minor) == (1, 0)]
    patch = max((v.patch for v in used), default=-1) + 1
    return Version.parse(f"1.0.{patch}")


def transfer_config(transfer: LabelTransfer) -> dict:
    """Provenance config of transferred labels: source object, residual, scale, rejections."""
    reg = transfer.registration
    return {
        "source_object": transfer.source,
        "registration_rms_m": float(reg.rms),
        "inlier_fraction": float(reg.inlier_fraction),
        "scale": float(reg.scale),
        "scaling": reg.scaling,
        "scales": [float(v) for v in reg.scales],
        "T_target_source": np.asarray(reg.T_target_source).round(12).tolist(),
        "tol_m": float(transfer.tol),
        "n_source": int(transfer.n_source),
        "n_rejected_distance": int(transfer.n_rejected_distance),
        "n_rejected_direction": int(transfer.n_rejected_direction),
    }


def _card(labels: ThumbLabels, name: str, version: Version, method: str, config: dict) -> str:
    how = {
        "auto": "automatic labels over the surface the thumb pad can touch "
        "(`taskgrasp.models.objects.auto_labels`)",
        "transfer": f"labels transferred from `{config.get('source_object', '?')}` by shape "
        "registration (`taskgrasp.models.objects.label_transfer`)",
        "regions": "labels sampled in region boxes (`taskgrasp.models.objects.labels`)",
    }[method]
    regions = ", ".join(sorted(set(map(str, labels.regions)))) or "none"
    return (
        f"# {name}: thumb labels of `{labels.object}` (SYNTHETIC)\n\n"
        f"> Made by taskgrasp, not painted by people: {how}.\n\n"
        f"| | |\n|---|---|\n| Version | {version} |\n| Kind (schema) | `thumb_placements` |\n"
        f"| Labels | {len(labels)} (regions: {regions}) |\n| Method | `{method}` |\n\n"
        "Columns as in `datasets/thumb_placements/README.md`: object frame (COM origin, "
        "principal axes), metres, outward unit normals, directions along object axes with "
        "`|direction . normal| <= 0.5`. The provenance config records the method's parameters.\n"
    )


def publish_labels(
    store,
    labels: ThumbLabels,
    *,
    method: str,
    config: dict,
    seed: int | None = None,
    code_commit: str | None = None,
) -> Manifest:
    """Publish one object's labels as the next version of ``thumb_placements_<object>``.

    Parameters
    ----------
    store : taskgrasp.data.store.DatasetStore
    labels : ThumbLabels
    method : {"auto", "transfer", "regions"}
    config : dict
        The method's parameters (JSON-serialisable), e.g. :func:`transfer_config`; stored in
        the provenance with ``method`` added.
    seed : int, optional
        Seed of the generator the labels were drawn from.
    code_commit : str, optional
        Default :func:`taskgrasp.paths.code_commit`.

    Returns
    -------
    Manifest
        Of the new version (``1.0.N``, the next free one; existing versions are untouched).

    Raises
    ------
    ValueError
        No labels, an unknown method, or an object name that cannot name a dataset.
    """
    if method not in LABEL_METHODS:
        raise ValueError(f"publish_labels: method {method!r}; expected one of {LABEL_METHODS}")
    if len(labels) == 0:
        raise ValueError(
            f"publish_labels: no labels for {labels.object}; expected at least one (for a "
            "transfer that rejected every label, use labels=auto or another source)"
        )
    name = labels_dataset_name(labels.object)
    version = next_labels_version(store, name)
    full = {"method": method, **config}
    provenance = Provenance(
        generator=f"{method}_labels",
        source="synthetic",
        config=full,
        seed=seed,
        code_commit=code_commit or paths.code_commit(),
        licence="MIT",
    )
    return store.write(
        name,
        version,
        labels_table([labels]),
        kind="thumb_placements",
        provenance=provenance,
        card=_card(labels, name, version, method, full),
    )
