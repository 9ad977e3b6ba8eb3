#!/usr/bin/python3
"""Builds small, fully deterministic leash results folders for the report tests.

    /usr/bin/python3 tests/reports/make_fixture.py OUT_DIR   # writes OUT_DIR/aoa_paper, OUT_DIR/aoa_crb

aoa_paper: cases open_space and wall, variants paper and plain_music, seeds 1-3, with
aoa_estimates.csv / aoa_bias.csv / run.json per run; wall/plain_music seed 3 failed. The errors are
built so that plain_music wins open_space (small spread, few outliers) and paper wins wall.
aoa_crb: an SNR sweep (scenario.snr_db = -10, 0, 10, 20) with summary.json only, Debug build with sanitizers.
The metrics in summary.json are computed here from the CSVs, the way the harness defines them.
"""

import json
import math
import os
import sys

import numpy as np

SEEDS = (1, 2, 3)
FAILED = ("wall", "plain_music", 3)
FAILED_ERROR = "estimator: covariance is singular (all snapshots identical)"
N_ESTIMATES = 200
OUTLIER_DEG = 20.0
T_STUDENT_975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262}

# (case, variant) -> (spread of the core error [deg], outlier every k-th estimate (0 = none), bias [deg])
ERROR_MODEL = {
    ("open_space", "paper"): (2.0, 40, 0.9),
    ("open_space", "plain_music"): (0.5, 0, 0.05),
    ("wall", "paper"): (5.0, 20, 1.2),
    ("wall", "plain_music"): (9.0, 8, 0.4),
}

METRICS_INFO = {
    "aoa_error_mean_deg": {"unit": "deg", "better": "none", "description": "mean signed error", "runtime": False},
    "aoa_error_std_deg": {"unit": "deg", "better": "lower", "description": "std of the signed error", "runtime": False},
    "aoa_abs_error_mean_deg": {"unit": "deg", "better": "lower", "description": "mean |error|", "runtime": False},
    "aoa_abs_error_median_deg": {"unit": "deg", "better": "lower", "description": "median |error|", "runtime": False},
    "aoa_abs_error_p95_deg": {"unit": "deg", "better": "lower", "description": "p95 |error|", "runtime": False},
    "aoa_rmse_deg": {"unit": "deg", "better": "lower", "description": "RMSE", "runtime": False},
    "aoa_outlier_rate": {"unit": "fraction", "better": "lower", "description": "fraction |error| > 20 deg", "runtime": False},
    "aoa_valid_rate": {"unit": "fraction", "better": "higher", "description": "fraction of valid estimates", "runtime": False},
    "aoa_crb_deg": {"unit": "deg", "better": "none", "description": "sqrt(CRB)", "runtime": False},
    "aoa_rmse_over_crb": {"unit": "ratio", "better": "lower", "description": "RMSE / sqrt(CRB)", "runtime": False},
    "aoa_bias_floor_mean_deg": {"unit": "deg", "better": "lower", "description": "noise-free mean |error|", "runtime": False},
    "aoa_bias_floor_max_deg": {"unit": "deg", "better": "lower", "description": "noise-free max |error|", "runtime": False,
                               "aggregation": "max"},
    "aoa_snapshots": {"unit": "count", "better": "none", "description": "effective snapshots T", "runtime": False},
    "aoa_snapshot_snr_db": {"unit": "dB", "better": "none", "description": "per-snapshot SNR", "runtime": False},
    "aoa_estimates": {"unit": "count", "better": "none", "description": "number of estimates", "runtime": False,
                      "aggregation": "sum"},
    "runtime_aoa_p50_ms": {"unit": "ms", "better": "lower", "description": "p50 per call", "runtime": True,
                           "aggregation": "median"},
    "runtime_aoa_p95_ms": {"unit": "ms", "better": "lower", "description": "p95 per call", "runtime": True},
    "runtime_aoa_max_ms": {"unit": "ms", "better": "lower", "description": "max per call", "runtime": True},
    "aoa_realtime_factor": {"unit": "x", "better": "higher", "description": "signal seconds per CPU second",
                            "runtime": True, "aggregation": "median"},
    "beacon_clock_drift_ppm": {"unit": "ppm", "better": "none", "description": "a metric the report does not know",
                               "runtime": False},
}

RUNTIME_MS = {"paper": (0.80, 1.40, 2.10), "plain_music": (0.30, 0.45, 0.90)}


def wrap_deg(x):
    return (np.asarray(x) + 180.0) % 360.0 - 180.0


