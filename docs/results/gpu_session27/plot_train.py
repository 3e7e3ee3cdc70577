"""Sessions 25, 26 and 27 of the sync GPU run (16,384 worlds of mujoco_warp; 25 on an H100, 26 and 27 on an H200;
27 with env.hold_squeeze=0.15 and ppo.bound_loss_coef=0.5) as one curve against the run's env steps, with
session 26's panels (../gpu_session26/plot_train.py).

    python docs/results/gpu_session27/plot_train.py    # -> train.png beside this file
"""
import importlib.util
from pathlib import Path

HERE = Path(__file__).resolve().parent
_spec = importlib.util.spec_from_file_location("plot26", HERE.parent / "gpu_session26" / "plot_train.py")
plot26 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(plot26)


RUNS = {**plot26.RUNS, "session 27 (H200, squeeze)": HERE / "train" / "metrics.csv"}  # session 28's plot adds to it


def main() -> None:
    plot26.plot(RUNS, HERE / "train.png")


if __name__ == "__main__":
    main()
