"""Generator of urdf/biped.urdf (numbers documented in the file and README)."""

import math
from pathlib import Path

M_REF = 50.0  # kg, reference human body mass
FR = dict(trunk=0.4346, thigh=0.1416, shank=0.0433, foot=0.0137)  # de Leva 1996
HIP_LINK_KG = 0.2
CAM_KG = 0.1
m_thigh = M_REF * FR["thigh"]
m_shank = M_REF * FR["shank"]
m_foot = M_REF * FR["foot"]
m_torso = M_REF * FR["trunk"] - 4 * HIP_LINK_KG - CAM_KG

TORSO = (0.15, 0.33, 0.20)  # x depth, y width(=Table "length"), z height (our choice)
HIP_Y = 0.0825
THIGH_L, THIGH_R = 0.38, 0.48 / (2 * math.pi)
SHANK_L, SHANK_R = 0.38, 0.37 / (2 * math.pi)
FOOT = (0.24, 0.09, 0.10)
FOOT_X = 0.03  # sole centre ahead of the ankle axis
FOOT_MEDIAL = 0.0325  # sole centre medial of the ankle axis
THIGH_COLL_GAP = 0.08  # collision cylinder starts this far below the hip axis


def box_inertia(m, x, y, z):
    return (m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12)


def cyl_inertia(m, r, l):
    ixx = m * (3 * r * r + l * l) / 12
    return (ixx, ixx, m * r * r / 2)


def f(v):
    return f"{v:.6g}"


def inertial(m, xyz, inert):
    ixx, iyy, izz = inert
    return (
        f'    <inertial>\n      <origin xyz="{f(xyz[0])} {f(xyz[1])} {f(xyz[2])}" rpy="0 0 0"/>\n'
        f'      <mass value="{f(m)}"/>\n'
        f'      <inertia ixx="{f(ixx)}" ixy="0" ixz="0" iyy="{f(iyy)}" iyz="0" izz="{f(izz)}"/>\n'
        "    </inertial>\n"
    )


def geom(kind, xyz, dims, material=None, collision=True, visual=True):
    if kind == "box":
        g = f'<box size="{f(dims[0])} {f(dims[1])} {f(dims[2])}"/>'
    else:
        g = f'<cylinder radius="{f(dims[0])}" length="{f(dims[1])}"/>'
    o = f'<origin xyz="{f(xyz[0])} {f(xyz[1])} {f(xyz[2])}" rpy="0 0 0"/>'
    s = ""
    if visual:
        mat = f'\n      <material name="{material}"/>' if material else ""
        s += f"    <visual>\n      {o}\n      <geometry>{g}</geometry>{mat}\n    </visual>\n"
    if collision:
        s += f"    <collision>\n      {o}\n      <geometry>{g}</geometry>\n    </collision>\n"
    return s


def joint(name, parent, child, xyz, axis, lo, hi, effort, vel, damping=1.0):
    return (
        f'  <joint name="{name}" type="revolute">\n'
        f'    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
        f'    <origin xyz="{f(xyz[0])} {f(xyz[1])} {f(xyz[2])}" rpy="0 0 0"/>\n'
        f'    <axis xyz="{axis}"/>\n'
        f'    <limit lower="{math.radians(lo):.9f}" upper="{math.radians(hi):.9f}" '
        f'effort="{f(effort)}" velocity="{f(vel)}"/>\n'
        f'    <dynamics damping="{f(damping)}" friction="0"/>\n  </joint>\n'
    )


# joint limits (deg): Table 3.2 proposed range, widened where noted in the README
LIM = {
    "hip_yaw": (-45, 45, 60, 6.0),
    "hip_roll": (0, 45, 150, 6.0),
    "hip_pitch": (-45, 100, 150, 6.0),
    "knee_pitch": (0, 100, 150, 6.0),
    "ankle_pitch": (-30, 30, 100, 6.0),
}

HERE = Path(__file__).resolve().parent

# The robots: the thesis's 10-DOF legs, and a 12-DOF variant that goes beyond the thesis
# (Table 3.2 has no ankle roll): ankle roll +-30 deg, hip roll +-45 deg and a stance wide
# enough to turn in (soles centred under the ankles, hips at +-0.11 m: 130 mm between the soles).
ROBOTS = {
    "thesis10": dict(file="biped.urdf", header="header.xml", hip_y=HIP_Y,
                     foot_medial=FOOT_MEDIAL, hip_roll=LIM["hip_roll"], ankle_roll=None,
                     cam_pitch_deg=45),
    "biped12": dict(file="biped12.urdf", header="header12.xml", hip_y=0.11, foot_medial=0.0,
                    hip_roll=(-45, 45, 150, 6.0), ankle_roll=(-30, 30, 100, 6.0),
                    cam_pitch_deg=35),
}
ANKLE_LINK_KG = 0.1  # biped12: the ankle-roll motor link, taken from the shank's mass


