"""Parameter sweeps: the cross product of case-field values, every case validated
before anything runs, each run by the ordinary driver into its own run file on a
Dask cluster (a LocalCluster on this machine by default, or an existing scheduler),
and one summary of all of them.

    sphflume sweep CASE.toml --vary wavemaker.period=0.6:1.4:9 --vary body[0].corner_radius=0,0.02

Cases with bodies get companion runs without the bodies (one per distinct set of the
non-body values, shared across body variants), so that each response is normalised by
the wave that reaches the body. A rerun skips completed runs and resumes interrupted
ones from their checkpoints; a case that fails numerically is reported in the summary
with its message and the others go on. Ctrl-C (SIGINT) or SIGTERM stops the running
cases at their next record, each with a checkpoint, and starts no more; a second one
stops at once (the cases then resume from their last periodic checkpoint)."""
from __future__ import annotations

import csv
import itertools
import json
import logging
import math
import os
import signal
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np

from .case import load_case, parse_override
from .errors import CaseError, RunInterrupted
from .stop_signals import StopRequest

STOP_FILE_NAME = ".sweep_stop"   # created in the sweep's directory on SIGINT; the runs poll it
SUMMARY_FIELDS = ("index", "name", "status", "message", "values", "wave_period", "wave_height", "kh",
                  "body_width_over_L", "heave_height", "rao_target", "incident_height", "rao_incident",
                  "phase_lag_deg", "transmission", "reflection", "peak_water_speed", "front_x_end", "wall_seconds",
                  "run_file", "companion_file")


@dataclass
class SweepCase:
    index: int
    name: str
    values: dict[str, str]            # field -> value as given on the command line
    overrides: list[str]              # base overrides + the varied values
    run_file: Path
    companion_file: Path | None = None   # shared by the cases that differ only in body fields


@dataclass
class Sweep:
    case_file: Path
    outdir: Path
    cases: list[SweepCase]
    companions: dict[str, tuple[list[str], Path]] = field(default_factory=dict)


def parse_vary(spec: str) -> tuple[str, list[str]]:
    """'FIELD=V1,V2,...' or 'FIELD=start:stop:count' -> (FIELD, [values as text])."""
    if "=" not in spec:
        raise CaseError(f"--vary {spec!r}: expected FIELD=V1,V2,... or FIELD=start:stop:count")
    key, text = (s.strip() for s in spec.split("=", 1))
    parse_override(f"{key}=0")   # the field name's syntax
    if not text:
        raise CaseError(f"--vary {spec!r}: no values")
    if text.count(":") == 2 and "," not in text:
        try:
            start, stop, count = text.split(":")
            a, b, n = float(start), float(stop), int(count)
        except ValueError:
            raise CaseError(f"--vary {spec!r}: start:stop:count needs two numbers and a whole count") from None
        if n < 1 or not (math.isfinite(a) and math.isfinite(b)):
            raise CaseError(f"--vary {spec!r}: count must be >= 1 and start, stop finite")
        return key, [f"{float(v):.12g}" for v in np.linspace(a, b, n)]
    values = [v.strip() for v in text.split(",")]
    if any(not v for v in values):
        raise CaseError(f"--vary {spec!r}: an empty value")
    return key, values


def _is_body_field(key: str) -> bool:
    return key.split(".")[0].split("[")[0] == "body"


