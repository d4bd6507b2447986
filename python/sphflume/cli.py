"""sphflume command line.

    sphflume run CASE.toml [-o OUT.h5] [--dx DX] [--kernel K] [--t-end T] [--set SECTION.FIELD=VALUE ...]
                           [--companion | --incident RUN.h5]  heave RAO against the wave that reaches the body
    sphflume analyse OUT.h5 [--incident RUN.h5]         body response against the target and incident wave;
                                                        an irregular sea's Hm0 and Tp at each gauge
    sphflume plot OUT.h5 [--field p|speed]
    sphflume prepare CASE.toml -o RUN.h5                  input for the standalone solver
    sphflume solve RUN.h5 [--resume]                      run it with sphflume-solve (no Python in the step loop)
    sphflume kernels CASE.toml [-o DIR] [--dx DX] [...]   the case with each kernel, records overlaid
    sphflume check CASE.toml [overrides]
    sphflume sweep CASE.toml --vary FIELD=V1,V2,... [--vary ...]   cases on Dask, summary.csv/h5

Exit status: 0 success, 2 invalid input (the message names the field and the
value), 3 the simulation failed numerically (the file keeps every snapshot up to
the last good state), 130 / 143 stopped by SIGINT / SIGTERM (status "interrupted",
a checkpoint: continue with --resume)."""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

EXIT_INPUT, EXIT_NUMERICS = 2, 3


def _overrides(args: argparse.Namespace) -> list[str]:
    ov = []
    for flag, key, quote in (("dx", "resolution.dx", False), ("kernel", "physics.kernel", True),
                             ("viscosity", "physics.viscosity", True), ("boundary", "boundary.model", True),
                             ("t_end", "time.t_end", False), ("cfl", "time.cfl", False)):
        v = getattr(args, flag, None)
        if v is not None:
            ov.append(f'{key}="{v}"' if quote else f"{key}={v}")
    return ov + list(args.set or [])


