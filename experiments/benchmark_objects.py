"""Benchmark on the user's own objects (issue #15): import, then plan every hand on every mesh.

    taskgrasp run benchmark_objects [full=true] [objects_dir=PATH] [decompose=METHOD]
    taskgrasp run benchmark_objects single_part=true decompose=coacd   # decomposition vs hull

For each mesh file of ``objects_dir`` (default: the shared OCRTOC scans beside the checkout;
when that folder is absent, library objects exported to OBJ files, labelled
``library_export``): the import time (and with ``decompose`` the import time with that convex
decomposition against a ``baseline`` import, by default the convex hull; ``single_part``
first merges each file's parts into one surface, as a visual scan would come, so that the
decomposition applies; parts_volume_ratio = the collision parts' volume over the surface's),
automatic thumb labels over the surface, then for every plan spec (hand, grasp type, planner)
whether a force-closure grasp was found, its epsilon, the evaluations and the seconds.
Masses: the published YCB masses of ``masses`` where listed, else the importer's default
density. One table (CSV and Markdown artifacts, printed), metrics per spec.
Timings are wall times on a shared machine. SIMULATED grasps (the scans are imported data).
"""

from __future__ import annotations

import hydra
import pandas as pd
from omegaconf import DictConfig, OmegaConf
from tabulate import tabulate

from experiments._objects import import_row, object_files, plan_spec, single_part_file
from experiments._tracking import tracked_run
from taskgrasp.models.objects.model import ObjectModelError
from taskgrasp.planning import PlanningInputError

#: Columns of the printed table (the CSV has every column).
SHOWN = ["object", "source", "mass_kg", "parts", "parts_volume_ratio", "import_s", "decompose",
         "decompose_parts", "decompose_volume_ratio", "import_decompose_s", "hand",
         "grasp_type", "planner", "success", "epsilon", "evaluations", "seconds",
         "status"]  # fmt: skip


def benchmark_rows(cfg: DictConfig, workdir: str) -> tuple[list[dict], str]:
    """One row per (object, plan spec); the objects' source (``scan`` or ``library_export``)."""
    names = None if cfg.full or cfg.objects is None else list(cfg.objects)
    files, source = object_files(cfg.objects_dir, names, cfg.fallback_objects, workdir)
    if cfg.single_part:
        files = [(name, single_part_file(path, workdir)) for name, path in files]
    specs = OmegaConf.to_container(cfg.full_specs if cfg.full else cfg.specs)
    masses = OmegaConf.to_container(cfg.masses)
    rows = []
    for name, path in files:
        try:
            obj_row, model, labels = import_row(name, path, source, masses=masses,
                                                decompose=cfg.decompose, labels_n=cfg.labels,
                                                seed=cfg.seed, baseline=cfg.baseline)  # fmt: skip
        except (ObjectModelError, PlanningInputError) as err:  # a row, not the end of the run
            rows.append({"object": name, "file": str(path), "source": source, "hand": "-",
                         "grasp_type": "-", "planner": "-",
                         "status": f"not imported: {err}"})  # fmt: skip
            print(f"{name}: {rows[-1]['status']}", flush=True)
            continue
        for spec in specs:
            row, _ = plan_spec(model, spec, labels, max_labels=cfg.max_labels, seed=cfg.seed,
                               top_n=cfg.top_n, task=cfg.task)  # fmt: skip
            rows.append({**obj_row, **row})
            print(f"{name} / {row['hand']} {row['grasp_type']}: {row['status']}, success "
                  f"{row['success']}, {row['evaluations']} evaluations, "
                  f"{row['seconds']:.1f} s", flush=True)  # fmt: skip
    return rows, source


def spec_metrics(table: pd.DataFrame) -> dict[str, float]:
    """Per planned spec: success rate, mean evaluations, mean and max seconds."""
    out = {}
    planned = table[table["status"] == "ok"]
    for (hand, gtype), g in planned.groupby(["hand", "grasp_type"], sort=False):
        key = f"{hand}_{gtype}"
        out[f"success_rate_{key}"] = float(g["success"].astype(float).mean())
        out[f"evaluations_mean_{key}"] = float(g["evaluations"].mean())
        out[f"seconds_mean_{key}"] = float(g["seconds"].mean())
        out[f"seconds_max_{key}"] = float(g["seconds"].max())
    out["objects"] = float(table["object"].nunique())
    out["import_s_mean"] = float(table.drop_duplicates("object")["import_s"].mean())
    imported = table["status"].str.startswith("not imported")
    out["objects_not_imported"] = float(table.loc[imported, "object"].nunique())
    out["plans_not_available"] = float(((table["status"] != "ok") & ~imported).sum())
    return out


@hydra.main(config_path="../conf", config_name="experiment/benchmark_objects", version_base="1.3")
def main(cfg: DictConfig) -> None:
    from hydra.core.hydra_config import HydraConfig

    with tracked_run(cfg) as run:
        rows, source = benchmark_rows(cfg, HydraConfig.get().runtime.output_dir)
        run.label_source("simulated")
        run.label_source("imported" if source == "scan" else "synthetic")
        table = pd.DataFrame(rows)
        run.log_table(table, "benchmark_objects")
        shown = table.reindex(columns=SHOWN)
        run.log_table(shown, "benchmark_objects_short")  # the report's table
        run.log_text(tabulate(shown, headers="keys", floatfmt=".3g", showindex=False,
                              tablefmt="github"), "tables/benchmark_objects.md")  # fmt: skip
        metrics = spec_metrics(table)
        run.log_metrics(metrics)
        with pd.option_context("display.width", 250, "display.max_columns", 30):
            print(shown.drop(columns="status").to_string(index=False, float_format="%.3g"))
        for _, r in table[table["status"] != "ok"].drop_duplicates("status").iterrows():
            print(f"{r['object']} / {r['hand']} / {r['planner']}: {r['status']}")
        label = "scans" if source == "scan" else "library objects exported to OBJ (not scans)"
        print(f"{int(metrics['objects'])} {label}; SIMULATED grasps; wall times on a shared "
              "machine")  # fmt: skip


if __name__ == "__main__":
    main()
