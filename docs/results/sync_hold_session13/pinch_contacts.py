"""Where the left hand touches the post base under session 12's best open-loop residual (0.1 rad for the
lift's first 0.3 s, then 0.15): every contact on the base (body, point in the base frame in mm, normal,
force) and its tilt, every 6th control step from the lift on, to the end of the episode.

    SCENE=.bench/train_sync_scene.pkl python docs/results/sync_hold_session13/pinch_contacts.py <processed> [overrides]
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "sync_grasp_session12"))
from lift_contacts import contact_rows, state  # noqa: E402
from play import make, play  # noqa: E402
from two_step_squeeze import two_step  # noqa: E402


def main() -> None:
    env, flex = make(sys.argv[1], sys.argv[2:])
    m, d = env.sim.model, env.sim.datas[0]
    base = [o.body for o in env.sim.info.objects if o.name == "base"][0]
    action = two_step(env, flex, 0.1, 0.3, 0.15)

    def show(k):
        if action.started and k % 6 == 0:
            print(f"t={k * env.dt:.2f} seg={int(env.seg[0])} {state(m, d, base)}", "; ".join(contact_rows(m, d, base)))

    r = play(env, action, on_step=show)
    print("done", r["end_s"], "success", r["success"])


if __name__ == "__main__":
    main()
