"""The ``taskgrasp`` command: dataset management and experiment runs.

User mistakes (a wrong name, a damaged file, a bad option) end in one line on stderr that says
what is wrong and how to fix it, and a non-zero exit code; never a traceback.
"""

from __future__ import annotations

import argparse
import signal
import subprocess
import sys
import time
import warnings
from pathlib import Path

import pyarrow as pa
import pyarrow.compute as pc
from tabulate import tabulate

from taskgrasp import paths
from taskgrasp.catalog import build_dataset, load_recipe
from taskgrasp.data.errors import DatasetError, DatasetExistsError, DatasetStoreError
from taskgrasp.data.glove_layout import GLOVE_KINDS, GloveLayout
from taskgrasp.data.manifest import Provenance
from taskgrasp.data.store import DatasetStore
from taskgrasp.models.objects.cli import add_objects_parser
from taskgrasp.planning.cli import add_plan_parser
from taskgrasp.planning.grasps_cli import add_grasps_parser
from taskgrasp.recognition.glove_import import (
    DEFAULT_FILE_GLOB,
    GloveCsvOptions,
    import_glove_csv,
)
from taskgrasp.recognition.screening import screen_channels, screening_lines
from taskgrasp.sim import vhacd as _vhacd  # noqa: F401  (registers decompose="vhacd")
from taskgrasp.survey.cli import add_survey_parser
from taskgrasp.tasks.ft_import import FtCsvOptions, write_ft_dataset

#: Exit codes: 1 = a dataset failed verification or a run failed, 2 = a usage/input error.
EXIT_FAILED, EXIT_USAGE = 1, 2


class UsageError(Exception):
    """A mistake in the command line or a config; the message says how to fix it."""


def _store(args) -> DatasetStore:
    return DatasetStore(args.root)


# -- datasets ------------------------------------------------------------------------------


def cmd_list(args) -> int:
    store = _store(args)
    rows, notes, entries = [], [], store.survey()
    for entry in entries:
        m = entry.manifest
        if entry.state == "ok":
            p = m.provenance
            size = f"{m.data_bytes / 1e6:.2f}"
            rows.append([m.ref, m.kind, p.source, m.num_rows, size, m.digest[:12], p.created_at])
        elif entry.state == "broken":
            rows.append([entry.label, f"BROKEN: {entry.detail}", "", "", "", "", ""])
        else:
            notes.append(f"taskgrasp: warning: {entry.path}: {entry.state}: {entry.detail}")
    for note in notes:
        print(note, file=sys.stderr)
    if any(e.state == "leftover" and not e.owner_alive for e in entries):
        print("taskgrasp: remove leftovers with: taskgrasp datasets clean --yes", file=sys.stderr)
    if not rows:
        recipes = ", ".join(sorted(p.stem for p in (paths.conf_dir() / "dataset").glob("*.yaml")))
        print(
            f"no datasets in {store.uri}; build one with: taskgrasp datasets build NAME "
            f"(recipes: {recipes})"
        )
        return 0
    print(tabulate(rows, headers=["dataset", "kind", "source", "rows", "MB", "digest", "created"]))
    return 0


def cmd_clean(args) -> int:
    store = _store(args)
    done = store.clean(dry_run=not args.yes)
    for entry, action in done:
        print(f"{action}: {entry.path} ({entry.detail})")
    if not done:
        print(f"no leftovers in {store.uri}")
    elif not args.yes and any(action == "would remove" for _, action in done):
        print("dry run: nothing was removed; run again with --yes to remove them")
    return 0


def cmd_show(args) -> int:
    store = _store(args)
    manifest = store.manifest(args.ref)
    p = manifest.provenance
    print(f"{manifest.ref}  (kind {manifest.kind}, format {manifest.format_version})")
    print(
        f"source: {p.source}"
        + ("  -- SYNTHETIC data, not a recording" if p.source == "synthetic" else "")
    )
    print(
        f"rows: {manifest.num_rows}  files: {len(manifest.data_files)}  "
        f"size: {manifest.data_bytes / 1e6:.2f} MB  digest: {manifest.digest}"
    )
    print(
        f"generator: {p.generator}  seed: {p.seed}  commit: {p.code_commit}  "
        f"licence: {p.licence}  created: {p.created_at}"
    )
    if p.config:
        print("config: " + ", ".join(f"{k}={v}" for k, v in sorted(p.config.items())))
    text_columns = [f.name for f in manifest.schema if pa.types.is_string(f.type)]
    table = store.load(manifest.ref, columns=text_columns) if text_columns else None
    rows = []
    for f in manifest.schema:
        distinct = len(pc.unique(table[f.name])) if f.name in text_columns else ""
        rows.append([f.name, str(f.type), "yes" if f.nullable else "no", distinct])
    print(tabulate(rows, headers=["column", "type", "nullable", "distinct values"]))
    if manifest.kind in GLOVE_KINDS:
        _print_glove_layout(GloveLayout.from_schema(manifest.schema))
    return 0


