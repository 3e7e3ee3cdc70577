import io

import pytest
import torch
from tensordict import TensorDict
from torchrl.data import Bounded, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase
from torchrl.envs.utils import check_env_specs

from demobot.rl.policy import LOG_PROB_KEY, build_actor_critic
from demobot.rl.ppo import PPO, PPOConfig

SMALL = {"hidden_dims": (32, 32), "min_mini_batch_size": 1}  # the minibatch counts these tests ask for


def fake_batch(n=4, t=6, obs_dim=5, act_dim=3, ppo=None, seed=0):
    """A rollout-shaped batch [n, t] (time last) as a TorchRL env + PPO.act would produce."""
    g = torch.Generator().manual_seed(seed)
    td = TensorDict(observation=torch.randn(n, t, obs_dim, generator=g), batch_size=[n, t])
    if ppo is not None:
        td = ppo.act(td)
    else:
        td.update(action=torch.randn(n, t, act_dim, generator=g), loc=torch.zeros(n, t, act_dim),
                  scale=torch.full((n, t, act_dim), 0.1))
        td[LOG_PROB_KEY] = torch.zeros(n, t)
    done = torch.rand(n, t, 1, generator=g) < 0.2
    td["next"] = TensorDict(observation=torch.randn(n, t, obs_dim, generator=g),
                            reward=torch.randn(n, t, 1, generator=g),
                            done=done, terminated=done & (torch.rand(n, t, 1, generator=g) < 0.5),
                            batch_size=[n, t])
    td["next", "truncated"] = td["next", "done"] & ~td["next", "terminated"]
    return td


def test_fresh_actor_residual_is_exactly_zero():
    actor, critic, norm = build_actor_critic(7, 4, init_noise_std=0.1)
    norm.update(torch.randn(100, 7) * 5 + 2)
    td = actor(TensorDict(observation=torch.randn(16, 7) * 10, batch_size=[16]))
    assert torch.equal(td["loc"], torch.zeros(16, 4))
    torch.testing.assert_close(td["scale"], torch.full((16, 4), 0.1))
    assert td[LOG_PROB_KEY].shape == (16,) and td["action"].shape == (16, 4)
    assert critic(td)["state_value"].shape == (16, 1)
    ppo = PPO(7, 4, PPOConfig(**SMALL))
    assert torch.equal(ppo.act_inference(torch.randn(5, 7)), torch.zeros(5, 4))


def test_gae_bootstraps_truncation_not_termination():
    cfg = PPOConfig(gamma=0.9, lam=0.8, **SMALL)
    ppo = PPO(3, 2, cfg)
    # non-trivial value statistics, so a missing denormalisation would show
    ppo.value_normalizer.update(torch.randn(50, 1) * 4 + 3)
    obs, next_obs = torch.randn(3, 2, 3), torch.randn(3, 2, 3)
    reward = torch.tensor([1.0, 2.0, 3.0, 4.0, 5.0, 6.0]).reshape(3, 2, 1)
    f = torch.zeros(3, 2, 1, dtype=torch.bool)
    truncated, terminated = f.clone(), f.clone()
    truncated[0, 0] = True  # world 0: time-out after step 0
    terminated[1, 0] = True  # world 1: real termination after step 0
    done = truncated | terminated  # world 2: no episode end
    batch = TensorDict(observation=obs, batch_size=[3, 2],
                       next=TensorDict(observation=next_obs, reward=reward, done=done, terminated=terminated,
                                       truncated=truncated, batch_size=[3, 2]))
    out = ppo.compute_returns(batch)

    def v(x):  # the critic in reward units, by hand
        with torch.no_grad():
            y = ppo.critic(TensorDict(observation=x, batch_size=x.shape[:-1]))["state_value"]
        return y * torch.sqrt(ppo.value_normalizer.var + 1e-2) + ppo.value_normalizer.mean

    V, Vn = v(obs), v(next_obs)
    g, lam = 0.9, 0.8
    delta = reward + g * Vn * (~terminated) - V
    adv = out["advantage"]
    torch.testing.assert_close(adv[0, 0], reward[0, 0] + g * Vn[0, 0] - V[0, 0])  # bootstrapped, no recursion
    torch.testing.assert_close(adv[1, 0], reward[1, 0] - V[1, 0])  # terminated: no bootstrap
    torch.testing.assert_close(adv[2, 0], delta[2, 0] + g * lam * delta[2, 1])
    torch.testing.assert_close(adv[:, 1], delta[:, 1])  # rollout end: bootstrap from next obs
    torch.testing.assert_close(out["state_value"], V)
    torch.testing.assert_close(out["value_target"], adv + V)


def test_update_stats_and_tiny_batch():
    ppo = PPO(5, 3, PPOConfig(**SMALL))
    stats = ppo.update(fake_batch(ppo=ppo))
    for k in ("loss_policy", "loss_value", "loss_entropy", "entropy", "kl", "lr", "clip_fraction", "value_mean",
              "explained_variance", "obs_z_max"):
        assert k in stats and torch.isfinite(torch.tensor(stats[k])), k
    tiny = fake_batch(n=1, t=3, ppo=ppo)  # 3 samples < 32 minibatches: 3 minibatches of one
    assert torch.isfinite(torch.tensor(list(ppo.update(tiny).values()))).all()