def aggregate(values):
    """The harness's statistics over seeds (values in seed order, None for a failed run)."""
    present = np.array([v for v in values if v is not None], dtype=float)
    n = int(present.size)
    if n == 0:
        return {"mean": None, "std": None, "median": None, "p95": None, "min": None, "max": None, "n": 0,
                "values": list(values), "ci95": [None, None]}
    mean = float(present.mean())
    std = float(present.std(ddof=1)) if n > 1 else 0.0
    half = T_STUDENT_975.get(n - 1, 1.96) * std / math.sqrt(n) if n > 1 else 0.0
    return {"mean": mean, "std": std, "median": float(np.median(present)),
            "p95": float(np.percentile(present, 95)), "min": float(present.min()), "max": float(present.max()),
            "n": n, "values": list(values), "ci95": [mean - half, mean + half]}


def run_errors(case, variant, seed):
    """Deterministic error sequence: a low-discrepancy core plus periodic outliers."""
    spread, every, bias = ERROR_MODEL[(case, variant)]
    i = np.arange(N_ESTIMATES)
    u = np.mod(i * 0.6180339887498949 + 0.1 * seed, 1.0)
    core = spread * np.tan(np.pi * 0.9 * (u - 0.5)) / np.tan(np.pi * 0.45)  # heavy-ish tails within +-spread
    error = bias + core
    if every:
        error[(i % every) == (seed % every)] = 60.0 + 10.0 * seed
    return wrap_deg(error)