def _print_glove_layout(layout: GloveLayout) -> None:
    """The glove's own channels: what recognition, figures and the report call them."""
    print(
        f"\nlabels: {layout.label_kind}  sensors ({layout.n_sensors}): {', '.join(layout.sensors)}"
    )
    for group, members in layout.groups.items():
        print(f"  group {group}: {', '.join(members)}")
    if layout.imu:
        print(f"IMUs ({len(layout.imu)}, quaternion w x y z each): {', '.join(layout.imu)}")


def cmd_verify(args) -> int:
    store = _store(args)
    try:
        manifest = store.verify(args.ref)
    except DatasetStoreError:
        raise  # the store cannot be read: an input error (exit 2), not a failed check
    except DatasetError as err:
        print(f"taskgrasp: verify FAILED: {err}", file=sys.stderr)
        return EXIT_FAILED
    print(
        f"{manifest.ref}: OK ({len(manifest.data_files)} data files, {manifest.num_rows} rows, "
        f"digest {manifest.digest})"
    )
    return 0


def cmd_build(args) -> int:
    names = [item for item in args.items if "=" not in item]
    overrides = [item for item in args.items if "=" in item]
    if not names:
        raise UsageError("name the recipe to build, e.g. taskgrasp datasets build twc")
    if len(names) > 1 and (overrides or args.version):
        raise UsageError(
            f"--version and KEY=VALUE overrides apply to one recipe; build {', '.join(names)} "
            "one at a time to change them"
        )
    store = _store(args)
    for name in names:  # one process: twc and tms share one simulation (same seed and params)
        _build_one(store, load_recipe(name, args.version, overrides), args.exist_ok)
    return 0


def _build_one(store: DatasetStore, recipe, exist_ok: bool) -> None:
    ref = f"{recipe.name}@{recipe.version}"
    exists = recipe.version in {str(v) for v in store.versions(recipe.name)}
    if exists and exist_ok:
        manifest = store.verify(ref)
        p = manifest.provenance
        same = (p.generator, p.config, p.seed) == (recipe.builder, recipe.params, recipe.seed)
        if not same:
            raise UsageError(
                f"{ref} exists but was built from another recipe (builder {p.generator}, seed "
                f"{p.seed}, config {p.config}); give the new recipe a new --version"
            )
        print(f"{ref}: up to date and verified (digest {manifest.digest[:12]})")
        return
    if exists:
        raise DatasetExistsError(
            f"{ref} already exists; versions are immutable. Build a new version with "
            f"--version, or pass --exist-ok to verify the existing one"
        )
    start = time.perf_counter()
    manifest = build_dataset(store, recipe, code_commit=paths.code_commit())
    print(
        f"built {manifest.ref}: {manifest.num_rows} rows, {manifest.data_bytes / 1e6:.2f} MB, "
        f"source {manifest.provenance.source}, digest {manifest.digest} "
        f"in {time.perf_counter() - start:.1f} s"
    )


def _column_list(text: str | None) -> tuple[str, ...] | tuple[int, ...] | None:
    """``"a,b"`` -> names; ``"0,1"`` -> 0-based indices; None stays None."""
    if not text:
        return None
    items = [c.strip() for c in text.split(",") if c.strip()]
    return tuple(int(c) for c in items) if all(c.isdigit() for c in items) else tuple(items)


def _glove_column(text: str | None) -> str | int | None:
    """One column: a name, or a 0-based position."""
    if text is None:
        return None
    text = text.strip()
    return int(text) if text.isdigit() else text


