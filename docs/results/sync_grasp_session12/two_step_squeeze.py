"""A residual that changes once in time: can the left hand hold the post base if it squeezes 0.1 rad while
the base comes up and then tightens (the constant squeezes of squeeze_grid.py lift it but none holds it)?

    SCENE=.bench/train_sync_scene.pkl python docs/results/sync_grasp_session12/two_step_squeeze.py <processed> [overrides]

From the lift segment on: every left flexion joint at FIRST rad for T seconds, then at SECOND (right hand
0.1 throughout). Prints the base's largest lift, the last segment reached and its time 30 mm up.
"""
import itertools
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parent))
from play import make, play  # noqa: E402


def left_flexion(env, flex: list[int]) -> tuple[torch.Tensor, torch.Tensor]:
    """(the flexion actuator ids as a tensor, which of them are the left hand's)."""
    names = env.sim.info.actuator_joint_names()
    return torch.as_tensor(flex), torch.as_tensor([names[i].startswith("left/") for i in flex])


def two_step(env, flex: list[int], first: float, t_switch: float, second: float):
    """The residual ``play`` takes: left flexion at ``first`` rad for ``t_switch`` s past the reach, then
    ``second``; the right hand's at 0.1. Its ``started`` list holds the lift's start time once it has run."""
    flex, left = left_flexion(env, flex)
    started = []  # the time of the first control step past the reach

    def action(step):
        if not started:
            started.append(step * env.dt)
        a = torch.zeros(env.n, env.nu)
        late = step * env.dt - started[0] >= t_switch
        a[:, flex] = torch.where(left, torch.tensor(second if late else first), torch.tensor(0.1))
        return a

    action.started = started
    return action


def run(processed, overrides, first: float, t_switch: float, second: float) -> dict:
    env, flex = make(processed, overrides)
    r = play(env, two_step(env, flex, first, t_switch, second))
    return {"base_lift_mm": round(1e3 * r["lift"]), "last_segment": r["last_segment"],
            "base_in_air_s": r["base_in_air_s"], "success": r["success"]}


def main() -> None:
    processed, overrides = sys.argv[1], sys.argv[2:]
    for t_switch, second in itertools.product((0.3, 0.5, 0.7), (0.15, 0.2, 0.25)):
        print(f"first=0.1 switch_s={t_switch} second={second}", run(processed, overrides, 0.1, t_switch, second),
              flush=True)


if __name__ == "__main__":
    main()
