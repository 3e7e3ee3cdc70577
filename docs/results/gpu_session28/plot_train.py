"""Sessions 25-28 of the sync GPU run (16,384 worlds of mujoco_warp; 25 on an H100, 26-28 on an H200; 27 with
env.hold_squeeze=0.15 and ppo.bound_loss_coef=0.5, 28 with the wide goal term goal_coarse added) as one curve
against the run's env steps, with session 26's panels (../gpu_session26/plot_train.py, through session 27's).

    python docs/results/gpu_session28/plot_train.py    # -> train.png beside this file
"""
import runpy
from pathlib import Path

HERE = Path(__file__).resolve().parent
plot27 = runpy.run_path(str(HERE.parent / "gpu_session27" / "plot_train.py"))  # its RUNS and plot26, not its main


def main() -> None:
    runs = {**plot27["RUNS"], "session 28 (H200, + goal_coarse)": HERE / "train" / "metrics.csv"}
    plot27["plot26"].plot(runs, HERE / "train.png")


if __name__ == "__main__":
    main()
