"""grasp_figure: pictures from a golden bag and from a scenario. The drawn contact arrows are checked
against the bag's own contact_forces (read independently with mcap-ros2-support) from the figure's data
and from the matplotlib artists, not the pixels."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from hand_grasp.cli import grasp_figure
from hand_grasp.hand import HandLayout
from hand_grasp.model import load_params
from hand_grasp.model.limits import JOINT_NAMES
from hand_grasp.scenario import load_scenario
from hand_grasp.sim.quasistatic import HandSim, SimConfig
from hand_grasp.sim.workpiece import Workpiece
from hand_grasp.viz.figures import MM, hand_figure, time_figure
from hand_grasp.viz.figures import ARROW_LENGTH
from hand_grasp.viz.markers import FORCE_SCALE
from hand_grasp.viz.recording import from_bag, from_scenario

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = ROOT / 'test' / 'data' / 'golden_cylinder_stable'
GOLDEN_INFO = yaml.safe_load((ROOT / 'test' / 'data' / 'golden_cylinder_stable.yaml').read_text())
PNG = b'\x89PNG\r\n\x1a\n'


def stamp_ns(header) -> int:
    return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec


@pytest.fixture(scope='module')
def golden():
    """The golden bag as grasp_figure reads it, and as mcap-ros2-support decodes it."""
    from mcap_ros2.reader import read_ros2_messages
    rec = from_bag(GOLDEN, load_params(ROOT / GOLDEN_INFO['params_file']), HandLayout(),
                   workpiece=Workpiece.make(GOLDEN_INFO['workpiece']))
    raw: dict[str, list] = {'/joint_states': [], '/contact_forces': []}
    for f in sorted(GOLDEN.glob('*.mcap')):
        for m in read_ros2_messages(str(f), topics=list(raw)):
            raw[m.channel.topic].append(m.ros_msg)
    cf = {stamp_ns(m.header): m for m in raw['/contact_forces']}
    js = sorted(stamp_ns(m.header) for m in raw['/joint_states'])
    kept = [s for s in js if s in cf]           # the documented rule: a joint state with its contact_forces
    assert len(kept) >= len(js) - 2               # at most the first and the last recorded alone
    return rec, kept, cf


def expected_arrows(cf_msg, scale):
    return {(c.finger, c.contact): (np.array([c.position.x, c.position.y, c.position.z]), c.normal_force,
                                    scale * c.normal_force * np.array([c.normal.x, c.normal.y, c.normal.z]))
            for c in cf_msg.contacts if c.in_contact}


def drawn_shafts(fig) -> list[dict]:
    """Per 3-D axis, gid -> (start, end) in m of the force shafts drawn (read back from the Line3D artists)."""
    out = []
    for ax in fig.axes:
        if getattr(ax, 'name', '') != '3d':
            continue
        shafts = {}
        for line in ax.get_lines():
            gid = line.get_gid()
            if gid and gid.startswith('force finger'):
                xs, ys, zs = line.get_data_3d()
                shafts[gid] = (np.array([xs[0], ys[0], zs[0]]) / MM, np.array([xs[-1], ys[-1], zs[-1]]) / MM)
        out.append(shafts)
    return out


def test_hand_picture_arrows_are_the_bags_contact_forces(golden):
    import matplotlib.pyplot as plt
    rec, js, cf = golden
    assert len(rec.t) == len(js)
    ends = rec.grasp_ends()
    assert ends, 'the golden bag closes the hand with f10 > 0'
    scale = 0.07
    samples = sorted(set(range(0, len(rec.t), max(1, len(rec.t) // 8))) | set(ends))
    drawn = 0
    for i in samples:
        want = expected_arrows(cf[js[i]], scale)      # the contact_forces of this joint state's stamp
        fig, arrows = hand_figure(rec, i, scale)
        got = {(a.finger, a.contact): a for a in arrows}
        assert set(got) == set(want), (i, sorted(got), sorted(want))
        for key, (start, force, vector) in want.items():
            np.testing.assert_array_equal(got[key].start, start)
            assert got[key].force == force
            np.testing.assert_allclose(got[key].vector, vector, rtol=1e-15, atol=1e-18)
        views = drawn_shafts(fig)
        assert len(views) == 2                                   # side and top
        for shafts in views:
            assert set(shafts) == {f'force finger {f} S{k}' for f, k in want}
            for (f, k), (start, force, vector) in want.items():
                s, e = shafts[f'force finger {f} S{k}']
                np.testing.assert_allclose(s, start, atol=1e-12)
                np.testing.assert_allclose(e - s, vector, atol=1e-12)
        drawn += len(want)
        plt.close(fig)
    assert drawn > 0, 'no closed contact in the golden bag'


def test_time_plots_margins_and_warning_spans_are_the_verdicts(golden):
    import matplotlib.pyplot as plt
    rec, _, _ = golden
    fig, spans = time_figure(rec)
    margin_lines = [ln for ax in fig.axes for ln in ax.get_lines() if ln.get_label() == 'margin min f_i']
    assert len(margin_lines) == 3
    for f, ln in enumerate(margin_lines):
        x, y = ln.get_data()
        np.testing.assert_array_equal(x, rec.vt)
        np.testing.assert_array_equal(y, rec.margin[:, f])
        for n, (t, s) in enumerate(zip(rec.vt, rec.status[:, f])):     # every non-OK verdict inside its span
            inside = [st for t0, t1, st in spans[f] if t0 <= t <= t1]
            assert (s in inside) if s != 0 else True, (f, n, t, s, spans[f])
        for t0, t1, s in spans[f]:                                    # and a span starts at such a verdict
            assert s != 0 and rec.status[np.searchsorted(rec.vt, t0), f] == s
    plt.close(fig)


def test_time_plots_labels_inside_the_figure_and_clear_of_other_axes(golden):
    """Issue 23: time_plots.png's y-labels were clipped (the twin f10 axes' labels under the next finger's
    plots, tight_layout). Every axis label, drawn, lies inside the figure and overlaps no other axes."""
    import matplotlib.pyplot as plt
    rec, _, _ = golden
    fig, _ = time_figure(rec)
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    W, H = fig.bbox.width, fig.bbox.height
    boxes = {ax: ax.get_window_extent(r) for ax in fig.axes}
    labels = [(ax, t) for ax in fig.axes for t in (ax.yaxis.label, ax.xaxis.label) if t.get_text()]
    assert any('f10' in t.get_text() for _, t in labels)
    for ax, t in labels:
        b = t.get_window_extent(r)
        assert b.x0 >= 0 and b.y0 >= 0 and b.x1 <= W and b.y1 <= H, (t.get_text(), b)
        others = [o for o in fig.axes if o is not ax and boxes[o].bounds != boxes[ax].bounds]
        assert not [o for o in others if b.overlaps(boxes[o])], t.get_text()
    plt.close(fig)


def test_stability_map_path_is_the_grasp(golden):
    import matplotlib.pyplot as plt
    rec, _, _ = golden
    end = rec.grasp_ends()[0]
    fig, paths = grasp_figure.map_figure(rec, end, ('theta6', 'theta7'), n=11)
    start = grasp_figure.grasp_start(rec, end)
    assert np.all(rec.f10[start:end + 1].max(1) > 0) and (start == 0 or rec.f10[start - 1].max() == 0)
    cols = [JOINT_NAMES.index('theta6'), JOINT_NAMES.index('theta7')]
    for f in range(3):
        np.testing.assert_array_equal(paths[f], rec.q[start:end + 1, f][:, cols])
        drawn = [ln for ln in fig.axes[f].get_lines() if ln.get_label() == 'configurations passed']
        assert len(drawn) == 1
        np.testing.assert_allclose(np.stack(drawn[0].get_data(), 1), paths[f], rtol=1e-14)
    plt.close(fig)


def test_grasp_figure_cli_from_a_golden_bag(tmp_path, capsys):
    out = tmp_path / 'figs'
    rc = grasp_figure.main([str(GOLDEN), '--out', str(out), '--params', str(ROOT / GOLDEN_INFO['params_file']),
                            '--workpiece', GOLDEN_INFO['workpiece'], '--times', '0.5'])
    assert rc == 0
    text = capsys.readouterr().out
    for name in ('grasp1_hand.png', 't0.500_hand.png', 'time_plots.png', 'grasp1_stability_map.png'):
        f = out / name
        assert f.read_bytes()[:8] == PNG and f.stat().st_size > 10_000, name
        assert f'wrote {f}' in text
    with pytest.raises(SystemExit):                              # a time outside the bag
        grasp_figure.main([str(GOLDEN), '--out', str(out), '--times', '1000'])


def test_figures_from_a_scenario_draw_the_simulators_forces(tmp_path, capsys):
    """A scenario file: the simulation core runs it; the arrows drawn at the end of the grasp are the
    forces of a HandSim stepped here with the same profile."""
    scn_file = tmp_path / 'short.yaml'
    scn_file.write_text(yaml.safe_dump({
        'params': str(ROOT / 'config' / 'hand_stable.yaml'), 'workpiece': {'type': 'cylinder'},
        'force': {'f10': 2.0, 'ramp': 0.1, 'hold': 0.4, 'release': 0.1}}))
    out = tmp_path / 'figs'
    assert grasp_figure.main([str(scn_file), '--out', str(out)]) == 0
    for name in ('grasp1_hand.png', 'time_plots.png', 'grasp1_stability_map.png'):
        assert (out / name).read_bytes()[:8] == PNG
    scn = load_scenario(scn_file)
    rec = from_scenario(scn)
    res = grasp_figure.write_figures(rec, tmp_path / 'again')
    pic = res.pictures[0]
    assert pic.time == pytest.approx(scn.hold_end)               # the end of the hold
    sim = HandSim(scn.params, SimConfig(**scn.sim), scn.hand, scn.workpiece)
    dt = 1e-3
    for n in range(int(round(scn.hold_end / dt))):
        st = sim.step(np.asarray(scn.f10_at(n * dt)), dt)
    assert st.t == pytest.approx(pic.time)
    got = {(a.finger, a.contact): a for a in pic.arrows}
    assert set(got) == {(int(i) + 1, int(k) + 1) for i, k in zip(*np.nonzero(st.in_contact))}
    # by default the largest force of the recording is drawn ARROW_LENGTH long, in every picture
    scale = ARROW_LENGTH / float(np.max(rec.force))
    for (f, k), a in got.items():
        assert a.force == st.force[f - 1, k - 1]
        np.testing.assert_array_equal(a.start, st.position[f - 1, k - 1])
        np.testing.assert_allclose(a.vector, scale * st.force[f - 1, k - 1] * st.normal[f - 1, k - 1])
    assert max(np.linalg.norm(a.vector) for a in pic.arrows) <= ARROW_LENGTH * (1 + 1e-12)
    given = grasp_figure.write_figures(rec, tmp_path / 'scaled', force_scale=FORCE_SCALE).pictures[0]
    for a in given.arrows:
        np.testing.assert_allclose(a.vector, FORCE_SCALE * a.force * st.normal[a.finger - 1, a.contact - 1])


def test_the_hand_picture_draws_interpenetrating_links_red_and_names_them(golden):
    """Issue 19: the golden cylinder grasp drawn on the old 50 mm layout, where fingers 2 and 3's
    spherical mechanisms cross: those links red (gid 'overlap finger <k> <link>'), the title names
    them; on the default layout none, and the title says so."""
    import dataclasses

    from hand_grasp import fingers
    rec = golden[0]
    i = int(np.argmax(np.abs(rec.q[:, 1, 1] - rec.q[0, 1, 1])))          # finger 2's theta2 turned most
    old = dataclasses.replace(rec, hand=HandLayout(finger_spacing=0.05))
    ov = fingers.finger_overlaps(fingers.link_segments(old.params, old.hand, old.q[i]), 0.008)
    assert ov and ov[0][:4] == (2, 'O2O3', 3, 'O2O3')
    fig, _ = hand_figure(old, i)
    red = {a.get_gid() for ax in fig.axes for a in ax.get_lines() if (a.get_gid() or '').startswith('overlap')}
    assert red == {f'overlap finger {k} {name}' for k, name in
                   {(o.finger_a, o.link_a) for o in ov} | {(o.finger_b, o.link_b) for o in ov}} | set()
    drawn = [a for ax in fig.axes for a in ax.get_lines() if a.get_gid() == 'overlap finger 2 O2O3']
    assert len(drawn) == 2 and all(a.get_color() == 'red' for a in drawn)           # both views
    assert 'fingers interpenetrate (red): finger 2 O2O3 x finger 3 O2O3' in fig._suptitle.get_text()
    fig, _ = hand_figure(rec, i)
    assert not [a for ax in fig.axes for a in ax.get_lines() if (a.get_gid() or '').startswith('overlap')]
    assert fig._suptitle.get_text().endswith('no two fingers meet')
