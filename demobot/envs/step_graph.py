"""``env.cuda_graph=true``: each environment call replayed as one CUDA graph (issue 6).

The environment step (the actuator model every substep, MuJoCo Warp's physics, object keypoints, reward
terms, sub-goals, success-gated snapshots, episode stats) and the masked reset are each captured once and
replayed: one launch instead of several hundred torch kernels and Warp graph launches per call. What
makes that possible, each tested on CPU:

- nothing waits for the device (``tests/envs/test_host_sync.py``);
- the state a call changes lives in fixed buffers updated in place (``tests/envs/test_in_place_state.py``),
  so a replay reads and writes the tensors the capture saw;
- Warp's kernels join torch's capture on its stream (``wp.capture_begin(external=True)``): a graph launch
  is not allowed inside a capture, so ``MujocoWarpSim`` launches its kernels directly while one runs;
- the run's random generator is registered with the graph, so each replay draws new numbers.

The first ``warmup`` calls run eagerly (they are real calls: kernels load, the reset buffers are
allocated), the next one is captured and replayed. Python values the call bakes in, the curricula's
thresholds, are the graph's key: a change captures another graph. On a CPU device this is the plain
call. Measured by ``benchmarks/train_throughput.py --cuda-graph`` on the GPU machine.
"""
from __future__ import annotations

from typing import Callable, Hashable, Sequence

import torch


class CapturedCall:
    def __init__(self, fn: Callable[..., tuple], device: torch.device, generator: torch.Generator | None = None,
                 warmup: int = 2, max_graphs: int = 4, enabled: bool = True):
        self.fn, self.device, self.generator, self.warmup = fn, torch.device(device), generator, int(warmup)
        self.max_graphs = int(max_graphs)  # each holds its own memory pool; a curriculum's old keys do not return
        self.enabled = bool(enabled) and self.device.type == "cuda"  # on a CPU device: the plain call
        self._eager = 0
        self._graphs: dict = {}  # key -> (static inputs, graph, static outputs, Warp's record of the capture)
        self.captures = 0

    def __call__(self, key: Hashable, *inputs: torch.Tensor) -> tuple:
        if not self.enabled:
            return self.fn(*inputs)
        entry = self._graphs.get(key)
        if entry is None:
            if self._eager < self.warmup:
                self._eager += 1
                return self.fn(*inputs)
            while len(self._graphs) >= self.max_graphs:
                self._graphs.pop(next(iter(self._graphs)))  # the oldest key
            entry = self._graphs[key] = self._capture(inputs)
        statics, graph, outs, _ = entry
        for s, x in zip(statics, inputs):
            s.copy_(x)
        graph.replay()
        return tuple(o.clone() for o in outs)  # the next replay overwrites the static outputs

    def _capture(self, inputs: Sequence[torch.Tensor]):
        import warp as wp

        statics = [x.clone() for x in inputs]
        graph = torch.cuda.CUDAGraph()
        if self.generator is not None and self.generator.device.type == "cuda":
            graph.register_generator_state(self.generator)
        stream = torch.cuda.Stream(self.device)
        stream.wait_stream(torch.cuda.current_stream(self.device))
        wp_stream = wp.stream_from_torch(stream)
        with wp.ScopedDevice(f"cuda:{self.device.index or 0}"), wp.ScopedStream(wp_stream), \
                torch.cuda.graph(graph, stream=stream, capture_error_mode="thread_local"):
            wp.capture_begin(stream=wp_stream, force_module_load=False, external=True,
                             capture_mode=wp.CaptureMode.THREAD_LOCAL)
            try:
                outs = self.fn(*statics)
            finally:
                # kept with the torch graph: Warp's record holds the CUDA modules whose kernels the graph
                # launches, and dropping it lets Warp unload a module that is rebuilt later (a new kernel
                # in it), after which a replay would call into freed code
                warp_graph = wp.capture_end(stream=wp_stream)
        torch.cuda.current_stream(self.device).wait_stream(stream)
        self.captures += 1
        return statics, graph, tuple(outs), warp_graph
