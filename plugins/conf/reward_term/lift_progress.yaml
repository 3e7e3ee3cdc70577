# Example plug-in term (plugins/lift_progress.py): dense progress towards lifting the object 10 cm.
lift_progress:
  name: lift_progress
  scale: 5.0
  stages: [grasp_and_lift]
  height: 0.10
