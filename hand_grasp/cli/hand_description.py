"""hand_description: the hand's description from its design parameters, written to a file.

``--format urdf`` (the default): the robot description of hand_grasp.description (README "Robot
description"): root link ``<prefix>hand``, the palm and the three fingers' links with the closed chains
cut into a tree, joints named as hand_sim publishes them on ``joint_states`` (all of them, the passive
ones too), so that robot_state_publisher gives TF for every link; a frame per model point and contact
face. ``--format mjcf``: the MuJoCo model of hand_grasp.physics (docs/physics.md): the palm and three
fingers with every link of the mechanism a body, the closed chains closed by equality constraints,
the actuators f10 on the prismatic joints, the return springs, stops and damping of the parameter
file's ``hand.*``, joint names as on ``joint_states`` (with ``--prefix``, as ``joint_prefix``), a site
per contact point ``<prefix>finger_<i>_S<k>``. The model is loaded in MuJoCo before it is written.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from hand_grasp.hand import LINK_THICKNESS
from hand_grasp.model import default_params_path
from hand_grasp.scenario import ScenarioError, hand_from_params

from .common import load_or_exit

PROG = 'hand_description'
FORMATS = ('urdf', 'mjcf')


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--params', help='ROS 2 parameter file: finger.* (the design) and hand.* (layout, springs, '
                                     'damping, link thickness); default config/hand.yaml')
    ap.add_argument('--prefix', default='', help="prefix of every joint, link, site and actuator name (hand_sim's "
                                                 'joint_prefix), e.g. left_')
    ap.add_argument('--format', choices=FORMATS, default='urdf', help='urdf: the robot description (default); '
                                                                      'mjcf: MuJoCo')
    ap.add_argument('--out', type=Path, required=True, help="file to write ('-': standard output)")
    return ap.parse_args(argv)


def describe(params_file: Path, prefix: str, fmt: str = 'mjcf') -> str:
    """The MJCF or URDF (str) of the hand described by ``params_file``; SystemExit(2) naming a bad parameter."""
    p = load_or_exit(str(params_file), PROG)
    try:
        hand, sim = hand_from_params(params_file)
    except ScenarioError as exc:
        print(f'{PROG}: error: {exc}', file=sys.stderr)
        raise SystemExit(2) from None
    if fmt == 'urdf':
        return _urdf(p, hand, sim, prefix, params_file.name)
    import mujoco

    from hand_grasp.physics.mjcf import MjcfOptions, hand_mjcf
    from hand_grasp.sim.quasistatic import SimConfig
    xml = hand_mjcf(p, hand, MjcfOptions(sim=SimConfig(**sim), joint_prefix=prefix))
    m = mujoco.MjModel.from_xml_string(xml)              # what we write must load
    print(f'{PROG}: {params_file.name}: {m.nbody - 1} bodies, {m.njnt} joints, {m.neq} equality constraints, '
          f'{m.nu} actuators, {m.nsite} sites', file=sys.stderr)
    return xml


def _urdf(p, hand, sim: dict, prefix: str, name: str) -> str:
    """The URDF, parsed back (ElementTree) to count what it holds."""
    import xml.etree.ElementTree as ET

    from hand_grasp.description.urdf import hand_urdf
    text = hand_urdf(p, hand, prefix=prefix, link_thickness=sim.get('link_thickness', LINK_THICKNESS))
    root = ET.fromstring(text)
    joints = root.findall('joint')
    moving = sum(j.get('type') != 'fixed' for j in joints)
    print(f'{PROG}: {name}: {len(root.findall("link"))} links, {moving} joints (+ {len(joints) - moving} fixed '
          f'frames), root {prefix}hand', file=sys.stderr)
    return text


def main(argv: list[str] | None = None) -> int:
    a = parse_args(argv)
    xml = describe(Path(a.params) if a.params else default_params_path(), a.prefix, a.format)
    if str(a.out) == '-':
        sys.stdout.write(xml)
    else:
        a.out.write_text(xml)
        print(f'{PROG}: wrote {a.out}', file=sys.stderr)
    return 0


if __name__ == '__main__':
    sys.exit(main())
