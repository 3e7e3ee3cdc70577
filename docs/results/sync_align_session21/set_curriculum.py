"""Copy a training checkpoint with one curriculum's threshold set to a new value, to resume from it
(learning_log.md, session 21: align from a looser delta_goal than the curriculum's start then, 5 cm).

    python docs/results/sync_align_session21/set_curriculum.py CKPT OUT NAME DELTA
    # e.g. ... ckpt_009750.pt /tmp/zN_start.pt goal_threshold 0.10; then train.resume=/tmp/zN_start.pt

The pooled success count restarts, so the next promotion is decided on this threshold's own segments.
"""
import sys

from demobot.rl.checkpoint import load_checkpoint, save_checkpoint


def main(ckpt: str, out: str, name: str, delta: str) -> None:
    state = load_checkpoint(ckpt)
    cur = state["env"]["curricula"]
    if name not in cur or "delta" not in cur[name]:
        sys.exit(f"{ckpt}: no threshold curriculum '{name}' (has: {', '.join(k for k, v in cur.items() if 'delta' in v)})")
    print(f"{name}: delta {cur[name]['delta']} -> {float(delta)}")
    cur[name] = {"delta": float(delta), "pool_ok": 0.0, "pool_n": 0.0}
    save_checkpoint(out, state)


if __name__ == "__main__":
    main(*sys.argv[1:])
