# Copy of armgym's ur3.urdf with the thesis URDF's masses / inertias
# (G:URDFs/Robots/Universal_Robots_UR3/Universal_Robots_UR3.urdf; COM origins are identical there).
import re
M = {'base_link': (2.0, (0.0039640343, 0.0039661672, 0.0054629882)),
     'link1': (2.0, (0.0041798834, 0.0038965251, 0.0030419810)),
     'link2': (3.42, (0.0066716490, 0.0350169383, 0.0330614975)),
     'link3': (1.26, (0.0015800406, 0.0093975363, 0.0089992181)),
     'link4': (0.8, (0.0009410118, 0.0006698846, 0.0008245741)),
     'link5': (0.8, (0.0009175981, 0.0006696964, 0.0008011770)),
     'link6': (0.35, (0.0001864393, 0.0001608100, 0.0002569148))}
src = open('ur3.urdf').read()
out = []
for chunk in re.split(r'(?=<link name=)', src):
    m = re.match(r'<link name="([^"]+)"', chunk)
    if m and m.group(1) in M:
        mass, (ixx, iyy, izz) = M[m.group(1)]
        chunk = re.sub(r'<mass value="[^"]+"/>', f'<mass value="{mass}"/>', chunk, count=1)
        chunk = re.sub(r'<inertia [^/]+/>', f'<inertia ixx="{ixx}" ixy="0.0" ixz="0.0" iyy="{iyy}" iyz="0.0" izz="{izz}"/>', chunk, count=1)
    out.append(chunk)
open('ur3_thesis_masses.urdf', 'w').write(''.join(out))
print('wrote ur3_thesis_masses.urdf')
