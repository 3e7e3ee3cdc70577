"""A checkpoint's PPO policy and curricula loaded into an env: the action function the scripts here step with;
the zero-noise sync env those scripts step; and that action function with some residuals zeroed where asked."""
import numpy as np
import torch
from hydra import compose, initialize_config_dir

from demobot import plugin_loader
from demobot.app import CONF_DIR
from demobot.envs.build import make_env
from demobot.rl.checkpoint import load_checkpoint
from demobot.rl.ppo import PPO
from demobot.rl.trainer import ppo_config


def load_ppo(env, checkpoint: str) -> PPO:
    """The checkpoint's PPO (eval mode) for ``env``; the env's curricula are set to the checkpoint's (the
    thresholds it trained at)."""
    with initialize_config_dir(CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=["+task=sync"])
    state = load_checkpoint(checkpoint)
    ppo = PPO(env.obs_dim, env.nu, ppo_config(cfg), env.device)
    ppo.load_state_dict(state["ppo"])
    ppo.eval_mode()
    saved = state.get("env", {}).get("curricula", {})
    for k, cur in env.c.curricula.items():
        if k in saved:
            cur.load_state_dict(saved[k])
    return ppo


def load_policy(env, checkpoint: str, sample: bool = False):
    """td -> action [N, nu]: the mean (or, ``sample``, a draw as in training) of the checkpoint's policy (load_ppo)."""
    ppo = load_ppo(env, checkpoint)
    return (lambda td: ppo.act(td.clone())["action"]) if sample else (lambda td: ppo.act_inference(td["observation"]))


def set_delta_goal(env, metres: float) -> None:
    """The env's goal curriculum set to ``metres`` (instead of the checkpoint's threshold; 0.002 is eval's final)."""
    from demobot.curricula.threshold_anneal import GoalThreshold
    for cur in env.c.curricula.values():
        if isinstance(cur, GoalThreshold):
            cur.delta = float(metres)


def sync_env(n: int, overrides: list, processed: str = ".bench/processed_sync", noise: bool = False,
             task: str = "sync"):
    """n worlds of CPU MuJoCo on the sync task (or ``task``) from .bench's scene and ``processed`` (default .bench's
    processed demo), with the caller's overrides; every episode from the scene's initial object poses, plus eval's
    reset noise (reset.pos_noise / rot_noise) with ``noise``."""
    plugin_loader.load_builtin()
    quiet = [] if noise else ["reset.pos_noise=0", "reset.rot_noise=0"]
    with initialize_config_dir(CONF_DIR, version_base="1.3"):
        cfg = compose("config", overrides=[f"+task={task}", "sim=mujoco", *quiet,
                                           f"scene_file=.bench/train_{task}_scene.pkl", *overrides])
    reset = {k: float(cfg.reset[k]) for k in ("pos_noise", "rot_noise")}
    return make_env(cfg, n, processed, reset_cfg={"name": "initial", **reset})


def zero_noise_env(n: int, overrides: list, processed: str = ".bench/processed_sync"):
    """``sync_env`` without reset noise: every episode from the scene's initial object poses."""
    return sync_env(n, overrides, processed)


def arms_zeroed(env, robots, scale: float = 0.0) -> torch.Tensor:
    """[nu]: 1, and ``scale`` on the arm joints of ``robots`` (scene RobotInfo): the mask that zeroes (or scales)
    their arms' residuals."""
    keep = torch.ones(env.nu)
    for r in robots:
        keep[torch.as_tensor(r.actuator_ids[:r.n_arm])] = scale
    return keep


def gated(policy, env, in_segment, keep: torch.Tensor, add: torch.Tensor | None = None):
    """``policy`` with its action times ``keep`` (plus ``add``) in the worlds where ``in_segment(env.seg)`` holds;
    one draw of the policy per step, as in training."""
    def act(td):
        a = policy(td)
        return torch.where(in_segment(env.seg).unsqueeze(1), a * keep if add is None else a * keep + add, a)
    return act


def first_episodes(env, act, horizon: float = 4.0):
    """Steps ``env`` from a reset with ``td["action"] = act(td)`` until every world's first episode is done (or
    ``horizon`` demo lengths): per step, yields (seg, seg_t, nxt, running): the segment and its clock as the step
    began, the step's "next" td, and [N] bool, the worlds still in their first episode as it began."""
    running = torch.ones(env.n, dtype=torch.bool)
    td = env.reset()
    for _ in range(int(env.prior.duration / env.dt * horizon)):
        td["action"] = act(td)
        seg, seg_t = env.seg.clone(), env.seg_t.clone()
        nxt = env.step(td)["next"]
        yield seg, seg_t, nxt, running.clone()
        running &= ~nxt["done"].reshape(-1).cpu()
        if not running.any():
            return
        td = nxt.clone()


def first_subgoals(env) -> np.ndarray:
    """[N] the sub-goals each world's first finished episode reached (the env's own count, as eval reads it); -1
    for a world none of whose episodes has finished."""
    reached = np.full(env.n, -1)
    for f in env.stats.finished:
        for w, k in zip(f["world"].tolist(), f["subgoals"].tolist()):
            if reached[w] < 0:
                reached[w] = k
    return reached