def write_run(root, case, variant, seed):
    run_dir = os.path.join(root, "runs", case, variant, str(seed))
    os.makedirs(run_dir, exist_ok=True)
    if (case, variant, seed) == FAILED:
        with open(os.path.join(run_dir, "run.json"), "w") as f:
            json.dump({"status": "failed", "error": FAILED_ERROR, "metrics": {}}, f)
        return None
    i = np.arange(N_ESTIMATES)
    t = 0.2 * i
    true = np.mod(45.0 * (i // 25) + 10.0, 360.0)  # 8 fixed beacon bearings, 25 estimates each
    error = run_errors(case, variant, seed)
    valid = np.ones(N_ESTIMATES, dtype=int)
    valid[(i % 50) == 49] = 0  # 2 % invalid cycles
    filtered = np.mod(true + error, 360.0)
    runtime = np.full(N_ESTIMATES, RUNTIME_MS[variant][0])
    runtime[i % 20 == 0] = RUNTIME_MS[variant][1]
    with open(os.path.join(run_dir, "aoa_estimates.csv"), "w") as f:
        f.write("t_s,true_bearing_deg,estimate_deg,filtered_deg,error_deg,valid,runtime_ms\n")
        for k in range(N_ESTIMATES):
            err = f"{error[k]:.4f}" if valid[k] else "nan"
            f.write(f"{t[k]:.1f},{true[k]:.1f},{filtered[k]:.4f},{filtered[k]:.4f},{err},{valid[k]},"
                    f"{runtime[k]:.3f}\n")
    bias_amp = ERROR_MODEL[(case, variant)][2]
    grid = np.arange(0.0, 360.0, 1.0)
    bias = bias_amp * np.sin(np.deg2rad(8.0 * grid)) + (0.05 * seed if case == "wall" else 0.0)
    with open(os.path.join(run_dir, "aoa_bias.csv"), "w") as f:
        f.write("true_bearing_deg,error_deg\n")
        for b, e in zip(grid, bias):
            f.write(f"{b:.1f},{e:.5f}\n")
    ok = valid == 1
    e = error[ok]
    crb = 0.049 * math.sqrt(10 ** ((20 - 15) / 10))
    metrics = {
        "aoa_error_mean_deg": float(e.mean()),
        "aoa_error_std_deg": float(e.std(ddof=1)),
        "aoa_abs_error_mean_deg": float(np.abs(e).mean()),
        "aoa_abs_error_median_deg": float(np.median(np.abs(e))),
        "aoa_abs_error_p95_deg": float(np.percentile(np.abs(e), 95)),
        "aoa_rmse_deg": float(math.sqrt(np.mean(e ** 2))),
        "aoa_outlier_rate": float(np.mean(np.abs(e) > OUTLIER_DEG)),
        "aoa_valid_rate": float(ok.mean()),
        "aoa_crb_deg": crb,
        "aoa_rmse_over_crb": float(math.sqrt(np.mean(e ** 2)) / crb),
        "aoa_bias_floor_mean_deg": float(np.abs(bias).mean()),
        "aoa_bias_floor_max_deg": float(np.abs(bias).max()),
        "aoa_snapshots": 25.0,
        "aoa_snapshot_snr_db": 3.5,
        "aoa_estimates": float(ok.sum()),
        "runtime_aoa_p50_ms": float(np.percentile(runtime, 50)),
        "runtime_aoa_p95_ms": float(np.percentile(runtime, 95)),
        "runtime_aoa_max_ms": RUNTIME_MS[variant][2],
        "aoa_realtime_factor": float((t[-1] + 0.2) / (runtime.sum() / 1000.0)),
    }
    if case == "wall":
        metrics["beacon_clock_drift_ppm"] = 1.5 + 0.25 * seed
    with open(os.path.join(run_dir, "run.json"), "w") as f:
        json.dump({"status": "ok", "error": "", "metrics": metrics}, f, indent=1)
    return metrics


def context(build_type):
    return {"git_sha": "0123456789abcdef0123456789abcdef01234567", "build_type": build_type,
            "host": "fixture-host", "started_at": "2026-01-02T03:04:05Z"}


def write_summary(root, summary):
    with open(os.path.join(root, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)


def make_aoa_paper(root):
    os.makedirs(root, exist_ok=True)
    cases = []
    params_by_case = {"open_space": {"scenario.wall_distance_m": 0.0, "scenario.snr_db": 15.0},
                      "wall": {"scenario.wall_distance_m": 0.3, "scenario.snr_db": 15.0}}
    for case in ("open_space", "wall"):
        for variant in ("paper", "plain_music"):
            per_seed = [write_run(root, case, variant, s) for s in SEEDS]
            names = sorted({n for m in per_seed if m for n in m})
            params = dict(params_by_case[case])
            params["estimator.type"] = "phase_mode_music" if variant == "paper" else "plain_music"
            entry = {
                "case": case, "variant": variant, "params": params, "seeds": len(SEEDS),
                "seed_values": list(SEEDS), "failed_runs": sum(m is None for m in per_seed),
                "metrics": {n: aggregate([m.get(n) if m else None for m in per_seed]) for n in names}}
            if (case, variant) == ("wall", "plain_music"):  # what RunRequest::warn writes
                entry["warnings"] = [{"seed": s, "message": "40 of 300 estimates were not scored"} for s in (1, 2)]
                entry["warnings"].append({"seed": 3, "message": "the recording skips cycles"})
            cases.append(entry)
    write_summary(root, {
        "schema_version": 1, "experiment": "aoa_paper",
        "spec": {"description": "Fixture: paper AoA conditions, phase-mode MUSIC (paper) vs plain MUSIC.",
                 "seeds": {"start": 1, "count": 3}},
        "context": context("Release"), "cases": cases, "metrics_info": METRICS_INFO})
    return root


def make_aoa_crb(root):
    """SNR sweep: plain MUSIC follows the bound down to 0 dB and breaks at -10 dB (threshold);
    the paper variant sits on its bias floor at high SNR."""
    os.makedirs(root, exist_ok=True)
    cases = []
    t_snap = 100.0
    for snr in (-10.0, 0.0, 10.0, 20.0):
        case = f"snr_{'m' if snr < 0 else ''}{abs(int(snr))}"
        snr_lin = 10 ** (snr / 10)
        crb_deg = math.degrees(math.sqrt(1.0 / (t_snap * 134.8 * snr_lin)))
        for variant in ("paper", "plain_music"):
            if variant == "plain_music":
                rmse = [crb_deg * (4.2 if snr < -5 else 1.05) * (1 + 0.02 * k) for k in range(3)]
            else:
                rmse = [math.hypot(0.9, 1.3 * crb_deg) * (1 + 0.02 * k) for k in range(3)]
            per_metric = {
                "aoa_rmse_deg": rmse,
                "aoa_crb_deg": [crb_deg] * 3,
                "aoa_rmse_over_crb": [r / crb_deg for r in rmse],
                "aoa_snapshots": [t_snap] * 3,
                "aoa_snapshot_snr_db": [snr - 3.0] * 3,
                "aoa_abs_error_p95_deg": [2.0 * r for r in rmse],
                "aoa_outlier_rate": [0.1 if (snr < -5 and variant == "plain_music") else 0.0] * 3,
                "runtime_aoa_p50_ms": [0.5 if variant == "plain_music" else 1.1] * 3,
                "runtime_aoa_p95_ms": [0.7 if variant == "plain_music" else 1.6] * 3,
            }
            cases.append({"case": case, "variant": variant,
                          "params": {"scenario.snr_db": snr, "scenario.multipath": False},
                          "seeds": 3, "seed_values": [1, 2, 3], "failed_runs": 0,
                          "metrics": {n: aggregate(v) for n, v in per_metric.items()}})
    write_summary(root, {
        "schema_version": 1, "experiment": "aoa_crb",
        "spec": {"description": "Fixture: RMSE against the Cramer-Rao bound over SNR."},
        "context": dict(context("Debug"), shard="1/2", sanitizers="address,undefined"), "cases": cases, "metrics_info": METRICS_INFO})
    return root


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else "."
    print(make_aoa_paper(os.path.join(out, "aoa_paper")))
    print(make_aoa_crb(os.path.join(out, "aoa_crb")))