def test_switches_off():
    cfg = PPOConfig(empirical_normalization=False, value_normalization=False, use_clipped_value_loss=False, **SMALL)
    ppo = PPO(5, 3, cfg)
    stats = ppo.update(fake_batch(ppo=ppo))
    assert torch.isfinite(torch.tensor(list(stats.values()))).all()
    assert int(ppo.obs_normalizer.count) == 0 and int(ppo.value_normalizer.count) == 0
    assert stats["value_clip_fraction"] == 0.0


@pytest.mark.parametrize("schedule", ["fixed", "adaptive"])
def test_schedule(schedule):
    ppo = PPO(5, 3, PPOConfig(schedule=schedule, learning_rate=1e-3, **SMALL))
    lr = ppo.update(fake_batch(n=8, t=8, ppo=ppo))["lr"]
    assert (lr == 1e-3) == (schedule == "fixed")
    assert ppo.optimizer.param_groups[0]["lr"] == lr


def test_state_dict_round_trip_is_bit_identical():
    torch.manual_seed(0)
    a = PPO(5, 3, PPOConfig(**SMALL))
    for s in range(2):
        a.update(fake_batch(ppo=a, seed=s))
    buf = io.BytesIO()
    torch.save(a.state_dict(), buf)
    buf.seek(0)
    torch.manual_seed(1)  # different initial weights
    b = PPO(5, 3, PPOConfig(**SMALL))
    b.load_state_dict(torch.load(buf, weights_only=False))
    assert b.learning_rate == a.learning_rate

    obs = TensorDict(observation=torch.randn(6, 5), batch_size=[6])
    assert torch.equal(a.act_inference(obs["observation"]), b.act_inference(obs["observation"]))
    torch.manual_seed(7)
    ta = a.act(obs.clone())
    torch.manual_seed(7)
    tb = b.act(obs.clone())
    for k in ("action", "loc", "scale", LOG_PROB_KEY):
        assert torch.equal(ta[k], tb[k]), k

    torch.manual_seed(8)
    batch_a = fake_batch(ppo=a, seed=5)  # act() also updates each one's observation normaliser
    torch.manual_seed(8)
    batch_b = fake_batch(ppo=b, seed=5)
    assert (batch_a == batch_b).all()
    assert a.update(batch_a) == b.update(batch_b)
    for (k, pa), pb in zip(a.actor.named_parameters(), b.actor.parameters()):
        assert torch.equal(pa, pb), k


class PointMassEnv(EnvBase):
    """``num_envs`` 2-D point masses: action = velocity command in [-1, 1]^2, reward = -distance to a
    per-world random target, truncation (never termination) after ``horizon`` steps; obs = (pos, target)."""

    def __init__(self, num_envs=64, horizon=32, dt=0.1, seed=0):
        super().__init__(batch_size=torch.Size([num_envs]), device="cpu")
        self.horizon, self.dt = horizon, dt
        self.gen = torch.Generator().manual_seed(seed)
        n = num_envs
        self.observation_spec = Composite(observation=Unbounded((n, 4)), shape=(n,))
        self.action_spec = Bounded(-1.0, 1.0, (n, 2))
        self.reward_spec = Unbounded((n, 1))
        self.done_spec = Composite(
            {k: Categorical(2, (n, 1), dtype=torch.bool) for k in ("done", "terminated", "truncated")}, shape=(n,))
        self.pos, self.target = torch.zeros(n, 2), torch.zeros(n, 2)
        self.t = torch.zeros(n, 1, dtype=torch.long)

    def _obs(self):
        return torch.cat([self.pos, self.target], -1)

    def _reset(self, tensordict=None, **kwargs):
        mask = None if tensordict is None else tensordict.get("_reset", None)
        ids = torch.ones(self.batch_size, dtype=torch.bool) if mask is None else mask.reshape(-1)
        k = int(ids.sum())
        self.pos[ids] = torch.rand(k, 2, generator=self.gen) * 2 - 1
        self.target[ids] = torch.rand(k, 2, generator=self.gen) * 2 - 1
        self.t[ids] = 0
        z = torch.zeros(*self.batch_size, 1, dtype=torch.bool)
        return TensorDict(observation=self._obs(), done=z, terminated=z.clone(), truncated=z.clone(),
                          batch_size=self.batch_size)

    def _step(self, tensordict):
        self.pos = self.pos + self.dt * tensordict["action"].clamp(-1.0, 1.0)
        self.t += 1
        reward = -(self.pos - self.target).norm(dim=-1, keepdim=True)
        truncated = self.t >= self.horizon
        return TensorDict(observation=self._obs(), reward=reward, done=truncated.clone(),
                          terminated=torch.zeros_like(truncated), truncated=truncated, batch_size=self.batch_size)

    def _set_seed(self, seed):
        if seed is not None:
            self.gen.manual_seed(seed)


