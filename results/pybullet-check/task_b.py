# Task B: how well does the thesis's per-step joint motion (quintic over 0.1 s, 101 POSITION_CONTROL samples,
# kp=1, kd=1, force=100, dt=1 ms, g=-9.81) track the commanded joint target in PyBullet?
import os, sys, json, subprocess, numpy as np, pybullet as pb

# The repository root (this file is in results/pybullet-check/); `armgym` from $ARMGYM or PATH.
ROOT = os.environ.get('ARMGYM_ROOT', os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..'))
URDFS = {'armgym': 'ur3.urdf', 'thesis_masses': 'ur3_thesis_masses.urdf'}
BASE_Q = pb.getQuaternionFromEuler([0, 0, np.pi / 2])   # URDF comment: base_link at rpy (0,0,pi/2)
HOME = np.deg2rad([-71.23467, -98.2801, -90.10467, -81.62488, 89.83034, 19.02965])
LIM = np.pi
DT = 0.001
T = np.arange(0.0, 0.1 + DT, DT)      # thesis grid: arange(t0, tf + dt, dt) -> 101 samples
assert len(T) == 101
RB = np.array(pb.getMatrixFromQuaternion(BASE_Q)).reshape(3, 3)
EE = 6                                 # ee_link (fixed joint index 6)
SEARCH_LO, SEARCH_HI = np.array([0.225, -0.175, 0.02]), np.array([0.425, 0.175, 0.32])

def quintic(q0, q1, t, tf=0.1):
    s = t / tf
    return q0 + (q1 - q0) * (10 * s**3 - 15 * s**4 + 6 * s**5)

class Sim:
    def __init__(self, urdf):
        self.c = pb.connect(pb.DIRECT)
        pb.setTimeStep(DT, physicsClientId=self.c); pb.setRealTimeSimulation(0, physicsClientId=self.c)
        pb.setGravity(0, 0, -9.81, physicsClientId=self.c)
        self.r = pb.loadURDF(urdf, [0, 0, 0], BASE_Q, useFixedBase=True, physicsClientId=self.c)
        # separate client for FK of arbitrary configurations (ghost)
        self.g = pb.connect(pb.DIRECT)
        self.gr = pb.loadURDF(urdf, [0, 0, 0], BASE_Q, useFixedBase=True, physicsClientId=self.g)
        self.idx = [i for i in range(pb.getNumJoints(self.r, physicsClientId=self.c))
                    if pb.getJointInfo(self.r, i, physicsClientId=self.c)[2] == pb.JOINT_REVOLUTE]
        assert self.idx == [0, 1, 2, 3, 4, 5], self.idx
    def reset(self, q):
        for j, v in zip(self.idx, q):
            pb.resetJointState(self.r, j, v, 0.0, physicsClientId=self.c)
    def q(self):
        s = pb.getJointStates(self.r, self.idx, physicsClientId=self.c)
        return np.array([x[0] for x in s]), np.array([x[1] for x in s])
    def ee(self):
        ls = pb.getLinkState(self.r, EE, computeLinkVelocity=1, computeForwardKinematics=1, physicsClientId=self.c)
        return np.array(ls[4]), np.array(ls[5]), np.array(ls[6])   # frame pos, orn, linear vel
    def fk(self, q):
        for j, v in zip(self.idx, q):
            pb.resetJointState(self.gr, j, v, physicsClientId=self.g)
        ls = pb.getLinkState(self.gr, EE, computeForwardKinematics=1, physicsClientId=self.g)
        return np.array(ls[4]), np.array(ls[5])
    def jac_v(self, q, qd):
        # NB: pb.calculateJacobian returns the Jacobian in the BASE frame (measured: differs from a numerical world-frame
        # Jacobian by the base's Rz(pi/2)); rotate it into the world frame.
        Jl, Ja = pb.calculateJacobian(self.r, EE, [0, 0, 0], list(q), list(qd), [0.0] * 6, physicsClientId=self.c)
        return RB @ np.array(Jl) @ qd
    def ik6(self, p_t, o_t, q_seed, iters=50):
        # damped least squares on the ghost: position + fixed orientation (the env keeps q_home)
        q = q_seed.copy()
        for _ in range(iters):
            p, o = self.fk(q)
            R = np.array(pb.getMatrixFromQuaternion(o)).reshape(3, 3)
            Rt = np.array(pb.getMatrixFromQuaternion(o_t)).reshape(3, 3)
            e_o = 0.5 * sum(np.cross(R[:, i], Rt[:, i]) for i in range(3))   # world-frame orientation error
            e = np.concatenate([p_t - p, e_o])
            if np.linalg.norm(e) < 1e-10: break
            Jl, Ja = pb.calculateJacobian(self.gr, EE, [0, 0, 0], list(q), [0.0] * 6, [0.0] * 6, physicsClientId=self.g)
            J = np.vstack([RB @ np.array(Jl), RB @ np.array(Ja)])
            q = q + np.linalg.solve(J.T @ J + 1e-6 * np.eye(6), J.T @ e)
        return q, np.linalg.norm(e)
    def step(self, q1, kp, kd, force, extra=0):
        q0, _ = self.q()
        for k, t in enumerate(T):
            qt = quintic(q0, q1, t)
            for j, v in zip(self.idx, qt):
                if kp is None:
                    pb.setJointMotorControl2(self.r, j, pb.POSITION_CONTROL, targetPosition=v, force=force, physicsClientId=self.c)
                else:
                    pb.setJointMotorControl2(self.r, j, pb.POSITION_CONTROL, targetPosition=v, positionGain=kp,
                                             velocityGain=kd, force=force, physicsClientId=self.c)
            pb.stepSimulation(physicsClientId=self.c)
        out = [self.measure(q1)]
        # optional settle: keep commanding q1 for `extra` more steps
        for k in range(extra):
            for j, v in zip(self.idx, q1):
                if kp is None:
                    pb.setJointMotorControl2(self.r, j, pb.POSITION_CONTROL, targetPosition=v, force=force, physicsClientId=self.c)
                else:
                    pb.setJointMotorControl2(self.r, j, pb.POSITION_CONTROL, targetPosition=v, positionGain=kp,
                                             velocityGain=kd, force=force, physicsClientId=self.c)
            pb.stepSimulation(physicsClientId=self.c)
            if k + 1 in (10, 100):
                out.append(self.measure(q1))
        return out
    def measure(self, q1):
        q, qd = self.q()
        p, o, v = self.ee()
        p1, _ = self.fk(q1)
        return dict(q=q, qd=qd, p=p, v_link=v, v_jac=self.jac_v(q, qd), p1=p1,
                    joint_err=np.max(np.abs(q - q1)), ee_err=np.linalg.norm(p - p1))
    def close(self):
        pb.disconnect(self.c); pb.disconnect(self.g)

def fk_check(sim):
    rng = np.random.default_rng(1)
    Q = np.vstack([HOME, np.zeros(6), rng.uniform(-np.pi, np.pi, (3, 6))])
    with open('fk_check_q.csv', 'w') as f:
        f.write('q1,q2,q3,q4,q5,q6\n')
        for q in Q: f.write(','.join(repr(float(x)) for x in q) + '\n')
    out = subprocess.run([os.environ.get('ARMGYM', 'armgym'), 'fk', '--input', 'fk_check_q.csv', os.path.join(ROOT, 'robots/ur3.toml')],
                         capture_output=True, text=True, check=True).stdout.strip().splitlines()[1:]
    res = []
    for q, line in zip(Q, out):
        a = np.array([float(x) for x in line.split(',')])   # x,y,z,qw,qx,qy,qz
        sim.reset(q); p, o, _ = sim.ee()
        qa = np.array([a[4], a[5], a[6], a[3]])
        # orientation difference: angle of Ra^T Rb from its skew part (acos of a quaternion dot near 1 amplifies rounding)
        Ra = np.array(pb.getMatrixFromQuaternion(list(qa / np.linalg.norm(qa)))).reshape(3, 3)
        Rb = np.array(pb.getMatrixFromQuaternion(list(o))).reshape(3, 3)
        Rd = Ra.T @ Rb; w = np.array([Rd[2, 1] - Rd[1, 2], Rd[0, 2] - Rd[2, 0], Rd[1, 0] - Rd[0, 1]]) / 2
        ang_deg = float(np.degrees(np.arcsin(min(1.0, np.linalg.norm(w)))))
        res.append(dict(q=q.round(5).tolist(), armgym_p=a[:3].round(7).tolist(), pybullet_p=p.round(7).tolist(),
                        dp=float(np.linalg.norm(a[:3] - p)), quat_angle_deg=ang_deg))
        print('FK check q=%s armgym p=%s pybullet p=%s |dp|=%.2e  orientation diff %.2e deg' %
              (np.round(q, 3), np.round(a[:3], 6), np.round(p, 6), res[-1]['dp'], res[-1]['quat_angle_deg']))
    return res

def run(urdf_key, mode, kp, kd, force, n_steps=200, ep_len=10, seed=0):
    sim = Sim(URDFS[urdf_key]); rng = np.random.default_rng(seed)
    _, o_home = sim.fk(HOME)
    rows = {'t0': [], 't10': [], 't100': []}; disp = []; carry_in = []; ikres = []
    for n in range(n_steps):
        if n % ep_len == 0:
            sim.reset(HOME)
        q0, qd0 = sim.q(); p0, _, v0 = sim.ee()
        carry_in.append(np.linalg.norm(v0))
        if mode == 'joint':
            q1 = np.clip(q0 + rng.uniform(-0.1, 0.1, 6), -LIM + 1e-3, LIM - 1e-3)
        else:  # cartesian env-like step: a ~ U(-1,1)^3 * 0.04, inside the Search box, orientation of home
            for _ in range(100):
                pt = p0 + rng.uniform(-1, 1, 3) * 0.04
                if np.all(pt >= SEARCH_LO) and np.all(pt <= SEARCH_HI): break
            q1, e = sim.ik6(pt, o_home, q0); ikres.append(e)
            q1 = np.clip(q1, -LIM + 1e-3, LIM - 1e-3)
        p_start_fk, _ = sim.fk(q0)
        outs = sim.step(q1, kp, kd, force, extra=100)
        for key, m in zip(('t0', 't10', 't100'), outs):
            m['mean_speed'] = np.linalg.norm(m['p'] - p0) / 0.1
            m['dq_cmd'] = np.max(np.abs(q1 - q0))
            m['dp_cmd'] = np.linalg.norm(m['p1'] - p_start_fk)
            rows[key].append(m)
        # state actually continues from the end of the quintic (the thesis reads obs and goes on);
        # re-run without settle so chained steps start from the thesis state:
        # (we restore the state right after the quintic)
        q_end, qd_end = outs[0]['q'], outs[0]['qd']
        for j, v, w in zip(sim.idx, q_end, qd_end):
            pb.resetJointState(sim.r, j, v, w, physicsClientId=sim.c)
    sim.close()
    summ = {}
    for key, L in rows.items():
        je = np.array([m['joint_err'] for m in L]); ee = np.array([m['ee_err'] for m in L])
        vl = np.array([np.linalg.norm(m['v_link']) for m in L]); vj = np.array([np.linalg.norm(m['v_jac']) for m in L])
        ms = np.array([m['mean_speed'] for m in L]); dq = np.array([m['dq_cmd'] for m in L]); dp = np.array([m['dp_cmd'] for m in L])
        ratio = vj / np.maximum(ms, 1e-12)
        summ[key] = dict(joint_err_mean=je.mean(), joint_err_max=je.max(), ee_err_mean=ee.mean(), ee_err_max=ee.max(),
                         v_link_mean=vl.mean(), v_link_max=vl.max(), v_jac_mean=vj.mean(), v_jac_max=vj.max(),
                         mean_speed_mean=ms.mean(), mean_speed_max=ms.max(), v_end_over_mean_speed_mean=ratio.mean(),
                         v_end_over_mean_speed_max=ratio.max(), dq_cmd_mean=dq.mean(), dq_cmd_max=dq.max(),
                         dp_cmd_mean=dp.mean(), dp_cmd_max=dp.max())
    summ['carry_in_speed_mean'] = float(np.mean(carry_in)); summ['carry_in_speed_max'] = float(np.max(carry_in))
    if ikres: summ['ik_residual_max'] = float(np.max(ikres))
    return summ

if __name__ == '__main__':
    results = {}
    s = Sim(URDFS['armgym']); results['fk_check'] = fk_check(s); s.close()
    configs = [('armgym', 'joint', 1.0, 1.0, 100.0), ('armgym', 'cartesian', 1.0, 1.0, 100.0),
               ('thesis_masses', 'joint', 1.0, 1.0, 100.0), ('thesis_masses', 'cartesian', 1.0, 1.0, 100.0),
               ('armgym', 'joint', None, None, 100.0), ('armgym', 'cartesian', None, None, 100.0)]
    for c in configs:
        name = f'{c[0]}|{c[1]}|kp={c[2]}|kd={c[3]}|force={c[4]}'
        r = run(*c); results[name] = r
        print('\n==', name)
        for key in ('t0', 't10', 't100'):
            x = r[key]
            print(f'  [{key:4s}] joint_err mean {x["joint_err_mean"]:.3e} max {x["joint_err_max"]:.3e} rad | '
                  f'EE err mean {x["ee_err_mean"]:.3e} max {x["ee_err_max"]:.3e} m | '
                  f'v_end(link) mean {x["v_link_mean"]:.3e} max {x["v_link_max"]:.3e} | v_end(J*qd) mean {x["v_jac_mean"]:.3e} max {x["v_jac_max"]:.3e} m/s | '
                  f'mean step speed mean {x["mean_speed_mean"]:.3f} max {x["mean_speed_max"]:.3f} m/s | v_end/mean speed mean {x["v_end_over_mean_speed_mean"]:.3e} max {x["v_end_over_mean_speed_max"]:.3e}')
        print(f'  commanded |dq|max per step mean {r["t0"]["dq_cmd_mean"]:.3f} max {r["t0"]["dq_cmd_max"]:.3f} rad; '
              f'commanded |dp| mean {r["t0"]["dp_cmd_mean"]:.4f} max {r["t0"]["dp_cmd_max"]:.4f} m; '
              f'EE speed at step start mean {r["carry_in_speed_mean"]:.3e} max {r["carry_in_speed_max"]:.3e}'
              + (f'; IK residual max {r["ik_residual_max"]:.1e}' if 'ik_residual_max' in r else ''))
    json.dump(results, open('task_b_results.json', 'w'), indent=1, default=float)