def _glove_columns(text: str | None, flag: str) -> tuple[str, ...] | tuple[int, ...] | None:
    """``"a,b"`` -> names; ``"0,1,5-7"`` -> 0-based positions 0, 1, 5, 6, 7; None stays None."""
    if not text:
        return None
    items = [c.strip() for c in text.split(",") if c.strip()]
    if not all(c.replace("-", "").isdigit() for c in items):
        return tuple(items)
    positions: list[int] = []
    for item in items:
        lo, _, hi = item.partition("-")
        if hi and int(hi) < int(lo):
            raise UsageError(f"{flag}: the range {item!r} runs backwards; write LO-HI")
        positions.extend(range(int(lo), int(hi or lo) + 1))
    return tuple(positions)


def _sensor_groups(text: str | None) -> dict[str, tuple[str, ...]]:
    """``"bend=a,b;pressure=c"`` -> {"bend": ("a", "b"), "pressure": ("c",)}."""
    groups = {}
    for part in (text or "").split(";"):
        if not part.strip():
            continue
        name, sep, members = part.partition("=")
        if not sep or not name.strip() or not members.strip():
            raise UsageError(
                f"--sensor-groups: write GROUP=SENSOR,SENSOR;GROUP=...; got {part.strip()!r}"
            )
        groups[name.strip()] = tuple(m.strip() for m in members.split(",") if m.strip())
    return groups


_TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6}


def _time_scale(args) -> float:
    if args.time_unit is not None and args.time_scale_s is not None:
        if abs(_TIME_UNITS[args.time_unit] - args.time_scale_s) > 1e-15:
            raise UsageError(
                f"--time-unit {args.time_unit} and --time-scale-s {args.time_scale_s:g} "
                "disagree; give one of them"
            )
    if args.time_scale_s is not None:
        return args.time_scale_s
    return _TIME_UNITS[args.time_unit or "s"]


def _glove_options(args) -> GloveCsvOptions:
    """The GloveCsvOptions of an ``import-glove`` command line."""
    extra = {}
    if args.allowed_grasp_types:
        extra["allowed_grasp_types"] = tuple(
            t.strip() for t in args.allowed_grasp_types.split(",") if t.strip()
        )
    return GloveCsvOptions(
        label_from=args.label_from,
        label_kind=args.label_kind,
        label_column=_glove_column(args.label_column),
        has_header=args.has_header,
        columns=tuple(c.strip() for c in args.columns.split(",")) if args.columns else None,
        sensor_columns=_glove_columns(args.sensor_columns, "--sensor-columns"),
        sensor_groups=_sensor_groups(args.sensor_groups),
        imu_columns=_glove_columns(args.imu_columns, "--imu-columns"),
        imu_names=tuple(n.strip() for n in args.imu_names.split(",")) if args.imu_names else None,
        raw_range=tuple(args.raw_range) if args.raw_range else None,
        time_column=_glove_column(args.time_column),
        counter_column=_glove_column(args.counter_column),
        time_scale_s=_time_scale(args),
        time_resets=args.time_resets,
        input_rate_hz=args.input_rate_hz,
        rate_hz=None if args.keep_rate else args.rate_hz,
        max_gap_s=args.max_gap_s,
        subject_from=args.subject_from,
        session_from=args.session_from,
        subject_column=_glove_column(args.subject_column),
        object_column=_glove_column(args.object_column),
        trial_column=_glove_column(args.trial_column),
        filename_pattern=args.filename_pattern,
        default_subject=args.default_subject,
        default_session=args.default_session,
        default_object=args.default_object,
        on_error=args.on_error,
        file_glob=args.file_glob,
        delimiter=args.delimiter,
        **extra,
    )


def _gap_lines(result, folder: Path) -> list[str]:
    """One line per imported file with gaps, lost packets or split runs."""
    lines = []
    for r in result.reports:
        if r.gaps or r.lost_packets or r.runs > 1 or r.clock_repairs or r.truncated_last_line:
            lines.append(
                f"{r.path.relative_to(folder).as_posix()}: {r.lines} lines, {r.gaps} gaps "
                f"(longest step {r.longest_gap_s:.3g} s, interpolated), {r.lost_packets} lost "
                f"packets, {r.runs} run(s)" + _repairs(r)
            )
    return lines


def _repairs(r) -> str:
    """What the importer repaired in one file (empty if nothing)."""
    out = f", {r.clock_repairs} time stamps not increasing (continued)" if r.clock_repairs else ""
    return out + (", a cut-off last line dropped" if r.truncated_last_line else "")


