"""Simulator tests that kill mutants test_sim.py lets live (./run.sh mutate sim)."""
from __future__ import annotations

import numpy as np
import pytest

from hand_grasp.hand import HandLayout
from hand_grasp.model import FingerParams, kernel
from hand_grasp.model.geometry import block
from hand_grasp.model.links import links_from_points
from hand_grasp.sim.quasistatic import HandSim
from hand_grasp.sim.workpiece import Workpiece

P = FingerParams()


@pytest.mark.parametrize('kind', ['cylinder', 'sphere'])
def test_contact_location_is_the_minimum_of_the_gap_along_the_face(kind):
    """Each closed contact sits where the workpiece's distance along its link's face is least: a
    dense search of wp.sdf along the face line, around the published point, finds its minimum
    within 0.1 mm of it (the face is sampled every L/32, about 2 mm: the location is refined
    between the samples)."""
    wp = Workpiece.make(kind)
    sim = HandSim(P, workpiece=wp)
    for _ in range(1500):
        st = sim.step(2.0, 1e-3)
    G, R = HandLayout().bases(P)
    links = links_from_points(P, kernel.run(block(P), st.q, full=True)[0])
    d = np.einsum('fij,fkj->fki', R, links.dir[..., 0])                 # link directions, hand frame
    delta = np.linspace(-3e-3, 3e-3, 1201)
    checked = 0
    for f, k in zip(*np.nonzero(st.in_contact)):
        if not 3e-3 < st.k[f, k] < links.length[k] - 3e-3:
            continue
        pts = st.position[f, k] + delta[:, None] * d[f, k]
        best = delta[np.argmin(wp.sdf(pts))]
        assert abs(best) < 1e-4, (f, k, best)
        checked += 1
    assert checked >= 2
