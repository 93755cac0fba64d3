"""Build the report from MLflow runs: Markdown + self-contained HTML under ``reports/out/``.

    python -m reports.build [--out reports/out] [--tracking-uri URI] [--profile quick]

The report only reads runs (tags, metrics, CSV tables and PNG figures they logged): per
experiment the newest finished run of the profile (``full`` by default; runs tagged
``taskgrasp.profile=quick`` are never shown there). ``--profile quick`` reports the smoke runs
of ``make reproduce-quick`` from their store (``mlruns/quick/mlflow.db``) to ``reports/out/quick``,
under a banner saying their numbers are not results.
"""

from __future__ import annotations

import argparse
import base64
import datetime as dt
import html
import os
import shutil
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import mlflow
import pandas as pd
from mlflow.exceptions import MlflowException
from tabulate import tabulate

from experiments._tracking import FULL, newest_finished_run, tracking_uri
from reports.sections import Section, all_sections

SOURCE_NOTES = {
    "synthetic": "SYNTHETIC data made by taskgrasp's generator; not the dissertation's recording",
    "simulated": "SIMULATED data from taskgrasp's physics simulation; not a recording",
    "recorded": "recorded data",
    "imported": "imported third-party data",
}


@dataclass
class RenderedSection:
    section: Section
    run: dict | None
    tables: list[tuple[str, pd.DataFrame]]
    figures: list[tuple[str, Path]]
    metrics: list[tuple[str, float]]


QUICK_BANNER = (
    "QUICK SMOKE RUNS (profile=quick): every experiment ran with small inputs to check that it "
    "runs; these numbers are not results. The report of the real runs: python -m reports.build."
)


def newest_run(experiment: str, profile: str = FULL) -> dict | None:
    """The newest finished, non-parent run of ``experiment`` and ``profile`` as a dict, or None."""
    run = newest_finished_run(experiment, profile)
    if run is None:
        return None
    return {
        "run_id": run.info.run_id,
        "start": dt.datetime.fromtimestamp(run.info.start_time / 1000, dt.UTC),
        "tags": run.data.tags,
        "metrics": run.data.metrics,
    }


def collect(section: Section, workdir: Path, profile: str = FULL) -> RenderedSection:
    """Fetch the artifacts one section shows from its newest run of ``profile``."""
    run = newest_run(section.experiment, profile)
    tables, figures, metrics = [], [], []
    if run is not None:
        for artifact, caption, *split in section.tables:
            path = _download(run["run_id"], artifact, workdir)
            if path is not None:
                tables += split_table(caption, pd.read_csv(path), *split)
        for artifact, caption in section.figures:
            path = _download(run["run_id"], artifact, workdir)
            if path is not None:
                figures.append((caption, path))
        metrics = [
            (label, run["metrics"][key]) for key, label in section.metrics if key in run["metrics"]
        ]
    return RenderedSection(section, run, tables, figures, metrics)


def split_table(
    caption: str, frame: pd.DataFrame, by: tuple[str, ...] = ()
) -> list[tuple[str, pd.DataFrame]]:
    """``frame`` as one ``(caption, table)``, or one per value of the columns ``by`` (in order
    of appearance; the caption names the value, the table drops those columns)."""
    if not by or not set(by) <= set(frame.columns) or frame.empty:
        return [(caption, frame)]
    out = []
    for values, part in frame.groupby(list(by), sort=False):
        named = ", ".join(f"{c} {v}" for c, v in zip(by, values, strict=True))
        out.append((f"{caption} ({named})", part.drop(columns=list(by)).reset_index(drop=True)))
    return out


def _download(run_id: str, artifact: str, workdir: Path) -> Path | None:
    target = workdir / run_id
    target.mkdir(parents=True, exist_ok=True)
    try:
        return Path(
            mlflow.artifacts.download_artifacts(
                run_id=run_id, artifact_path=artifact, dst_path=str(target)
            )
        )
    except (MlflowException, OSError):
        return None


def _provenance_lines(run: dict) -> list[str]:
    tags = run["tags"]
    lines = [
        f"Run `{run['run_id']}` of {run['start']:%Y-%m-%d %H:%M} UTC, code "
        f"`{tags.get('taskgrasp.code_commit', 'unknown')}`."
    ]
    datasets = sorted(
        (k.removeprefix("taskgrasp.dataset."), v)
        for k, v in tags.items()
        if k.startswith("taskgrasp.dataset.") and not k.endswith(".digest")
    )
    for name, ref in datasets:
        digest = tags.get(f"taskgrasp.dataset.{name}.digest", "")[:12]
        lines.append(f"Dataset `{ref}` (digest `{digest}`).")
    for source in filter(None, tags.get("taskgrasp.data_source", "").split(",")):
        lines.append(f"**Data source: {SOURCE_NOTES.get(source, source)}.**")
    return lines


