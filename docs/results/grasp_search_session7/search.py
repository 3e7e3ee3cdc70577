"""Random search over an open-loop finger residual in a demo's grasp-and-lift segment: can a residual
inside the 0.25-rad clip make the open-loop prior lift the peg, and what does it look like?

    python docs/results/grasp_search_session7/search.py <processed dir> <task> <scene.pkl> [N] [out.json]

The processed demo must be annotated with ``demo.reach_keyframe=pre_grasp`` (its "lift" segment then
holds the descent, the closure and the lift). Per sample, 10 parameters: per finger (index, middle,
ring, thumb) an offset on its flexion joints from the segment's start until t_c (open: [-0.25, 0]),
ramped over 10 frames to a squeeze held to the end ([0, 0.25]); a thumb-rotation offset; t_c as a
fraction of the segment. Each sample is one open-loop replay (prior_replay.replay, CPU MuJoCo, demo
indexed by global time, no reset noise); the score is the peg's largest lift (lowest keypoint above
its start; a peg lying on its side reads 0.012 m).
"""
import json
import sys
import time

import numpy as np
import torch
from hydra import compose, initialize_config_dir

from demobot import plugin_loader
from demobot.app import CONF_DIR
from demobot.diagnostics.prior_replay import replay
from demobot.envs.build import make_env
from demobot.pipeline.artifact import load_processed

plugin_loader.load_builtin()
proc, task, scene = sys.argv[1], sys.argv[2], sys.argv[3]
n_samples = int(sys.argv[4]) if len(sys.argv) > 4 else 20
with initialize_config_dir(CONF_DIR, version_base="1.3"):
    cfg = compose("config", overrides=["sim=mujoco", "reset.pos_noise=0", "reset.rot_noise=0", "curriculum=[]",
                                       "ablation=no_segment", f"+task={task}", f"scene_file={scene}"])
env = make_env(cfg, 1, proc)
meta, arrays = load_processed(proc, task=env.task.task_name)
T = len(arrays["q"])
segs = {s["label"]: (s["start"], s["end"]) for s in meta["segments"]}
print(segs, T)
names = env.sim.info.actuator_joint_names()
FING = {"index": (1, 2, 3), "middle": (5, 6, 7), "ring": (9, 10, 11), "thumb": (13, 14, 15)}
def dims(robot, joints):
    return [i for i, n in enumerate(names) if n == f"{robot}/joint_{joints}.0"]
robot = env.task.hands["peg"]
fd = {f: sum((dims(robot, j) for j in js), []) for f, js in FING.items()}
rot = dims(robot, 12)
print(fd, rot)
s, e = segs["lift"]

def residual(p):
    # p: open[4], squeeze[4], thumb_rot, t_c (fraction of lift segment)
    r = torch.zeros(T, env.nu)
    tc = int(s + p[9] * (e - s))
    for k, f in enumerate(FING):
        r[s:tc, fd[f]] = p[k]
        ramp = torch.linspace(p[k], p[4 + k], 10)
        n = min(10, T - tc)
        r[tc:tc + n, fd[f]] = ramp[:n, None]
        r[tc + n:, fd[f]] = p[4 + k]
    r[s:, rot] = p[8]
    return r

rng = np.random.default_rng(0)
results = []
t0 = time.time()
base = replay(env)
print("zero residual lift", base["object_max_lift_m"], "moved", base["object_moved_mm"]["peg"], f"{time.time()-t0:.1f}s", flush=True)
for i in range(n_samples):
    p = np.concatenate([rng.uniform(-0.25, 0, 4), rng.uniform(0, 0.25, 4), rng.uniform(-0.25, 0.25, 1), rng.uniform(0.2, 0.9, 1)])
    out = replay(env, residual(p))
    lift = out["object_max_lift_m"]["peg"]
    results.append((lift, p.round(3).tolist(), out["object_moved_mm"]["peg"]))
    print(i, round(lift, 4), p.round(2).tolist(), out["object_moved_mm"]["peg"][s // 10: e // 10 + 3], flush=True)
results.sort(key=lambda x: -x[0])
json.dump(results, open(sys.argv[5] if len(sys.argv) > 5 else "/tmp/s7/search.json", "w"))
print("best", results[:3])