def _print_gaps(result, folder: Path, max_lines: int = 10) -> None:
    """Gaps per file on stdout (a summary when more than ``max_lines`` files have gaps)."""
    lines = _gap_lines(result, folder)
    if len(lines) <= max_lines:
        for line in lines:
            print(f"gaps: {line}")
        return
    worst = max(result.reports, key=lambda r: r.longest_gap_s)
    lost = sum(r.lost_packets for r in result.reports)
    print(
        f"gaps: {len(lines)} of {len(result.reports)} files have gaps, lost packets or split "
        f"runs ({lost} packets lost; longest step {worst.longest_gap_s:.3g} s in "
        f"{worst.path.relative_to(folder).as_posix()}), interpolated; the dataset card "
        "(meta/README.md) lists every file"
    )


def _glove_card(args, folder: Path, result, screening: list[str]) -> str:
    """The default dataset card of an imported glove dataset."""
    layout = result.layout
    synthetic = args.source == "synthetic"
    table = result.table
    sessions = (
        sorted(set(table.column("session").to_pylist())) if "session" in table.schema.names else []
    )
    label = table.column(layout.label_kind).to_pylist()
    lines = [
        f"# {args.name}",
        "",
        ("**SYNTHETIC data (a generated fixture), not a recording.** " if synthetic else "")
        + f"Glove recordings imported from {folder.resolve()} ({len(result.imported)} files, "
        f"{len(result.skipped)} skipped); source: {args.source}; kind {result.kind}.",
        "",
        f"- classes ({layout.label_kind}): {', '.join(sorted(set(label)))}",
        f"- sessions: {', '.join(sessions) or 'none (legacy table)'}",
        f"- sensors ({layout.n_sensors}, 0..1 from raw range {args.raw_range or '0..1'}): "
        + ", ".join(layout.sensors),
        "- sensor groups: "
        + ("; ".join(f"{g}: {', '.join(m)}" for g, m in layout.groups.items()) or "none"),
        "- IMUs (quaternions w, x, y, z; as recorded, interpolated when resampled): "
        + (", ".join(layout.imu) or "none"),
        f"- rate: {'as recorded' if args.keep_rate else f'resampled to {args.rate_hz:g} Hz'}",
        "",
        "The layout (sensor names, groups, IMUs, label kind) is in the schema metadata of every "
        "Parquet file.",
    ]
    lines += ["", "Channel screening of the whole set (recognition screens training folds only):"]
    lines += [f"- {line}" for line in screening]
    lines += [""]
    lines += [f"- gaps: {line}" for line in _gap_lines(result, folder)]
    lines += [f"- skipped {path}: {reason}" for path, reason in result.skipped]
    return "\n".join(lines) + "\n"


def cmd_import_glove(args) -> int:
    folder = Path(args.dir)
    if not folder.is_dir():
        raise UsageError(f"{folder} is not a folder; give the folder that holds the recordings")
    store = _store(args)
    if args.version in {str(v) for v in store.versions(args.name)}:
        raise DatasetExistsError(
            f"{args.name}@{args.version} already exists; versions are immutable: import into a "
            "new --version"
        )
    try:
        options = _glove_options(args)
        result = import_glove_csv(folder, options)
    except ValueError as err:
        raise UsageError(str(err)) from None
    for path, reason in result.skipped:
        print(f"skipped {path}: {reason}", file=sys.stderr)
    _print_gaps(result, folder)
    screening = screening_lines(screen_channels(result.table))
    for line in screening:
        print(f"screening: {line}")
    provenance = Provenance(
        generator="import-glove",
        source=args.source,
        config={
            "folder": str(folder.resolve()),
            **{k: (list(v) if isinstance(v, tuple) else v) for k, v in vars(options).items()},
        },
        code_commit=paths.code_commit(),
        licence=args.licence,
    )
    card = (
        Path(args.card).read_text(encoding="utf-8")
        if args.card
        else _glove_card(args, folder, result, screening)
    )
    manifest = store.write(
        args.name,
        args.version,
        result.table,
        kind=result.kind,
        provenance=provenance,
        card=card,
        schema=None if result.kind == "glove_trajectories" else result.schema,
    )
    print(
        f"imported {len(result.imported)} files ({len(result.skipped)} skipped) as "
        f"{manifest.ref} (kind {result.kind}, {result.layout.n_sensors} sensors, "
        f"{len(result.layout.imu)} IMUs): {manifest.num_rows} frames, "
        f"digest {manifest.digest[:12]}"
    )
    return 0


