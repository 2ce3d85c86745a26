"""Speed of the Python bindings, measured against the Rust environment in the same run.

1. Vector environment: ``make_vec(robot, num_envs=256)`` stepped from Python with uniform
   random actions drawn by NumPy each step, against ``armgym bench env`` (same robot, task,
   number of environments, IK preset; a separate process, run right before and after the
   Python loop, the mean of the two taken) and against the same batch stepped by Rust alone
   inside the extension (``bench_rust``: random actions drawn in Rust, no Python in the loop).
   Rates per wall second and per CPU second (the process's threads; ``armgym bench env``'s
   ``steps_per_cpu_second``), which a shared machine's other load moves less.
2. One environment: the Python-side cost of ``env.step`` beyond the Rust step. The same
   pre-drawn actions are stepped twice from the same seed — from Python (``env.step`` in a
   loop, resetting at episode ends) and from Rust (``bench_rust``, the same steps and resets)
   — timed in the thread's CPU time, and the difference per step is the overhead; repeated,
   the median reported.

Usage (from the repository root, the package installed, the workspace built):

    python crates/python/bench/bench_step.py [--robot robots/ur3.toml] [--envs 256]
        [--steps 200000] [--preset thesis] [--single-steps 20000] [--repeats 5]

Prints one JSON object. The machine is what it is: on a shared machine every figure moves
with the other load, which the interleaved runs and medians only partly cancel.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import time
from pathlib import Path

import numpy as np

import armgym

ROOT = Path(__file__).resolve().parents[3]


def cli_bench(binary: Path, robot: str, task: str, envs: int, steps: int, preset: str) -> dict:
    out = subprocess.run(
        [str(binary), "bench", "env", "--robot", robot, "--env", task, "--envs", str(envs),
         "--steps", str(steps), "--preset", preset, "--swept", "0", "--controller-episodes", "0"],
        cwd=ROOT, capture_output=True, text=True, check=True,
    ).stdout
    for line in out.splitlines():
        line = line.strip()
        if line.startswith("{"):
            return json.loads(line)
    raise RuntimeError(f"no JSON line in the output of armgym bench env:\n{out}")


def python_vec(robot: str, task: str, envs: int, steps: int, preset: str, seed: int) -> tuple[float, float]:
    """Steps per wall second and per CPU second (all of the process's threads)."""
    vec = armgym.make_vec(robot, task=task, num_envs=envs, seed=seed, ik={"preset": preset})
    vec.reset()
    rng = np.random.default_rng(seed)
    batches = max(1, steps // envs)
    for _ in range(min(10, batches)):  # warm-up: pool threads started, caches filled
        vec.step(rng.uniform(-1, 1, (envs, 3)).astype(np.float32))
    t, c = time.perf_counter(), time.process_time()
    for _ in range(batches):
        vec.step(rng.uniform(-1, 1, (envs, 3)).astype(np.float32))
    n = batches * envs
    return n / (time.perf_counter() - t), n / (time.process_time() - c)


def rust_vec(robot: str, task: str, envs: int, steps: int, preset: str, seed: int) -> tuple[float, float]:
    vec = armgym.make_vec(robot, task=task, num_envs=envs, seed=seed, ik={"preset": preset})
    vec.reset()
    batches = max(1, steps // envs)
    vec.bench_rust(min(10, batches), seed)
    c = time.process_time()
    wall = vec.bench_rust(batches, seed + 1)
    n = batches * envs
    return n / wall, n / (time.process_time() - c)


def single_overhead(robot: str, task: str, steps: int, preset: str, seed: int) -> dict:
    actions = np.random.default_rng(seed).uniform(-1, 1, (steps, 3)).astype(np.float32)
    # Thread CPU time, not wall time: on a shared machine a preempted thread's wall time grows
    # with the others' load, its CPU time does not (the Rust loop runs on this thread too).
    clock = time.thread_time
    env = armgym.make(robot, task=task, seed=seed, ik={"preset": preset})
    env.reset()
    step, reset = env.step, env.reset
    t = clock()
    for a in actions:
        _, _, terminated, truncated, _ = step(a)
        if terminated or truncated:
            reset()
    py = clock() - t
    env = armgym.make(robot, task=task, seed=seed, ik={"preset": preset})
    env.reset()
    t = clock()
    env.bench_rust(actions)
    rust = clock() - t
    return {"python_us": 1e6 * py / steps, "rust_us": 1e6 * rust / steps}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robot", default="robots/ur3.toml")
    p.add_argument("--task", default="e1")
    p.add_argument("--envs", type=int, default=256)
    p.add_argument("--steps", type=int, default=200_000, help="environment steps per vector run")
    p.add_argument("--preset", default="thesis", choices=["thesis", "fast"])
    p.add_argument("--single-steps", type=int, default=20_000)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--binary", default=str(ROOT / "target" / "release" / "armgym"))
    args = p.parse_args()
    robot = str(ROOT / args.robot) if not os.path.isabs(args.robot) else args.robot

    rounds = []
    for k in range(args.repeats):
        before = cli_bench(Path(args.binary), robot, args.task, args.envs, args.steps, args.preset)
        py, py_cpu = python_vec(robot, args.task, args.envs, args.steps, args.preset, args.seed + k)
        rust, rust_cpu = rust_vec(robot, args.task, args.envs, args.steps, args.preset, args.seed + k)
        after = cli_bench(Path(args.binary), robot, args.task, args.envs, args.steps, args.preset)
        cli = (before["steps_per_second"] + after["steps_per_second"]) / 2
        cpu = [r.get("steps_per_cpu_second") for r in (before, after)]
        cli_cpu = sum(cpu) / 2 if None not in cpu else None
        rounds.append({"cli_steps_per_s": cli, "python_steps_per_s": py, "rust_in_module_steps_per_s": rust,
                       "python_over_cli": py / cli,
                       "cli_steps_per_cpu_s": cli_cpu, "python_steps_per_cpu_s": py_cpu,
                       "rust_in_module_steps_per_cpu_s": rust_cpu,
                       "python_over_cli_cpu": py_cpu / cli_cpu if cli_cpu else None,
                       "cli_threads": before["threads"], "cli_wait_share": before.get("cpu_wait_share")})
    singles = [single_overhead(robot, args.task, args.single_steps, args.preset, args.seed + k)
               for k in range(args.repeats)]
    med = lambda xs: statistics.median(xs)  # noqa: E731
    result = {
        "robot": args.robot, "task": args.task, "envs": args.envs, "preset": args.preset,
        "steps_per_run": args.steps, "repeats": args.repeats,
        "cpu": platform.processor() or platform.machine(), "cores": os.cpu_count(),
        "load_average_at_end": os.getloadavg(),
        "vector": {
            "median_cli_steps_per_s": med([r["cli_steps_per_s"] for r in rounds]),
            "median_python_steps_per_s": med([r["python_steps_per_s"] for r in rounds]),
            "median_rust_in_module_steps_per_s": med([r["rust_in_module_steps_per_s"] for r in rounds]),
            "median_python_over_cli": med([r["python_over_cli"] for r in rounds]),
            "median_python_over_cli_cpu": med([r["python_over_cli_cpu"] for r in rounds
                                               if r["python_over_cli_cpu"] is not None] or [float("nan")]),
            "rounds": rounds,
        },
        "single": {
            "steps": args.single_steps,
            "median_python_step_us": med([s["python_us"] for s in singles]),
            "median_rust_step_us": med([s["rust_us"] for s in singles]),
            "median_overhead_us": med([s["python_us"] - s["rust_us"] for s in singles]),
            "rounds": singles,
        },
    }
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
