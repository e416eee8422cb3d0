"""The ``loadersim`` command."""

from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path

from . import __version__
from .config import ConfigFileError
from .mechanism import Mechanism


def _mechanism(config: str | None) -> Mechanism:
    return Mechanism.from_toml(config) if config else Mechanism.default()


def cmd_workspace(args: argparse.Namespace) -> int:
    """The workspace table (lengths, sway, mass matrix, static force at the middle, corners and edges) and a
    drawing of the middle and the corners."""
    from .drawing import draw_poses
    from .workspace import format_table, rows_as_dicts, workspace_poses, workspace_table

    mech = _mechanism(args.config)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = workspace_table(mech)
    print(f"loadersim {__version__}: workspace of the 2-DOF cab platform ({args.config or 'embedded default'})\n")
    print(format_table(rows, mech))
    dicts = rows_as_dicts(rows)
    with open(out / "workspace.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(dicts[0]))
        w.writeheader()
        w.writerows(dicts)
    (out / "workspace.json").write_text(
        json.dumps(
            {
                "version": __version__,
                "config": args.config or "embedded default",
                "poses": dicts,
                "workspace_lengths_m": mech.workspace_lengths().tolist(),
                "end_stops_m": mech.end_stops.tolist(),
            },
            indent=2,
        )
    )
    poses = [p for p in workspace_poses(mech) if p[0] == "middle" or p[0].startswith("corner")]
    png = draw_poses(mech, poses, out / "mechanism.png")
    print(f"\nwrote {out / 'workspace.csv'}, {out / 'workspace.json'}, {png}")
    return 0


def _parse_units(text: str | None) -> dict | None:
    if not text:
        return None
    out = {}
    for item in text.split(","):
        key, sep, value = item.partition("=")
        if not sep:
            raise ValueError(f"--units: expected key=value pairs like omega=deg/s,accel=g, got {item!r}")
        out[key.strip()] = value.strip()
    return out


def _parse_point(text: str | None) -> list[float] | None:
    if not text:
        return None
    try:
        v = [float(x) for x in text.split(",")]
    except ValueError:
        v = []
    if len(v) != 3:
        raise ValueError(f"--imu-point: expected x,y,z in m (loader frame), got {text!r}")
    return v


def cmd_demo(args: argparse.Namespace) -> int:
    """The main job: ride (synthetic, or --ride CSV) → plan at f_gr → closed loop → study → report."""
    from . import ride as rides
    from .job import run_job
    from .report import summary_table, write_report
    from .simulator import Simulator

    cfg = _config(args)
    Simulator(cfg)  # validates every section first; errors name file:line and field
    cfg.plan.validate()
    if args.ride:
        if not args.imu_point:
            raise ValueError("--imu-point x,y,z (the IMU's position in the loader frame, m) is required with --ride")
        kw = {}
        if args.units:
            kw["units"] = _parse_units(args.units)
        kw["imu_point_m"] = _parse_point(args.imu_point)
        ride = rides.read_csv(args.ride, **kw)
        for w in ride.warnings:
            print(f"loadersim: ride repaired: {w}", file=sys.stderr)
        if args.duration is not None and args.duration < ride.duration_s:
            ride = ride.resample(ride.rate_hz, duration_s=args.duration)
        seed = None
    else:
        kw = {"preset": args.ride_preset}
        if args.seed is not None:
            kw["seed"] = args.seed
        if args.terrain:
            kw["terrain_class"] = args.terrain
        if args.speed is not None:
            kw["speed_mps"] = args.speed
        ride = rides.synthetic(args.duration if args.duration is not None else 120.0, **kw)
        seed = ride.meta.get("seed", args.seed)
    fgr = cfg.plan.f_gr_hz if args.fgr is None else args.fgr  # the configuration's [plan] unless given
    f_gr = None if fgr <= 0 else fgr
    print(
        f"loadersim {__version__}: {ride.source}, {ride.duration_s:.1f} s → plan (f_gr = {f_gr} Hz) → closed loop "
        f"→ study → report in {args.out}  [{cfg.source}]",
        file=sys.stderr,
    )
    job = run_job(ride, cfg, f_gr, progress=not args.quiet, seed=seed)
    files = write_report(job, args.out)
    print(summary_table(job))
    print(f"\nreport: {files['report.html']} ({len(files)} files); whole run {job.meta['timings']['total_s']:.1f} s")
    return 0


def _config(args: argparse.Namespace):
    from .settings import Config

    cfg = Config.from_toml(args.config) if args.config else Config.default()
    if getattr(args, "gains", None):
        cfg = cfg.with_gains(args.gains)
    return cfg


def cmd_sizing(args: argparse.Namespace) -> int:
    """Sizing figures of the hydraulic plant for a configuration (docs/hydraulics.md)."""
    from .sizing import report

    print(report(_config(args)))
    return 0


def cmd_tune(args: argparse.Namespace) -> int:
    """Model-based gains over the operating grid (linear loop), with the report of every point."""
    from .harness.tuning import tune, write_tune_report

    cfg = _config(args)
    print(
        f"loadersim {__version__}: {'checking' if args.check else 'tuning'} the servo gains of {cfg.source} over 9 "
        "poses × 19 plants (payload × βe × valve gain, and the nominal), the controller's model as described"
    )
    if args.check:
        from .harness.tuning import check

        res = check(cfg, workers=args.workers)
    else:
        res = tune(
            cfg,
            seed=args.seed,
            workers=args.workers,
            maxiter=args.maxiter,
            global_search=args.global_search,
            progress=True,
        )
    files = write_tune_report(res, args.out)
    print(
        f"\n{'pose':<12}{'payload':>8}{'βe':>6}{'kv':>6}{'bw1 Hz':>8}{'bw4 Hz':>8}{'PM min':>8}{'GM min':>8}"
        f"{'Ms max':>8}{'|T|max':>8}{'ζ min':>7}{'ff 8Hz dB 1/4':>15}  ok"
    )
    for p in res.points:
        m = p.metrics
        print(
            f"{p.name:<12}{p.payload:>8.1f}{p.bulk_modulus:>6.1f}{p.valve_gain:>6.2f}{p.bandwidth_hz[0]:>8.2f}"
            f"{p.bandwidth_hz[1]:>8.2f}{min(m.pm_deg):>8.1f}{min(m.gm_db):>8.1f}{max(m.ms):>8.2f}{m.peak_t:>8.2f}"
            f"{m.zeta_min:>7.3f}{p.ff_gain_db_8hz[0]:>8.2f}{p.ff_gain_db_8hz[1]:>7.2f}  {'yes' if p.meets else 'NO'}"
        )
    for a, g in zip("14", res.gains, strict=True):
        print(
            f"actuator {a}: kp {g.kp:.4g} N/m, ki {g.ki:.4g} N/(m·s), kd {g.kd:.4g} N·s/m, tau_s {g.tau_s:.3g} s, "
            f"force_gain_per_n {g.force_gain_per_n:.3g} 1/N, flow_ff_gain {g.flow_ff_gain:.3g}"
        )
    ok = sum(p.meets for p in res.points)
    ffp = [p for p in res.points if p.ff_meets is not None]
    print(
        f"worst linear bandwidth {res.worst_bandwidth_hz:.2f} Hz; {ok}/{len(res.points)} points meet every loop "
        f"constraint; with feed-forward at 8 Hz within ±1.5 dB (±1 dB at the nominal plant) and 15° at "
        f"{sum(p.ff_meets for p in ffp)}/{len(ffp)} points; large-signal (2 Hz, 20/15 mm) tracking error "
        + " / ".join(f"{100 * e:.2f} %" for e in res.large_signal_error)
        + f" of the reference RMS; {res.evaluations} evaluations in {res.seconds:.0f} s"
    )
    print("wrote " + ", ".join(str(f) for f in files.values()))
    print(f"check on the nonlinear loop: loadersim bandwidth --gains {files['gains']}")
    return 0 if res.feasible else 1


def cmd_bandwidth(args: argparse.Namespace) -> int:
    """Closed-loop frequency response over the operating grid, measured on the nonlinear loop."""
    from .harness import measure_grid, write_bandwidth_report

    cfg = _config(args)
    points = measure_grid(cfg, amplitude_m=args.amplitude_mm * 1e-3, workers=args.workers, progress=True)
    files = write_bandwidth_report(points, args.out)
    from .harness.grid import bandwidth_summary, truth_label

    if args.verbose:
        print(f"{'pose':<12}{'plant':>18}{'axis':>6}{'ff':>5}{'-3 dB, Hz':>11}{'@8 Hz dB':>10}{'@8 Hz deg':>11}")
        for p in points:
            print(
                f"{p.pose:<12}{truth_label(p.truth):>18}{'14'[p.axis]:>6}{('on' if p.feedforward else 'off'):>5}"
                f"{p.bandwidth_hz:>11.2f}{p.gain_db_8hz:>10.2f}{p.phase_deg_8hz:>11.1f}"
            )
    print(bandwidth_summary(points))
    from .harness.margins import write_margins_report

    files["margins"], worst = write_margins_report(cfg, args.out)
    print(worst)
    print("wrote " + ", ".join(str(f) for f in files.values()))
    return 0


def cmd_montecarlo(args: argparse.Namespace) -> int:
    """Monte-Carlo robustness over random true plants on dask.distributed (docs/controller.md)."""
    from .harness.montecarlo import FIGURES, montecarlo

    cfg = _config(args)
    client = None
    if args.scheduler:
        from distributed import Client

        client = Client(args.scheduler)
    try:
        r = montecarlo(
            cfg, args.n, args.duration, seed=args.seed, client=client, batch_size=args.batch_size, workers=args.workers
        )
    finally:
        if client is not None:
            client.close()
    files = r.write(args.out)
    print(f"{args.n} true plants × {args.duration:g} s ({r.reference_source}); seed {args.seed}")
    print(f"{'figure':<20}" + "".join(f"{'p' + str(q):>10}" for q in (5, 50, 95, 99)))
    pct = r.percentiles()
    for k in FIGURES:
        print(f"{k:<20}" + "".join(f"{pct[k][q]:>10.4g}" for q in (5, 50, 95, 99)))
    bad = r.faulted()
    print(f"runs with a fault, not ENGAGED at the end or not run: {len(bad)} of {args.n}")
    for w in r.worst("tracking_rms_mm_4", 3):
        print(
            f"  worst actuator-4 tracking: run {w['run']}: {w['tracking_rms_mm_4']:.3f} mm RMS at payload "
            f"{w['payload']:.3f}, βe {w['bulk_modulus']:.3f}, valve gain {w['valve_gain']:.3f}, friction "
            f"{w['friction']:.2f}, offsets {1e3 * w['displacement_offset_m'][0]:+.3f}/"
            f"{1e3 * w['displacement_offset_m'][1]:+.3f} mm"
        )
    print(f"{r.timings['runs_s']:.1f} s in the runs, {r.timings['total_s']:.1f} s in all")
    print("wrote " + ", ".join(str(f) for f in files.values()))
    return 0


def cmd_excitation(args: argparse.Namespace) -> int:
    """Write an identification reference (t,s1,s4) for the controller binary (docs/controller.md)."""
    import numpy as np

    from .harness.identify import excitation

    cfg = _config(args)
    e = excitation(cfg, args.duration, amplitude_m=args.amplitude_mm * 1e-3, seed=args.seed)
    np.savetxt(args.out, np.column_stack([e.t, e.s]), delimiter=",", header="t,s1,s4", comments="", fmt="%.10g")
    print(
        f"excitation: {args.duration:g} s, {e.frequencies_hz.size} lines {e.frequencies_hz[0]:.2f}–"
        f"{e.frequencies_hz[-1]:.2f} Hz, ±{args.amplitude_mm:g} mm; peak velocity {e.peak_velocity_mps.max():.3f} "
        f"m/s, acceleration {e.peak_accel_mps2.max():.2f} m/s²; wrote {args.out}"
    )
    return 0


def cmd_identify(args: argparse.Namespace) -> int:
    """Identify the rig's plant from a controller log; write the identified config, a Bode plot and a table."""
    from pathlib import Path

    from .harness.identify import PARAMETERS, identify, read_log

    cfg = _config(args)
    found = identify(read_log(args.log), cfg)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    toml = found.config.to_toml(out / "identified.toml")
    lines = ["parameter,factor,ci95_low,ci95_high"]
    print(f"{'parameter':<14}{'factor':>9}{'95 % interval':>22}")
    for k in PARAMETERS:
        lo, hi = found.ci[k]
        lines.append(f"{k},{getattr(found, k):.6g},{lo:.6g},{hi:.6g}")
        print(f"{k:<14}{getattr(found, k):>9.4f}   [{lo:.4f}, {hi:.4f}]")
    (out / "identified.csv").write_text("\n".join(lines) + "\n")
    _bode(found, out / "identified_bode.png")
    print(
        f"{found.evaluations} closed-loop simulations; wrote {toml}, {out / 'identified.csv'}, "
        f"{out / 'identified_bode.png'}; re-tune with: loadersim tune --config {toml}"
    )
    return 0


def cmd_zero(args: argparse.Namespace) -> int:
    """Zero the length transducers on the end stops: write the sweep (reference and the configuration to run it
    with), and from its log (or, without one, a run on the simulated plant) the zeroed configuration."""
    from pathlib import Path

    import numpy as np

    from .harness.identify import read_log
    from .harness.zeroing import estimate_zero, supervisor_for, zero_sensors, zeroing_sweep

    cfg = _config(args)
    sweep_args = {"creep_mps": args.creep_mm_s * 1e-3, "overtravel_m": args.overtravel_mm * 1e-3}
    try:
        sweep = zeroing_sweep(cfg, **sweep_args)
    except ValueError as e:  # restated for the flags, which are in mm and mm/s
        raise ValueError(f"--creep-mm-s {args.creep_mm_s:g} / --overtravel-mm {args.overtravel_mm:g}: {e}") from None
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    np.savetxt(
        out / "sweep.csv",
        np.column_stack([sweep.t, sweep.s]),
        delimiter=",",
        header="t,s1,s4",
        comments="",
        fmt="%.10g",
    )
    supervisor_for(cfg, sweep).to_toml(out / "sweep.toml")
    if args.log:
        z, source = estimate_zero(read_log(args.log), cfg, sweep), args.log
    else:
        z, source = zero_sensors(cfg, **sweep_args), "the simulated plant of the configuration"
    toml = z.config.to_toml(out / "zeroed.toml")
    keys = (
        "actuator",
        "end",
        "stop_m",
        "contact_at_s",
        "reading_m",
        "contact_force_n",
        "zero_error_m",
        "stop_stiffness_npm",
        "described_stiffness_npm",
        "spread_m",
    )
    lines = [",".join(keys)] + [
        ",".join(f"{r[k]:.9g}" if isinstance(r[k], float) else str(r[k]) for k in keys) for r in z.stops
    ]
    (out / "zeroing.csv").write_text("\n".join(lines) + "\n")
    print(
        f"zeroing sweep: {sweep.t[-1]:.1f} s, creep {args.creep_mm_s:g} mm/s, overtravel {args.overtravel_mm:g} mm; "
        f"from {source}"
    )
    print(
        f"{'actuator':<10}{'stop':>6}{'stop, m':>9}{'contact force, kN':>19}{'zero error, mm':>16}"
        f"{'stop k, MN/m':>14}{'spread, µm':>12}"
    )
    for r in z.stops:
        print(
            f"{r['actuator']:<10}{r['end']:>6}{r['stop_m']:>9.4f}{r['contact_force_n'] / 1e3:>19.2f}"
            f"{1e3 * r['zero_error_m']:>+16.4f}{r['stop_stiffness_npm'] / 1e6:>14.2f}{1e6 * r['spread_m']:>12.1f}"
        )
    print(
        f"found {1e3 * z.found_m[0]:+.4f} / {1e3 * z.found_m[1]:+.4f} mm beyond the calibration (stroke check "
        f"{1e3 * z.stroke_error_m[0]:+.4f} / {1e3 * z.stroke_error_m[1]:+.4f} mm); [sensors] displacement_offset_m = "
        f"[{z.displacement_offset_m[0]:.7g}, {z.displacement_offset_m[1]:.7g}] m"
    )
    print(f"wrote {out / 'sweep.csv'}, {out / 'sweep.toml'}, {toml}, {out / 'zeroing.csv'}")
    return 0


def _bode(found, path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    f = found.frequency_hz
    keep = f > 0
    fig, ax = plt.subplots(2, 2, figsize=(11, 6), sharex=True)
    for i, name in enumerate(("actuator 1", "actuator 4")):
        for h, lab, style in (
            (found.measured_response, "measured (cross-spectra)", "-"),
            (found.fitted_response, "identified model", "--"),
        ):
            ax[0, i].semilogx(f[keep], 20 * np.log10(np.abs(h[keep, i])), style, label=lab)
            ax[1, i].semilogx(f[keep], np.degrees(np.angle(h[keep, i])), style, label=lab)
        ax[0, i].set_title(f"{name}: measured length / reference")
        ax[0, i].set_ylabel("gain, dB")
        ax[1, i].set_ylabel("phase, deg")
        ax[1, i].set_xlabel("frequency, Hz")
        ax[0, i].legend(fontsize=8)
        for a in ax[:, i]:
            a.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def _add_live_commands(sub) -> None:
    """`send` and `monitor`: the live controller's sender and telemetry view."""
    sd = sub.add_parser("send", help="replay a ride as cues over UDP to loadersim-controller --live")
    sd.add_argument("--to", required=True, help="HOST:PORT of the live controller's --listen")
    sd.add_argument("--ride", help="an IMU log (CSV, docs/ride-log.md); default: the synthetic ride of --preset")
    sd.add_argument("--imu-point", help="with --ride: the IMU's position in the loader frame, x,y,z in m")
    sd.add_argument("--preset", choices=("cab", "body"), default="cab", help="synthetic ride preset (default: cab)")
    sd.add_argument("--duration", type=float, default=60.0, help="seconds of synthetic ride (default 60)")
    sd.add_argument("--rate-hz", type=float, default=100.0, help="cue rate (default 100)")
    sd.add_argument("--stop-at", type=float, help="stop sending at this ride time, s")
    sd.add_argument(
        "--lead-in-s",
        type=float,
        default=0.0,
        help="seconds at rest before the ride, which then starts with a step as plan() starts it (default 0)",
    )
    sd.add_argument("--lockstep", action="store_true", help="as fast as the receiver takes them (for --lockstep)")
    sd.add_argument("--format", choices=("text", "binary"), default="text", help="cue datagrams (default: text)")
    sd.add_argument("--loss", type=float, default=0.0, help="drop each cue with this probability (default 0)")
    sd.add_argument("--reorder", type=float, default=0.0, help="swap a cue with the next with this probability")
    sd.add_argument("--duplicate", type=float, default=0.0, help="send a cue twice with this probability")
    sd.add_argument("--seed", type=int, default=0, help="seed of the impairments (default 0)")
    sd.set_defaults(func=cmd_send)
    mo = sub.add_parser("monitor", help="a live terminal view of loadersim-controller --live's telemetry")
    mo.add_argument("--listen", help="HOST:PORT the controller's --telemetry sends to")
    mo.add_argument("--replay", help="a recorded telemetry stream (JSON lines) to show instead")
    mo.add_argument("--record", help="with --listen: also write every datagram to this file (JSON lines)")
    mo.add_argument("--duration", type=float, help="with --listen: stop after this many seconds")
    mo.add_argument("--every", type=float, default=1.0, help="without a terminal: a frame per this much t_s (1)")
    mo.set_defaults(func=cmd_monitor)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="loadersim",
        description="Motion planning, servo control and commissioning of the 2-DOF wheel-loader cab platform. "
        "Every command takes --help. Exit codes: 0 ok, 1 a run ended in a fault, 2 bad input (the message names the "
        "file, line or field; a missing input file included), 3 a read or a write failed.",
    )
    parser.add_argument("--version", action="version", version=f"loadersim {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    demo = sub.add_parser(
        "demo", help="the main job: ride → plan → closed loop → paper's study → report (synthetic ride by default)"
    )
    demo.add_argument("--config", help="a loadersim TOML file (default: the embedded default)")
    demo.add_argument("--gains", help="a gain file ([controller] only, e.g. from loadersim tune) laid over the config")
    demo.add_argument("--ride", help="an IMU log (CSV, docs/ride-log.md) instead of the synthetic ride")
    demo.add_argument("--units", help="units of the log, e.g. omega=deg/s,accel=g,t=ms,angle=deg")
    demo.add_argument("--imu-point", help="the IMU's position in the loader frame, x,y,z in m")
    demo.add_argument(
        "--fgr", type=float, help="low-pass limit f_gr, Hz (0: none; default: the config's plan.f_gr_hz, 8)"
    )
    demo.add_argument("--duration", type=float, help="seconds of ride (synthetic default 120; a log is cut)")
    demo.add_argument(
        "--ride-preset",
        choices=("cab", "body"),
        default="cab",
        help="synthetic ride: the cab on its mounts (cab, default) or the loader's body alone (body)",
    )
    demo.add_argument("--seed", type=int, help="seed of the synthetic ride (default: the calibrated drive's)")
    demo.add_argument("--terrain", help="ISO 8608 class A..H of the synthetic ride (default: the calibrated drive's)")
    demo.add_argument("--speed", type=float, help="driving speed of the synthetic ride, m/s (default 1.5)")
    demo.add_argument("--out", default="out/demo", help="output folder (default: out/demo)")
    demo.add_argument("--quiet", action="store_true", help="no progress bar")
    demo.set_defaults(func=cmd_demo)
    ws = sub.add_parser("workspace", help="print the workspace table and draw the mechanism at the corners")
    ws.add_argument("--config", help="a loadersim TOML file (default: the embedded default)")
    ws.add_argument("--out", default="out/workspace", help="output folder (default: out/workspace)")
    ws.set_defaults(func=cmd_workspace)
    sizing = sub.add_parser("sizing", help="print the plant sizing figures (demands, capability, frequencies)")
    sizing.add_argument("--config", help="a loadersim TOML file (default: the embedded default)")
    sizing.set_defaults(func=cmd_sizing)
    bw = sub.add_parser("bandwidth", help="measure the closed-loop frequency response over the operating grid")
    bw.add_argument("--config", help="a loadersim TOML file (default: the embedded default)")
    bw.add_argument("--gains", help="a gain file ([controller] only, e.g. from loadersim tune) laid over the config")
    bw.add_argument("--out", default="out/bandwidth", help="output folder (default: out/bandwidth)")
    bw.add_argument("--amplitude-mm", type=float, default=1.5, help="small-signal amplitude, mm (default 1.5)")
    bw.add_argument("--workers", type=int, default=2, help="parallel simulations (default 2)")
    bw.add_argument("--verbose", action="store_true", help="print every point, not only the summary")
    bw.set_defaults(func=cmd_bandwidth)
    tn = sub.add_parser(
        "tune",
        help="tune the servo gains on the linear model over the operating grid (margins, Ms, |T|, ζ constraints)",
    )
    tn.add_argument("--config", help="a loadersim TOML file (default: the embedded default)")
    tn.add_argument("--gains", help="a gain file laid over the config: the search starts from it")
    tn.add_argument("--out", default="out/tune", help="output folder (default: out/tune)")
    tn.add_argument("--seed", type=int, default=1, help="optimiser seed (default 1)")
    tn.add_argument("--maxiter", type=int, default=15, help="generations of the global search per round (default 15)")
    tn.add_argument(
        "--global-search",
        choices=("never", "auto", "always"),
        default="never",
        help="differential evolution: never (default: local search from the config's gains), auto (where the local "
        "search leaves a constraint broken), always",
    )
    tn.add_argument("--workers", type=int, default=2, help="parallel evaluations (default 2)")
    tn.add_argument(
        "--check", action="store_true", help="evaluate the configuration's gains over the grid, without a search"
    )
    tn.set_defaults(func=cmd_tune)
    mc = sub.add_parser(
        "montecarlo", help="run the default drive on N random true plants (dask.distributed) and report the spread"
    )
    mc.add_argument("--config", help="a loadersim TOML file (default: the embedded default)")
    mc.add_argument("--gains", help="a gain file laid over the config")
    mc.add_argument("--n", type=int, default=1000, help="runs (default 1000)")
    mc.add_argument("--duration", type=float, default=30.0, help="seconds of the default drive per run (default 30)")
    mc.add_argument("--seed", type=int, default=0, help="seed of the draws (default 0); the table depends on it alone")
    mc.add_argument("--scheduler", help="address of a running dask scheduler (default: a LocalCluster)")
    mc.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    mc.add_argument("--batch-size", type=int, help="runs per task (default: four tasks per worker)")
    mc.add_argument("--out", default="out/montecarlo", help="output folder (default: out/montecarlo)")
    mc.set_defaults(func=cmd_montecarlo)
    ex = sub.add_parser("excitation", help="write an identification reference t,s1,s4 for loadersim-controller")
    ex.add_argument("--config", help="a loadersim TOML file (default: the embedded default)")
    ex.add_argument("--duration", type=float, default=20.0, help="seconds (default 20)")
    ex.add_argument("--amplitude-mm", type=float, default=4.0, help="peak amplitude per actuator, mm (default 4)")
    ex.add_argument("--seed", type=int, default=0, help="phase seed (default 0)")
    ex.add_argument("--out", default="excitation.csv", help="the reference CSV (default excitation.csv)")
    ex.set_defaults(func=cmd_excitation)
    idf = sub.add_parser("identify", help="identify the plant (payload, βe, valve gain, friction) from a log")
    idf.add_argument("log", help="a loadersim-controller log (CSV) of an excitation run")
    idf.add_argument("--config", help="the configuration the log was run with (default: the embedded default)")
    idf.add_argument("--gains", help="a gain file laid over the config")
    idf.add_argument("--out", default="out/identify", help="output folder (default: out/identify)")
    idf.set_defaults(func=cmd_identify)
    zr = sub.add_parser("zero", help="zero the length transducers on the end stops ([sensors] displacement_offset_m)")
    zr.add_argument("--config", help="the rig's configuration (default: the embedded default)")
    zr.add_argument("--gains", help="a gain file laid over the config")
    zr.add_argument("--log", help="a loadersim-controller log of sweep.csv run with sweep.toml (default: simulate)")
    zr.add_argument("--creep-mm-s", type=float, default=2.0, help="speed onto the stops, mm/s (default 2)")
    zr.add_argument("--overtravel-mm", type=float, default=1.5, help="reference past each stop, mm (default 1.5)")
    zr.add_argument("--out", default="out/zero", help="output folder (default: out/zero)")
    zr.set_defaults(func=cmd_zero)
    _add_live_commands(sub)
    return parser


def cmd_send(args: argparse.Namespace) -> int:
    """Replays a ride as cue datagrams (loadersim.live)."""
    from . import ride as rides
    from .live import cue_datagrams, impair, parse_address, send

    to = parse_address(args.to)
    if args.ride:
        if not args.imu_point:
            raise ValueError("--imu-point x,y,z (the IMU's position in the loader frame, m) is required with --ride")
        ride = rides.read_csv(args.ride, imu_point_m=_parse_point(args.imu_point))
    else:
        ride = rides.synthetic(args.duration, preset=args.preset)
    cues = cue_datagrams(ride, args.rate_hz, args.stop_at, lead_in_s=args.lead_in_s, format=args.format)
    datagrams, what = impair(cues, args.loss, args.reorder, args.duplicate, args.seed)
    n = send(datagrams, to, args.rate_hz, realtime=not args.lockstep)
    print(
        f"loadersim send: {n} {args.format} datagrams at {args.rate_hz:g} Hz to {args.to} ({ride.source}); "
        f"{what.given} cues, {what.lost} lost, {what.reordered} reordered, {what.duplicated} duplicated"
    )
    return EXIT_OK


def cmd_monitor(args: argparse.Namespace) -> int:
    """The telemetry as a terminal view (loadersim.monitor)."""
    from .live import parse_address
    from .monitor import listen, replay

    if (args.listen is None) == (args.replay is None):
        raise ValueError("monitor: give one of --listen HOST:PORT and --replay FILE")
    if args.replay:
        return replay(args.replay, every_s=args.every)
    return listen(
        parse_address(args.listen, "--listen"), record=args.record, duration_s=args.duration, every_s=args.every
    )


# The exit codes of every loadersim command, as the controller binary's (README, "Exit codes").
EXIT_OK, EXIT_FAULT, EXIT_BAD_INPUT, EXIT_IO = 0, 1, 2, 3


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (ConfigFileError, ValueError) as e:
        print(f"loadersim: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except RuntimeError as e:  # the closed loop stopped (the supervisor's status says why)
        print(f"loadersim: error: {e}", file=sys.stderr)
        return EXIT_FAULT
    except FileNotFoundError as e:  # an input that does not exist is bad input, as in the binary
        print(f"loadersim: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as e:  # a file that could not be read or written: its name is in the message
        print(f"loadersim: error: {e}", file=sys.stderr)
        return EXIT_IO


if __name__ == "__main__":
    sys.exit(main())
