"""Monte-Carlo robustness: thousands of random true plants under the shipped controller, on dask.distributed.

Each run draws a truth (payload, bulk modulus, valve gain, friction) and transducer offsets from the documented
distributions (:data:`DISTRIBUTIONS`), and runs the first ``duration_s`` of the default drive's plan closed loop
with the controller's model as configured: the controller never learns the draw. The runs are grouped in
batches; each batch is one task, and one C++ call (``_core.simulate_batch``, the GIL released) that keeps each
run's reduced figures (``SimulationSummary``), not its samples. Tasks go to a ``dask.distributed`` cluster: a
LocalCluster of worker processes by default, or any running scheduler by address, which is how the sweep scales
past one machine.

Determinism: run i's draw and its sensor-noise seed come from ``numpy.random.SeedSequence(seed, spawn_key=(i,))``
alone, so the table depends only on ``seed`` and ``n``: not on the number of workers, the batch size or the
order the tasks finish in (a test holds all three). docs/controller.md gives the distributions and what the
shipped controller reaches over them.
"""

from __future__ import annotations

import copy
import csv
import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import _core
from ..settings import Config

__all__ = ["DISTRIBUTIONS", "MonteCarloResult", "default_reference", "draw_truth", "montecarlo", "run_batch"]

# The distributions of the true plant and of the transducers' zero errors, per run. Truth factors are on the
# configuration's description, as in [truth]; the length offsets are the zero errors left after commissioning
# ([truth] displacement_offset_m, beyond [sensors]), the pressure offsets added to the true value by the sensor
# model.
DISTRIBUTIONS = {
    "payload": ("uniform", 0.8, 1.2),  # platform mass and inertia: the cab's fit-out, the operator, a seat
    "bulk_modulus": ("uniform", 0.6, 1.4),  # effective βe: air in the oil, hose compliance, temperature
    "valve_gain": ("normal", 1.0, 0.05),  # rated flow: the servo valves' ±5 % (1σ) production spread
    "friction": ("uniform", 0.5, 2.0),  # seal friction: run-in, temperature, wear
    "displacement_offset_m": ("normal", 0.0, 0.2e-3),  # each length transducer's residual zero error (1σ), m
    "pressure_offset_pa": ("normal", 0.0, 0.3e5),  # each chamber pressure transducer's zero error (1σ), Pa
}
TRUTH_DRAWN = ("payload", "bulk_modulus", "valve_gain", "friction")
FIGURES = (
    "tracking_rms_mm_1",
    "tracking_rms_mm_4",
    "tracking_max_mm_1",
    "tracking_max_mm_4",
    "servo_rms_mm_1",
    "servo_rms_mm_4",
    "servo_max_mm_1",
    "servo_max_mm_4",
    "peak_pressure_mpa",
    "mean_power_kw",
)


def _sample(rng: np.random.Generator, spec: tuple, size: int | None = None):
    kind, a, b = spec
    if kind == "uniform":
        return rng.uniform(a, b, size)
    if kind == "normal":
        return rng.normal(a, b, size)
    raise ValueError(f"unknown distribution {kind!r}")


def draw_truth(seed: int, index: int) -> dict:
    """Run `index`'s draw under `seed`: the truth factors, the transducer offsets and the sensor-noise seed. It
    depends on (seed, index) alone, through numpy's SeedSequence spawn key."""
    rng = np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(int(index),)))
    out = {k: float(_sample(rng, DISTRIBUTIONS[k])) for k in TRUTH_DRAWN}
    out["displacement_offset_m"] = _sample(rng, DISTRIBUTIONS["displacement_offset_m"], 2).tolist()
    out["pressure_offset_pa"] = _sample(rng, DISTRIBUTIONS["pressure_offset_pa"], 4).tolist()
    out["noise_seed"] = int(rng.integers(1, 10**9))  # [simulation] seed's range
    return out


def default_reference(cfg: Config, duration_s: float) -> dict:
    """The first `duration_s` of the default drive's plan (the cab ride, seed 87, planned at the configuration's
    f_gr), lead-in included: the limited reference's s, ṡ, s̈ ((n, 2) each) at the controller rate."""
    from ..planner import plan
    from ..ride import synthetic

    rate = float(cfg.controller.rate_hz)
    n = round(duration_s * rate)
    if n < 2:
        raise ValueError(f"duration_s must give at least 2 samples at {rate:g} Hz, got {duration_s!r}")
    ride = synthetic(max(120.0, duration_s))
    p = plan(ride, cfg.plan.f_gr_hz or None, cfg)
    ref = p.reference
    if ref.s.shape[0] < n:
        raise ValueError(f"duration_s = {duration_s:g} s is longer than the plan ({ref.s.shape[0] / rate:g} s)")
    return {
        "s": np.ascontiguousarray(ref.s[:n]),
        "s_dot": np.ascontiguousarray(ref.s_dot[:n]),
        "s_ddot": np.ascontiguousarray(ref.s_ddot[:n]),
        "source": f"{ride.source}, planned at f_gr = {cfg.plan.f_gr_hz:g} Hz, first {duration_s:g} s",
    }