def _floats(text: str | None, n: int, what: str) -> tuple[float, ...] | None:
    """``"1,2,3"`` -> n floats (or None); a wrong count is a UsageError naming ``what``."""
    if text is None:
        return None
    try:
        values = tuple(float(v) for v in text.replace(",", " ").split())
    except ValueError:
        raise UsageError(f"{what} must be {n} numbers separated by commas; got {text!r}") from None
    if len(values) != n:
        raise UsageError(f"{what} must be {n} numbers; got {len(values)} in {text!r}")
    return values


def cmd_import_ft(args) -> int:
    csv = Path(args.csv)
    if not csv.is_file():
        raise UsageError(f"{csv} is not a file; give the F/T sensor CSV to import")
    store = _store(args)
    if args.version in {str(v) for v in store.versions(args.name)}:
        raise DatasetExistsError(
            f"{args.name}@{args.version} already exists; versions are immutable: import into a "
            "new --version"
        )
    T = _floats(args.transform, 16, "--transform (row-major 4x4 T_tool_sensor, metres)")
    try:
        options = FtCsvOptions(
            time_column=args.time_column,
            wrench_columns=_column_list(args.wrench_columns) or FtCsvOptions.wrench_columns,
            time_scale_s=args.time_scale_s,
            force_scale_n=args.force_scale_n,
            torque_scale_nm=args.torque_scale_nm,
            T_tool_sensor=[T[4 * i : 4 * i + 4] for i in range(4)]
            if T
            else FtCsvOptions.T_tool_sensor,
            measures=args.measures,
            mass_kg=args.mass_kg,
            orientation_columns=_column_list(args.orientation_columns),
            orientation=_floats(args.orientation, 4, "--orientation (quaternion x,y,z,w)"),
            gravity=_floats(args.gravity, 3, "--gravity"),
            rate_hz=None if args.keep_rate else args.rate_hz,
            drop_nan=args.drop_nan,
            task=args.task,
            tool=args.tool,
            demonstrator=args.demonstrator,
            trial=args.trial,
            task_column=args.task_column,
            demonstrator_column=args.demonstrator_column,
            trial_column=args.trial_column,
            delimiter=args.delimiter,
        )
        card = Path(args.card).read_text(encoding="utf-8") if args.card else None
        manifest, result = write_ft_dataset(
            store, args.name, args.version, csv, options, source=args.source,
            licence=args.licence, card=card, code_commit=paths.code_commit(),
        )  # fmt: skip
    except ValueError as err:
        raise UsageError(str(err)) from None
    if result.dropped_lines:
        print(f"dropped {len(result.dropped_lines)} rows with missing values", file=sys.stderr)
    print(
        f"imported {csv.name} ({result.trials} trials, source {args.source}) as {manifest.ref}: "
        f"{manifest.num_rows} rows, digest {manifest.digest[:12]}"
    )
    return 0


# -- experiments ---------------------------------------------------------------------------


def experiment_names() -> list[str]:
    """Experiments are the modules ``experiments/<name>.py`` not starting with ``_``."""
    folder = paths.project_root() / "experiments"
    return sorted(p.stem for p in folder.glob("*.py") if not p.stem.startswith("_"))


#: ``taskgrasp run NAME --skip-unchanged``: no run when the newest finished run of the
#: experiment has the fingerprint this one would have (config ``skip_unchanged=true``).
SKIP_UNCHANGED = "--skip-unchanged"


def cmd_run(args) -> int:
    names = experiment_names()
    if args.experiment not in names:
        raise UsageError(
            f"no experiment {args.experiment!r}; experiments: {', '.join(names) or 'none'}"
        )
    overrides = [o for o in args.overrides if o != SKIP_UNCHANGED]
    if args.skip_unchanged or len(overrides) < len(args.overrides):
        if {"--multirun", "-m"} & set(overrides):
            raise UsageError(f"{SKIP_UNCHANGED} applies to single runs; drop it or --multirun")
        overrides.append("skip_unchanged=true")
    command = [sys.executable, "-m", f"experiments.{args.experiment}", *overrides]
    child = subprocess.Popen(command, cwd=paths.project_root())
    # SIGTERM/SIGINT/SIGHUP go on to the experiment, which ends its run KILLED: no orphan
    forwarded = (signal.SIGTERM, signal.SIGINT, signal.SIGHUP)
    previous = {s: signal.signal(s, lambda signum, _: child.send_signal(signum)) for s in forwarded}
    try:
        code = child.wait()
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
    return 128 - code if code < 0 else code


