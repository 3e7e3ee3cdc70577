import os

# Offscreen rendering (the synthetic demo, the rollout video) goes through EGL unless the user chose a
# GL backend; mujoco reads this when it makes its first context.
os.environ.setdefault("MUJOCO_GL", "egl")

from demobot.app import main  # noqa: E402

main()