def run_batch(cfg_doc: dict, reference: dict, draws: list[dict]) -> list[dict]:
    """Runs the draws on the reference in one C++ call (GIL released) and returns one figures dict per draw. This
    is what a worker executes; `cfg_doc` is ``Config.to_dict()`` (plain data, so it crosses process borders)."""
    cfg = Config.from_dict(cfg_doc, source="montecarlo")
    truths, sensors, seeds = [], [], []
    for d in draws:
        doc = copy.deepcopy(cfg_doc)
        doc["truth"].update({k: d[k] for k in TRUTH_DRAWN})
        doc["truth"]["displacement_offset_m"] = d["displacement_offset_m"]  # beyond the commissioned zero
        doc["sensors"]["pressure_offset_pa"] = d["pressure_offset_pa"]
        c = Config.from_dict(doc, source="montecarlo draw")
        truths.append(c.truth)
        sensors.append(c.sensors)
        seeds.append(d["noise_seed"])
    out = _core.simulate_batch(
        cfg.mechanism,
        cfg.hydraulics,
        cfg.controller,
        cfg.supervisor,
        cfg.simulation,
        truths,
        sensors,
        seeds,
        reference["s"],
        reference["s_dot"],
        reference["s_ddot"],
    )
    rows = []
    for i in range(len(draws)):
        rows.append(
            {
                "tracking_rms_mm_1": 1e3 * float(out["tracking_rms_m"][i, 0]),
                "tracking_rms_mm_4": 1e3 * float(out["tracking_rms_m"][i, 1]),
                "tracking_max_mm_1": 1e3 * float(out["tracking_max_m"][i, 0]),
                "tracking_max_mm_4": 1e3 * float(out["tracking_max_m"][i, 1]),
                "servo_rms_mm_1": 1e3 * float(out["servo_rms_m"][i, 0]),
                "servo_rms_mm_4": 1e3 * float(out["servo_rms_m"][i, 1]),
                "servo_max_mm_1": 1e3 * float(out["servo_max_m"][i, 0]),
                "servo_max_mm_4": 1e3 * float(out["servo_max_m"][i, 1]),
                "peak_pressure_mpa": float(out["peak_pressure_pa"][i]) / 1e6,
                "mean_power_kw": float(out["mean_supply_power_w"][i]) / 1e3,
                "engaged_share": float(out["engaged_samples"][i]) / reference["s"].shape[0],
                "faults": int(out["faults"][i]),
                "final_state": out["final_state"][i],
                "status": out["status"][i],
                "failed_at": int(out["failed_at"][i]),
                "error": out["error"][i],
            }
        )
    return rows


