"""The process report's grasp section: which frames the demo holds an object, and the prior's fingertip gaps."""
import json
from pathlib import Path

import numpy as np

from demobot.pipeline.artifact import load_processed
from demobot.pipeline.grasp_report import grasp_report, held_frames


def test_held_frames_are_the_closed_part_of_the_lift_and_the_goal_segments(sync_task):
    spans = [(0, 9), (10, 19), (20, 29), (30, 39), (40, 49)]  # reach, lift, align, pre_insert, insert
    held = held_frames(sync_task, spans, 50, closed_fraction=0.4)
    for name in ("base", "peg"):
        assert np.flatnonzero(held[name]).tolist() == list(range(16, 50))  # lift's last 40 % (from 16) onwards


def test_grasp_report_measures_fingertip_gaps_on_the_scene_colliders(sync_processed, sync_task, sync_scene):
    art = Path(sync_processed)
    rep = json.loads((art / "process_report.json").read_text())["grasp"]
    assert set(rep) == {"left/base", "right/peg"}
    for r in rep.values():
        assert r["held_frames"] > 10 and len(r["tip_dist_mm"]) == 4 and 0 <= r["pinch_frames"] <= 1
    # the same numbers again from the artifact; then with the peg 20 cm higher every gap grows by ~20 cm
    meta, arrays = load_processed(art, task="sync")
    poses = {n: arrays[f"object_{n}"] for n in ("base", "peg")}
    held = held_frames(sync_task, [(s["start"], s["end"]) for s in meta["segments"]], len(arrays["q"]))
    assert grasp_report(sync_scene, arrays["q"], poses, sync_task.hands, held) == rep
    up = {**poses, "peg": poses["peg"].copy()}
    up["peg"][:, 2, 3] += 0.2
    far = grasp_report(sync_scene, arrays["q"], up, sync_task.hands, held)["right/peg"]
    assert all(f > r + 100 for f, r in zip(far["tip_dist_mm"], rep["right/peg"]["tip_dist_mm"]))
    assert far["pinch_frames"] == 0 and far["touching_tips"] == 0
