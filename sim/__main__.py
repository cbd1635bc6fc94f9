"""``python -m sim``: run the paper's conditions and write logs, metrics, claims and figures.

    python -m sim run [--condition N] [--case XY] [--variant V] [--config FILE]
                      [--out DIR] [--engine c|python] [--quick] [--no-csv] [--no-figures]
    python -m sim figures [--out DIR]
    python -m sim table [--out DIR]

``run`` simulates the selected runs (default: every case of every variant of every file in
sim/scenarios/), writes ``<out>/<condition>/<run id>.npz`` and ``.csv``, merges their
figures into ``<out>/metrics.json`` (runs not selected keep their previous entries),
compares the run pairs of sim.claims.COMPARISONS, evaluates the claims into
``<out>/claims.md`` and ``claims.json``, renders ``<out>/figures/*.png`` and prints the
claims table. ``--condition`` takes 1, 2 (= 2a and 2b), 2a, 2b, 3, phri or a condition
name; ``--case`` a case (00, 11, explicit, ...) or a run id (11-exp); ``--variant`` ideal or
exp. ``--quick`` cuts every run to 0.5 s (a smoke test: most claims are then "not
evaluated"). ``figures`` re-renders the figures from the saved logs; ``table`` re-evaluates
the claims from metrics.json and prints them.

A progress line is shown while running when stdout is a terminal. Exit status: 0 done,
1 a run failed, 2 bad arguments or an invalid scenario file.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
import time
from pathlib import Path
from typing import Any, TextIO

from sim import config

DEFAULT_OUT = Path("out/sim")
QUICK_DURATION = 0.5
METRICS_FORMAT = "ph15-sim-metrics/1"


def _say(text: str = "", stream: TextIO | None = None) -> None:
    """The CLI's output (library modules log instead)."""
    (stream or sys.stdout).write(text + "\n")


class Progress:
    """A one-line carriage-return progress display; silent unless enabled (a TTY)."""

    def __init__(self, total: int, enabled: bool, stream: TextIO | None = None) -> None:
        self.total = total
        self.enabled = enabled
        self.stream = stream or sys.stdout
        self.t0 = time.monotonic()
        self._width = 0

    def update(self, done: int, label: str) -> None:
        if not self.enabled:
            return
        frac = done / self.total if self.total else 1.0
        bar = "#" * round(24 * frac)
        line = (f"[{bar:<24}] {done}/{self.total} {label}  "
                f"{time.monotonic() - self.t0:5.1f} s")
        pad = max(0, self._width - len(line))
        self.stream.write("\r" + line + " " * pad)
        self.stream.flush()
        self._width = len(line)

    def close(self) -> None:
        if self.enabled and self._width:
            self.stream.write("\n")
            self.stream.flush()


# --------------------------------------------------------------------------------------
# Files
# --------------------------------------------------------------------------------------


def _study_files(config_file: str | None) -> tuple[list[config.StudyFile], list[Any]]:
    """(files to run, files for the claims: the shipped ones with --config's in its place)."""
    shipped = config.load_all()
    if config_file is None:
        return shipped, shipped
    custom = config.load_file(config_file)
    merged = {f.condition: f for f in shipped}
    merged[custom.condition] = custom
    return [custom], list(merged.values())


def _read_metrics(path: Path) -> dict[str, Any]:
    if not path.exists():
        return {"format": METRICS_FORMAT, "runs": {}, "comparisons": {}}
    data = json.loads(path.read_text(encoding="utf-8"))
    if data.get("format") != METRICS_FORMAT:
        raise ValueError(f"{path}: not a {METRICS_FORMAT} file")
    return data


def _write_json(path: Path, data: Any) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=1, sort_keys=True, allow_nan=False) + "\n",
                    encoding="utf-8")


def _comparisons(out: Path, files: list[Any], metrics: dict[str, Any]) -> dict[str, Any]:
    from sim import claims
    from sim import metrics as mt
    from sim.log import Log

    by_cond = {f.condition: f for f in files}
    result: dict[str, Any] = {}
    for cond, a, b in claims.COMPARISONS:
        pa, pb = out / cond / f"{a}.npz", out / cond / f"{b}.npz"
        if cond not in by_cond or not (pa.exists() and pb.exists()):
            continue
        run = by_cond[cond].run(b)
        la, lb = Log.load_npz(pa), Log.load_npz(pb)
        c = mt.compare_runs(la, lb, run.windows.steady_window)
        if c is not None:
            c["quick"] = bool(metrics["runs"].get(cond, {}).get(b, {}).get("quick", False))
            result[f"{cond}/{a}~{b}"] = c
    return result


def _write_claims(out: Path, results: dict[str, Any], files: list[Any]) -> list[Any]:
    from sim import claims

    cl = claims.build_claims(results, files)
    (out / "claims.md").write_text(claims.render_markdown(cl, results), encoding="utf-8")
    (out / "claims.json").write_text(claims.render_json(cl), encoding="utf-8")
    return cl