@dataclass
class MonteCarloResult:
    """The sweep: one row per run, in run order (its index, its draw and its figures)."""

    rows: list[dict]
    seed: int
    duration_s: float
    reference_source: str
    timings: dict = field(default_factory=dict)

    def table(self) -> list[dict]:
        """Rows in run order: index, the drawn truth and offsets, the noise seed, and the run's figures."""
        return self.rows

    def column(self, key: str) -> np.ndarray:
        return np.array([r[key] for r in self.rows], dtype=float)

    def percentiles(self, q=(5, 50, 95, 99)) -> dict:
        """Per figure, {percentile: value} over the runs (runs that did not happen are left out)."""
        ok = [r for r in self.rows if r["error"] is None]
        return {k: {p: float(np.percentile([r[k] for r in ok], p)) for p in q} for k in FIGURES}

    def worst(self, key: str = "tracking_rms_mm_4", count: int = 5) -> list[dict]:
        """The `count` runs with the largest `key`, worst first."""
        ok = [r for r in self.rows if r["error"] is None and math.isfinite(r[key])]
        return sorted(ok, key=lambda r: r[key], reverse=True)[:count]

    def faulted(self) -> list[dict]:
        """Runs that latched a fault, left ENGAGED, did not finish or could not be configured."""
        return [
            r
            for r in self.rows
            if r["error"] is not None or r["faults"] != 0 or r["final_state"] != "ENGAGED" or r["status"] != "ok"
        ]

    def write(self, out_dir) -> dict[str, Path]:
        """montecarlo.csv (the table), montecarlo.json (everything), montecarlo.png (the figures' distributions
        and their worst against the truth)."""
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        keys = list(self.rows[0]) if self.rows else []
        with open(out / "montecarlo.csv", "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(keys)
            for r in self.rows:
                w.writerow([json.dumps(r[k]) if isinstance(r[k], list) else r[k] for k in keys])
        doc = {
            "seed": self.seed,
            "n": len(self.rows),
            "duration_s": self.duration_s,
            "reference": self.reference_source,
            "distributions": {k: list(v) for k, v in DISTRIBUTIONS.items()},
            "percentiles": self.percentiles(),
            "worst_tracking_rms_4": self.worst("tracking_rms_mm_4"),
            "worst_tracking_rms_1": self.worst("tracking_rms_mm_1"),
            "worst_peak_pressure": self.worst("peak_pressure_mpa"),
            "faulted": self.faulted(),
            "timings": self.timings,
            "rows": self.rows,
        }
        (out / "montecarlo.json").write_text(json.dumps(doc, indent=1))
        self._plot(out / "montecarlo.png")
        return {n: out / n for n in ("montecarlo.csv", "montecarlo.json", "montecarlo.png")}

    def _plot(self, path: Path) -> None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(2, 3, figsize=(13, 7))
        for a, (key, label) in zip(
            ax[0],
            (
                ("tracking_rms_mm_1", "tracking error RMS, mm"),
                ("peak_pressure_mpa", "peak chamber pressure, MPa"),
                ("mean_power_kw", "mean supply power, kW"),
            ),
            strict=True,
        ):
            if key == "tracking_rms_mm_1":
                a.hist(self.column("tracking_rms_mm_1"), bins=40, alpha=0.6, label="actuator 1")
                a.hist(self.column("tracking_rms_mm_4"), bins=40, alpha=0.6, label="actuator 4")
                a.legend(fontsize=8)
            else:
                a.hist(self.column(key), bins=40)
            a.set_xlabel(label)
            a.set_ylabel("runs")
        for a, key in zip(ax[1], ("bulk_modulus", "valve_gain", "payload"), strict=True):
            a.plot(self.column(key), self.column("tracking_rms_mm_4"), ".", ms=3, label="actuator 4")
            a.plot(self.column(key), self.column("tracking_rms_mm_1"), ".", ms=3, label="actuator 1")
            a.set_xlabel(f"true {key.replace('_', ' ')} (factor on the model's)")
            a.set_ylabel("tracking error RMS, mm")
            a.legend(fontsize=8)
        fig.suptitle(f"Monte-Carlo: {len(self.rows)} true plants, {self.duration_s:g} s each, seed {self.seed}")
        fig.tight_layout()
        fig.savefig(path, dpi=90)
        plt.close(fig)


def montecarlo(
    cfg: Config | None,
    n: int,
    duration_s: float,
    *,
    seed: int = 0,
    client=None,
    batch_size: int | None = None,
    workers: int = 2,
    reference: dict | None = None,
) -> MonteCarloResult:
    """`n` runs of `duration_s` of the default drive's plan (:func:`default_reference`, or `reference`), each on
    its own drawn true plant (:func:`draw_truth`), on dask.distributed.

    `client`: a ``distributed.Client`` (for a running scheduler: ``Client("tcp://host:8786")``); None starts a
    LocalCluster of `workers` single-threaded worker processes for the call and closes it after. `batch_size`
    runs per task (default: n spread over four tasks per worker). The table depends only on `seed` and `n`.
    """
    from distributed import Client, LocalCluster

    cfg = Config.default() if cfg is None else cfg
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise ValueError(f"n must be a positive integer, got {n!r}")
    if not (isinstance(duration_s, int | float) and math.isfinite(duration_s) and duration_s > 0):
        raise ValueError(f"duration_s must be a positive number of seconds, got {duration_s!r}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    if batch_size is not None and (isinstance(batch_size, bool) or int(batch_size) != batch_size or batch_size < 1):
        raise ValueError(f"batch_size must be a positive integer, got {batch_size!r}")
    t0 = time.perf_counter()
    ref = default_reference(cfg, duration_s) if reference is None else reference
    t_ref = time.perf_counter() - t0
    draws = [draw_truth(seed, i) for i in range(n)]
    own = client is None
    cluster = None
    if own:
        cluster = LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None, host="127.0.0.1"
        )
        client = Client(cluster)
    try:
        n_workers = max(1, len(client.scheduler_info().get("workers", {})) or workers)
        size = int(batch_size) if batch_size else max(1, math.ceil(n / (4 * n_workers)))
        cfg_doc = cfg.to_dict()
        # unique keys (hash=False): two sweeps on one client with the same data must not share, and release, them
        [ref_future] = client.scatter([ref], broadcast=True, hash=False)
        [cfg_future] = client.scatter([cfg_doc], broadcast=True, hash=False)
        starts = list(range(0, n, size))
        t1 = time.perf_counter()
        futures = [client.submit(run_batch, cfg_future, ref_future, draws[a : a + size], pure=False) for a in starts]
        results = client.gather(futures)
        t_runs = time.perf_counter() - t1
    finally:
        if own:
            client.close()
            cluster.close()
    rows = []
    for a, batch in zip(starts, results, strict=True):
        for j, figures in enumerate(batch):
            i = a + j
            rows.append({"run": i, **draws[i], **figures})
    return MonteCarloResult(
        rows=rows,
        seed=int(seed),
        duration_s=float(duration_s),
        reference_source=ref.get("source", "given"),
        timings={"reference_s": t_ref, "runs_s": t_runs, "total_s": time.perf_counter() - t0},
    )
