"""Play world 0 of the sync training env to the episode's end with a residual from the lift segment on, and
measure the base: the loop shared by squeeze_grid.py, two_step_squeeze.py and base_hold_search.py."""
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "sync_grasp_session11"))
from lift_trace import dwell, make  # noqa: E402,F401  (re-exported for the scripts beside this one)


def play(env, action, steps: int = 900, on_step=None) -> dict:
    """``action(step)`` -> [N, nu] residual while the episode is past the reach (zero before). Returns the
    base's largest lift over the episode and within the lift segment (m), the last segment reached, how long
    the base stayed 30 mm or more above its start (s), whether the episode succeeded and when it ended (s).
    ``on_step(k)``, if given, runs after the k-th control step (k from 1)."""
    td = env.reset()
    z0 = float(env.reader.read().kp["base"][0, :, 2].min())
    lift, lift_in_segment, last, air = 0.0, 0.0, 0, 0.0
    for step in range(steps):
        td["action"] = action(step) if int(env.seg[0]) >= 1 else torch.zeros(env.n, env.nu)
        nxt = env.step(td)["next"]
        if on_step is not None:
            on_step(step + 1)
        seg = int(env.seg[0])
        dz = float(env.reader.read().kp["base"][0, :, 2].min()) - z0
        if abs(dz) < 1.0:  # (a simulation that blew up reads metres)
            lift, air = max(lift, dz), air + env.dt * (dz >= 0.03)
            if seg == 1:
                lift_in_segment = max(lift_in_segment, dz)
        last = max(last, seg)
        if bool(nxt["done"][0]):
            break
        td = nxt.clone()
    return {"lift": lift, "lift_in_lift_segment": lift_in_segment, "last_segment": last,
            "base_in_air_s": round(air, 2), "success": bool(env.success[0]), "end_s": round((step + 1) * env.dt, 2)}