def build(robot):
    """The URDF text of one robot of ``ROBOTS``."""
    v = ROBOTS[robot]
    lim = dict(LIM, hip_roll=v["hip_roll"])
    if v["ankle_roll"] is not None:
        lim["ankle_roll"] = v["ankle_roll"]
    shank_kg = m_shank - (ANKLE_LINK_KG if v["ankle_roll"] else 0.0)
    out = [(HERE / v["header"]).read_text()]
    out.append('  <material name="torso_grey"><color rgba="0.55 0.57 0.6 1"/></material>\n')
    out.append('  <material name="leg_blue"><color rgba="0.1 0.3 0.7 1"/></material>\n')
    out.append('  <material name="foot_dark"><color rgba="0.15 0.15 0.15 1"/></material>\n')
    out.append('  <material name="camera_black"><color rgba="0 0 0 1"/></material>\n')
    out.append(
        '  <link name="torso">\n'
        + inertial(m_torso, (0, 0, 0), box_inertia(m_torso, *TORSO))
        + geom("box", (0, 0, 0), TORSO, "torso_grey")
        + "  </link>\n"
    )
    cam_size = (0.03, 0.06, 0.04)
    out.append(
        '  <link name="camera_link">\n'
        + inertial(CAM_KG, (0, 0, 0), box_inertia(CAM_KG, *cam_size))
        + geom("box", (0, 0, 0), cam_size, "camera_black", collision=False)
        + "  </link>\n"
    )
    # thesis10: sees the ground 0.5-2.5 m ahead; biped12 (lower, walking): 0.5 m to beyond 4 m
    cam_pitch = math.radians(v["cam_pitch_deg"])
    out.append(
        '  <joint name="camera_mount" type="fixed">\n    <parent link="torso"/>\n'
        '    <child link="camera_link"/>\n'
        f'    <origin xyz="{f(TORSO[0] / 2 + cam_size[0] / 2)} 0 {f(TORSO[2] / 4)}" rpy="0 {f(cam_pitch)} 0"/>\n'
        "  </joint>\n"
    )
    hip_z = -TORSO[2] / 2
    small = box_inertia(HIP_LINK_KG, 0.05, 0.05, 0.05)
    for side, s in (("left", 1), ("right", -1)):
        p = side + "_"
        # mirrored axes: positive roll = abduction, positive yaw = external (toe-out) rotation,
        # positive ankle roll = eversion (the sole turns outward)
        ax = {
            "hip_yaw": f"0 0 {s}",
            "hip_roll": f"{s} 0 0",
            "hip_pitch": "0 -1 0",
            "knee_pitch": "0 1 0",
            "ankle_pitch": "0 -1 0",
            "ankle_roll": f"{s} 0 0",
        }
        out.append(
            f'  <link name="{p}hip_yaw_link">\n'
            + inertial(HIP_LINK_KG, (0, 0, 0), small)
            + "  </link>\n"
        )
        out.append(
            f'  <link name="{p}hip_roll_link">\n'
            + inertial(HIP_LINK_KG, (0, 0, 0), small)
            + "  </link>\n"
        )
        coll_len = THIGH_L - THIGH_COLL_GAP
        out.append(
            f'  <link name="{p}thigh">\n'
            + inertial(m_thigh, (0, 0, -THIGH_L / 2), cyl_inertia(m_thigh, THIGH_R, THIGH_L))
            + geom("cyl", (0, 0, -THIGH_L / 2), (THIGH_R, THIGH_L), "leg_blue", collision=False)
            + geom("cyl", (0, 0, -THIGH_COLL_GAP - coll_len / 2), (THIGH_R, coll_len), visual=False)
            + "  </link>\n"
        )
        out.append(
            f'  <link name="{p}shank">\n'
            + inertial(shank_kg, (0, 0, -SHANK_L / 2), cyl_inertia(shank_kg, SHANK_R, SHANK_L))
            + geom("cyl", (0, 0, -SHANK_L / 2), (SHANK_R, SHANK_L), "leg_blue")
            + "  </link>\n"
        )
        if v["ankle_roll"] is not None:
            out.append(
                f'  <link name="{p}ankle_link">\n'
                + inertial(ANKLE_LINK_KG, (0, 0, 0), box_inertia(ANKLE_LINK_KG, 0.04, 0.04, 0.04))
                + "  </link>\n"
            )
        fc = (FOOT_X, -s * v["foot_medial"], -FOOT[2] / 2)
        out.append(
            f'  <link name="{p}foot">\n'
            + inertial(m_foot, fc, box_inertia(m_foot, *FOOT))
            + geom("box", fc, FOOT, "foot_dark")
            + "  </link>\n"
        )

        def J(n, parent, child, xyz):
            lo, hi, eff, vel = lim[n]
            return joint(p + n, parent, child, xyz, ax[n], lo, hi, eff, vel)

        out.append(J("hip_yaw", "torso", f"{p}hip_yaw_link", (0, s * v["hip_y"], hip_z)))
        out.append(J("hip_roll", f"{p}hip_yaw_link", f"{p}hip_roll_link", (0, 0, 0)))
        out.append(J("hip_pitch", f"{p}hip_roll_link", f"{p}thigh", (0, 0, 0)))
        out.append(J("knee_pitch", f"{p}thigh", f"{p}shank", (0, 0, -THIGH_L)))
        if v["ankle_roll"] is None:
            out.append(J("ankle_pitch", f"{p}shank", f"{p}foot", (0, 0, -SHANK_L)))
        else:
            out.append(J("ankle_pitch", f"{p}shank", f"{p}ankle_link", (0, 0, -SHANK_L)))
            out.append(J("ankle_roll", f"{p}ankle_link", f"{p}foot", (0, 0, 0)))
    out.append("</robot>\n")
    return "".join(out)


if __name__ == "__main__":
    for name, robot in ROBOTS.items():
        text = build(name)
        # the repository copy and the package-data copy a wheel carries; tests check they match
        (HERE.parent / robot["file"]).write_text(text)
        (HERE.parent.parent / "biped_cli" / "data" / robot["file"]).write_text(text)
    print("masses", m_torso, m_thigh, m_shank, m_foot,
          "total", m_torso + CAM_KG + 2 * (2 * HIP_LINK_KG + m_thigh + m_shank + m_foot))
    print("radii", THIGH_R, SHANK_R)
