"""Which episodes evaluate() keeps: each world's first ones in world order, never the first to finish."""
from types import SimpleNamespace

import torch
from tensordict import TensorDict

from demobot.rl.evaluate import evaluate


class _Stats:
    def __init__(self):
        self.finished = []

    def clear(self):
        self.finished = []


class _Env:
    """World 0's episodes last 3 steps and reach 2 sub-goals; world 1's last 1 step and reach none."""

    n, dt, episode_timeout = 2, 0.02, 1.0
    LENGTH, SUBGOALS = (3, 1), (2, 0)

    def __init__(self):
        self.stats, self.t = _Stats(), torch.zeros(2, dtype=torch.long)
        self.prior = SimpleNamespace(num_segments=5)
        self.sim = SimpleNamespace(get=lambda f: torch.tensor([[0.0] * 3, [1.0] * 3]))  # world w's qpos: all w

    def reset(self):
        return TensorDict({"observation": torch.zeros(2, 1)}, batch_size=[2])

    def step_and_maybe_reset(self, td):
        self.t += 1
        done = torch.tensor([int(self.t[w]) % self.LENGTH[w] == 0 for w in range(2)])
        for w in done.nonzero().flatten().tolist():
            self.stats.finished.append({"world": torch.tensor([w]), "subgoals": torch.tensor([self.SUBGOALS[w]]),
                                        "success": torch.tensor([False]), "return": torch.tensor([1.0]),
                                        "dropped": torch.tensor([False]), "timeout": torch.tensor([True])})
        out = TensorDict({"next": {"done": done.unsqueeze(1)}}, batch_size=[2])
        return out, self.reset()


def test_keeps_each_worlds_first_episodes_in_world_order_not_the_first_to_finish():
    # 3 episodes from 2 worlds: 2 per world, cut to 3. World 1's short failures finish first (steps 1, 2);
    # cutting in that order would give sub-goals [0, 0, 2] (mean 0.67) instead of world 0's two and world 1's first
    res = evaluate(_Env(), lambda obs: torch.zeros(obs.shape[0], 1), episodes=3)
    assert res["per_episode"]["subgoals"] == [2, 2, 0]
    assert abs(res["subgoals_reached_mean"] - 4 / 3) < 1e-6


def test_records_the_first_episode_of_the_world_asked_for():
    # world 0's first episode ends at step 3: its start and steps 1-2 are recorded; world 1's ends at step 1
    for world, frames in ((0, 3), (1, 1)):
        res = evaluate(_Env(), lambda obs: torch.zeros(obs.shape[0], 1), episodes=2, record_world=world)
        assert len(res["qpos_recorded"]) == frames
        assert all((q == world).all() for q in res["qpos_recorded"])