def build_sweep(case_file: str | Path, varies: list[str], base: list[str], outdir: str | Path) -> Sweep:
    """The cross product of the --vary values, each case loaded and validated (a bad
    value raises CaseError naming the field and the value) before anything runs."""
    case_file, outdir = Path(case_file), Path(outdir)
    axes = [parse_vary(v) for v in varies]
    if not axes:
        raise CaseError("--vary: give at least one FIELD=V1,V2,...")
    keys = [k for k, _ in axes]
    if len(set(keys)) != len(keys):
        raise CaseError(f"--vary: a field is varied twice ({', '.join(sorted(k for k in keys if keys.count(k) > 1))})")
    sweep = Sweep(case_file, outdir, [])
    stem = load_case(case_file, base).case.name
    for i, combo in enumerate(itertools.product(*[vals for _, vals in axes])):
        values = dict(zip(keys, combo))
        overrides = list(base) + [f"{k}={v}" for k, v in values.items()]
        try:
            case = load_case(case_file, overrides)
            twin = case.companion() if case.bodies else None
        except CaseError as exc:
            raise CaseError(f"{exc} (sweep case {i}: {', '.join(f'{k}={v}' for k, v in values.items())})") from None
        sc = SweepCase(i, f"{stem}_{i:03d}", values, overrides, outdir / f"{stem}_{i:03d}.h5")
        if twin is not None:
            key = json.dumps([o for o in overrides if not _is_body_field(o.split("=", 1)[0])])
            if key not in sweep.companions:
                sweep.companions[key] = (json.loads(key), outdir / f"{stem}_incident_{len(sweep.companions):03d}.h5")
            sc.companion_file = sweep.companions[key][1]
        sweep.cases.append(sc)
    return sweep


# ---------------------------------------------------------------- one run (on a worker)
def run_one(case_file: str, overrides: list[str], out: str, companion: bool = False,
            stop_file: str | None = None) -> dict:
    """Run (or skip, or resume) one case; never raises for a numerical failure. Once
    stop_file exists, a running case stops at its next record with a checkpoint and one
    not yet started does not start."""
    from .errors import SimulationError
    from .run import run_case
    from .output import checkpoint_path
    from .runfile import check_run_file
    out_path = Path(out)
    case = load_case(case_file, overrides)
    if companion:
        case = case.companion()
    if out_path.exists():
        try:
            attrs = check_run_file(out_path)
            if attrs["status"] == "completed":
                return dict(status="completed", message="", wall_seconds=float(attrs.get("wall_seconds", 0.0)),
                            skipped=True)
        except CaseError:
            pass   # damaged or foreign: run it again
    stop = Path(stop_file) if stop_file else None
    if stop is not None and stop.exists():
        return dict(status="not started", message="the sweep was stopped", wall_seconds=float("nan"),
                    skipped=False)
    resume = out_path.exists() and checkpoint_path(out_path).exists()
    if out_path.exists() and not resume:
        out_path.unlink()
    try:
        res = run_case(case, out_path, progress=False, resume=resume, checkpoint_every=60.0, stop_file=stop)
        return dict(status="completed", message="", wall_seconds=res.wall_seconds, skipped=False)
    except SimulationError as exc:
        return dict(status="failed", message=str(exc), wall_seconds=float("nan"), skipped=False)
    except RunInterrupted as exc:
        # the sweep's own message says how to go on
        return dict(status="interrupted", message=str(exc).removesuffix("; continue it with --resume"),
                    wall_seconds=float("nan"), skipped=False)


