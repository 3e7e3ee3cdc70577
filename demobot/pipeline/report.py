"""The process report: JSON, a short markdown, and figures (MANO joints on frames, object tracks, the
retargeted robot hands beside the human hands)."""
from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np

from demobot.demo.synthetic.generate import project
from demobot.hands.keypoints import BONES
from demobot.pipeline.retarget_figure import pick_frames, write_retarget_figure
from demobot.utils.io import write_atomic


def _markdown(report: dict) -> str:
    lines = [f"# Processed demo: {report['task']}", "", f"Demo `{report['demo']}`, {report['num_frames']} frames; "
             f"hand layer: {report['hand_layer']}.", "", "| stage | seconds |", "|---|---|"]
    lines += [f"| {k} | {v:.2f} |" for k, v in report["time_s"].items()]
    lines += ["", "## Hands", "", "| hand | frames without hand | 3D joint error before / after alignment (mm) | reprojection (px) |",
              "|---|---|---|---|"]
    for s, h in report["hands"].items():
        err = f"{h.get('joint_err_before_mm', float('nan')):.1f} / {h.get('joint_err_after_mm', float('nan')):.1f}"
        lines.append(f"| {s} | {h['frames_without_hand']} | {err} | {h['reprojection_px']:.2f} |")
    lines += ["", "## Objects", "", "| object | frames lost | before refinement (mm, deg, ADD-S mm) | after |", "|---|---|---|---|"]
    for n, o in report["objects"].items():
        fmt = lambda e: f"{e['pos_mm']:.1f}, {e['rot_deg']:.2f}, {e['add_s_mm']:.1f}" if e else "-"
        lines.append(f"| {n} | {o['frames_lost']} | {fmt(o.get('before_refinement'))} | {fmt(o.get('after_refinement'))} |")
    if "peg_hole_axis" in report:
        a = report["peg_hole_axis"]
        lines += ["", f"Peg-hole axis where assembled: {a['before_refinement']['angle_deg']:.2f} deg / "
                      f"{a['before_refinement']['offset_mm']:.1f} mm before refinement, "
                      f"{a['after_refinement']['angle_deg']:.2f} deg / {a['after_refinement']['offset_mm']:.1f} mm after."]
    lines += ["", "## Robots", "", "| robot | fingertip error thumb/index/middle/ring (mm) | IK pos (mm) / rot (deg) | unreachable frames |",
              "|---|---|---|---|"]
    for r, v in report.get("robots", {}).items():
        lines.append(f"| {r} | {v['retarget_tip_err_mm']} | {v['ik_pos_err_mm_reachable']} / {v['ik_rot_err_deg_reachable']} | "
                     f"{v['ik_unreachable_frames']} |")
    lines += ["", "Segments: " + ", ".join(f"{s['label']} [{s['start']}-{s['end']}]" for s in report["segments"]), ""]
    lines += ["## Figures", "", "- `mano_overlay.png`: aligned MANO joints projected on frames",
              "- `object_tracks.png`: refined object positions over time, keyframes in grey",
              "- `retarget_figure.png`: per robot hand and keyframe, the human hand (MANO joints, orange) and the "
              "retargeted Allegro hand (pinocchio FK at the retargeted joints and palm pose, scaled back to human size "
              "by 1/scale, blue), fingertip pairs dashed, per-finger tip error (mm) in the titles", ""]
    return "\n".join(lines)


def _overlay(demo, joints: dict, frames) -> np.ndarray:
    K, T_wc = demo.camera.K, demo.camera.T_world_cam
    tiles = []
    for f in frames:
        img = np.ascontiguousarray(demo.rgb(f)[..., ::-1])
        for side, J in joints.items():
            uv, _ = project(K, T_wc, J[f])
            colour = (255, 80, 0) if side == "left" else (0, 80, 255)
            for a, b in BONES:
                cv2.line(img, tuple(map(int, uv[a])), tuple(map(int, uv[b])), colour, 2)
        cv2.putText(img, f"frame {f}", (8, 24), cv2.FONT_HERSHEY_SIMPLEX, 0.7, (20, 20, 20), 2)
        tiles.append(img)
    return np.concatenate(tiles, 1)


def write_report(out: Path, report: dict, demo, arrays: dict, task, joints: dict | None = None) -> None:
    write_atomic(out / "process_report.json", json.dumps(report, indent=2, default=float))
    write_atomic(out / "process_report.md", _markdown(report))
    if joints:
        frames = np.linspace(0, demo.num_frames - 1, 4).astype(int)
        ok, png = cv2.imencode(".png", _overlay(demo, joints, frames))
        write_atomic(out / "mano_overlay.png", png.tobytes())
        write_retarget_figure(out / "retarget_figure.png", [(r.name, r.hand) for r in task.robots], joints, arrays,
                              report, pick_frames(demo))
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 3, figsize=(12, 3))
    t = np.arange(len(arrays["q"])) / max(demo.fps, 1)
    for n in (o.name for o in task.objects):
        P = arrays[f"object_{n}"]
        for k, axis in enumerate("xyz"):
            ax[k].plot(t, P[:, k, 3], label=n)
            ax[k].set_title(f"object {axis} (m)")
    for k in demo.keyframes:
        for a in ax:
            a.axvline(k.frame / demo.fps, color="grey", lw=0.5)
    ax[0].legend()
    ax[1].set_xlabel("time (s); grey: keyframes")
    fig.tight_layout()
    fig.savefig(out / "object_tracks.png", dpi=80)
    plt.close(fig)
