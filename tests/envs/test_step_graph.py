"""CapturedCall's plumbing (warm-up, one capture per key, static inputs, cloned outputs) on CPU.

A CUDA graph cannot be captured here: the capture is replaced by a stand-in whose replay calls the
function again on the static inputs and writes the static outputs in place, which is what a replay
does to memory. Whether the captured step reads and writes the same buffers every time is
tests/envs/test_in_place_state.py; the graphs themselves run on the GPU machine
(benchmarks/train_throughput.py --cuda-graph).
"""
import torch

from demobot.envs.step_graph import CapturedCall
from tests.envs.test_residual_env import env_for


class _ReplayByCall:
    def __init__(self, fn, statics, outs):
        self.fn, self.statics, self.outs = fn, statics, outs

    def replay(self):
        for o, new in zip(self.outs, self.fn(*self.statics)):
            o.copy_(new)


class _Emulated(CapturedCall):
    env = None  # a real capture runs nothing: the stand-in's capture-time call is undone on this env

    def _capture(self, inputs):
        statics = [x.clone() for x in inputs]
        saved = None
        if self.env is not None:
            st = self.env.stats
            saved = self.env.state_dict(), [t.clone() for t in (st._slot, st._ring_done, *st._sums())]
        outs = tuple(o.clone() for o in self.fn(*statics))
        if saved is not None:
            self.env.load_state_dict(saved[0])
            for t, v in zip((st._slot, st._ring_done, *st._sums()), saved[1]):
                t.copy_(v)
        self.captures += 1
        return statics, _ReplayByCall(self.fn, statics, outs), outs, None  # no Warp record to keep


def test_warmup_then_one_capture_per_key_and_outputs_that_survive_the_next_call():
    calls = []

    def fn(x):
        calls.append(float(x.sum()))
        return (x * 2,)

    c = _Emulated(fn, torch.device("cpu"), warmup=2)
    c.enabled = True
    a = [c("k", torch.full((3,), float(i)))[0] for i in range(5)]
    assert c.captures == 1 and len(calls) == 2 + 1 + 3  # 2 eager, the capture's own call, 3 replays
    assert [float(t[0]) for t in a] == [0.0, 2.0, 4.0, 6.0, 8.0]  # earlier outputs not overwritten
    c("other", torch.ones(3))
    assert c.captures == 2  # a new key (another curriculum threshold) captures again, no new warm-up
    c.max_graphs = 2
    c("third", torch.ones(3))
    assert list(c._graphs) == ["other", "third"]  # the oldest graph (and its memory pool) let go


def test_the_env_rolls_out_alike_eager_and_through_captured_calls(sync_processed):
    def rollout(emulate: bool):
        e = env_for(sync_processed, "env.segment_timeout=0.05", "env.timeout_pad_s=0.0", n=3)
        if emulate:
            for name, fn in (("_step_call", e._step_tensors), ("_reset_call", e._reset_tensors)):
                call = _Emulated(fn, e.device, warmup=1)
                call.enabled, call.env = True, e
                setattr(e, name, call)
        torch.manual_seed(0)
        td = e.reset()
        out = []
        for _ in range(8):
            td["action"] = 0.05 * torch.randn(3, e.nu)
            stepped, td = e.step_and_maybe_reset(td)
            out.append(torch.cat([stepped["next", "observation"], stepped["next", "reward"],
                                  stepped["next", "done"].float(), td["observation"]], 1))
        return torch.stack(out), e

    eager, _ = rollout(False)
    emulated, e = rollout(True)
    assert e._step_call.captures == 1 and e._reset_call.captures == 1
    assert torch.equal(eager, emulated)  # observations, rewards, done flags, post-reset observations
    assert float(eager[..., -e.obs_dim - 1].sum()) >= 1  # some world was done and reset on the way


def test_cuda_graph_on_a_cpu_device_is_the_eager_call(sync_processed):
    e = env_for(sync_processed, "env.cuda_graph=true", n=2)
    assert not e._step_call.enabled and not e._reset_call.enabled
    td = e.reset()
    td["action"] = torch.zeros(2, e.nu)
    _, td = e.step_and_maybe_reset(td)
    assert e._step_call.captures == 0 and torch.isfinite(td["observation"]).all()
