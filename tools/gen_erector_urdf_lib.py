"""The shapes' mass properties the erector generators share (tools/gen_erector_urdf.py,
tools/gen_erector6_urdf.py)."""
import math

STEEL = 7850.0  # kg/m^3


def box_solid(m, a, b, c):
    """Principal inertia of a solid box of mass m, edges a (x), b (y), c (z)."""
    return (m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12)


def box_tube(m, length, b, c):
    """Rectangular steel tube along local x: outer b x c, length `length`, mass m; the wall t
    is solved so that the tube is solid steel (7850 kg/m^3) of mass m.
    Inertia = outer solid box minus inner solid box at that density."""
    # (b - 2t)(c - 2t) = b c - m / (rho L)  ->  quadratic in s = 2t
    inner = b * c - m / (STEEL * length)
    s = ((b + c) - math.sqrt((b + c) ** 2 - 4 * (b * c - inner))) / 2
    t = s / 2
    vo = length * b * c
    vi = length * (b - 2 * t) * (c - 2 * t)
    rho = m / (vo - vi)
    io = box_solid(rho * vo, length, b, c)
    ii = box_solid(rho * vi, length, b - 2 * t, c - 2 * t)
    return tuple(x - y for x, y in zip(io, ii)), t


def hollow_cylinder(m, ri, ro, length):
    """Hollow cylinder about local y (axis), mass m."""
    iax = m * (ri * ri + ro * ro) / 2
    itr = m * (3 * (ri * ri + ro * ro) + length * length) / 12
    return (itr, iax, itr)


def solid_cylinder_z(m, r, h):
    return (m * (3 * r * r + h * h) / 12, m * (3 * r * r + h * h) / 12, m * r * r / 2)


def sector(m, r1, r2, phi, w):
    """Hollow-cylinder sector (segment), axis along T.y, centred on T.x, about its COG.
    Returns (x_cog_from_axis, (Ixx, Iyy, Izz)) in T axes (x radial, y axial, z tangential);
    the products of inertia vanish by symmetry."""
    area = phi / 2 * (r2 ** 2 - r1 ** 2)
    rho_w = m / (area * w)  # mass per unit volume
    # integrals over the cross-section (r dr dtheta) times w
    ix = rho_w * w * (r2 ** 3 - r1 ** 3) / 3 * 2 * math.sin(phi / 2)  # int x dm
    ixx = rho_w * w * (r2 ** 4 - r1 ** 4) / 4 * (phi / 2 + math.sin(phi) / 2)  # int x^2
    izz = rho_w * w * (r2 ** 4 - r1 ** 4) / 4 * (phi / 2 - math.sin(phi) / 2)  # int z^2
    yy = m * w * w / 12  # int y^2
    xc = ix / m
    sxx = ixx - m * xc * xc  # int (x - xc)^2 dm
    return xc, (yy + izz, sxx + izz, sxx + yy), rho_w


def fmt(v):
    return " ".join(f"{x:.10g}" for x in v)


def inertia_tag(i):
    return (f'<inertia ixx="{i[0]:.9g}" ixy="0" ixz="0" iyy="{i[1]:.9g}" iyz="0" '
            f'izz="{i[2]:.9g}"/>')


def head_xml(roll, pitch, yaw, sensor_drop, m_seg, i_seg):
    """The 3-axis head (roll about y, pitch about x, yaw about z, meeting at the segment's
    centre of gravity), the F/T sensor and the segment, hung on the link `slide`: the part
    both erectors share. Joint names as given."""
    SENSOR_DROP, M_SEG, I_SEG = sensor_drop, m_seg, i_seg
    return f"""  <joint name="{roll}" type="revolute">
    <parent link="slide"/><child link="head_roll"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.5" effort="20000" velocity="0.3"/>
    <dynamics damping="100"/>
  </joint>
  <link name="head_roll">
    <inertial><origin xyz="0 0 -0.40"/><mass value="150"/>{inertia_tag(box_solid(150, .5, .6, .3))}</inertial>
    <collision><origin xyz="0 0 -0.40"/><geometry><box size="0.5 0.6 0.3"/></geometry></collision>
  </link>
  <joint name="{pitch}" type="revolute">
    <parent link="head_roll"/><child link="head_pitch"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.3" upper="0.3" effort="20000" velocity="0.3"/>
    <dynamics damping="100"/>
  </joint>
  <link name="head_pitch">
    <inertial><origin xyz="0 0 -0.30"/><mass value="120"/>{inertia_tag(box_solid(120, .5, .5, .25))}</inertial>
    <collision><origin xyz="0 0 -0.30"/><geometry><box size="0.5 0.5 0.25"/></geometry></collision>
  </link>
  <joint name="{yaw}" type="revolute">
    <parent link="head_pitch"/><child link="head_yaw"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.3" upper="0.3" effort="20000" velocity="0.3"/>
    <dynamics damping="100"/>
  </joint>
  <link name="head_yaw">
    <inertial><origin xyz="0 0 -0.25"/><mass value="100"/>{inertia_tag(box_solid(100, .6, .4, .2))}</inertial>
    <collision><origin xyz="0 0 -0.25"/><geometry><box size="0.6 0.4 0.2"/></geometry></collision>
  </link>
  <joint name="sensor_mount" type="fixed">
    <parent link="head_yaw"/><child link="sensor"/>
    <origin xyz="0 0 {-SENSOR_DROP}" rpy="0 -1.5707963267948966 0"/>
  </joint>
  <link name="sensor">
    <inertial><origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/><mass value="25"/>{inertia_tag(solid_cylinder_z(25, .15, .08))}</inertial>
  </link>
  <joint name="segment_clamp" type="fixed">
    <parent link="sensor"/><child link="segment"/>
    <origin xyz="{SENSOR_DROP} 0 0" rpy="0 0 0"/>
  </joint>
  <link name="segment">
    <inertial><origin xyz="0 0 0"/><mass value="{M_SEG:g}"/>{inertia_tag(I_SEG)}</inertial>
  </link>
"""
