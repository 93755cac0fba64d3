"""Benchmark of the dataset store against a bare pyarrow read of the same Parquet files.

    taskgrasp run benchmark_datasets [benchmark.repeats=7]

Prints and logs: the glove dataset's build time (generate + write), load-with-verification
throughput in MB/s, and the ratio of that load to ``pyarrow.parquet.read_table`` on the same
files (goal: under 1.5x). Builds go to temporary stores; the project's store is not touched.
"""

from __future__ import annotations

import statistics
import tempfile
import time

import hydra
import pandas as pd
import pyarrow.parquet as pq
from omegaconf import DictConfig, OmegaConf

from experiments._tracking import tracked_run
from taskgrasp.catalog import check_recipe, generate_table
from taskgrasp.data.recipes import DatasetRecipe, recipe_provenance
from taskgrasp.data.store import DatasetStore


def _median_seconds(function, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


@hydra.main(config_path="../conf", config_name="experiment/benchmark_datasets", version_base="1.3")
def main(cfg: DictConfig) -> None:
    recipe_cfg = OmegaConf.to_container(cfg.dataset, resolve=True)
    recipe_cfg["card"] = None
    recipe = check_recipe(DatasetRecipe.from_dict(recipe_cfg))
    bench = cfg.benchmark
    with tracked_run(cfg) as run, tempfile.TemporaryDirectory() as tmp:
        generate_s, write_s = [], []
        for index in range(bench.builds):
            start = time.perf_counter()
            table = generate_table(recipe)
            generate_s.append(time.perf_counter() - start)
            store = DatasetStore(f"{tmp}/build-{index}")
            start = time.perf_counter()
            manifest = store.write(
                recipe.name,
                recipe.version,
                table,
                kind=recipe.kind,
                provenance=recipe_provenance(recipe),
                rows_per_file=bench.rows_per_file,
            )
            write_s.append(time.perf_counter() - start)
        root = store.version_path(manifest.name, manifest.version_obj)
        files = [f"{root}/{entry.path}" for entry in manifest.data_files]
        megabytes = manifest.data_bytes / 1e6

        def bare():
            for path in files:
                pq.read_table(path)

        readers = {
            "pyarrow.parquet.read_table (peer)": bare,
            "taskgrasp load, verify=False": lambda: store.load(manifest.ref, verify=False),
            "taskgrasp load, verify=True": lambda: store.load(manifest.ref, verify=True),
            "taskgrasp verify (all files + card)": lambda: store.verify(manifest.ref),
        }
        for reader in readers.values():  # warm the page cache and the readers
            reader()
        seconds = {name: _median_seconds(reader, bench.repeats) for name, reader in readers.items()}
        peer = seconds["pyarrow.parquet.read_table (peer)"]
        rows = [
            {"reader": name, "median_s": s, "MB_per_s": megabytes / s, "ratio_to_peer": s / peer}
            for name, s in seconds.items()
        ]
        table_frame = pd.DataFrame(rows)
        build = pd.DataFrame(
            [
                {"step": "generate", "median_s": statistics.median(generate_s)},
                {"step": "write + publish", "median_s": statistics.median(write_s)},
            ]
        )
        ratio = seconds["taskgrasp load, verify=True"] / peer
        run.log_metrics(
            {
                "build_generate_s": statistics.median(generate_s),
                "build_write_s": statistics.median(write_s),
                "data_mb": megabytes,
                "rows": manifest.num_rows,
                "load_verify_mb_per_s": megabytes / seconds["taskgrasp load, verify=True"],
                "bare_read_mb_per_s": megabytes / peer,
                "verify_over_bare_ratio": ratio,
            }
        )
        run.log_table(table_frame, "load_throughput")
        run.log_table(build, "build_time")
        print(f"{manifest.ref}: {manifest.num_rows} rows, {megabytes:.2f} MB in {len(files)} files")
        print(build.to_string(index=False, float_format="%.3f"))
        print(table_frame.to_string(index=False, float_format="%.3f"))
        verdict = "meets" if ratio < 1.5 else "MISSES"
        print(f"load with verification / bare read = {ratio:.2f}x ({verdict} the 1.5x goal)")


if __name__ == "__main__":
    main()