def _float(value) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def render_markdown(sections: list[RenderedSection], out: Path, header: list[str]) -> str:
    """The report as Markdown; figures are copied next to it under ``figures/``."""
    lines = ["# taskgrasp report", "", *header, ""]
    (out / "figures").mkdir(parents=True, exist_ok=True)
    for rendered in sections:
        section = rendered.section
        lines += [f"## {section.title}", "", section.text, ""]
        if rendered.run is None:
            lines += [f"_Not run yet: `taskgrasp run {section.experiment}`._", ""]
            continue
        lines += [*_provenance_lines(rendered.run), ""]
        if rendered.metrics:
            lines += [
                tabulate(
                    rendered.metrics, headers=["metric", "value"], tablefmt="github", floatfmt=".4g"
                ),
                "",
            ]
        for caption, frame in rendered.tables:
            lines += [f"**{caption}**", "", frame.to_markdown(index=False, floatfmt=".4g"), ""]
        for caption, path in rendered.figures:
            name = f"{section.experiment}-{path.name}"
            shutil.copyfile(path, out / "figures" / name)
            lines += [f"![{caption}](figures/{name})", "", f"_{caption}_", ""]
    return "\n".join(lines)


def render_html(sections: list[RenderedSection], header: list[str]) -> str:
    """The report as one self-contained HTML page (figures embedded as base64 PNG)."""
    esc = html.escape
    body = ["<h1>taskgrasp report</h1>", *(f"<p>{esc(h)}</p>" for h in header)]
    for rendered in sections:
        section = rendered.section
        body += [f"<h2>{esc(section.title)}</h2>", f"<p>{esc(section.text)}</p>"]
        if rendered.run is None:
            body.append(f"<p><em>Not run yet: taskgrasp run {esc(section.experiment)}</em></p>")
            continue
        for line in _provenance_lines(rendered.run):
            strong = line.startswith("**")
            text = esc(line.strip("*").replace("`", ""))
            body.append(
                f"<p class='source'><strong>{text}</strong></p>" if strong else f"<p>{text}</p>"
            )
        if rendered.metrics:
            frame = pd.DataFrame(rendered.metrics, columns=["metric", "value"])
            body.append(frame.to_html(index=False, float_format=_float, border=0))
        for caption, frame in rendered.tables:
            body += [
                f"<h3>{esc(caption)}</h3>",
                frame.to_html(index=False, float_format=_float, border=0),
            ]
        for caption, path in rendered.figures:
            data = base64.b64encode(path.read_bytes()).decode("ascii")
            body.append(
                f"<figure><img alt='{esc(caption)}' src='data:image/png;base64,{data}'>"
                f"<figcaption>{esc(caption)}</figcaption></figure>"
            )
    style = (
        "body{font-family:sans-serif;max-width:1100px;margin:2em auto;line-height:1.4}"
        "table{border-collapse:collapse;margin:1em 0}td,th{padding:3px 8px;"
        "border-bottom:1px solid #ddd;text-align:right}img{max-width:100%}"
        ".source{color:#a03000}"
    )
    return (
        "<!DOCTYPE html><html><head><meta charset='utf-8'><title>taskgrasp report</title>"
        f"<style>{style}</style></head><body>{''.join(body)}</body></html>\n"
    )


def build_report(out: Path, uri: str | None = None, profile: str = FULL) -> tuple[Path, Path]:
    """Write ``report.md`` and ``report.html`` of the ``profile`` runs into ``out``."""
    os.environ.setdefault("MLFLOW_ENABLE_ARTIFACTS_PROGRESS_BAR", "false")
    mlflow.set_tracking_uri(tracking_uri(uri, profile))
    out.mkdir(parents=True, exist_ok=True)
    header = [
        *([] if profile == FULL else [QUICK_BANNER]),
        f"Built {dt.datetime.now(dt.UTC):%Y-%m-%d %H:%M} UTC from the MLflow store "
        f"{mlflow.get_tracking_uri()}. Every number below was logged by an experiment run; "
        "the report computes nothing.",
    ]
    with tempfile.TemporaryDirectory() as tmp:
        sections = [collect(section, Path(tmp), profile) for section in all_sections()]
        markdown = render_markdown(sections, out, header)
        page = render_html(sections, header)
    md_path, html_path = out / "report.md", out / "report.html"
    md_path.write_text(markdown, encoding="utf-8")
    html_path.write_text(page, encoding="utf-8")
    return md_path, html_path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m reports.build", description=__doc__)
    parser.add_argument("--out", help="folder (default reports/out, reports/out/<profile>)")
    parser.add_argument("--tracking-uri", default=None)
    parser.add_argument("--profile", choices=[FULL, "quick"], default=FULL)
    args = parser.parse_args(argv)
    out = Path(__file__).parent / "out"
    out = Path(args.out) if args.out else out if args.profile == FULL else out / args.profile
    md_path, html_path = build_report(out, args.tracking_uri, args.profile)
    print(f"report: {md_path} and {html_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
