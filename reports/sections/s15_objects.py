"""Report section of issue 15 (your own objects): the benchmark on imported meshes."""

from __future__ import annotations

from reports.sections import Section

SECTIONS: tuple[Section, ...] = (
    Section(
        experiment="benchmark_objects",
        title="Benchmark: planning on imported meshes (the shared OCRTOC scans)",
        text=(
            "SIMULATED grasps on imported meshes. Each mesh file is imported (the time is "
            "import_s; with a decomposition method, import_decompose_s is the import with the "
            "convex decomposition), given automatic SYNTHETIC thumb labels (auto_labels: "
            "where the thumb pad can touch, evenly spread; not a person's labels), and planned "
            "for each hand and grasp type through plan(): the thumb-constrained coarse-to-fine "
            "planner on max_labels of them (it widens before giving up), the parallel jaw's "
            "antipodal planner, for the config's task (a wrench specification, SPECIFIED: "
            "the tool's weight over tilts up to 45 degrees by default), ranked by coverage. "
            "success = a force-closure grasp was found; epsilon = the best one's L1 epsilon "
            "(mu 0.9, 8 edges); evaluations = candidates evaluated; seconds = wall time of the "
            "plan. The default run is a small subset (3 scans, Barrett power and precision); "
            "`taskgrasp run benchmark_objects full=true` plans every scan with the Barrett and "
            "Shadow hands (power, precision) and the parallel jaw (a row 'not planned' says "
            "why the planner refused). Masses: the published YCB masses (MODELS.md) where the "
            "scan is a YCB object, else 1000 kg/m^3 x volume (mass_source). The scans are "
            "OCRTOC collision meshes (V-HACD parts, MIT); where they are absent the run uses "
            "library objects exported to OBJ (source library_export: procedural, not scans). "
            "Goal of issue 15: a force-closure grasp on every object for the Barrett and the "
            "Shadow (power and precision), under a minute per object and hand on 2 cores. "
            "Timings come from a shared machine and are noisy."
        ),
        tables=(
            (
                "tables/benchmark_objects_short.csv",
                "Per object and plan (simulated grasps; file, digest and mass source in the "
                "run's tables/benchmark_objects.csv)",
            ),
        ),
        metrics=(
            ("objects", "objects"),
            ("import_s_mean", "import time per object, s (mean)"),
            ("success_rate_barrett_power", "Barrett power: share of objects planned"),
            ("success_rate_barrett_precision", "Barrett precision: share of objects planned"),
            ("success_rate_shadow_power", "Shadow power: share of objects planned"),
            ("success_rate_shadow_precision", "Shadow precision: share of objects planned"),
            ("success_rate_parallel_jaw_precision", "Parallel jaw: share of objects planned"),
            ("seconds_max_barrett_power", "Barrett power: slowest plan, s"),
            ("seconds_max_barrett_precision", "Barrett precision: slowest plan, s"),
            ("seconds_max_shadow_power", "Shadow power: slowest plan, s"),
            ("seconds_max_shadow_precision", "Shadow precision: slowest plan, s"),
            ("seconds_max_parallel_jaw_precision", "Parallel jaw: slowest plan, s"),
        ),
    ),
)