def _add_case_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("case", help="case file (TOML); see cases/ and the README's field reference")
    p.add_argument("--dx", type=float, help="particle spacing [m] (resolution.dx)")
    p.add_argument("--kernel", help="gaussian | cubic | wendland | quadratic (physics.kernel)")
    p.add_argument("--viscosity", help="artificial | laminar | riemann (physics.viscosity)")
    p.add_argument("--boundary", help="dbc | repulsive (boundary.model)")
    p.add_argument("--t-end", dest="t_end", type=float, help="simulated time [s] (time.t_end)")
    p.add_argument("--cfl", type=float, help="CFL number (time.cfl)")
    p.add_argument("--set", action="append", metavar="SECTION.FIELD=VALUE",
                   help="override any case field, e.g. --set physics.alpha=0.1 (repeatable)")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="sphflume",
        description="A 2D numerical wave flume on weakly-compressible SPH. Describe a tank in a short "
                    "TOML file, run it, open the HDF5 result (or its XDMF sidecar in ParaView).")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run a case and write OUT.h5 (+ OUT.xdmf)")
    _add_case_args(r)
    r.add_argument("-o", "--output", help="output file (default: runs/<case name>.h5)")
    r.add_argument("--overwrite", action="store_true", help="replace an existing output file")
    r.add_argument("--resume", action="store_true",
                   help="continue an interrupted run of this case from OUT.h5.checkpoint")
    r.add_argument("--checkpoint-every", type=float, default=60.0, metavar="SECONDS",
                   help="wall seconds between checkpoints (default 60; 0 = after every snapshot)")
    r.add_argument("--threads", type=int, help="OpenMP threads (default: OMP_NUM_THREADS or all cores)")
    r.add_argument("--no-progress", action="store_true", help="no progress bar")
    r.add_argument("--plot", action="store_true", help="draw the standard plots after the run")
    r.add_argument("--companion", action="store_true",
                   help="with bodies: also run the same flume without them (same dx and numerics) into "
                        "OUT_incident.h5, and normalise the body's response by the wave it gives at the body")
    r.add_argument("--incident", metavar="RUN.h5",
                   help="with bodies: an existing run of the flume without them, to normalise by")
    an = sub.add_parser("analyse", help="a body's heave against the target wave and the wave that reaches it "
                                        "(companion run and two-gauge split; stored in OUT.h5 /analysis), or an "
                                        "irregular sea's spectrum, Hm0 and Tp at each gauge")
    an.add_argument("run_file", help="an OUT.h5 with a floating body or an irregular sea")
    an.add_argument("--incident", metavar="RUN.h5", help="a run of the same flume without the bodies")
    c = sub.add_parser("check", help="validate a case file without running it")
    _add_case_args(c)
    pr = sub.add_parser("prepare", help="write RUN.h5 for the standalone solver (sphflume-solve RUN.h5)")
    _add_case_args(pr)
    pr.add_argument("-o", "--output", help="run file (default: runs/<case name>.h5)")
    pr.add_argument("--overwrite", action="store_true", help="replace an existing file")
    pr.add_argument("--companion", action="store_true",
                    help="also prepare RUN_incident.h5, the same flume without the bodies (solve both, then "
                         "'sphflume analyse RUN.h5 --incident RUN_incident.h5')")
    so = sub.add_parser("solve", help="run a prepared RUN.h5 with the standalone solver")
    so.add_argument("run_file", help="a RUN.h5 written by 'sphflume prepare'")
    so.add_argument("--resume", action="store_true", help="continue from RUN.h5.checkpoint after an interruption")
    so.add_argument("--checkpoint-every", type=float, default=None, metavar="SECONDS",
                    help="wall seconds between checkpoints (default 60; 0 = after every snapshot)")
    so.add_argument("--threads", type=int, help="OpenMP threads")
    so.add_argument("--plot", action="store_true", help="draw the standard plots after the run")
    k = sub.add_parser("kernels", help="run a case with the Gaussian, cubic and Wendland kernels and overlay "
                                      "the wave and heave records (the paper's figures 5-7)")
    _add_case_args(k)
    k.add_argument("-o", "--output-dir", default="runs/kernels", help="directory for the three runs and plots")
    k.add_argument("--kernels", default="gaussian,cubic,wendland", help="comma-separated kernels to run")
    k.add_argument("--overwrite", action="store_true", help="replace existing runs (default: reuse them)")
    k.add_argument("--resume", action="store_true",
                   help="continue runs that were interrupted (from their checkpoints) instead of refusing them")
    k.add_argument("--no-progress", action="store_true", help="no progress bar")
    sw = sub.add_parser("sweep", help="the cross product of --vary values, each case run on Dask; summary.csv/h5")
    _add_case_args(sw)
    sw.add_argument("--vary", action="append", metavar="FIELD=V1,V2,...|start:stop:count", default=[],
                    help="a case field and its values (repeat for a cross product), e.g. "
                         "--vary wavemaker.period=0.6:1.4:9 --vary body[0].corner_radius=0,0.02")
    sw.add_argument("-o", "--output-dir", help="directory for the runs and the summary (default: runs/sweep_<case>)")
    sw.add_argument("--workers", type=int, help="Dask workers on this machine (default: cores used once)")
    sw.add_argument("--threads", type=int, help="OpenMP threads per run (default: cores / workers)")
    sw.add_argument("--scheduler", metavar="ADDRESS", help="submit to an existing Dask scheduler (e.g. one "
                    "started by dask-jobqueue on a SLURM/PBS cluster) instead of a LocalCluster")
    sw.add_argument("--dry-run", action="store_true", help="validate and list the cases, run nothing")
    pl = sub.add_parser("plot", help="draw snapshots and energy history of a run file as PNG")
    pl.add_argument("run_file", help="an OUT.h5 written by 'sphflume run'")
    pl.add_argument("--field", choices=("p", "speed"), default="p", help="colour particles by this")
    pl.add_argument("--count", type=int, default=6, help="number of snapshots to draw")
    pl.add_argument("--incident", metavar="RUN.h5", help="companion run without the bodies: the wave-at-body "
                    "figure shows its record at the body")
    return p


