"""What the report shows: one section per experiment, naming the artifacts it reads.

A section reads the newest finished run of its experiment (a sweep's parent runs are skipped)
and shows the tables, figures and metrics that run logged. Nothing is computed here.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Section:
    """One report section.

    Parameters
    ----------
    experiment : str
        MLflow experiment name (= ``experiments/<name>.py``).
    title : str
        Section heading.
    text : str
        What the section shows and how to read it.
    tables : tuple of (artifact path, caption)
        CSV artifacts, e.g. ``("tables/glove_summary.csv", "...")``.
    figures : tuple of (artifact path, caption)
        PNG artifacts.
    metrics : tuple of (metric key, label)
        Scalar metrics shown in a small table.
    """

    experiment: str
    title: str
    text: str
    tables: tuple[tuple[str, str], ...] = ()
    figures: tuple[tuple[str, str], ...] = ()
    metrics: tuple[tuple[str, str], ...] = field(default=())


SECTIONS: tuple[Section, ...] = (
    Section(
        experiment="glove_summary",
        title="Glove grasp trajectories (dataset summary)",
        text=(
            "Data-glove trajectories from open hand to grasp, 14 sensors of a 5DT Data Glove "
            "14 Ultra (0 open .. 1 closed), 100 Hz, for the dissertation's 12 grasp types "
            "(section 6.4.1, Fig. 41). The built-in version is produced by taskgrasp's "
            "synthetic hand-motion model: it is not the dissertation's recording."
        ),
        tables=(("tables/glove_summary.csv", "Trajectories per grasp type"),),
        figures=(
            (
                "figures/glove_trajectories_by_grasp_type.png",
                "Selected sensor trajectories per grasp type",
            ),
        ),
        metrics=(("frames", "frames"), ("trajectories", "trajectories")),
    ),
    Section(
        experiment="benchmark_datasets",
        title="Benchmark: dataset store",
        text=(
            "Build time of the glove dataset, and load throughput with full sha256 "
            "verification against a bare pyarrow.parquet.read_table of the same files, run "
            "side by side (goal: verification costs under 1.5x a bare read)."
        ),
        tables=(
            ("tables/build_time.csv", "Build time (median over builds)"),
            ("tables/load_throughput.csv", "Load throughput (median over repeats)"),
        ),
        metrics=(
            ("verify_over_bare_ratio", "load with verification / bare read"),
            ("load_verify_mb_per_s", "load with verification, MB/s"),
        ),
    ),
)
