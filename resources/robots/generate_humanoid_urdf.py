#!/usr/bin/env python3
"""Writes resources/robots/humanoid.urdf from the D-H tables of the default scenario.

The simulated humanoid of resources/scenarios/valve.yaml as a URDF: mobile base, chest
(vgrasp's `base` frame, chest_height above the floor), the 2-DOF neck and stereo head
with REP 103 optical frames, two 6-DOF arms with F/T sensor frames at the flanges,
wrist cameras and two-finger grippers. Each D-H row i becomes a revolute joint about z
whose origin is the previous row's fixed part A_{i-1} = Trans(z,d)·Trans(x,a)·Rot(x,α)
(the mount for the first) times Rot(z, offset); the last A_n then the tool close the
chain, so FK of the URDF equals DhChain::Forward (tests/robot/test_humanoid_urdf.cpp
checks it to 1e-9 mm). Head cameras use the BELIEVED (CAD) head-eye transform and the
rig's T_right_left orthonormalised as the rig loader does.

Pure Python (no numpy, no yaml module): the numbers below are copied from valve.yaml and
rigs/chapter2007.yaml; the test compares against those files, so a change there that is
not carried here fails the test. Run:  python3 resources/robots/generate_humanoid_urdf.py
"""
import math
import os

# ---- from resources/scenarios/valve.yaml (robot:, believed:) and rigs/chapter2007.yaml
CHEST_HEIGHT_MM = 1150.0
NECK = dict(mount=[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 250], [0, 0, 0, 1]],
            links=[dict(d=120, alpha_deg=90, q_min_deg=-100, q_max_deg=100, q_dot_max_deg=90),
                   dict(a=60, q_min_deg=-50, q_max_deg=35, q_dot_max_deg=90)],
            tool=[[1, 0, 0, 0], [0, 0, 1, 0], [0, -1, 0, 0], [0, 0, 0, 1]])
ARM_LINKS = lambda j1_min, j1_max: [
    dict(alpha_deg=-90, q_min_deg=j1_min, q_max_deg=j1_max, q_dot_max_deg=80),
    dict(a=300, q_min_deg=-150, q_max_deg=45, q_dot_max_deg=80),
    dict(alpha_deg=90, offset_deg=90, q_min_deg=-140, q_max_deg=5, q_dot_max_deg=90),
    dict(alpha_deg=-90, d=280, q_min_deg=-150, q_max_deg=150, q_dot_max_deg=120),
    dict(alpha_deg=90, q_min_deg=-105, q_max_deg=105, q_dot_max_deg=120),
    dict(d=80, q_min_deg=-160, q_max_deg=160, q_dot_max_deg=150)]
HAND_TOOL = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 100], [0, 0, 0, 1]]
ARMS = dict(
    left=dict(mount=[[0, 0, 1, 0], [0, 1, 0, 200], [-1, 0, 0, 150], [0, 0, 0, 1]], links=ARM_LINKS(-35, 95)),
    right=dict(mount=[[0, 0, 1, 0], [0, 1, 0, -200], [-1, 0, 0, 150], [0, 0, 0, 1]], links=ARM_LINKS(-95, 35)))
T_HAND_WRIST_CAM = [[0.961262, 0, 0.275637, -55], [0, 1, 0, 0], [-0.275637, 0, 0.961262, -90], [0, 0, 0, 1]]
T_HEAD_CAM_BELIEVED = [[0, 0, 1, 63.107], [-1, 0, 0, 46.254], [0, -1, 0, -4.158], [0, 0, 0, 1]]
T_RIGHT_LEFT = [[0.9998, -0.0198, -0.0063, -93.4482], [0.0195, 0.9990, -0.0403, 1.4111],
                [0.0071, 0.0402, 0.9991, 125.7946], [0, 0, 0, 1]]
GRIPPER_MAX_OPENING_MM = 100.0
GRIPPER_SPEED_MM_S = 120.0
FINGER_LENGTH_MM = 60.0


def mul(A, B):
    return [[sum(A[r][k] * B[k][c] for k in range(4)) for c in range(4)] for r in range(4)]


def inverse(T):
    R = [[T[c][r] for c in range(3)] for r in range(3)]
    p = [-sum(R[r][k] * T[k][3] for k in range(3)) for r in range(3)]
    return [R[0] + [p[0]], R[1] + [p[1]], R[2] + [p[2]], [0, 0, 0, 1]]