def _writable(directory: Path, field: str) -> None:
    """The directory an output goes to exists (or can be made) and can be written."""
    from .errors import CaseError
    d = directory if str(directory) else Path(".")
    probe = d
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    if not probe.is_dir():
        raise CaseError(f"{field}: {str(d)!r} is not a directory")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise CaseError(f"{field}: cannot write in {str(probe)!r} (permission denied)")


def _plot(run_file: Path, field: str, count: int, incident: Path | None = None) -> list[Path]:
    from .plots import (plot_body_fields, plot_energy, plot_gauge_spectra, plot_gauges, plot_heave, plot_snapshots,
                        plot_wave_at_body)
    stem = run_file.with_suffix("")
    out = [plot_snapshots(run_file, f"{stem}_snapshots_{field}.png", field=field, count=count),
           plot_energy(run_file, f"{stem}_energy.png"),
           plot_gauges(run_file, f"{stem}_gauges.png"),
           plot_gauge_spectra(run_file, f"{stem}_spectra.png"),
           plot_wave_at_body([run_file], ["sphflume"], f"{stem}_wave_at_body.png", incident=incident),
           plot_heave([run_file], ["sphflume"], f"{stem}_heave.png"),
           plot_body_fields(run_file, f"{stem}_body_fields.png")]
    return [p for p in out if p is not None]


def _print_contact_summary(run_file: Path) -> None:
    """For each body that touched the walls or another body: when first, for how much of
    the run after that, and the largest contact force against its weight."""
    import tomllib

    import h5py
    import numpy as np
    from .case import Physics
    with h5py.File(run_file, "r") as f:
        gravity = tomllib.loads(f.attrs.get("case_toml", "")).get("physics", {}).get("gravity", Physics().gravity)
        for name, g in (f["bodies"].items() if "bodies" in f else ()):
            if "contact_fx" not in g:
                continue
            t = g["time"][:]
            force = np.hypot(g["contact_fx"][:], g["contact_fz"][:])
            touching = force > 0
            if not touching.any():
                continue
            first = int(np.argmax(touching))
            weight = float(g.attrs["mass"]) * gravity
            print(f"body '{name}' touched the bed, a wall or another body at t = {t[first]:.3f} s; in contact at "
                  f"{100 * touching[first:].mean():.0f}% of the samples after that, largest contact force "
                  f"{force.max():.3g} N/m ({force.max() / weight:.2f} x its weight in air)")


def _print_body_summary(run_file: Path, incident: Path | None = None) -> None:
    import h5py
    _print_contact_summary(run_file)
    with h5py.File(run_file, "r") as f:
        if "bodies" not in f or not len(f["bodies"]) or "wave_height" not in f.attrs:
            return
        dx = float(f.attrs["dx"])
    from .body_analysis import analyse_body, peak_water_speed
    try:
        res = analyse_body(run_file, incident)
    except ValueError as exc:
        from .errors import CaseError
        raise CaseError(f"--incident: {exc}") from None
    r = res.response
    print(f"body '{r.name}', steady window {r.window[0]:.2f}-{r.window[1]:.2f} s: heave {200 * r.heave_amplitude:.2f} cm "
          f"(first harmonic, peak to trough; zero crossings {100 * r.heave_height:.2f} cm), heave period "
          f"{r.heave_period:.3f} s, peak heave speed {r.peak_heave_speed:.3f} m/s")
    print(f"  RAO against the target wave H = {100 * r.wave_height:.2f} cm: {res.rao_target:.3f}")
    for w in res.incident:
        extra = f", K_r = {w.reflection:.3f}" if w.method != "companion" else ""
        print(f"  RAO against the incident wave at the body ({w.method}: {w.source}, {w.window[0]:.2f}-"
              f"{w.window[1]:.2f} s): H_inc = {100 * w.height:.2f} cm, RAO {res.rao(w):.3f}{extra}")
    if not res.incident:
        print("  no incident-wave estimate: run with --companion, or give two gauges ahead of the body "
              "0.05-0.45 L apart")
    if res.phase_lag_deg == res.phase_lag_deg:
        print(f"  heave lags the incident wave at the body by {res.phase_lag_deg:.1f} deg")
    if res.transmission == res.transmission:
        print(f"  transmission K_t = {res.transmission:.3f} (gauge {res.transmission_gauge!r} against the "
              "companion run's wave there)")
    near = peak_water_speed(run_file, reach=3 * dx)
    wide = peak_water_speed(run_file, reach=0.1)
    for label, p in ((f"within 3 dx ({3 * dx:.3g} m)", near), ("within 0.1 m", wide)):
        print(f"  peak water speed {label} of the box: {p.speed:.3f} m/s "
              f"({p.speed / r.peak_heave_speed:.2f} x peak heave speed) at t = {p.time:.2f} s, "
              f"({p.x:.3f}, {p.z:.3f}) m: {p.where}")