# --------------------------------------------------------------------------------------
# Commands
# --------------------------------------------------------------------------------------


def cmd_run(args: argparse.Namespace) -> int:
    from sim import claims, engine
    from sim import metrics as mt

    files, claim_files = _study_files(args.config)
    try:
        runs = config.select(files, condition=args.condition, case=args.case,
                             variant=args.variant)
    except KeyError as exc:
        _say(f"error: {exc.args[0]}", sys.stderr)
        return 2
    if args.quick:
        runs = [config.quick(r, QUICK_DURATION) for r in runs]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    metrics_path = out / "metrics.json"
    results = _read_metrics(metrics_path)
    progress = Progress(len(runs), enabled=sys.stdout.isatty() and not args.no_progress)
    failed: list[str] = []
    for i, run in enumerate(runs):
        progress.update(i, f"{run.condition}/{run.run_id}")
        try:
            log = engine.run(run.scenario, args.engine)
        except ImportError as exc:  # the simulation library is missing or stale: stop
            progress.close()
            _say(f"error: {exc}", sys.stderr)
            return 2
        except Exception as exc:  # a failed run is reported, the others go on
            failed.append(f"{run.condition}/{run.run_id}: {exc}")
            logging.getLogger("sim").error("%s/%s failed: %s", run.condition, run.run_id, exc)
            continue
        base = out / run.condition / run.run_id
        log.save_npz(base.with_suffix(".npz"))
        if not args.no_csv:
            log.save_csv(base.with_suffix(".csv"))
        m = mt.case_metrics(log, run.windows, run_id=run.run_id, condition=run.condition,
                            case=run.case, variant=run.variant)
        m["engine"] = args.engine
        m["quick"] = bool(args.quick)
        results["runs"].setdefault(run.condition, {})[run.run_id] = m
    progress.update(len(runs), "done")
    progress.close()
    results["comparisons"] = _comparisons(out, claim_files, results)
    _write_json(metrics_path, results)
    cl = _write_claims(out, results, claim_files)
    written: list[Path] = []
    if not args.no_figures:
        from sim import figures

        try:
            written = figures.make_all(out)
        except ImportError as exc:
            failed.append(f"figures: {exc}")
    _say(f"{len(runs) - len(failed)} of {len(runs)} runs written under {out}/ "
         f"(metrics.json, claims.md, claims.json"
         + (f", {len(written)} figures in figures/" if written else "") + ")")
    _say()
    _say(claims.render_table(cl))
    for f in failed:
        _say(f"FAILED {f}", sys.stderr)
    return 1 if failed else 0


def cmd_figures(args: argparse.Namespace) -> int:
    from sim import figures

    out = Path(args.out)
    try:
        written = figures.make_all(out)
    except ImportError as exc:
        _say(f"error: {exc}", sys.stderr)
        return 1
    for p in written:
        _say(str(p))
    if not written:
        _say(f"no logs under {out}/: run `python -m sim run` first", sys.stderr)
        return 1
    return 0


def cmd_table(args: argparse.Namespace) -> int:
    from sim import claims

    out = Path(args.out)
    path = out / "metrics.json"
    if not path.exists():
        _say(f"{path} does not exist: run `python -m sim run` first", sys.stderr)
        return 1
    _, claim_files = _study_files(args.config)
    cl = _write_claims(out, _read_metrics(path), claim_files)
    _say(claims.render_table(cl))
    return 0


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m sim", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--out", default=str(DEFAULT_OUT),
                        help=f"output folder (default {DEFAULT_OUT})")
    common.add_argument("-v", "--verbose", action="store_true", help="log progress (INFO)")
    r = sub.add_parser("run", parents=[common], help="simulate and write everything")
    r.add_argument("--condition", help="1, 2, 2a, 2b, 3, phri or a condition name")
    r.add_argument("--case", help="case (00, 01, 10, 11, explicit, ...) or run id (11-exp)")
    r.add_argument("--variant", help=f"{config.BASE_VARIANT} or a [variants.*] name (exp)")
    r.add_argument("--config", help="one scenario file instead of sim/scenarios/*.toml")
    r.add_argument("--engine", choices=("c", "python"), default="c")
    r.add_argument("--quick", action="store_true",
                   help=f"cut every run to {QUICK_DURATION} s (smoke test)")
    r.add_argument("--no-csv", action="store_true", help="skip the CSV logs")
    r.add_argument("--no-figures", action="store_true", help="skip the figures")
    r.add_argument("--no-progress", action="store_true", help="no progress line")
    r.set_defaults(func=cmd_run)
    f = sub.add_parser("figures", parents=[common], help="render the figures from the logs")
    f.set_defaults(func=cmd_figures)
    t = sub.add_parser("table", parents=[common], help="print the claims table")
    t.add_argument("--config", help="scenario file used by the run (if not the shipped one)")
    t.set_defaults(func=cmd_table)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                        format="%(levelname)s %(name)s: %(message)s")
    try:
        return int(args.func(args))
    except config.ConfigError as exc:
        _say(f"error: {exc}", sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
