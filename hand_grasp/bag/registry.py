"""Message types of a bag: full ros2msg definitions and RIHS01 type hashes (no rclpy here).

The definitions come from rosbags' Jazzy typestore plus the project's own ``hand_grasp_msgs``
(installed share directory, else ``msg_defs/msg`` of the source tree); the type hashes from the
type descriptions rosidl installs with each package (``share/PKG/msg/NAME.json``).
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Iterable

from .errors import BagError

OWN_PACKAGE = 'hand_grasp_msgs'


class TypeRegistry:
    """Full ros2msg definitions of the Jazzy types and of hand_grasp_msgs (rosbags' typestore)."""

    def __init__(self, extra_msg_dirs: Iterable[Path] = ()) -> None:
        from rosbags.typesys import Stores, get_types_from_msg, get_typestore
        self.store = get_typestore(Stores.ROS2_JAZZY)
        self._hashes: dict[str, str] = {}
        types: dict = {}
        for d in [*extra_msg_dirs, *own_msg_dirs()]:
            for f in sorted(Path(d).glob('*.msg')):
                types.update(get_types_from_msg(f.read_text(), f'{OWN_PACKAGE}/msg/{f.stem}'))
        if types:
            self.store.register(types)

    def definition(self, msgtype: str) -> str:
        """The ros2msg text of ``msgtype`` ('pkg/msg/Name') with its dependencies; BagError if unknown."""
        try:
            text, _ = self.store.generate_msgdef(msgtype, ros_version=2)
        except Exception as exc:  # noqa: BLE001 - rosbags raises its own TypesysError
            raise BagError(f'unknown message type {msgtype!r}: {exc}') from None
        return text

    def known(self, msgtype: str) -> bool:
        """Whether ``msgtype`` has a definition here."""
        return msgtype in self.store.fielddefs

    def type_hash(self, msgtype: str) -> str:
        """The RIHS01 type hash of ``msgtype`` from the type description rosidl installed with it
        (``share/PKG/msg/NAME.json``); '' when the package is not installed."""
        if msgtype not in self._hashes:
            self._hashes[msgtype] = installed_type_hash(msgtype)
        return self._hashes[msgtype]


def installed_type_hash(msgtype: str) -> str:
    """RIHS01 hash of 'pkg/kind/Name' from its installed type description; '' when there is none."""
    try:
        from ament_index_python.packages import get_package_share_directory
        pkg, kind, name = msgtype.split('/')
        desc = json.loads((Path(get_package_share_directory(pkg)) / kind / f'{name}.json').read_text())
        return next(h['hash_string'] for h in desc['type_hashes'] if h['type_name'] == msgtype)
    except Exception:  # noqa: BLE001 - not installed, or no type description: no hash
        return ''


def own_msg_dirs() -> list[Path]:
    """The directory of hand_grasp_msgs' .msg files: installed share first, else the source tree."""
    out = []
    try:
        from ament_index_python.packages import get_package_share_directory
        out.append(Path(get_package_share_directory(OWN_PACKAGE)) / 'msg')
    except Exception:  # noqa: BLE001 - not installed: the source tree
        pass
    out.append(Path(__file__).resolve().parents[2] / 'msg_defs' / 'msg')
    return [d for d in out if d.is_dir()][:1]