IMPORT_GLOVE_HELP = r"""Import a folder of glove recordings, one per file, as a new dataset version.

Fields: by the header row, or with --no-header --columns NAME,... naming every field of a
line in order. Reserved names: time (time stamp), counter (packet counter), _ or - (drop the
field). Names listed in --imu-columns are IMU quaternion components (four per IMU, w,x,y,z);
names given to --label-column / --subject-column / ... are metadata; every other name is a
sensor. Without --columns, --no-header files have fields col0, col1, ... and every column
option takes 0-based positions over all fields (ranges like 2-24 for --sensor-columns).

Output: the legacy 14-sensor layout (GLOVE_SENSORS header, grasp types, no IMU, no session)
gives kind glove_trajectories; anything else gives kind glove_recordings with the data's own
sensor names, a session column and an imu column. IMU values are stored as recorded.

Example (header-less .txt files DIR/<object>/<YYYYMMDD_HHMMSS>.txt):
  taskgrasp datasets import-glove DIR --name my_glove --no-header --label-kind object \
      --columns counter,time,s1,s2,s3,hand_qw,hand_qx,hand_qy,hand_qz \
      --imu-columns hand_qw,hand_qx,hand_qy,hand_qz --raw-range 0 1000 \
      --session-from 'filename:(?P<session>\d{8})_' --max-gap-s 0.2
"""


