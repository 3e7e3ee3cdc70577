"""The state a step changes is written in place, never reassigned (issue 6: a CUDA graph of the step).

A captured graph reads and writes the buffers it saw at capture: a tensor the step replaced by a new one
would be frozen at its captured value on every replay. Checked on CPU MuJoCo: across steps, masked
resets and a stats read, every piece of state keeps its storage while its values change.
"""
import torch

from tests.envs.test_residual_env import env_for


def _state(e) -> dict:
    out = {k: getattr(e, k) for k in ("seg", "seg_t", "start_seg", "first_hit", "ep_return", "ep_len", "success",
                                      "top_start")}
    out.update({f"actuator/{k}": v for k, v in getattr(e.c.actuator, "params", {}).items()})
    out.update({"reset/count": e.c.reset.count, "reset/head": e.c.reset.head})
    for s, buf in enumerate(e.c.reset.buffers):
        if buf is not None:
            out[f"reset/buffer{s}/qpos"] = buf.qpos
    st = e.stats
    out.update({"stats/reward": st.reward, "stats/seg_ok": st.seg_ok, "stats/ring_done": st._ring_done,
                "stats/slot": st._slot, **{f"stats/ring/{k}": v for k, v in st._ring.items()},
                **{f"stats/term/{k}": v for k, v in st.term_sums.items()}})
    return out


def test_the_step_updates_its_state_in_place(sync_processed):
    # as in test_host_sync: segments advance, worlds fail and reset within a few steps
    e = env_for(sync_processed, "env.delta_reach=1.0", "env.delta_reach_rot=4.0", "reset.p_init=0.0", "env.segment_timeout=0.2",
                "env.timeout_pad_s=0.0", "actuator=dc_motor", n=4)
    td = e.reset()
    td["action"] = torch.zeros(4, e.nu)
    e._step(td)  # allocates the success-gated buffers once
    before = {k: (v.data_ptr(), v.clone()) for k, v in _state(e).items()}
    changed = set()
    for i in range(12):
        out = e._step(td)
        e.reset_where(out.select("observation", "done", "terminated", "truncated"), out["done"].reshape(4))
        if i == 5:
            e.stats.pop()  # the trainer's read between iterations zeroes the sums in place
        after = _state(e)
        moved = [k for k, (ptr, _) in before.items() if after[k].data_ptr() != ptr]
        assert not moved, f"reassigned by step {i}: {moved}"
        changed |= {k for k, (_, v) in before.items() if not torch.equal(after[k], v)}
    # the values did change: the test saw a live episode, not frozen state
    assert {"seg_t", "ep_len", "stats/ring_done", "stats/slot", "actuator/alpha_p"} <= changed


def test_the_outcome_ring_returns_every_ended_episode_in_order(sync_processed):
    e = env_for(sync_processed, "env.segment_timeout=0.05", "env.timeout_pad_s=0.0", n=3)
    e.stats = type(e.stats)(e.stats.terms, e.device, 3, e.stats.labels, e.stats.seg_stage, capacity=4)  # a ring shorter than the run: read when full
    td = e.reset()
    td["action"] = torch.zeros(3, e.nu)
    ended = []
    for step in range(11):
        out = e._step(td)
        done = out["done"].reshape(3)
        ended += [(step, w, int(e.ep_len[w])) for w in range(3) if done[w]]
        e.reset_where(out.select("observation", "done", "terminated", "truncated"), done)
    fin = e.stats.finished
    got = torch.cat([f["world"] for f in fin]).tolist(), torch.cat([f["length"] for f in fin]).tolist()
    assert got == ([w for _, w, _ in ended], [n for _, _, n in ended]) and len(ended) >= 3
