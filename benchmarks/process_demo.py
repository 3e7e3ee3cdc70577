"""Time the demonstration pipeline on a 15-s, 30-fps, two-hand synthetic sync demo (CPU, offline estimators).

    python benchmarks/process_demo.py [--seconds 15] [--out results/] [--demo-dir /tmp/sync_demo] [overrides...]

Renders the demo first (not counted), then runs stage ``process`` with the default plug-ins
(hand_estimator=synthetic, object_estimator=icp, pose_refiner=peg_hole, retargeter=fingertip_ik,
arm_ik=dls, segmenter=keyframe) and prints the time of each stage and the total (target: 60 s on the
2-core CPU machine; the report needs 4 minutes on a GPU).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
os.environ.setdefault("MUJOCO_GL", "egl")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=15.0, help="demo length")
    ap.add_argument("--task", default="sync")
    ap.add_argument("--out", help="folder for process_demo.json")
    ap.add_argument("--demo-dir", help="reuse the demo rendered in this folder (render it there first if it has "
                                       "no demo.json); default: render into a temporary folder")
    ap.add_argument("overrides", nargs="*", help="config overrides for the processing, e.g. "
                                                 "alignment.smooth_orientation=false (the alignment before session 31)")
    args = ap.parse_args()

    from hydra import compose, initialize_config_dir

    from demobot import plugin_loader
    from demobot.components import as_dict, build_task
    from demobot.demo.format import open_demo
    from demobot.demo.synthetic.generate import generate_demo
    from demobot.pipeline.process import process_demo
    from demobot.scene.builder import build_scene
    from demobot.stages.process import KINDS

    plugin_loader.load_builtin()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose("config", overrides=[f"+task={args.task}", *args.overrides])
    task = build_task(cfg)
    d = dict(task.demo["durations"])
    total = d.get("start", 0) + d.get("hold", 0) + sum(d[s.stage] for s in task.segments)
    k = args.seconds / total
    demo_cfg = {**task.demo, "durations": {key: v * k for key, v in d.items()}}
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        if args.demo_dir and (Path(args.demo_dir) / "demo.json").exists():
            demo = open_demo(Path(args.demo_dir))
            seconds = (demo.num_frames - 1) / demo.fps
            if demo.task != task.task_name or abs(seconds - args.seconds) > 0.5 / demo.fps + 0.05:
                sys.exit(f"--demo-dir {args.demo_dir}: holds a {seconds:.1f}-s demo of task '{demo.task}', not the "
                         f"{args.seconds:g}-s '{args.task}' demo asked for; use another folder or matching options")
        else:
            demo_path = Path(args.demo_dir) if args.demo_dir else Path(tmp) / "demo"
            demo = open_demo(generate_demo(task, demo_path, demo_cfg, progress=False))
        render_s = time.perf_counter() - t0
        t0 = time.perf_counter()
        plugins = {name: reg.build(as_dict(cfg[name])) for name, reg in KINDS.items()}
        scene = build_scene(task.scene_config(visual=False))
        setup_s = time.perf_counter() - t0
        _, _, report = process_demo(demo, task, scene, plugins, as_dict(cfg.alignment), as_dict(cfg.mano))
    times = {"setup (plug-ins, scene)": setup_s, **report["time_s"]}
    times["total"] = setup_s + report["time_s"]["total"]
    print(f"demo: {args.task}, {demo.num_frames} frames ({demo.num_frames / demo.fps:.1f} s at {demo.fps:g} fps), "
          f"{demo.camera.width}x{demo.camera.height}; rendering it took {render_s:.1f} s (not counted)")
    print(f"{'stage':<26} seconds")
    for name, s in times.items():
        print(f"{name:<26} {s:7.2f}")
    print(f"target <= 60 s: {'met' if times['total'] <= 60 else 'MISSED'} ({os.cpu_count()} CPU cores)")
    if args.out:
        Path(args.out).mkdir(parents=True, exist_ok=True)
        (Path(args.out) / "process_demo.json").write_text(json.dumps({"times_s": times, "frames": demo.num_frames,
                                                                      "overrides": args.overrides, "report": report},
                                                                     indent=2, default=float))


if __name__ == "__main__":
    main()
