import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from demobot.errors import ConfigError
from demobot.objects import make_object
from demobot.objects.refine_peg_hole import PegHoleRefiner, axis_error
from demobot.objects.track import ObjectTrack


def _noisy_world_tracks(demo, seed=0):
    gt = demo.ground_truth()
    rng = np.random.default_rng(seed)
    tracks = {}
    for n in demo.objects:
        P = gt[f"object_{n}"].copy()
        T = len(P)
        # an estimator's error is mostly a slowly varying bias (2 deg, 3 mm here) plus a little jitter
        bias = Rotation.from_rotvec(rng.normal(0, np.radians(2), 3))
        R = (Rotation.from_rotvec(rng.normal(0, np.radians(0.3), (T, 3))) * bias).as_matrix()
        P[:, :3, :3] = R @ P[:, :3, :3]
        P[:, :3, 3] += rng.normal(0, 0.003, 3) + rng.normal(0, 0.0005, (T, 3))
        tracks[n] = ObjectTrack(P, np.ones(T, bool), "world")
    return tracks


def test_peg_hole_refinement_lowers_the_axis_error(sync_demo, sync_task):
    gt = sync_demo.ground_truth()
    noisy = _noisy_world_tracks(sync_demo)
    refined = PegHoleRefiner().refine(noisy, sync_task, sync_demo.keyframes)
    start = [k.frame for k in sync_demo.keyframes if k.label == "align"][0] + 1
    pa, ha = make_object("peg", "peg", radius=0.012, length=0.1).axis, make_object("base", "base_with_hole").axis
    a0, o0 = axis_error(noisy["peg"].poses[start:], noisy["base"].poses[start:], pa, ha)
    a1, o1 = axis_error(refined["peg"].poses[start:], refined["base"].poses[start:], pa, ha)
    assert a1.mean() < 0.3 * a0.mean() and o1.mean() < 0.5 * o0.mean()
    err = lambda tr: np.linalg.norm(tr["peg"].poses[start:, :3, 3] - gt["object_peg"][start:, :3, 3], axis=1).mean()
    assert err(refined) < err(noisy)
    assert np.array_equal(refined["base"].poses, noisy["base"].poses)  # the hole is the reference
    assert np.array_equal(refined["peg"].poses[:start], noisy["peg"].poses[:start])  # only where assembled


def test_refiner_needs_the_tasks_assembly(sync_demo, sync_task):
    import dataclasses

    task = dataclasses.replace(sync_task, assembly={})
    with pytest.raises(ConfigError, match="needs assembly.peg"):
        PegHoleRefiner().refine(_noisy_world_tracks(sync_demo), task, sync_demo.keyframes)