def summarise(sc: SweepCase, status: dict) -> dict:
    """One summary row from a case's run file (and its companion's)."""
    from .waves import wavenumber
    row = {k: "" for k in SUMMARY_FIELDS}
    row.update(index=sc.index, name=sc.name, status=status["status"], message=status["message"],
               values=json.dumps(sc.values), run_file=str(sc.run_file),
               companion_file=str(sc.companion_file or ""), wall_seconds=status.get("wall_seconds", float("nan")))
    if not sc.run_file.exists():
        return row
    with h5py.File(sc.run_file, "r") as f:
        if "front_x" in f.get("series", {}) and f["series/front_x"].shape[0]:
            row["front_x_end"] = float(f["series/front_x"][-1])
        has_body = "bodies" in f and len(f["bodies"]) > 0
        if "wave_height" in f.attrs:
            T, H, d = float(f.attrs["wave_period"]), float(f.attrs["wave_height"]), float(f.attrs["still_water_level"])
            k = wavenumber(T, d)
            row.update(wave_period=T, wave_height=H, kh=k * d)
            if has_body:
                width = float(next(iter(f["bodies"].values())).attrs["width"])
                row["body_width_over_L"] = width * k / (2 * math.pi)
    if has_body and status["status"] == "completed":
        from .body_analysis import analyse_body, peak_water_speed
        try:
            companion = sc.companion_file if sc.companion_file and sc.companion_file.exists() else None
            res = analyse_body(sc.run_file, companion)
            row.update(heave_height=2 * res.response.heave_amplitude, rao_target=res.rao_target)
            inc = next((w for w in res.incident if w.method == "companion"), None)
            split = next((w for w in res.incident if w.method != "companion"), None)
            if inc is not None:
                row.update(incident_height=inc.height, rao_incident=res.rao(inc), phase_lag_deg=res.phase_lag_deg,
                           transmission=res.transmission)
            if split is not None:
                row["reflection"] = split.reflection
            row["peak_water_speed"] = peak_water_speed(sc.run_file).speed
        except (ValueError, KeyError) as exc:
            row["message"] = f"analysis: {exc}"
    return row


def write_summary(rows: list[dict], outdir: Path) -> tuple[Path, Path]:
    rows = sorted(rows, key=lambda r: r["index"])
    csv_path, h5_path = outdir / "summary.csv", outdir / "summary.h5"
    with open(csv_path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=SUMMARY_FIELDS)
        w.writeheader()
        for r in rows:
            w.writerow(r)
    with h5py.File(h5_path, "w") as f:
        for key in SUMMARY_FIELDS:
            vals = [r[key] for r in rows]
            numeric = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals)
            if numeric:
                f[key] = np.asarray(vals, dtype=float)
            else:
                f[key] = np.asarray(["" if v is None else str(v) for v in vals], dtype=h5py.string_dtype())
    return csv_path, h5_path


# ---------------------------------------------------------------- the sweep
class _SweepStop(StopRequest):
    """The sweep's SIGINT/SIGTERM handler. The runs sit in worker threads of other
    processes, where no handler can reach them, so the first signal creates a file that
    each run polls at every record; the second stops at once."""

    def __init__(self, path: Path, echo) -> None:
        super().__init__()
        self.path, self.echo = path, echo
        self.hard = False

    def __call__(self, signum: int, frame) -> None:
        if self.signum is not None:
            self.hard = True   # read by the driver's loop: raising here would land inside Dask's machinery
            return
        self.signum = signum
        self.path.write_text(str(int(signum)))   # the runs record this signal
        self.echo(f"{signal.Signals(signum).name}: the running cases stop at their next record with a checkpoint "
                  "and no more start (once more to stop at once)")


def _local_cluster(workers: int):
    """A LocalCluster whose worker processes ignore SIGINT: Ctrl-C in a terminal reaches
    the whole process group, and a worker killed by it would take its run's last records
    with it; the driver's handler stops the runs instead."""
    from dask.distributed import LocalCluster
    main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None
    try:
        # ":0": the scheduler's HTTP server on any free port, so a second sweep does not warn
        # silence_logs: the workers' warnings about the tasks a stop at once cancels are not news
        return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                            silence_logs=logging.ERROR)
    finally:
        if main:
            signal.signal(signal.SIGINT, previous)


def _as_finished(futures, stop: _SweepStop, poll: float = 0.2):
    """The futures as they finish, until all have or a second signal asks to stop at once
    (a polling loop, so that the signal handler never has to raise inside Dask's waits)."""
    pending = list(futures)
    while pending and not stop.hard:
        finished = [f for f in pending if f.done()]
        if not finished:
            time.sleep(poll)
            continue
        for fut in finished:
            pending.remove(fut)
            yield fut