def _print_sea_states(run_file: Path) -> None:
    import h5py
    from .irregular import gauge_sea_states
    with h5py.File(run_file, "r") as f:
        hs, tp, kind = float(f.attrs["wave_height"]), float(f.attrs["wave_period"]), f.attrs["spectrum"]
    print(f"irregular sea ({kind}, target Hs = {100 * hs:.2f} cm, Tp = {tp:g} s); spectra by Welch over 16 Tp windows:")
    for g in gauge_sea_states(run_file):
        if g["f"] is None:
            print(f"  {g['name']} (x = {g['x']:g} m): record after the sea develops too short ({g['duration']:.1f} s)")
        else:
            print(f"  {g['name']} (x = {g['x']:g} m, {g['duration']:.1f} s): Hm0 = {100 * g['hm0']:.2f} cm "
                  f"({g['hm0'] / hs:.3f} x Hs), Tp = {g['tp']:.3f} s ({g['tp'] / tp:.3f} x Tp); "
                  f"linear theory of the same components over the same record: Hm0 = {100 * g['hm0_linear']:.2f} cm "
                  f"(measured / linear {g['hm0'] / g['hm0_linear']:.3f})")


def _run_sweep(args: argparse.Namespace) -> int:
    from .errors import CaseError
    from .sweep import build_sweep, run_sweep
    if args.workers is not None and args.workers < 1:
        raise CaseError(f"--workers: must be >= 1, got {args.workers}")
    if args.scheduler and (args.workers or args.threads):
        raise CaseError("--scheduler with --workers/--threads: the cluster's own workers run the cases")
    from .case import load_case
    name = load_case(args.case, _overrides(args)).case.name
    outdir = Path(args.output_dir) if args.output_dir else Path("runs") / f"sweep_{name}"
    _writable(outdir, "--output-dir")
    sweep = build_sweep(args.case, args.vary, _overrides(args), outdir)   # every case validated first
    for sc in sweep.cases:
        print(f"  {sc.name}: {', '.join(f'{k}={v}' for k, v in sc.values.items())}")
    if args.dry_run:
        print(f"{len(sweep.cases)} cases + {len(sweep.companions)} companion runs valid; nothing run (--dry-run)")
        return 0
    rows = run_sweep(sweep, workers=args.workers, threads=args.threads, scheduler=args.scheduler)
    failed = [r for r in rows if r["status"] != "completed"]
    return EXIT_NUMERICS if failed else 0


