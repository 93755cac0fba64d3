"""Plan over a folder of meshes: one Hydra job and one MLflow child run per mesh file.

    taskgrasp run plan_objects --multirun objects_dir=path/to/meshes hand=barrett
    taskgrasp run plan_objects objects_dir=path/to/meshes     # one run, every file in a loop

Each object: import (timed), automatic thumb labels over its surface, plan (``hand``,
``grasp_type``, ``planner``), the top grasps published as ``grasps@1.1.N`` (``save``) and
exported as JSON with the wrist pose in the object and the mesh file's frame (artifact
``grasps/<object>.json``). A child run logs the params ``file``, ``digest``, ``hand``,
``grasp_type`` and the metrics ``success`` (a force-closure grasp found), ``epsilon``,
``evaluations``, ``seconds``, ``import_s``; the sweep's parent run gets the summary table of
its children (``tables/sweep_summary.csv`` and ``.md``, printed). SIMULATED grasps.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import hydra
import mlflow
import pandas as pd
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from experiments._objects import import_row, plan_spec, project_path, register_resolvers
from experiments._tracking import tracked_run
from taskgrasp import paths
from taskgrasp.data.store import DatasetStore
from taskgrasp.planning import PlanningInputError
from taskgrasp.planning.batch import mesh_files
from taskgrasp.planning.dataset import save_grasps
from taskgrasp.planning.export import export_grasps

register_resolvers()


def _files(cfg) -> list[Path]:
    names = None if cfg.object is None else [str(cfg.object)]
    return mesh_files(project_path(cfg.objects_dir), names)


def plan_file(cfg, path: Path, run, store) -> dict:
    """Import, label, plan and (with ``save``) publish + export one mesh; its summary row."""
    masses = OmegaConf.to_container(cfg.masses)
    obj_row, model, labels = import_row(path.stem, path, "scan", masses=masses,
                                        decompose=cfg.decompose, labels_n=cfg.labels,
                                        seed=cfg.seed, density=cfg.density)  # fmt: skip
    spec = {"hand": cfg.hand, "grasp_type": cfg.grasp_type, "planner": cfg.planner}
    row, result = plan_spec(model, spec, labels, max_labels=cfg.max_labels, seed=cfg.seed,
                            top_n=cfg.top_n, task=cfg.task)  # fmt: skip
    row = {**obj_row, **row, "grasps": None}
    if result is not None and result.grasps and cfg.save:
        manifest = save_grasps(store, result, obj=model)
        doc = export_grasps(store, manifest.ref)
        run.log_text(json.dumps(doc, indent=1, allow_nan=False), f"grasps/{path.stem}.json")
        row["grasps"] = manifest.ref
    return row


def _log_single(row: dict, run) -> None:
    """The params and metrics of one object's child run."""
    mlflow.log_params({"file": row["file"], "digest": row["digest"], "type": row["grasp_type"],
                       "status": row["status"][:500]})  # fmt: skip
    metrics = {k: float(row[k]) for k in ("success", "epsilon", "evaluations", "seconds",
                                          "import_s", "force_closure_grasps")}  # fmt: skip
    run.log_metrics({k: v for k, v in metrics.items() if not math.isnan(v)})
    if row["grasps"]:
        mlflow.set_tag("taskgrasp.grasps", row["grasps"])


@hydra.main(config_path="../conf", config_name="experiment/plan_objects", version_base="1.3")
def main(cfg: DictConfig) -> None:
    try:
        files = _files(cfg)
    except PlanningInputError as err:
        sys.exit(f"taskgrasp: error: {err}")
    store = DatasetStore(paths.datasets_root())
    with tracked_run(cfg) as run:
        run.label_source("simulated")
        run.label_source("imported")
        rows = [plan_file(cfg, path, run, store) for path in files]
        if len(rows) == 1:
            _log_single(rows[0], run)
        table = pd.DataFrame(rows)
        run.log_table(table, "plan_objects")
        shown = ["object", "hand", "grasp_type", "success", "epsilon", "evaluations", "seconds",
                 "grasps"]  # fmt: skip
        print(table[shown].to_string(index=False, float_format="%.3g"))
        if HydraConfig.get().mode.name != "MULTIRUN":
            run.log_metrics({"success_rate": float(table["success"].astype(float).mean())})


if __name__ == "__main__":
    main()
