import numpy as np, pybullet as pb
from task_b import Sim, HOME, URDFS, RB
s = Sim(URDFS['armgym']); p0, o0 = s.fk(HOME)
print('p0', p0)
q = HOME.copy()
for it in range(5):
    p, o = s.fk(q)
    Jl, Ja = pb.calculateJacobian(s.gr, 6, [0, 0, 0], list(q), [0.0]*6, [0.0]*6, physicsClientId=s.g)
    # numeric jacobian check
    Jn = np.zeros((3, 6))
    for k in range(6):
        dq = np.zeros(6); dq[k] = 1e-6
        Jn[:, k] = (s.fk(q + dq)[0] - s.fk(q)[0]) / 1e-6
    print('J diff', np.abs(RB @ np.array(Jl) - Jn).max())
    break
q1, e = s.ik6(p0 + np.array([0.02, -0.01, 0.03]), o0, HOME)
print('res', e, q1 - HOME)
