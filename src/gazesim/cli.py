"""The ``gazesim`` command.

Every user mistake (an unknown scenario, a bad field, a missing run folder) is printed as one
clear message and exits with status 2, without a traceback.
"""

from __future__ import annotations

import functools
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Literal, NoReturn

import typer
from rich.console import Console
from rich.markup import escape
from rich.progress import BarColumn, Progress, TaskID, TextColumn, TimeElapsedColumn
from rich.table import Table

if TYPE_CHECKING:
    from gazesim.interrupts import HeldInterrupts

app = typer.Typer(
    name="gazesim",
    help="Multi-agent imitation simulator with attention analytics.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
# soft_wrap: never break a line inside a path when the output is not a terminal (80 columns)
console = Console(soft_wrap=True)
errors = Console(stderr=True, soft_wrap=True)


class UserError(Exception):
    """A mistake in what the user asked for; printed without a traceback, exit 2."""


def _say(text: str, *, err: bool = False) -> None:
    """Print a plain line: no rich markup or highlighting, so paths and names come out as given."""
    (errors if err else console).print(text, markup=False, highlight=False)


def _error(message: str) -> None:
    """Print ``error: message`` on stderr (the message is plain text)."""
    errors.print(f"[bold red]error:[/] {escape(message)}", highlight=False)


def _fail(message: str) -> NoReturn:
    _error(message)
    raise typer.Exit(code=2)


@app.command("scenarios")
def scenarios_cmd() -> None:
    """List the built-in scenarios, one line each."""
    from gazesim.scenarios import describe_builtins

    for name, line in describe_builtins():
        if console.is_terminal:
            console.print(f"[bold]{name:<18}[/] {escape(line)}", highlight=False)
        else:  # piped: one unwrapped line per scenario, for grep, cut and friends
            sys.stdout.write(f"{name:<18} {line}\n")


@app.command("validate")
def validate_cmd(files: Annotated[list[str], typer.Argument(help="scenario files or built-in names")]) -> None:
    """Check scenario files; print what is wrong and where."""
    from gazesim.scenarios import ScenarioError, load_scenario

    bad = 0
    for ref in files:
        try:
            scenario = load_scenario(ref)
        except ScenarioError as exc:
            _error(str(exc))
            bad += 1
            continue
        _say(f"{ref}: ok ({scenario.name}: {len(scenario.conditions)} conditions, seeds {scenario.seeds})")
    if bad:
        raise typer.Exit(code=2)


@app.command("schema")
def schema_cmd(out: Annotated[Path | None, typer.Option("--out", help="write to this file")] = None) -> None:
    """Print (or write) the JSON schema of scenario files, for editors."""
    from gazesim.scenarios import scenario_json_schema

    text = json.dumps(scenario_json_schema(), indent=2)
    if out is None:
        sys.stdout.write(text + "\n")
    else:
        _atomic_write(out, text + "\n")
        _say(f"wrote {out}")


ALL_SYSTEMS = ("cup-seriation", "visual-search", "block-transport", "ball-approach")
"""The four systems ``gazesim run --all`` runs side by side (those that are built in)."""


@app.command("run")
def run_cmd(
    scenario: Annotated[str | None, typer.Argument(help="a built-in scenario name or a scenario file")] = None,
    all_systems: Annotated[
        bool,
        typer.Option(
            "--all", help="run the four systems (" + ", ".join(ALL_SYSTEMS) + ") and report them side by side"
        ),
    ] = False,
    condition: Annotated[
        list[str] | None, typer.Option("--condition", "-c", help="condition to run (repeatable)")
    ] = None,
    seed: Annotated[
        list[int] | None, typer.Option("--seed", "-s", help="seed to run (repeatable)", min=0, max=2**63 - 1)
    ] = None,
    out: Annotated[Path, typer.Option("--out", "-o", help="folder for the run folders")] = Path("runs"),
    report: Annotated[bool, typer.Option("--report/--no-report", help="write the HTML report")] = True,
    workers: Annotated[
        int,
        typer.Option("--workers", "-j", min=0, help="runs at once (0: one per core); 1 runs them one after another"),
    ] = 1,
    overwrite: Annotated[
        bool, typer.Option("--overwrite", help="replace run folders that hold another scenario's run")
    ] = False,
) -> None:
    """Run a scenario's conditions and seeds; write a run folder per run and a report.

    A run folder that already holds the same run (the same resolved scenario, complete) is
    kept and the run skipped; one that holds another scenario's run is refused (exit 2) unless
    ``--overwrite`` is given.
    """
    from gazesim.runner import RunRefused, run_one
    from gazesim.scenarios import ScenarioError, builtin_names, load_scenario, resolve
    from gazesim.storage import FolderBusy

    if all_systems == (scenario is not None):
        _fail("give a scenario, or --all for the four systems side by side (not both)")
    refs = [n for n in ALL_SYSTEMS if n in builtin_names()] if all_systems else [str(scenario)]
    if all_systems:
        missing = [n for n in ALL_SYSTEMS if n not in refs]
        if missing:
            _say(f"not built in yet, left out: {', '.join(missing)}", err=True)
    runs = []
    try:
        for ref in refs:
            base = load_scenario(ref)
            conditions = condition or ([base.condition] if base.condition else base.condition_names())
            seeds = seed or ([base.seed] if base.seed is not None else base.seeds)
            runs += [resolve(base, c, s, label=ref) for c in conditions for s in seeds]
    except ScenarioError as exc:
        _fail(str(exc))
    _check_runnable(runs)
    _check_folders(runs, out, overwrite)
    if_exists: Literal["replace", "refuse"] = "replace" if overwrite else "refuse"
    results = []
    try:
        pooled = workers != 1 and len(runs) > 1
        if pooled:
            results = _run_in_pool(runs, out, workers, if_exists)
        for resolved in runs if not pooled else []:
            label = escape(f"{resolved.name} {resolved.condition} seed {resolved.seed}")
            with Progress(
                TextColumn("{task.description}"),
                BarColumn(),
                TextColumn("{task.percentage:>3.0f}%"),
                TimeElapsedColumn(),
                console=console,
                transient=False,
            ) as bar:
                task = bar.add_task(label, total=None)
                results.append(
                    run_one(resolved, out, on_tick=functools.partial(_advance, bar, task), if_exists=if_exists)
                )
                bar.update(task, completed=bar.tasks[0].total or 1, total=bar.tasks[0].total or 1)
    except (RunRefused, FolderBusy) as exc:
        _fail(str(exc))
    except KeyboardInterrupt:
        if pooled:
            _say(
                f"interrupted: the runs listed as finished are complete under {out}; those in flight were removed",
                err=True,
            )
            raise typer.Exit(code=130) from None
        _say(f"interrupted: {len(results)} of {len(runs)} runs complete; the unfinished run was removed", err=True)
        _print_results(results)
        raise typer.Exit(code=130) from None
    _print_results(results)
    if report and any(r.ok for r in results):
        target = out / "report.html" if all_systems else out / base.name / "report.html"
        _report([r.path for r in results if r.ok], target)
    if not all(r.ok for r in results):
        raise typer.Exit(code=1)


def _check_folders(runs, out: Path, overwrite: bool) -> None:
    """Refuse (exit 2) run folders outside ``out`` and, without ``overwrite``, folders holding
    another scenario's run; say which runs are skipped, complete already."""
    from gazesim.runner import COMPLETE, DIFFERENT, UnsafeRunFolder, run_folder, run_status
    from gazesim.scenarios import to_yaml

    for resolved in runs:
        try:
            final = run_folder(resolved, out)
        except UnsafeRunFolder as exc:
            _fail(str(exc))
        if overwrite:
            continue
        state, why = run_status(final, to_yaml(resolved))
        if state == DIFFERENT:
            _fail(
                f"{final} already holds a run of another scenario ({why}): pass --overwrite to replace it, "
                "or --out for another folder"
            )
        if state == COMPLETE:
            _say(f"{final}: already holds this run, complete (the same scenario): skipped")


def _advance(bar: Progress, task: TaskID, tick: int, ticks: int) -> None:
    bar.update(task, completed=tick, total=ticks)


def _run_in_pool(runs, out: Path, workers: int, if_exists: Literal["replace", "refuse"] = "replace") -> list:
    """The runs on a pool of local processes (the sweeps' own): the same run folders, byte for
    byte, as one after another; a line per finished run, results in the order of ``runs``."""
    from gazesim.runner import RunResult, run_folder_name
    from gazesim.sweep.backends import LocalBackend
    from gazesim.sweep.worker import RunOutcome, RunTask

    tasks = [
        RunTask(
            key=f"{r.name}/{run_folder_name(r)}",
            point="",
            scenario=r.model_dump(mode="json"),
            runs_root=str(out),
            record=True,
            if_exists=if_exists,
        )
        for r in runs
    ]
    done: dict[str, RunOutcome] = {}

    def on_done(outcome) -> None:
        done[outcome.key] = outcome
        _say(f"[{len(done)}/{len(tasks)}] {outcome.key}: {outcome.headline}")

    backend = LocalBackend(workers or None)
    _say(f"{len(tasks)} runs on {backend.workers} local processes")
    backend.run(tasks, on_done)
    refused = [o.error or "" for o in done.values() if o.headline.startswith("refused: ")]
    if refused:
        _fail(f"{refused[0].split(': ', 1)[-1]}" + (f" (and {len(refused) - 1} more)" if len(refused) > 1 else ""))
    return [
        RunResult(r.name, r.condition, r.seed, out / t.key, done[t.key].ok, done[t.key].headline)
        for r, t in zip(runs, tasks, strict=True)
    ]


def _check_runnable(runs) -> None:
    """Refuse, with the task's reason, runs that cannot start yet (a model to train first)."""
    from gazesim.tasks import TaskNotReady, task_class

    for resolved in runs:
        check = getattr(task_class(resolved.task.kind), "check_runnable", None)
        try:
            if check is not None:
                check(resolved)
        except TaskNotReady as exc:
            _fail(str(exc))


@app.command("train")
def train_cmd(
    scenario: Annotated[str, typer.Argument(help="a built-in scenario name or a scenario file (e.g. block-transport)")],
    out: Annotated[
        Path | None, typer.Option("--out", "-o", help="model folder (default: the scenario's task.model)")
    ] = None,
    settings: Annotated[
        str | None, typer.Option("--settings", help="'paper' (the paper's settings) or 'tiny' (seconds)")
    ] = None,
    seed: Annotated[int, typer.Option("--seed", "-s", help="training seed", min=0)] = 0,
) -> None:
    """Learn what a scenario's task needs before it runs (block-transport: the MTRNN)."""
    from gazesim.scenarios import ScenarioError, load_scenario, resolve
    from gazesim.tasks import TaskNotReady, Trainable, task_class

    try:
        base = load_scenario(scenario)
        resolved = resolve(base, base.condition or base.condition_names()[0], seed, label=scenario)
        cls = task_class(resolved.task.kind)
        if not isinstance(cls, Trainable):
            raise TaskNotReady(f"task '{cls.kind}' has nothing to train")
        with console.status(f"training {resolved.name} ({settings or 'scenario settings'})"):
            folder = cls.train(resolved, out, settings=settings)
    except (ScenarioError, TaskNotReady) as exc:
        _fail(str(exc))
    _say(f"trained: {folder}")


def _print_results(results) -> None:
    if not results:
        return
    table = Table(title="runs")
    for column in ("scenario", "condition", "seed", "folder", "outcome"):
        table.add_column(column)
    for r in results:
        headline = escape(r.headline)
        table.add_row(
            escape(r.scenario),
            escape(r.condition),
            str(r.seed),
            escape(str(r.path)),
            headline if r.ok else f"[red]{headline}[/]",
        )
    console.print(table)


def _named(exc: OSError, target: Path) -> OSError:
    """``exc`` naming ``target`` when it names no file (a full disk fails a write, not an open)."""
    if exc.filename is None:
        return OSError(exc.errno, exc.strerror or str(exc), str(target))
    return exc


def _report(paths: list[Path], out: Path) -> None:
    from gazesim.analysis import AnalysisError, write_report

    try:
        html, markdown = write_report(paths, out)
    except AnalysisError as exc:
        _fail(str(exc))
    except OSError as exc:
        raise _named(exc, out) from None
    _say(f"report: {html} (Markdown: {markdown})")


def _sweep_report(folder: Path, out: Path | None = None) -> None:
    from gazesim.analysis import AnalysisError
    from gazesim.analysis.sweep_report import write_sweep_report

    try:
        html, markdown = write_sweep_report(folder, out)
    except AnalysisError as exc:
        _fail(str(exc))
    except OSError as exc:
        raise _named(exc, out or folder / "report.html") from None
    _say(f"sweep report: {html} (Markdown: {markdown})")


def _verify_runs(folders: list[Path], *, sweep: Path | None = None) -> None:
    """Check each run folder against its manifest before a report reads it: refuse (exit 2),
    naming them, runs whose files are missing, truncated or altered; warn of runs without a
    manifest (written before manifests), which are read unverified."""
    from gazesim.runner import DAMAGED, run_status
    from gazesim.storage import MANIFEST_FILE

    damaged: list[str] = []
    unverified: list[str] = []
    for folder in folders:
        state, why = run_status(folder)
        if state == DAMAGED:
            (unverified if why == f"no {MANIFEST_FILE}" else damaged).append(f"{folder} ({why})")
    if unverified:
        _say(
            f"warning: {len(unverified)} run folders have no {MANIFEST_FILE} and are read unverified: "
            + "; ".join(unverified[:3])
            + (" …" if len(unverified) > 3 else ""),
            err=True,
        )
    if damaged:
        hint = f"; gazesim sweep {sweep} --resume reruns them" if sweep is not None else ""
        _fail(
            f"{len(damaged)} run folders fail their manifest: "
            + "; ".join(damaged[:5])
            + (" …" if len(damaged) > 5 else "")
            + hint
        )


@app.command("sweep")
def sweep_cmd(
    sweep: Annotated[str, typer.Argument(help="a sweep file, a built-in sweep name, or a sweep folder")],
    backend: Annotated[str, typer.Option("--backend", "-b", help="local (a process pool) or ray")] = "local",
    workers: Annotated[
        int | None,
        typer.Option("--workers", "-w", min=1, help="processes / Ray CPUs (default: all cores, or the cluster's CPUs)"),
    ] = None,
    address: Annotated[
        str | None, typer.Option("--address", help="a Ray cluster's address (default: a local Ray)")
    ] = None,
    out: Annotated[
        Path | None, typer.Option("--out", "-o", help="the sweep folder (default runs/<sweep name>)")
    ] = None,
    resume: Annotated[
        bool,
        typer.Option("--resume", help="continue the sweep folder: skip complete runs, rerun failed or missing ones"),
    ] = False,
    report: Annotated[bool, typer.Option("--report/--no-report", help="write the sweep report at the end")] = True,
) -> None:
    """Run a scenario over a grid of settings and seeds; resumable; ends with the sweep report."""
    from gazesim.interrupts import HeldInterrupts

    # SIGTERM (a scheduler ending the job) stops a sweep as Ctrl-C does; both are held while
    # the driver imports and opens the folder, and raised once the runs are dispatched
    with HeldInterrupts() as held:
        _sweep(sweep, backend, workers, address, out, resume, report, held)


def _sweep(
    sweep: str,
    backend: str,
    workers: int | None,
    address: str | None,
    out: Path | None,
    resume: bool,
    report: bool,
    held: HeldInterrupts,
) -> None:
    from rich.progress import MofNCompleteColumn, TimeRemainingColumn

    from gazesim.storage import FolderBusy
    from gazesim.sweep import RayMissing, SweepError, SweepInterrupted, run_sweep

    columns = (
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("[red]{task.fields[failed]} failed[/]"),
        TimeElapsedColumn(),
        TextColumn("left"),
        TimeRemainingColumn(),
    )
    with Progress(*columns, console=console, transient=False) as bar:
        task = None

        def start(p) -> None:
            nonlocal task
            held.release()  # a signal held while starting interrupts the sweep here
            skipped = f" ({p.skipped} complete already)" if p.skipped else ""
            for key, why in p.incomplete.items():
                bar.console.print(f"rerun {key}: {why}", markup=False, highlight=False)
            task = bar.add_task(f"sweep{skipped}", total=p.total, completed=p.done, failed=0)

        def step(p) -> None:
            assert task is not None  # start() ran first
            bar.update(task, completed=p.done, failed=p.failed)
            if p.last is not None and not p.last.ok:
                bar.console.print(f"[red]failed[/] {escape(p.last.key)}: {escape(p.last.error or '')}", highlight=False)

        try:
            result = run_sweep(
                sweep,
                out,
                backend=backend,
                workers=workers,
                address=address,
                resume=resume,
                on_start=start,
                on_progress=step,
            )
        except (SweepError, RayMissing, FolderBusy, ValueError) as exc:
            bar.stop()
            _fail(str(exc))
        except SweepInterrupted as exc:
            bar.stop()
            r = exc.result
            _say(
                f"interrupted: {r.counts['ok']} of {len(r.plan.runs)} runs complete in {r.folder}; "
                f"the runs in flight were lost. Continue with: gazesim sweep {r.folder} --resume",
                err=True,
            )
            raise typer.Exit(code=130) from None
    held.finish()
    c = result.counts
    rate = 60.0 * result.ran / result.elapsed_s if result.elapsed_s > 0 and result.ran else 0.0
    _say(
        f"sweep {result.plan.spec.name}: {c['ok']} ok, {c['failed']} failed, {c['pending']} pending "
        f"({result.ran} run now, {result.skipped} complete already; {rate:.1f} runs/min on "
        f"{result.backend} × {result.workers}); folder {result.folder}"
    )
    if report and c["ok"]:
        _sweep_report(result.folder)
    if c["failed"] or c["pending"]:
        raise typer.Exit(code=1)


@app.command("report")
def report_cmd(
    paths: Annotated[list[Path], typer.Argument(help="run folders, scenario folders or sweep folders")],
    out: Annotated[Path, typer.Option("--out", "-o", help="the HTML file to write")] = Path("report.html"),
) -> None:
    """Write one self-contained HTML report (and a Markdown twin) for a set of runs; for one
    sweep folder, the sweep report (curves and claims over the grid)."""
    for path in paths:
        if not path.exists():
            _fail(f"{path}: no such run folder")
    if len(paths) == 1 and (paths[0] / "index.parquet").is_file() and (paths[0] / "sweep.yaml").is_file():
        _verify_runs(_sweep_runs(paths[0]), sweep=paths[0])
        _sweep_report(paths[0], out)
        return
    from gazesim.analysis import AnalysisError
    from gazesim.analysis.load import find_runs

    try:
        _verify_runs(find_runs(paths))
    except AnalysisError as exc:
        _fail(str(exc))
    _report(list(paths), out)


def _sweep_runs(folder: Path) -> list[Path]:
    """The run folders a sweep's index lists as complete."""
    from gazesim.sweep import RUNS_DIR, read_index

    try:
        index = read_index(folder)
    except Exception as exc:  # an unreadable index: the report says so itself
        _fail(
            f"{folder / 'index.parquet'}: not a readable index ({type(exc).__name__}); "
            f"gazesim sweep {folder} --resume rewrites it"
        )
    return [folder / RUNS_DIR / key for key in index.loc[index["status"] == "ok", "run"]]


@app.command("view")
def view_cmd(run: Annotated[Path, typer.Argument(help="a run folder")]) -> None:
    """Open a run's recording in the rerun viewer (or say how to)."""
    from gazesim.recording import RecordingError, view

    try:
        message = view(run)
    except RecordingError as exc:
        _fail(str(exc))
    if message:
        _say(message)


@app.command("export")
def export_cmd(
    run: Annotated[Path, typer.Argument(help="a run folder")],
    format: Annotated[str, typer.Option("--format", "-f", help="csv or parquet")] = "csv",
    out: Annotated[Path | None, typer.Option("--out", "-o", help="folder to write (default RUN/export)")] = None,
) -> None:
    """Export a run's timeline, and each agent's gaze as head-centred yaw/pitch in degrees
    (the column layout pymovements reads)."""
    from gazesim.analysis import AnalysisError
    from gazesim.analysis.export import export_run

    if format not in {"csv", "parquet"}:
        _fail(f"--format {format!r}: expected csv or parquet")
    if not run.is_dir():
        _fail(f"{run}: no such run folder")
    try:
        written = export_run(run, out, format=format)
    except AnalysisError as exc:
        _fail(str(exc))
    for path in written:
        _say(f"wrote {path}")


def _atomic_write(path: Path, text: str) -> None:
    from gazesim.storage import atomic_write

    atomic_write(path, text)


def main() -> None:
    """Entry point of the console script and ``python -m gazesim``."""
    try:
        app()
    except OSError as exc:  # an output path that cannot be made or written: the user's path, not a bug
        _error((f"{exc.filename}: " if exc.filename else "") + (exc.strerror or str(exc)))
        sys.exit(2)
