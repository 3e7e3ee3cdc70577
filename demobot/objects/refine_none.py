"""``pose_refiner=none``: no task-aware refinement; the estimator's tracks are passed on unchanged."""
import copy

from demobot.objects.registry import POSE_REFINER


@POSE_REFINER.register("none")
class NoRefinement:
    def refine(self, tracks, task, keyframes=None):
        return {name: copy.deepcopy(t) for name, t in tracks.items()}
