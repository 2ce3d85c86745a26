"""Batch kinematics against the Rust CLI on the same inputs (`armgym fk`, `armgym ik`,
`armgym check`; the CLI's FK is tested against Robotics Toolbox poses in the Rust tests),
against finite differences (the Jacobian) and round trips (IK of FK poses)."""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np
import pytest

import armgym
from conftest import IRB120, ROOT, UR3, armgym_cli


def read_csv(text: str) -> tuple[list[str], np.ndarray]:
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], np.array(rows[1:], dtype=np.float64)


def write_csv(path: Path, header: list[str], rows: np.ndarray) -> Path:
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(repr(float(v)) for v in r) + "\n")
    return path


def random_q(robot: armgym.Robot, n: int, seed: int) -> np.ndarray:
    lim = robot.joint_limits
    return np.random.default_rng(seed).uniform(lim[:, 0], lim[:, 1], (n, robot.dof))


def quat_matrix(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


@pytest.mark.parametrize("robot_file", [UR3, IRB120])
def test_fk_batch_equals_the_cli(robot_file, tmp_path):
    robot = armgym.Robot.from_file(robot_file)
    q = random_q(robot, 200, 1)
    header = [f"q{i + 1}" for i in range(robot.dof)]
    _, cli = read_csv(armgym_cli("fk", robot_file, "--input", write_csv(tmp_path / "q.csv", header, q)))
    poses = robot.fk(q)
    assert poses.shape == (200, 4, 4) and poses.dtype == np.float64
    np.testing.assert_allclose(poses[:, :3, 3], cli[:, :3], rtol=0, atol=1e-12)
    for p, row in zip(poses, cli):
        np.testing.assert_allclose(p[:3, :3], quat_matrix(row[3:7]), atol=1e-12)
        np.testing.assert_array_equal(p[3], [0, 0, 0, 1])
    np.testing.assert_array_equal(robot.fk(q[0]), poses[0])


def test_jacobian_matches_finite_differences_of_fk():
    robot = armgym.Robot.from_file(IRB120)
    q = random_q(robot, 20, 2)
    jac = robot.jacobian(q)
    assert jac.shape == (20, 6, robot.dof)
    h = 1e-6
    for k in range(20):
        p0 = robot.fk(q[k])
        for j in range(robot.dof):
            dq = q[k].copy()
            dq[j] += h
            dp = (robot.fk(dq)[:3, 3] - p0[:3, 3]) / h
            dr = (robot.fk(dq)[:3, :3] - p0[:3, :3]) / h @ p0[:3, :3].T  # = [ω]×
            w = np.array([dr[2, 1], dr[0, 2], dr[1, 0]])
            np.testing.assert_allclose(jac[k, :3, j], dp, atol=1e-5)
            np.testing.assert_allclose(jac[k, 3:, j], w, atol=1e-5)


def test_ik_batch_equals_the_cli(tmp_path):
    robot = armgym.Robot.from_file(UR3)
    q_true = random_q(robot, 30, 3) * 0.5
    poses = robot.fk(q_true)
    start = np.zeros(robot.dof)
    rows = np.array([np.r_[p[:3, 3], _quat_wxyz(p[:3, :3])] for p in poses])
    pf = write_csv(tmp_path / "poses.csv", ["x", "y", "z", "qw", "qx", "qy", "qz"], rows)
    sf = write_csv(tmp_path / "start.csv", [f"q{i + 1}" for i in range(robot.dof)], start[None])
    for method in ["lm", "nr"]:
        _, cli = read_csv(armgym_cli("ik", UR3, "--input", pf, "--start", sf, "--method", method,
                                     "--waypoints", "5"))
        r = robot.ik(rows, start, method=method, waypoints=5)
        np.testing.assert_array_equal(r["success"], cli[:, 0] == 1)
        np.testing.assert_array_equal(r["iterations"], cli[:, 1])
        np.testing.assert_allclose(r["residual"], cli[:, 2], rtol=1e-9, atol=1e-300)
        np.testing.assert_allclose(r["q"], cli[:, 3:], atol=1e-9)
    # The solutions reach the poses (FK round trip) where they converged; matrices give the
    # same result as the (x, y, z, quaternion) rows.
    r = robot.ik(poses, start, waypoints=5)
    ok = r["success"]
    assert ok.sum() >= 15  # 19 of 30 from the zero start here
    np.testing.assert_allclose(robot.fk(r["q"][ok]), poses[ok], atol=1e-9)
    assert (r["position_error"][ok] < 1e-9).all() and set(r["status"]) <= {"converged", "not_converged", "joint_limit"}


def _quat_wxyz(r: np.ndarray) -> np.ndarray:
    w = np.sqrt(max(0.0, 1 + np.trace(r))) / 2
    if w > 1e-6:
        return np.array([w, (r[2, 1] - r[1, 2]) / (4 * w), (r[0, 2] - r[2, 0]) / (4 * w),
                         (r[1, 0] - r[0, 1]) / (4 * w)])
    i = int(np.argmax(np.diag(r)))
    j, k = (i + 1) % 3, (i + 2) % 3
    v = np.zeros(4)
    v[i + 1] = np.sqrt(max(0.0, 1 + r[i, i] - r[j, j] - r[k, k])) / 2
    v[0] = (r[k, j] - r[j, k]) / (4 * v[i + 1])
    v[j + 1] = (r[j, i] + r[i, j]) / (4 * v[i + 1])
    v[k + 1] = (r[k, i] + r[i, k]) / (4 * v[i + 1])
    return v


def test_self_collision_batch_equals_the_cli(tmp_path):
    robot = armgym.Robot.from_file(UR3)
    q = random_q(robot, 400, 4)
    header = [f"q{i + 1}" for i in range(robot.dof)]
    _, cli = read_csv(armgym_cli("check", UR3, "--input", write_csv(tmp_path / "q.csv", header, q)))
    hit = robot.self_collision(q)
    assert hit.dtype == np.bool_ and hit.shape == (400,)
    np.testing.assert_array_equal(hit, cli[:, 0] == 1)
    assert 0 < hit.sum() < 400  # both outcomes occur in the sample
    assert robot.self_collision(q[0]) == hit[0]


def test_kinematics_errors():
    with pytest.raises(FileNotFoundError, match="missing.toml"):
        armgym.Robot.from_file(ROOT / "missing.toml")
    robot = armgym.Robot.from_file(UR3)
    with pytest.raises(ValueError, match=r"q: expected shape \(N, 6\)"):
        robot.fk(np.zeros((3, 5)))
    with pytest.raises(ValueError, match="method"):
        robot.ik(robot.fk(np.zeros(6)), np.zeros(6), method="xx")
    with pytest.raises(ValueError, match="outside the joint limits"):
        robot.ik(robot.fk(np.zeros(6)), np.full(6, 100.0))
    with pytest.raises(ValueError, match="not a rotation"):
        robot.ik(np.eye(4) * 2, np.zeros(6))
    with pytest.raises(ValueError, match="start"):
        robot.ik(robot.fk(np.zeros((3, 6))), np.zeros((2, 6)))
    # Non-finite joints are not an error: FK returns NaN rather than crash.
    assert np.isnan(robot.fk(np.full(6, np.nan))).any()
