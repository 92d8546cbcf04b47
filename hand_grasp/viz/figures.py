"""Pictures of a grasp with matplotlib (Agg): the hand in 3-D with the workpiece and the contact forces,
and time plots of a Recording. No ROS.

Drawn in mm (MM per m). Every contact force is drawn as an arrow from the contact point along the
force on the workpiece, ``force_scale`` m per N long: a shaft (a Line3D whose gid is
``force finger <i> S<k>``) and a head; :func:`hand_figure` returns the arrows it drew.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hand_grasp.fingers import Overlap, finger_overlaps, overlap_text
from hand_grasp.hand import LINK_THICKNESS, N_FINGERS
from hand_grasp.model import home
from hand_grasp.model.limits import JOINT_NAMES
from hand_grasp.sim.workpiece import Workpiece

from .links import LINK_NAMES, link_segments
from .markers import FORCE_SCALE, palm_radius
from .recording import Recording

MM = 1e3                           # mm per m: the pictures' unit
VIEWS = (('side', 0.0, -90.0), ('top', 90.0, -90.0))    # name, elevation, azimuth (deg)
FINGER_COLOURS = ('tab:blue', 'tab:orange', 'tab:purple')
OVERLAP_COLOUR = 'red'             # the links that pass through another finger's (dashed: not an arrow)
STATUS_SHADE = {1: ('tab:red', 'ejection risk'), 2: ('0.6', 'singular'), 3: ('0.6', 'undefined'),
                4: ('0.8', 'no data'), 5: ('tab:blue', 'closing'), 6: ('tab:orange', 'no contact')}


@dataclass
class Arrow:
    """A contact force as drawn: finger 1..3, contact 1..4, from ``start`` (m, hand frame) along
    ``vector`` (m) = force_scale * force * normal; force in N."""

    finger: int
    contact: int
    start: np.ndarray
    vector: np.ndarray
    force: float


#: m, the longest contact-force arrow of a figure when no scale is given (auto_force_scale)
ARROW_LENGTH = 0.03


def auto_force_scale(rec: Recording) -> float:
    """m/N: the scale that draws the largest contact force of the whole recording ARROW_LENGTH long, so
    that every picture of one recording shares it and the hand stays readable; FORCE_SCALE when no
    contact is ever loaded."""
    fmax = float(np.max(rec.force)) if rec.force.size else 0.0
    return ARROW_LENGTH / fmax if fmax > 0.0 else FORCE_SCALE


def contact_arrows(rec: Recording, i: int, force_scale: float = FORCE_SCALE) -> list[Arrow]:
    """The closed contacts of sample i as arrows (none where the contacts are unknown)."""
    out = []
    for f in range(N_FINGERS):
        for k in range(4):
            if rec.in_contact[i, f, k] and np.all(np.isfinite(rec.position[i, f, k])):
                out.append(Arrow(f + 1, k + 1, rec.position[i, f, k].copy(),
                                 force_scale * rec.force[i, f, k] * rec.normal[i, f, k], float(rec.force[i, f, k])))
    return out


def workpiece_lines(wp: Workpiece, n: int = 16) -> list[np.ndarray]:
    """Wireframe of a workpiece: polylines (k, 3) in m, hand frame."""
    if wp is None or wp.type == 'none':
        return []
    u = np.linspace(0, 2 * np.pi, n + 1)
    lines: list[np.ndarray] = []
    if wp.type == 'sphere':
        r = wp.size[0]
        for lat in np.linspace(-np.pi / 2, np.pi / 2, 7)[1:-1]:
            lines.append(np.stack([r * np.cos(lat) * np.cos(u), r * np.cos(lat) * np.sin(u),
                                   np.full_like(u, r * np.sin(lat))], 1))
        for lon in np.linspace(0, np.pi, 5)[:-1]:          # meridians: great circles through the poles
            lines.append(np.stack([r * np.cos(u) * np.cos(lon), r * np.cos(u) * np.sin(lon), r * np.sin(u)], 1))
    elif wp.type == 'cylinder':
        r, length = wp.size
        for z in (-length / 2, 0.0, length / 2):
            lines.append(np.stack([r * np.cos(u), r * np.sin(u), np.full_like(u, z)], 1))
        for a in u[:-1:2]:
            lines.append(np.array([[r * np.cos(a), r * np.sin(a), -length / 2],
                                   [r * np.cos(a), r * np.sin(a), length / 2]]))
    elif wp.type == 'box':
        h = np.asarray(wp.size) / 2
        corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
        for a in range(8):
            for b in range(a + 1, 8):
                if np.sum(corners[a] != corners[b]) == 1:
                    lines.append(corners[[a, b]])
    R, c = wp.rotation, np.asarray(wp.pose[:3])
    return [c + line @ R.T for line in lines]


def crossing_links(overlaps: list[Overlap]) -> set[tuple[int, str]]:
    """(finger 1..3, link name) of every link in ``overlaps`` (hand_grasp.fingers.finger_overlaps)."""
    return {(o.finger_a, o.link_a) for o in overlaps} | {(o.finger_b, o.link_b) for o in overlaps}


def draw_hand(ax, rec: Recording, i: int, arrows: list[Arrow], overlaps: list[Overlap] = ()) -> None:
    """The hand of sample i on a 3-D axis (mm): palm outline, every link (those of ``overlaps``, which
    interpenetrate another finger's, in dashed red, gid 'overlap finger <k> <link>'), the workpiece, the arrows."""
    seg = link_segments(rec.params, rec.hand, rec.q[i]) * MM                       # (3, 6, 2, 3)
    rp = palm_radius(rec.params, rec.hand) * MM
    u = np.linspace(0, 2 * np.pi, 65)
    ax.plot(rp * np.cos(u), rp * np.sin(u), np.zeros_like(u), color='0.3', lw=1.0)
    red = crossing_links(list(overlaps))
    for f in range(N_FINGERS):
        for j, name in enumerate(LINK_NAMES):
            thin = name in ('O3O4', 'O2O5')
            cross = (f + 1, name) in red
            ax.plot(*seg[f, j].T, color=OVERLAP_COLOUR if cross else FINGER_COLOURS[f], lw=1.2 if thin else 3.0,
                    alpha=0.7 if thin else 1.0, solid_capstyle='round', label=f'finger {f + 1}' if j == 0 else None,
                    ls=(0, (2, 1)) if cross else '-', gid=f'overlap finger {f + 1} {name}' if cross else None)
    for line in workpiece_lines(rec.workpiece):
        ax.plot(*(line * MM).T, color='0.55', lw=0.7)
    for a in arrows:
        p0, p1 = a.start * MM, (a.start + a.vector) * MM
        ax.plot(*np.stack([p0, p1]).T, color='crimson', lw=2.0, gid=f'force finger {a.finger} S{a.contact}')
        length = float(np.linalg.norm(p1 - p0))
        if length > 0:
            h = min(0.35 * length, 6.0)
            d = (p1 - p0) / length * h
            ax.quiver(*(p1 - d), *d, color='crimson', arrow_length_ratio=1.0, lw=2.0)
    pts = [seg.reshape(-1, 3)] + [line * MM for line in workpiece_lines(rec.workpiece)]
    pts += [np.stack([a.start, a.start + a.vector]) * MM for a in arrows]
    allp = np.concatenate(pts)
    lo, hi = allp.min(0), allp.max(0)
    centre, half = (lo + hi) / 2, max(float(np.max(hi - lo)) / 2, rp) * 1.05
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel('x_H (mm)')
    ax.set_ylabel('y_H (mm)')
    ax.set_zlabel('z_H (mm)')


def hand_figure(rec: Recording, i: int, force_scale: float = FORCE_SCALE, title: str = '',
                link_thickness: float = LINK_THICKNESS):
    """(figure, arrows): the hand at sample i in two views (side, top) with the contact forces; the
    links of two fingers closer than ``link_thickness`` (m) in red, and named in the title."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    arrows = contact_arrows(rec, i, force_scale)
    overlaps = finger_overlaps(link_segments(rec.params, rec.hand, rec.q[i]), link_thickness)
    fig = plt.figure(figsize=(11, 5.4), dpi=100)
    for n, (view, elev, azim) in enumerate(VIEWS):
        ax = fig.add_subplot(1, 2, n + 1, projection='3d')
        draw_hand(ax, rec, i, arrows, overlaps)
        ax.view_init(elev=elev, azim=azim)
        if view == 'side':                  # the axis seen end-on carries no information
            ax.set_yticks([])
            ax.set_ylabel('')
        else:
            ax.set_zticks([])
            ax.set_zlabel('')
        ax.set_title(f'{view} view', fontsize=9)
        if n == 0:
            ax.legend(loc='upper left', fontsize=7)
    forces = '; '.join(f'f{a.finger} S{a.contact} {a.force:.3f} N' for a in arrows) or 'no contact closed'
    wp = rec.workpiece.type if rec.workpiece is not None else 'workpiece unknown'
    meet = (f'fingers interpenetrate (red): {overlap_text(overlaps[:2])}' + (f' and {len(overlaps) - 2} more'
                                                                            if len(overlaps) > 2 else '')
            if overlaps else 'no two fingers meet')
    fig.suptitle(f'{title or rec.name}: t = {rec.t[i]:.3f} s, f10 = {np.round(rec.f10[i], 3).tolist()} N, {wp}\n'
                 f'contact forces (arrows, {force_scale * MM:.3g} mm/N): {forces}\n{meet}', fontsize=9)
    fig.tight_layout()
    return fig, arrows


def _runs(values: np.ndarray) -> list[tuple[int, int, int]]:
    """(first, last, value) of each run of equal values."""
    out, start = [], 0
    for k in range(1, len(values) + 1):
        if k == len(values) or values[k] != values[start]:
            out.append((start, k - 1, int(values[start])))
            start = k
    return out


def warning_spans(rec: Recording) -> list[list[tuple[float, float, int]]]:
    """Per finger, the spans (start s, end s, status) where the verdict was not OK: from the first such
    verdict to the next verdict (the last one: to its own time)."""
    out = []
    for f in range(N_FINGERS):
        spans = []
        for a, b, s in _runs(rec.status[:, f]) if len(rec.vt) else []:
            if s != 0:
                spans.append((float(rec.vt[a]), float(rec.vt[b + 1] if b + 1 < len(rec.vt) else rec.vt[b]), s))
        out.append(spans)
    return out


def time_figure(rec: Recording):
    """(figure, spans): per finger (columns) the joint angles from home, the contact forces with f10,
    and the monitor's margin with the warning spans shaded (rows); spans as :func:`warning_spans`."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    h = home(rec.params).q
    spans = warning_spans(rec)
    ends = rec.grasp_ends()
    # constrained layout makes room for every label, the twin axes' f10 labels included (tight_layout
    # left them under the next finger's axes, the y-labels clipped)
    fig, axes = plt.subplots(3, N_FINGERS, figsize=(13, 8.5), dpi=100, sharex=True, layout='constrained')
    for f in range(N_FINGERS):
        ax = axes[0, f]
        for j, name in enumerate(JOINT_NAMES):
            ax.plot(rec.t, rec.q[:, f, j] - h[j], label=name)
        ax.set_title(f'finger {f + 1}', fontsize=10)
        ax = axes[1, f]
        for k in range(4):
            ax.plot(rec.t, rec.force[:, f, k], label=f'S{k + 1}')
        tw = ax.twinx()
        tw.plot(rec.t, rec.f10[:, f], 'k--', lw=1)
        tw.set_ylabel('f10 (N), dashed', fontsize=8)
        tw.set_ylim(bottom=0.0)
        ax = axes[2, f]
        if len(rec.vt):
            ax.plot(rec.vt, rec.margin[:, f], color='k', lw=1.2, label='margin min f_i')
        ax.axhline(0.0, color='0.5', lw=0.8)
        seen = set()
        for t0, t1, s in spans[f]:
            colour, label = STATUS_SHADE.get(s, ('0.8', str(s)))
            ax.axvspan(t0, t1, color=colour, alpha=0.25, lw=0, label=None if label in seen else label)
            seen.add(label)
        for row in axes[:, f]:
            for e in ends:
                row.axvline(rec.t[e], color='0.4', ls=':', lw=1)
            for name, t0, t1 in rec.phases:
                row.axvline(t0, color='0.85', lw=0.8)
        axes[2, f].set_xlabel('t (s)')
    axes[0, 0].set_ylabel('joint angle - home (rad)')
    axes[1, 0].set_ylabel('contact force (N)')
    axes[2, 0].set_ylabel("monitor's margin (N)")
    for row in axes:
        row[-1].legend(fontsize=7, loc='best')
    axes[2, 0].legend(fontsize=7, loc='best')
    phases = ', '.join(f'{n} {t0:.2f}-{t1:.2f} s' for n, t0, t1 in rec.phases)
    fig.suptitle(f'{rec.name} ({rec.source}){": " + phases if phases else ""}; dotted: end of each grasp',
                 fontsize=9)
    return fig, spans