def _run_kernels(args: argparse.Namespace) -> int:
    from .case import load_case
    from .errors import CaseError
    from .plots import plot_heave, plot_wave_at_body
    from .run import run_case
    kernels = [k.strip() for k in args.kernels.split(",") if k.strip()]
    outdir = Path(args.output_dir)
    _writable(outdir, "--output-dir")
    runs = []
    for kern in kernels:
        case = load_case(args.case, _overrides(args) + [f'physics.kernel="{kern}"'])
        for w in case.warnings:
            print(f"warning: {w}", file=sys.stderr)
        out = outdir / f"{case.case.name}_{kern}.h5"
        if args.resume and args.overwrite:
            raise CaseError("--resume and --overwrite: choose one (continue the runs, or start them again)")
        done = False
        if out.exists() and not args.overwrite:
            from .runfile import check_run_file
            done = str(check_run_file(out, "--output-dir")["status"]) == "completed"
            if not done and not args.resume:
                raise CaseError(f"--output-dir: {str(out)!r} exists but did not complete; pass --resume to continue "
                                "it or --overwrite to rerun it")
        if done:
            print(f"{out}: exists, reused (pass --overwrite to rerun)")
        elif out.exists() and args.resume:
            print(f"resuming {case.case.name} with the {kern} kernel -> {out}")
            res = run_case(case, out, progress=not args.no_progress and None, resume=True)
            print(f"  {res.steps} steps, {res.wall_seconds:.1f} s wall")
        else:
            print(f"running {case.case.name} with the {kern} kernel -> {out}")
            res = run_case(case, out, progress=not args.no_progress and None)
            print(f"  {res.steps} steps, {res.wall_seconds:.1f} s wall")
        runs.append(out)
        _print_body_summary(out)
    if not runs:
        raise CaseError(f"--kernels: no kernel given in {args.kernels!r}")
    name = runs[0].stem.rsplit("_", 1)[0]
    for p in (plot_wave_at_body(runs, kernels, outdir / f"{name}_kernels_wave.png"),
              plot_heave(runs, kernels, outdir / f"{name}_kernels_heave.png")):
        if p is not None:
            print(p)
    return 0


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if getattr(args, "threads", None) is not None:
        if args.threads < 1:
            print(f"error: --threads: must be >= 1, got {args.threads}", file=sys.stderr)
            return EXIT_INPUT
        os.environ["OMP_NUM_THREADS"] = str(args.threads)  # before the core is loaded
    from .errors import CaseError, RunInterrupted, SimulationError

    try:
        from .runfile import check_run_file, status_note, upgrade_solver_input
        if args.command == "plot":
            run_file = Path(args.run_file)
            attrs = check_run_file(run_file)
            incident = Path(args.incident) if args.incident else None
            if incident is not None:
                check_run_file(incident, "--incident")
            if args.count < 1:
                raise CaseError(f"--count: must be >= 1, got {args.count}")
            _writable(run_file.parent, "run_file")
            note = status_note(attrs, run_file)
            if note:
                print(f"note: {note}", file=sys.stderr)
            for out in _plot(run_file, args.field, args.count, incident):
                print(out)
            return 0
        if args.command == "kernels":
            return _run_kernels(args)
        if args.command == "sweep":
            return _run_sweep(args)
        if args.command == "analyse":
            run_file = Path(args.run_file)
            incident = Path(args.incident) if args.incident else None
            attrs = check_run_file(run_file)
            if incident is not None:
                check_run_file(incident, "--incident")
            import h5py
            with h5py.File(run_file, "r") as f:
                has_body = "bodies" in f and len(f["bodies"]) > 0 and "wave_height" in f.attrs
                irregular = f.attrs.get("spectrum", "none") != "none" and "gauges" in f and len(f["gauges"]) > 0
            if not has_body and not irregular:
                raise CaseError(f"run_file: {str(run_file)!r} has no floating body in waves, nor an irregular "
                                "sea at gauges, to analyse")
            note = status_note(attrs, run_file)
            if note:
                print(f"note: {note}", file=sys.stderr)
            if irregular:
                _print_sea_states(run_file)
            if has_body:
                _print_body_summary(run_file, incident)
            return 0
        if args.command == "solve":
            from .standalone import read_status, run_solver
            run_file = Path(args.run_file)
            if not run_file.exists():
                raise CaseError(f"run_file: {str(run_file)!r} does not exist (write it with 'sphflume prepare')")
            if args.checkpoint_every is not None and args.checkpoint_every < 0:
                raise CaseError(f"--checkpoint-every: must be >= 0 seconds, got {args.checkpoint_every:g}")
            upgraded = upgrade_solver_input(run_file)
            if upgraded:
                print(f"note: {upgraded}", file=sys.stderr)
            attrs = check_run_file(run_file, need_solver_input=True)
            if str(attrs["status"]) == "completed":
                raise CaseError(f"run_file: {str(run_file)!r} has already completed; nothing to "
                                f"{'resume' if args.resume else 'run'} (prepare it again to rerun)")
            _writable(run_file.parent, "run_file")
            code = run_solver(run_file, resume=args.resume, checkpoint_every=args.checkpoint_every,
                              threads=args.threads)
            if code == 0:
                _print_body_summary(run_file)
                if args.plot:
                    for p in _plot(run_file, "p", 6):
                        print(p)
            return {0: 0, 2: EXIT_INPUT, 3: EXIT_NUMERICS}.get(code, code)
        from .case import load_case
        case = load_case(args.case, _overrides(args))
        for w in case.warnings:
            print(f"warning: {w}", file=sys.stderr)
        if args.command == "check":
            print(f"{args.case}: valid ({case.case.name}; h = {case.h:.4g} m, c0 = {case.c0:.4g} m/s)")
            return 0
        out = Path(args.output) if args.output else Path("runs") / f"{case.case.name}.h5"
        _writable(out.parent, "--output")
        resume = getattr(args, "resume", False)
        if resume and args.overwrite:
            raise CaseError("--resume and --overwrite: choose one (continue the run, or start it again)")
        if resume and not out.exists():
            raise CaseError(f"--resume: {str(out)!r} does not exist; there is nothing to resume")
        if resume:
            from .runfile import check_run_file
            if check_run_file(out, "--output")["status"] == "completed":
                raise CaseError(f"--resume: {str(out)!r} has already completed; there is nothing to resume")
        if out.exists() and not args.overwrite and not resume:
            raise CaseError(f"output: {str(out)!r} exists; pass --overwrite to replace it or --resume to continue it")
        if args.command == "prepare":
            from .standalone import prepare_case
            twin = case.companion() if args.companion else None   # validated before anything is written
            incident = out.with_name(out.stem + "_incident.h5")
            if twin is not None and incident.exists() and not args.overwrite:
                raise CaseError(f"--companion: {str(incident)!r} exists; pass --overwrite to replace it")
            prepare_case(case, out)
            print(f"wrote {out}; run it with: sphflume solve {out}")
            if twin is not None:
                prepare_case(twin, incident)
                print(f"wrote {incident} (the flume without the bodies); solve it too, then: "
                      f"sphflume analyse {out} --incident {incident}")
            return 0
        from .run import run_case
        if args.checkpoint_every < 0:
            raise CaseError(f"--checkpoint-every: must be >= 0 seconds, got {args.checkpoint_every:g}")
        incident = Path(args.incident) if args.incident else None
        if args.companion and incident is not None:
            raise CaseError("--companion and --incident: choose one (run the companion, or use an existing one)")
        if incident is not None and not incident.is_file():
            raise CaseError(f"--incident: {str(incident)!r} does not exist")
        twin = case.companion() if args.companion else None   # validated before anything runs
        res = run_case(case, out, progress=not args.no_progress and None, resume=resume,
                       checkpoint_every=args.checkpoint_every)
        print(f"wrote {res.path} ({res.steps} steps, {res.n_fluid} fluid particles, {res.wall_seconds:.1f} s wall, "
              f"{res.particle_steps_per_second:.3g} particle-steps/s)")
        if twin is not None:
            incident = out.with_name(out.stem + "_incident.h5")
            print(f"companion run without the bodies -> {incident}")
            res2 = run_case(twin, incident, progress=not args.no_progress and None, resume=resume and incident.exists(),
                            checkpoint_every=args.checkpoint_every)
            print(f"wrote {res2.path} ({res2.steps} steps, {res2.wall_seconds:.1f} s wall)")
        _print_body_summary(out, incident)
        if args.plot:
            for p in _plot(out, "p", 6, incident):
                print(p)
        return 0
    except CaseError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except SimulationError as exc:
        print(f"simulation failed: {exc}", file=sys.stderr)
        return EXIT_NUMERICS
    except RunInterrupted as exc:
        print(f"stopped: {exc}", file=sys.stderr)
        return 128 + exc.signum   # the shell's convention for a process ended by a signal


if __name__ == "__main__":
    raise SystemExit(main())
