"""benchmarks/train_throughput.py's --drive-steps: the rows are timed after the policy has stepped the worlds
(here a fresh policy on the short sync demo, 4 worlds of CPU MuJoCo), and each says where the worlds stood."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))

import train_throughput  # noqa: E402

SMALL = ["sim=mujoco", "device=cpu", "ppo.num_steps_per_env=4", "ppo.num_learning_epochs=1"]


def test_a_driven_row_steps_the_policy_first_and_lists_the_segment_shares(sync_processed):
    row = train_throughput.measure(SMALL, str(sync_processed), 4, steps=2, iterations=1, drive_steps=30)
    share = row["segment_share"]
    assert row["drive_steps"] == 30 and list(share) == ["reach", "lift", "align", "pre_insert", "insert"]
    assert abs(sum(share.values()) - 1.0) < 1e-6 and all(0.0 <= v <= 1.0 for v in share.values())
    assert row["physics_steps_per_s"] > 0 and row["env_steps_per_s"] > 0 and row["train_steps_per_s"] > 0
    plain = train_throughput.measure(SMALL, str(sync_processed), 4, steps=2, iterations=1)
    assert "segment_share" not in plain


def test_drive_advances_the_episode_clocks(sync_processed):
    import tempfile

    from demobot.envs.build import make_env
    from demobot.rl.trainer import Trainer
    from tests.conftest import compose_config

    cfg = compose_config("+task=sync", "sim=mujoco", "train.export=false")
    env = make_env(cfg, 4, str(sync_processed))
    with tempfile.TemporaryDirectory() as tmp:
        trainer = Trainer(cfg, env, Path(tmp))
        assert int(env.ep_len.max()) == 0
        train_throughput.drive(trainer, 12)
    assert int(env.ep_len.max()) > 0 and env.stats is not None
