import numpy as np, roboticstoolbox as rtb, sys
from spatialmath.base import r2q
print(rtb.__version__)
out = sys.argv[1]
def write(name, robot, qlim, fk, n=300, seed=0):
    rng = np.random.default_rng(seed)
    lo, hi = np.array(qlim).T
    rows = []
    for _ in range(n):
        q = lo + (hi - lo) * rng.random(len(lo))
        T = fk(q)
        R = T.R; t = T.t
        uq = r2q(R)
        if uq[0] < 0: uq = -uq
        rows.append(list(q) + list(t) + list(uq))
    k = len(lo)
    hdr = ",".join([f"q{i+1}" for i in range(k)] + ["x","y","z","qw","qx","qy","qz"])
    with open(f"{out}/{name}_fk.csv", "w") as f:
        f.write(hdr + "\n")
        for r in rows:
            f.write(",".join(repr(float(v)) for v in r) + "\n")
    print(name, "written", k)
deg = np.pi/180
s = rtb.models.DH.Stanford(); print(s)
write("stanford", s, s.qlim.T, lambda q: s.fkine(q))
c = rtb.models.DH.Cobra600(); print(c)
ql = c.qlim.T.copy(); print(ql)
write("cobra600", c, [[-50*deg,50*deg],[-88*deg,88*deg],[0,0.21],[-np.pi,np.pi]], lambda q: c.fkine(q))
k = rtb.models.DH.KR5(); print(k)
write("kr5", k, k.qlim.T, lambda q: k.fkine(q))
p = rtb.models.Panda(); print(p)
print([l.name for l in p.links])
write("panda_link8", p, p.qlim.T, lambda q: p.fkine(q, end="panda_link8"))
