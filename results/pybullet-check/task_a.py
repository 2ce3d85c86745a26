# Task A: measure pb.getAABB padding of a unit-radius sphere mesh loaded with globalScaling / meshScale.
import os, json, numpy as np, pybullet as pb
D = os.path.dirname(os.path.abspath(__file__))
SPH = os.path.join(D, 'Sphere')

INERTIAL = '''    <contact><rolling_friction value="1.0"/><spinning_friction value="1.0"/></contact>
    <inertial><origin rpy="0 0 0" xyz="0 0 0"/><mass value="1.0"/>
      <inertia ixx="0.4" ixy="0.0" ixz="0.0" iyy="0.4" iyz="0.0" izz="0.4"/></inertial>'''
def vis(fn): return f'    <visual><geometry><mesh filename="{fn}" scale="1 1 1"/></geometry></visual>'
def col_mesh(fn): return f'    <collision><geometry><mesh filename="{fn}" scale="1 1 1"/></geometry></collision>'
COL_SPH = '    <collision><geometry><sphere radius="1"/></geometry></collision>'
variants = {
  # exact structure of G:URDFs/Primitives/Sphere/Sphere.urdf (leading-slash mesh path, visual+collision mesh)
  'V0_thesis_copy':        [vis('/Mesh/Visual/Sphere.stl'), col_mesh('/Mesh/Visual/Sphere.stl')],
  'V1_vis+col_mesh':       [vis('Mesh/Visual/Sphere.stl'), col_mesh('Mesh/Visual/Sphere.stl')],
  'V1uv_vis+col_mesh_UV':  [vis('Mesh/Visual/SphereUV.stl'), col_mesh('Mesh/Visual/SphereUV.stl')],
  'V2_visual_only':        [vis('Mesh/Visual/Sphere.stl')],
  'V3_col_sphere_prim':    [vis('Mesh/Visual/Sphere.stl'), COL_SPH],
}
for name, parts in variants.items():
    with open(os.path.join(SPH, name + '.urdf'), 'w') as f:
        f.write('<?xml version="1.0" ?>\n<robot name="Sphere">\n  <link name="sphere_link">\n'
                + INERTIAL + '\n' + '\n'.join(parts) + '\n  </link>\n</robot>\n')

P = (0.325, -0.10, 0.20)
rows = []
def rec(label, s, body, where):
    lo, hi = map(np.array, pb.getAABB(body, -1))
    edge = hi - lo
    pad = (edge - 2 * s) / 2
    centre = (hi + lo) / 2
    rows.append(dict(variant=label, scale=s, pos=where, aabb_min=lo.round(6).tolist(), aabb_max=hi.round(6).tolist(),
                     edge=edge.round(6).tolist(), pad_per_side=pad.round(6).tolist(), centre=centre.round(6).tolist()))
    print(f'{label:34s} s={s:<7} pos={where:6s} min={np.round(lo,5)} max={np.round(hi,5)} edge={np.round(edge,6)} pad/side={np.round(pad,6)}')

pb.connect(pb.DIRECT)
pb.setGravity(0, 0, -9.81)
for s in (0.015, 0.0075, 1.0):
    for name in variants:
        for where, pos in (('P_O', P), ('origin', (0, 0, 0))):
            for fixed in (True, False):
                b = pb.loadURDF(os.path.join(SPH, name + '.urdf'), basePosition=pos, globalScaling=s, useFixedBase=fixed)
                rec(f'URDF {name}{"" if fixed else " (free base)"}', s, b, where)
                if name == 'V0_thesis_copy' and fixed and where == 'origin':
                    # thesis Add_External_Object: load at origin, getAABB, then resetBasePositionAndOrientation
                    pb.resetBasePositionAndOrientation(b, P, (0, 0, 0, 1))
                    rec(f'URDF {name} moved to P_O', s, b, 'P_O')
                pb.removeBody(b)
    # direct shape creation
    fn = os.path.join(SPH, 'Mesh/Visual/Sphere.stl')
    for label, kw, mass in (('createCollisionShape MESH convex', {}, 0.0),
                            ('createCollisionShape MESH convex m=1', {}, 1.0),
                            ('createCollisionShape MESH FORCE_CONCAVE', {'flags': pb.GEOM_FORCE_CONCAVE_TRIMESH}, 0.0)):
        cs = pb.createCollisionShape(pb.GEOM_MESH, fileName=fn, meshScale=[s, s, s], **kw)
        b = pb.createMultiBody(baseMass=mass, baseCollisionShapeIndex=cs, basePosition=P)
        rec(label, s, b, 'P_O'); pb.removeBody(b)
    cs = pb.createCollisionShape(pb.GEOM_SPHERE, radius=s)
    b = pb.createMultiBody(baseMass=0, baseCollisionShapeIndex=cs, basePosition=P)
    rec('createCollisionShape SPHERE r=s', s, b, 'P_O'); pb.removeBody(b)
    # mesh created at scale 1 in a URDF, margin check: visual-only createMultiBody
    vs = pb.createVisualShape(pb.GEOM_MESH, fileName=fn, meshScale=[s, s, s])
    b = pb.createMultiBody(baseMass=0, baseVisualShapeIndex=vs, basePosition=P)
    rec('createVisualShape MESH only (no collision)', s, b, 'P_O'); pb.removeBody(b)
json.dump(rows, open(os.path.join(D, 'task_a_results.json'), 'w'), indent=1)