def test_ppo_learns_point_mass_reaching():
    check_env_specs(PointMassEnv(num_envs=4), seed=0)
    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # tiny networks: one thread is faster and the CI machine is shared
    try:
        torch.manual_seed(0)
        env = PointMassEnv(num_envs=64, seed=0)
        cfg = PPOConfig(hidden_dims=(64, 64), num_mini_batches=4)
        ppo = PPO(4, 2, cfg)
        td = env.reset()
        rewards, truncations = [], 0
        for _ in range(50):
            steps = []
            for _ in range(cfg.num_steps_per_env):
                td = ppo.act(td)
                step, td = env.step_and_maybe_reset(td)
                steps.append(step)
            batch = torch.stack(steps, dim=1)  # [N, T]: time last
            truncations += int(batch["next", "truncated"].sum())
            ppo.update(batch)
            rewards.append(batch["next", "reward"].mean().item())
    finally:
        torch.set_num_threads(threads)
    assert truncations == 64 * (50 * 24 // 32)  # episodes of 32 steps span rollouts of 24: resets mid-rollout
    early, late = sum(rewards[:5]) / 5, sum(rewards[-5:]) / 5
    # a zero residual leaves the masses where they start (about -1.05); reaching halves the distance or better
    assert early < -0.95
    assert late > early + 0.3, (early, late, rewards)  # seeds 0-3 give +0.5; a sign-flipped advantage -0.7


def _mean_at(ppo, value: float) -> None:
    """Every action mean ``value`` whatever the observation (the actor's last layer: zero weights, bias)."""
    last = [m for m in ppo._actor_net.modules() if isinstance(m, torch.nn.Linear)][-1]
    with torch.no_grad():
        last.weight.zero_()
        last.bias.fill_(value)


def test_bound_loss_is_the_squared_excess_of_the_mean_past_the_bound():
    ppo = PPO(5, 3, PPOConfig(bound_loss_coef=2.0, action_bound=0.25, **SMALL))
    _mean_at(ppo, 0.75)
    mb = fake_batch(ppo=ppo).reshape(-1)
    # 2 x 3 dims x (0.75 - 0.25)^2 = 1.5 per sample, whatever the batch
    assert float(ppo._bound_loss(mb).detach()) == pytest.approx(1.5)
    _mean_at(ppo, -0.2)  # within the bound: no penalty
    assert float(ppo._bound_loss(mb).detach()) == 0.0
    assert float(PPO(5, 3, PPOConfig(action_bound=0.25, **SMALL))._bound_loss(mb).detach()) == 0.0  # coefficient 0: off


def test_bound_loss_pulls_means_back_inside_the_clip_and_is_reported():
    torch.manual_seed(0)
    ppo = PPO(5, 3, PPOConfig(bound_loss_coef=10.0, action_bound=0.25, schedule="fixed", learning_rate=1e-2, **SMALL))
    _mean_at(ppo, 0.75)
    stats = ppo.update(fake_batch(ppo=ppo))
    assert stats["beyond_bound"] == 1.0 and stats["loss_bound"] > 0.5  # the rollout's means were all past it
    for _ in range(30):
        stats = ppo.update(fake_batch(ppo=ppo))
    mean = ppo.act_inference(torch.randn(64, 5))
    assert mean.abs().median() < 0.5 and stats["beyond_bound"] < 1.0  # moved back towards +-0.25


def test_ppo_config_bounds_the_mean_at_the_residual_clip_unless_told():
    from demobot.errors import ConfigError
    from demobot.rl.trainer import ppo_config
    from tests.conftest import compose_config

    assert ppo_config(compose_config("ppo.bound_loss_coef=1.0")).action_bound == 0.25  # method.residual_clip
    assert ppo_config(compose_config("ablation=no_clip")).action_bound is None  # nothing clips: no bound
    assert ppo_config(compose_config("ppo.action_bound=0.5")).action_bound == 0.5
    with pytest.raises(ConfigError, match="bound_loss_coef"):
        ppo_config(compose_config("ppo.bound_loss_coef=-1"))


def test_obs_clip_bounds_what_both_networks_read_and_obs_z_max_reports_the_batchs_outlier():
    """ppo.obs_clip=5: an observation 1e6 out moves the actor's mean and the value no further than one at +5
    standard deviations does; the update reports the batch's largest |z| before the clamp."""
    ppo = PPO(5, 3, PPOConfig(obs_clip=5.0, **SMALL))
    batch = fake_batch(ppo=ppo)
    torch.nn.init.normal_(ppo._actor_net.net[-1].weight)  # a fresh actor's last layer is zero: every mean the same
    far, edge = torch.zeros(1, 5), torch.zeros(1, 5)
    far[0, 0], edge[0, 0] = 1e6, 5.0 * float(ppo.obs_normalizer.std[0]) + float(ppo.obs_normalizer.mean[0])
    torch.testing.assert_close(ppo.act_inference(far), ppo.act_inference(edge))
    batch["observation"][0, 0, 0] = 1e6
    stats = ppo.update(batch)
    assert stats["obs_z_max"] > 1e4 and all(torch.isfinite(torch.tensor(list(stats.values()))))
