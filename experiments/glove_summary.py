"""Summary of the glove-trajectory dataset: a counts table and sensor trajectories per type.

taskgrasp run glove_summary [dataset.version=1.0.0] [summary.max_per_type=4]
"""

from __future__ import annotations

import hydra
from omegaconf import DictConfig

from experiments._tracking import tracked_run
from taskgrasp import paths
from taskgrasp.data.store import DatasetStore
from taskgrasp.viz.glove import plot_trajectories_by_grasp_type, summarise_glove_table


@hydra.main(config_path="../conf", config_name="experiment/glove_summary", version_base="1.3")
def main(cfg: DictConfig) -> None:
    with tracked_run(cfg) as run:
        store = DatasetStore(paths.datasets_root())
        manifest = run.use_dataset(store, cfg.dataset)
        table = store.load(manifest.ref)
        summary = summarise_glove_table(table)
        run.log_table(summary, "glove_summary")
        run.log_metrics(
            {
                "frames": table.num_rows,
                "trajectories": int(summary["n_trajectories"].sum()),
                "grasp_types": len(summary),
            }
        )
        figure = plot_trajectories_by_grasp_type(
            table,
            sensors=tuple(cfg.summary.sensors),
            max_per_type=cfg.summary.max_per_type,
            source_label=manifest.provenance.source,
        )
        run.log_figure(figure, "glove_trajectories_by_grasp_type")
        print(summary.reset_index().to_string(index=False, float_format="%.2f"))
        print(f"{manifest.ref} ({manifest.provenance.source}): logged to run {run.run_id}")


if __name__ == "__main__":
    main()
