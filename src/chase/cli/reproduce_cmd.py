"""``chase reproduce``: the paper's pipeline on shipped defaults, into one report folder;
``chase docs``: the generated documents of a source tree."""

from __future__ import annotations

from pathlib import Path

import click

from chase.cli.common import emit, eprint, json_option, out_dir_option


@click.command("reproduce")
@out_dir_option(default="chase-report")
@click.option(
    "--full",
    is_flag=True,
    help="Fly the whole held-out family in the verdict and the envelope shares (20 missions, "
    "ten noise seeds each; default: its first 6 missions with 5 seeds, said in the report). "
    "The documents are written from such a run.",
)
@click.option(
    "--retune",
    is_flag=True,
    help="Also rerun the gain tuning (chase study tune) and fly its gains (default: the shipped "
    "tuned control definition).",
)
@click.option(
    "--samples",
    type=click.IntRange(500, 2_000_000),
    default=100_000,
    show_default=True,
    help="Size of the demanded-power data set.",
)
@json_option
def reproduce_cmd(out_dir: Path, full: bool, retune: bool, samples: int, as_json: bool) -> None:
    """Run the paper's pipeline end to end and write a report folder with an index."""
    from chase.report.reproduce import reproduce

    record = reproduce(
        out_dir, progress=None if as_json else eprint, full=full, retune=retune, samples=samples
    )

    def human(d):
        click.echo(f"report written to {out_dir} (index.html, index.md) in {d['seconds']:.0f} s")
        for s in d["stages"]:
            took = f"{s['seconds']:.0f} s" if "seconds" in s else ""
            click.echo(f"  {s['name']:<22} {s['status']:<8} {took}")

    emit(record, as_json, human)


@click.command("docs")
@click.option(
    "--root",
    type=click.Path(file_okay=False, exists=True, path_type=Path),
    default=".",
    show_default=True,
    help="The CHASE source tree to write into (its README.md and docs/).",
)
@click.option(
    "--report",
    type=click.Path(file_okay=False, exists=True, path_type=Path),
    default=None,
    help="A report folder of chase reproduce: also write docs/results.md, its record "
    "docs/results.json and the README's results block from it.",
)
def docs_cmd(root: Path, report: Path | None) -> None:
    """Write the generated documents: docs/cli.md (this command tree), docs/definitions.md
    (the definition schemas) and, from a report, the results."""
    from chase.report.docs import write_docs

    for path in write_docs(root, click.get_current_context().find_root().command, report):
        click.echo(f"wrote {path}")


def register(cli: click.Group) -> None:
    cli.add_command(reproduce_cmd)
    cli.add_command(docs_cmd)
