"""Shared fixtures: the repository's robot files and the armgym binaries of the workspace
build (the truth the bindings are compared with), and a small trained run."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
UR3 = ROOT / "robots" / "ur3.toml"
IRB120 = ROOT / "robots" / "irb120.toml"


def _target_dir() -> Path:
    return Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "release"


def binary(name: str) -> Path:
    """A binary of the workspace's release build (`cargo build --release --workspace
    --all-targets`, which CI's `cargo test --workspace --release` also produces)."""
    path = _target_dir() / name
    if not path.is_file():
        pytest.fail(
            f"{path} not found: build the workspace first "
            "(cargo build --release --workspace --all-targets)"
        )
    return path


def armgym_cli(*args: str, cwd: Path = ROOT) -> str:
    """Runs the `armgym` binary and returns its stdout (failing the test on an error)."""
    r = subprocess.run(
        [str(binary("armgym")), *map(str, args)],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=600,
    )
    if r.returncode != 0:
        pytest.fail(f"armgym {' '.join(map(str, args))} failed ({r.returncode}):\n{r.stderr}")
    return r.stdout


def json_head(text: str) -> dict:
    """The JSON object at the start of a command's output (a Markdown table may follow)."""
    obj, _ = json.JSONDecoder().raw_decode(text.lstrip())
    return obj


TINY_EXPERIMENT = """
[robot]
file = "{robot}"

[environment]
task = "e1"
step_size = 0.04
max_steps = 30

[environment.ik]
preset = "fast"

[agent]
algorithm = "td3"
learning_rate = 0.001
gamma = 0.95
batch_size = 32
tau = 0.005
learning_starts = 100
buffer_size = 10000
action_noise = 0.1
net_arch = {{ hidden = [32, 32], activation = "relu" }}
train_freq = [1, "episode"]
gradient_steps = -1

[training]
total_timesteps = 400
n_envs = 1
seed = 3
eval_every = 0
eval_episodes = 10
checkpoint_every = 0
threads = 1
log_interval = 10
save_replay = false

[logging]
dir = "{dir}"
tensorboard = false
csv = false
"""


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory) -> Path:
    """A TD3 run of 400 steps on UR3 E1 (a few seconds): a trained policy with an online and
    a target actor that differ."""
    d = tmp_path_factory.mktemp("run")
    exp = d / "tiny.toml"
    exp.write_text(TINY_EXPERIMENT.format(robot=UR3, dir=d / "logs"))
    run = d / "run"
    armgym_cli("train", exp, "--out", run)
    return run


@pytest.fixture(scope="session")
def tiny_sac_run(tmp_path_factory) -> Path:
    """The same 400-step run with SAC: a policy whose sampled and mean actions differ."""
    d = tmp_path_factory.mktemp("sac_run")
    exp = d / "tiny_sac.toml"
    text = TINY_EXPERIMENT.format(robot=UR3, dir=d / "logs")
    assert 'algorithm = "td3"' in text
    exp.write_text(text.replace('algorithm = "td3"', 'algorithm = "sac"'))
    run = d / "run"
    armgym_cli("train", exp, "--out", run)
    return run