# -- parser --------------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="taskgrasp", description="Task-oriented grasp planning: datasets and experiments."
    )
    parser.add_argument(
        "--root",
        default=paths.datasets_root(),
        help="dataset store: a folder or pyarrow URI (default: $TASKGRASP_DATASETS or "
        "<project>/datasets)",
    )
    commands = parser.add_subparsers(dest="command", required=True)

    datasets = commands.add_parser("datasets", help="list, show, build, verify, import datasets")
    ds = datasets.add_subparsers(dest="action", required=True)
    ds.add_parser(
        "list", help="every dataset version in the store (damaged ones as BROKEN rows)"
    ).set_defaults(func=cmd_list)
    clean = ds.add_parser(
        "clean", help="remove staging folders left by killed writers (dry run without --yes)"
    )
    clean.add_argument("--yes", action="store_true", help="remove them (default: only list)")
    clean.set_defaults(func=cmd_clean)
    show = ds.add_parser("show", help="schema, counts and provenance of NAME[@VERSION]")
    show.add_argument("ref", metavar="NAME[@VERSION]")
    show.set_defaults(func=cmd_show)
    verify = ds.add_parser("verify", help="check every checksum and the schema of a version")
    verify.add_argument("ref", metavar="NAME@VERSION")
    verify.set_defaults(func=cmd_verify)
    build = ds.add_parser("build", help="build versions from their recipes in conf/dataset/")
    build.add_argument("--version", help="build this version instead of the recipe's")
    build.add_argument(
        "--exist-ok",
        action="store_true",
        help="if the version exists and was built from this recipe, verify it and succeed",
    )
    build.add_argument(
        "items",
        nargs="+",
        metavar="NAME|KEY=VALUE",
        help="recipe names (several build in one process: twc tms simulate once), then "
        "overrides of a single recipe, e.g. twc params.trials=3 seed=7",
    )
    build.set_defaults(func=cmd_build)

    glove = ds.add_parser(
        "import-glove",
        help="import a folder of glove recordings (.csv/.txt, with or without a header)",
        description=IMPORT_GLOVE_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    glove.add_argument("dir", help="folder of recordings, e.g. DIR/<label>/<file>.txt")
    glove.add_argument("--name", required=True, help="dataset name of the new version")
    glove.add_argument("--version", default="1.0.0")
    glove.add_argument(
        "--label-from",
        choices=["folder", "column", "filename"],
        default="folder",
        help="class label from the file's sub-folder (default), --label-column or the "
        "--filename-pattern group named as --label-kind",
    )
    glove.add_argument(
        "--label-kind",
        choices=["grasp_type", "object"],
        default="grasp_type",
        help="what the labels name: grasp types (checked against --allowed-grasp-types) or "
        "objects (any names)",
    )
    glove.add_argument(
        "--label-column", default="grasp_type", help="label column (name or position)"
    )
    glove.add_argument(
        "--no-header",
        dest="has_header",
        action="store_false",
        help="files have no header row: name the fields with --columns, or use positions",
    )
    glove.add_argument(
        "--columns",
        metavar="NAME,...",
        help="names of every field of a line, in order: time, counter, _ or - (drop), IMU "
        "components (see --imu-columns), metadata columns; every other name is a sensor",
    )
    glove.add_argument(
        "--sensor-columns", help="sensor columns: names, or 0-based positions / ranges (2-24)"
    )
    glove.add_argument(
        "--sensor-groups", metavar="GROUP=S,S;...", help="named groups of sensors, e.g. bend=a,b"
    )
    glove.add_argument(
        "--imu-columns",
        help="IMU quaternion columns, four per IMU in w,x,y,z order (names or positions)",
    )
    glove.add_argument("--imu-names", help="one name per IMU (default: the columns' prefix)")
    glove.add_argument(
        "--raw-range",
        nargs=2,
        type=float,
        metavar=("LO", "HI"),
        help="raw sensor range mapped to 0..1, e.g. 0 1000 (default: values are 0..1)",
    )
    glove.add_argument("--time-column", help="time-stamp column (name or position)")
    glove.add_argument("--counter-column", help="packet-counter column: lost packets are reported")
    glove.add_argument("--time-unit", choices=sorted(_TIME_UNITS), help="unit of the time stamps")
    glove.add_argument(
        "--time-scale-s", type=float, help="seconds per time unit (instead of --time-unit)"
    )
    glove.add_argument(
        "--time-resets",
        choices=["continue", "split", "refuse"],
        default="continue",
        help="a time stamp that resets, goes back or repeats in a file: one median step of the "
        "file's clock, counted per file (default), the start of a new run (trajectory "
        "<id>#run<k>), or an error",
    )
    glove.add_argument(
        "--max-gap-s",
        type=float,
        help="longest gap interpolated over; a file with a longer one is refused (default: any)",
    )
    glove.add_argument(
        "--keep-rate",
        action="store_true",
        help="keep the recorded frames instead of resampling to --rate-hz",
    )
    glove.add_argument(
        "--input-rate-hz",
        type=float,
        default=100.0,
        help="sampling rate of files without a time column",
    )
    glove.add_argument("--rate-hz", type=float, default=100.0, help="rate to resample to")
    glove.add_argument(
        "--session-from",
        metavar="SPEC",
        help="folder:K | column:NAME | filename:REGEX (group 'session', else group 1) | value:TEXT",
    )
    glove.add_argument("--subject-from", metavar="SPEC", help="as --session-from, for the subject")
    glove.add_argument("--default-session", default="unknown")
    glove.add_argument("--subject-column")
    glove.add_argument("--object-column")
    glove.add_argument("--trial-column")
    glove.add_argument(
        "--filename-pattern",
        help="regex matching the whole file name, groups subject/session/object/grasp_type/trial",
    )
    glove.add_argument("--default-subject", default="unknown")
    glove.add_argument("--default-object", default="unknown")
    glove.add_argument("--allowed-grasp-types", help="comma-separated accepted grasp types")
    glove.add_argument(
        "--file-glob",
        default=DEFAULT_FILE_GLOB,
        help=f"comma-separated patterns of the recordings (default {DEFAULT_FILE_GLOB})",
    )
    glove.add_argument(
        "--delimiter",
        default="auto",
        help="field separator: auto (per file: tab, ';', ',' or ', ', else whitespace), tab, "
        "whitespace, or the character",
    )
    glove.add_argument("--on-error", choices=["skip", "reject"], default="reject")
    glove.add_argument(
        "--source",
        choices=["recorded", "imported", "synthetic"],
        default="recorded",
        help="provenance: synthetic for generated files (e.g. the recorded-like fixture)",
    )
    glove.add_argument("--licence", help="licence of the recordings")
    glove.add_argument("--card", help="Markdown dataset card to store with the version")
    glove.set_defaults(func=cmd_import_glove)

    ft = ds.add_parser("import-ft", help="import a force/torque sensor CSV as a twc version")
    ft.add_argument("csv")
    ft.add_argument("--name", required=True, help="dataset name of the new version")
    ft.add_argument("--version", default="1.0.0")
    ft.add_argument("--task", default="recorded_task", help="task of the rows")
    ft.add_argument("--tool", default="unknown", help="tool (object library name)")
    ft.add_argument("--demonstrator", default="d00")
    ft.add_argument("--trial", type=int, default=0)
    ft.add_argument("--task-column")
    ft.add_argument("--demonstrator-column")
    ft.add_argument("--trial-column")
    ft.add_argument("--time-column", default="time")
    ft.add_argument("--wrench-columns", help="6 comma-separated names: fx,fy,fz,tx,ty,tz")
    ft.add_argument("--time-scale-s", type=float, default=1.0, help="s per time unit")
    ft.add_argument("--force-scale-n", type=float, default=1.0, help="N per unit (mN: 0.001)")
    ft.add_argument("--torque-scale-nm", type=float, default=1.0, help="N m per unit (N mm: 0.001)")
    ft.add_argument("--transform", help="T_tool_sensor: 16 numbers, row-major, metres")
    ft.add_argument(
        "--measures",
        choices=["hand", "contact"],
        default="hand",
        help="the sensor reads the hand's wrench on the tool, or the environment's",
    )
    ft.add_argument("--mass-kg", type=float, help="tool mass: enables gravity compensation")
    ft.add_argument("--orientation-columns", help="quaternion x,y,z,w columns of R_world_tool")
    ft.add_argument("--orientation", help="constant R_world_tool quaternion x,y,z,w")
    ft.add_argument("--gravity", default="0,0,-9.81", help="world gravity, m/s^2")
    ft.add_argument("--rate-hz", type=float, default=100.0, help="rate to resample to")
    ft.add_argument("--keep-rate", action="store_true", help="keep the recorded time stamps")
    ft.add_argument("--drop-nan", action="store_true", help="drop rows with missing values")
    ft.add_argument("--delimiter", default=",")
    ft.add_argument("--source", choices=["recorded", "imported", "synthetic"], default="recorded",
                    help="provenance: synthetic for a synthesised recording")  # fmt: skip
    ft.add_argument("--licence", help="licence of the recording")
    ft.add_argument("--card", help="Markdown dataset card to store with the version")
    ft.set_defaults(func=cmd_import_ft)

    add_objects_parser(commands)
    add_plan_parser(commands)
    add_grasps_parser(commands)
    add_survey_parser(commands)

    run = commands.add_parser("run", help="run experiments/<EXPERIMENT>.py with Hydra overrides")
    run.add_argument(SKIP_UNCHANGED, action="store_true", help=argparse.SUPPRESS)  # or after
    run.add_argument("experiment")
    run.add_argument(
        "overrides",
        nargs=argparse.REMAINDER,
        help="Hydra overrides, e.g. seed=3 or profile=quick, or --multirun seed=1,2,3,4; "
        f"{SKIP_UNCHANGED}: reuse the newest finished run when its fingerprint (config, code, "
        "package versions, named files, dataset digests) is unchanged",
    )
    run.set_defaults(func=cmd_run)
    return parser


def _one_line(err: BaseException) -> str:
    return " ".join(str(err).split())


def _one_line_warning(message, category, filename, lineno, file=None, line=None) -> None:
    print(f"taskgrasp: warning: {_one_line(message)}", file=sys.stderr)


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``taskgrasp`` command; returns the exit code."""
    parser = build_parser()
    args, extra = parser.parse_known_args(argv)
    # recipe overrides may follow --version / --exist-ok (argparse stops the positionals there)
    if extra and hasattr(args, "items") and all("=" in e and not e.startswith("-") for e in extra):
        args.items += extra
    elif extra:
        parser.error(f"unrecognized arguments: {' '.join(extra)}")
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _one_line_warning
            return args.func(args)
    except (UsageError, DatasetError, ValueError, OSError) as err:
        print(f"taskgrasp: error: {_one_line(err)}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("taskgrasp: interrupted; nothing was published", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
