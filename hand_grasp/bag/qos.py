"""QoS profiles in rosbag2's v9 metadata layout (``offered_qos_profiles``); no rclpy import here."""
from __future__ import annotations

from typing import Any

# rmw's 'infinite' duration, as rosbag2 writes it
INFINITE = {'sec': 2147483647, 'nsec': 4294967295}


def default_qos(reliable: bool = True, depth: int = 10) -> dict:
    """A QoS profile in rosbag2's v9 metadata layout: keep_last ``depth``, volatile, no deadline."""
    return {'history': 'keep_last', 'depth': depth, 'reliability': 'reliable' if reliable else 'best_effort',
            'durability': 'volatile', 'deadline': dict(INFINITE), 'lifespan': dict(INFINITE),
            'liveliness': 'automatic', 'liveliness_lease_duration': dict(INFINITE),
            'avoid_ros_namespace_conventions': False}


def profile_dict(profile: Any) -> dict:
    """An rclpy QoSProfile (or anything with its attributes) in rosbag2's v9 metadata layout."""
    def dur(d: Any) -> dict:
        return {'sec': d.nanoseconds // 1_000_000_000, 'nsec': d.nanoseconds % 1_000_000_000}

    def name(e: Any) -> str:
        return e.name.lower()
    return {'history': name(profile.history), 'depth': int(profile.depth), 'reliability': name(profile.reliability),
            'durability': name(profile.durability), 'deadline': dur(profile.deadline),
            'lifespan': dur(profile.lifespan), 'liveliness': name(profile.liveliness),
            'liveliness_lease_duration': dur(profile.liveliness_lease_duration),
            'avoid_ros_namespace_conventions': bool(profile.avoid_ros_namespace_conventions)}


def is_reliable(offered: list[dict]) -> bool:
    """Whether every offered profile is reliable (no profile: reliable, rosbag2's default)."""
    return all(q.get('reliability') == 'reliable' for q in offered)


def is_transient_local(offered: list[dict]) -> bool:
    """Whether there are offered profiles and every one is transient_local."""
    return bool(offered) and all(q.get('durability') == 'transient_local' for q in offered)