def orthonormalised(T):
    """Nearest rotation (the polar factor, = U·Vᵀ of the SVD) by Newton's iteration."""
    R = [row[:3] for row in T[:3]]
    for _ in range(50):
        det = (R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) - R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0])
               + R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]))
        cof = [[R[1][1] * R[2][2] - R[1][2] * R[2][1], R[1][2] * R[2][0] - R[1][0] * R[2][2], R[1][0] * R[2][1] - R[1][1] * R[2][0]],
               [R[0][2] * R[2][1] - R[0][1] * R[2][2], R[0][0] * R[2][2] - R[0][2] * R[2][0], R[0][1] * R[2][0] - R[0][0] * R[2][1]],
               [R[0][1] * R[1][2] - R[0][2] * R[1][1], R[0][2] * R[1][0] - R[0][0] * R[1][2], R[0][0] * R[1][1] - R[0][1] * R[1][0]]]
        R = [[0.5 * (R[r][c] + cof[r][c] / det) for c in range(3)] for r in range(3)]  # (R + R⁻ᵀ)/2
    return [R[0] + [T[0][3]], R[1] + [T[1][3]], R[2] + [T[2][3]], [0, 0, 0, 1]]


def rot_z(t):
    c, s = math.cos(t), math.sin(t)
    return [[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]


def dh_fixed_part(link):
    """Trans(z,d)·Trans(x,a)·Rot(x,α): the D-H link transform at θ = 0 without the offset."""
    a, d, al = link.get('a', 0.0), link.get('d', 0.0), math.radians(link.get('alpha_deg', 0.0))
    ca, sa = math.cos(al), math.sin(al)
    return [[1, 0, 0, a], [0, ca, -sa, 0], [0, sa, ca, d], [0, 0, 0, 1]]


def origin(T):
    """URDF <origin>: xyz in metres, rpy with R = Rz(yaw)·Ry(pitch)·Rx(roll)."""
    R = T
    pitch = math.atan2(-R[2][0], math.hypot(R[0][0], R[1][0]))
    if math.hypot(R[0][0], R[1][0]) > 1e-9:
        roll, yaw = math.atan2(R[2][1], R[2][2]), math.atan2(R[1][0], R[0][0])
    else:  # gimbal lock: put everything in yaw
        roll, yaw = 0.0, math.atan2(-R[0][1], R[1][1])
    f = lambda x: repr(0.0 if abs(x) < 1e-17 else float(x))
    xyz = ' '.join(f(T[r][3] / 1000.0) for r in range(3))
    return '<origin xyz="%s" rpy="%s %s %s"/>' % (xyz, f(roll), f(pitch), f(yaw))


class Writer:
    def __init__(self):
        self.out = []

    def link(self, name, shapes=()):
        if not shapes:
            self.out.append('  <link name="%s"/>' % name)
            return
        self.out.append('  <link name="%s">' % name)
        for kind, T, geometry, material in shapes:
            self.out.append('    <%s>%s<geometry>%s</geometry>%s</%s>' % (
                kind, origin(T), geometry, '<material name="%s"/>' % material if material and kind == 'visual' else '', kind))
        self.out.append('  </link>')

    def joint(self, name, kind, parent, child, T, axis=None, limit=None, mimic=None):
        body = '<parent link="%s"/><child link="%s"/>%s' % (parent, child, origin(T))
        if axis:
            body += '<axis xyz="%s"/>' % axis
        if limit:
            body += '<limit lower="%r" upper="%r" effort="%r" velocity="%r"/>' % limit
        if mimic:
            body += '<mimic joint="%s" multiplier="1" offset="0"/>' % mimic
        self.out.append('  <joint name="%s" type="%s">%s</joint>' % (name, kind, body))


def both(T, geometry, material):
    return [('visual', T, geometry, material), ('collision', T, geometry, None)]


def translation(x, y, z):
    return [[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]]


def segment_shapes(link, radius_m):
    """Cylinders along the D-H link's d (its z) and a (its x after d)."""
    shapes = []
    d, a = link.get('d', 0.0), link.get('a', 0.0)
    if d:
        shapes += both(translation(0, 0, d / 2), '<cylinder radius="%r" length="%r"/>' % (radius_m, abs(d) / 1000), 'limb')
    if a:
        y_to_x = [[0, 0, 1, a / 2], [0, 1, 0, 0], [-1, 0, 0, d], [0, 0, 0, 1]]
        shapes += both(y_to_x, '<cylinder radius="%r" length="%r"/>' % (radius_m, abs(a) / 1000), 'limb')
    return shapes


def dh_chain(w, prefix, parent, chain, radius_m):
    """Joints prefix_joint1..n, links prefix_link1..n; returns (last link, T from it to the flange)."""
    before = chain['mount']
    for i, link in enumerate(chain['links'], start=1):
        name = '%s_link%d' % (prefix, i)
        w.link(name, segment_shapes(link, radius_m))
        limit = (math.radians(link['q_min_deg']), math.radians(link['q_max_deg']), 50.0, math.radians(link['q_dot_max_deg']))
        w.joint('%s_joint%d' % (prefix, i), 'revolute', parent, name,
                mul(before, rot_z(math.radians(link.get('offset_deg', 0.0)))), axis='0 0 1', limit=limit)
        parent, before = name, dh_fixed_part(link)
    return parent, before


def humanoid():
    w = Writer()
    w.out += ['<?xml version="1.0"?>',
              '<!-- GENERATED by resources/robots/generate_humanoid_urdf.py from the D-H tables of',
              '     resources/scenarios/valve.yaml: edit those and rerun, do not edit by hand. -->',
              '<robot name="vgrasp_humanoid">',
              '  <material name="body"><color rgba="0.85 0.55 0.2 1"/></material>',
              '  <material name="limb"><color rgba="0.6 0.6 0.65 1"/></material>',
              '  <material name="dark"><color rgba="0.15 0.15 0.15 1"/></material>']
    w.link('base_link', both(translation(0, 0, 150), '<box size="0.6 0.5 0.3"/>', 'dark'))
    w.link('chest', both(translation(0, 0, -200), '<box size="0.25 0.45 0.5"/>', 'body'))
    w.joint('chest_joint', 'fixed', 'base_link', 'chest', translation(0, 0, CHEST_HEIGHT_MM))
    # Neck and head (the head frame: midpoint of the cameras, x forward, y left, z up).
    last, flange = dh_chain(w, 'neck', 'chest', NECK, 0.03)
    w.link('head', both(translation(40, 0, 0), '<box size="0.12 0.22 0.12"/>', 'body'))
    w.joint('head_joint', 'fixed', last, 'head', mul(flange, NECK['tool']))
    T_head_right = mul(T_HEAD_CAM_BELIEVED, inverse(orthonormalised(T_RIGHT_LEFT)))
    for cam, T in (('head_left', T_HEAD_CAM_BELIEVED), ('head_right', T_head_right)):
        w.link(cam + '_optical_frame', both(translation(0, 0, -20), '<cylinder radius="0.02" length="0.04"/>', 'dark'))
        w.joint(cam + '_optical_joint', 'fixed', 'head', cam + '_optical_frame', T)
    half = GRIPPER_MAX_OPENING_MM / 2000.0
    for side, arm in ARMS.items():
        last, flange = dh_chain(w, 'arm_' + side, 'chest', arm, 0.045)
        # F/T sensor at the flange; the hand (between the fingertips, z approach) beyond.
        w.link('ft_' + side, both(translation(0, 0, 10), '<cylinder radius="0.04" length="0.02"/>', 'dark'))
        w.joint('ft_%s_joint' % side, 'fixed', last, 'ft_' + side, flange)
        w.link('hand_' + side, both(translation(0, 0, -70), '<box size="0.06 0.12 0.06"/>', 'limb'))
        w.joint('hand_%s_joint' % side, 'fixed', 'ft_' + side, 'hand_' + side, HAND_TOOL)
        w.link('wrist_%s_optical_frame' % side, both(translation(0, 0, -15), '<box size="0.03 0.03 0.03"/>', 'dark'))
        w.joint('wrist_%s_optical_joint' % side, 'fixed', 'hand_' + side, 'wrist_%s_optical_frame' % side, T_HAND_WRIST_CAM)
        # Two fingers along the hand's y, closed at 0, open at max_opening; the second mimics.
        finger = both(translation(0, 0, -FINGER_LENGTH_MM / 2), '<box size="0.02 0.01 %r"/>' % (FINGER_LENGTH_MM / 1000), 'dark')
        limit = (0.0, half, 40.0, GRIPPER_SPEED_MM_S / 2000.0)
        for finger_side, axis, mimic in (('a', '0 1 0', None), ('b', '0 -1 0', 'gripper_%s_finger_a_joint' % side)):
            name = 'gripper_%s_finger_%s' % (side, finger_side)
            w.link(name, finger)
            w.joint(name + '_joint', 'prismatic', 'hand_' + side, name, translation(0, 0, 0), axis=axis,
                    limit=limit, mimic=mimic)
    w.out.append('</robot>')
    return '\n'.join(w.out) + '\n'


if __name__ == '__main__':
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'humanoid.urdf')
    with open(path, 'w') as f:
        f.write(humanoid())
    print('wrote', path)