def run_sweep(sweep: Sweep, workers: int | None = None, threads: int | None = None,
              scheduler: str | None = None, echo=print) -> list[dict]:
    """Run every companion and case on Dask; returns the summary rows (also written)."""
    from dask.distributed import Client
    sweep.outdir.mkdir(parents=True, exist_ok=True)
    stop = _SweepStop(sweep.outdir / STOP_FILE_NAME, echo)
    stop.path.unlink(missing_ok=True)   # left by a sweep stopped at once
    cores = os.cpu_count() or 1
    if scheduler is None:
        if workers is None and threads is None:
            workers = max(1, min(cores, len(sweep.cases) + len(sweep.companions)))
        workers = workers or max(1, cores // (threads or 1))
        threads = threads or max(1, cores // workers)
        # OpenMP reads OMP_NUM_THREADS when a worker process loads the core
        os.environ["OMP_NUM_THREADS"] = str(threads)
    total = len(sweep.companions) + len(sweep.cases)
    counts: dict[str, int] = {}
    cluster = client = None
    stop.install()
    try:
        if scheduler is None:
            cluster = _local_cluster(workers)
            client = Client(cluster)
        else:
            client = Client(scheduler)
        echo(f"sweep: {len(sweep.cases)} cases + {len(sweep.companions)} companion runs -> {sweep.outdir} "
             f"({'scheduler ' + scheduler if scheduler else f'{workers} workers x {threads} threads'})")
        stop_file = str(stop.path)
        futures = {}
        for key, (ov, path) in sweep.companions.items():
            futures[client.submit(run_one, str(sweep.case_file), ov, str(path), True, stop_file,
                                  pure=False)] = ("companion", key)
        for sc in sweep.cases:
            futures[client.submit(run_one, str(sweep.case_file), sc.overrides, str(sc.run_file), False, stop_file,
                                  pure=False)] = ("case", sc)
        status: dict[int, dict] = {}
        done = failed = reused = 0
        t0 = time.perf_counter()
        for fut in _as_finished(futures, stop):
            kind, what = futures[fut]
            try:
                st = fut.result()
            except Exception as exc:   # a worker lost, or an error outside the numerics
                st = dict(status="failed", message=f"{type(exc).__name__}: {exc}", wall_seconds=float("nan"))
            done += 1
            counts[st["status"]] = counts.get(st["status"], 0) + 1
            failed += st["status"] == "failed"
            reused += bool(st.get("skipped"))
            if kind == "case":
                status[what.index] = st
            elapsed = time.perf_counter() - t0
            # runs reused from an earlier sitting take no time: estimate from the ones run
            ran = done - reused
            eta_text = f"ETA {elapsed / ran * (total - done):.0f} s" if ran else "ETA -"
            if stop.signum is not None:
                eta_text = "stopping"
            label = what.name if kind == "case" else f"companion {Path(sweep.companions[what][1]).name}"
            if st["status"] == "not started":
                continue
            echo(f"  [{done}/{total}] {label}: {st['status']}{' (reused)' if st.get('skipped') else ''}"
                 f"{': ' + st['message'] if st['message'] else ''}; {failed} failed, {eta_text}")
    finally:
        stop.restore()
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
        stop.path.unlink(missing_ok=True)
    if stop.signum is not None:
        name = signal.Signals(stop.signum).name
        if stop.hard:
            raise RunInterrupted(f"sweep stopped at once by a second {name}; the cases that were running resume "
                                 "from their last checkpoint (taken every 60 s) when the same command is run again",
                                 stop.signum)
        told = ", ".join(f"{n} {what}" for what, n in sorted(counts.items()))
        raise RunInterrupted(f"sweep stopped by {name} ({told} of {total} runs), no summary written; run the same "
                             "command again to resume", stop.signum)
    rows = [summarise(sc, status[sc.index]) for sc in sweep.cases]
    csv_path, h5_path = write_summary(rows, sweep.outdir)
    from .plots import plot_response_curves
    curves = sweep.outdir / "response_curves.png"
    echo(f"summary: {csv_path}, {h5_path}" + (f", {curves}" if plot_response_curves(rows, curves) else ""))
    return rows
