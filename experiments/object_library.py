"""The object library and its thumb-placement labels: Table 4-style table, gallery, labels.

taskgrasp run object_library [figures.label_objects=[tote_tool,mug]]

Needs the datasets: taskgrasp datasets build object_set; taskgrasp datasets build
thumb_placements.
"""

from __future__ import annotations

import hydra
import pandas as pd
from omegaconf import DictConfig

from experiments._tracking import tracked_run
from taskgrasp import paths
from taskgrasp.data.store import DatasetStore
from taskgrasp.models.objects import OBJECTS, get_object
from taskgrasp.models.objects.library import TABLE4_NUMBERS
from taskgrasp.viz.objects import object_table, plot_library_gallery, plot_object_labels

#: Published numbers of the dissertation (section 6.3.2 and Table 4).
DISSERTATION = {
    "tote_handle_labels": 161,
    "tote_model_faces": 5666,
    "table4_rows": 20,
    "table4_distinct_objects": 19,  # "Bucket" is listed twice (no. 4 and no. 15)
}


def label_counts(labels: pd.DataFrame) -> pd.DataFrame:
    """Labels per object and direction axis (plus regions and the demonstrated pose)."""
    labelled = labels[labels["source"] == "labelled"]
    counts = labelled.groupby(["object", "axis"]).size().unstack(fill_value=0)
    counts = counts.reindex(columns=["+x", "+y", "+z"], fill_value=0)
    counts.columns = [f"thumb_along_{c[1]}" for c in counts.columns]
    counts["labels"] = counts.sum(axis=1)
    counts["regions"] = labelled.groupby("object")["region"].agg(
        lambda r: ", ".join(sorted(set(r)))
    )
    counts["demonstrated_poses"] = (
        labels[labels["source"] == "demonstrated"].groupby("object").size()
    )
    counts.index.name = "object"
    return counts.reindex([n for n in OBJECTS if n in counts.index])


@hydra.main(config_path="../conf", config_name="experiment/object_library", version_base="1.3")
def main(cfg: DictConfig) -> None:
    with tracked_run(cfg) as run:
        store = DatasetStore(paths.datasets_root())
        objects_manifest = run.use_dataset(store, cfg.dataset)
        labels_manifest = run.use_dataset(store, cfg.labels_dataset)
        objects = store.load(objects_manifest.ref).to_pandas()
        labels = store.load(labels_manifest.ref).to_pandas()

        table = object_table(objects)
        table.insert(
            0,
            "table4_no",
            [" & ".join(map(str, TABLE4_NUMBERS.get(n, ()))) or "-" for n in table.index],
        )
        run.log_table(table, "object_set")
        counts = label_counts(labels)
        run.log_table(counts, "thumb_label_counts")

        tote = get_object("tote_tool")
        handle = int(((labels["object"] == "tote_tool") & (labels["region"] == "handle")).sum())
        ours = {
            "tote_handle_labels": handle,
            "tote_model_faces": len(tote.mesh.faces),
            "table4_rows": sum(len(TABLE4_NUMBERS.get(n, ())) for n in table.index),
            "table4_distinct_objects": sum(n in TABLE4_NUMBERS for n in table.index),
        }
        compare = pd.DataFrame(
            {"dissertation": DISSERTATION, "taskgrasp (synthetic)": ours}
        ).rename_axis("quantity")
        run.log_table(compare, "dissertation_comparison")
        run.log_metrics(
            {
                "objects": len(objects),
                "labels": int((labels["source"] == "labelled").sum()),
                "tote_handle_labels": handle,
                "total_mass_kg": float(objects["mass"].sum()),
            }
        )
        run.log_figure(plot_library_gallery([get_object(n) for n in objects["name"]]), "gallery")
        for name in cfg.figures.label_objects:
            figure = plot_object_labels(
                get_object(name), labels, source_label=labels_manifest.provenance.source
            )
            run.log_figure(figure, f"labels_{name}")
        with pd.option_context("display.width", 160):
            print(table.drop(columns=["mass_source"]).to_string(float_format="%.3g"))
            print(counts.to_string())
            print(compare.to_string())
        print(
            f"{objects_manifest.ref}, {labels_manifest.ref} "
            f"({labels_manifest.provenance.source}): logged to run {run.run_id}"
        )


if __name__ == "__main__":
    main()
