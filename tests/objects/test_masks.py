"""SAM-Track mask import: the loader, and icp / foundationpose_import with imported masks."""
import logging
import shutil

import numpy as np
import pytest
import trimesh
from PIL import Image
from scipy.spatial import cKDTree

from demobot.demo.format import open_demo
from demobot.errors import DemoBotError
from demobot.objects.foundationpose_import import FoundationPoseImport
from demobot.objects.icp import DepthICP, backproject
from demobot.objects.masks import iou, load_sam_track_masks, silhouette
from tests.objects.test_estimators import _errors

IDS = {"base": 1, "peg": 2}
PALETTE = [0, 0, 0, 128, 0, 0, 0, 128, 0, 128, 128, 0] + [0] * (768 - 12)


def save_palette_png(path, ids: np.ndarray) -> None:
    """As SAM-Track's save_prediction: a 'P'-mode PNG whose pixel values are the object ids."""
    im = Image.fromarray(ids.astype(np.uint8), mode="P")
    im.putpalette(PALETTE)
    im.save(path)


def id_image(demo, i, gt, trees, tol=0.003):
    """The ids of frame ``i``: a pixel is an object's where its depth point lies on that object's mesh
    at the ground-truth pose, above the table (so hands and the other object occlude it, as SAM-Track
    would see it)."""
    K, T_wc = demo.camera.K, demo.camera.T_world_cam
    pc, vu = backproject(demo.depth(i), K, 1)
    pw = pc @ T_wc[:3, :3].T + T_wc[:3, 3]
    out = np.zeros((demo.camera.height, demo.camera.width), np.uint8)
    best = np.where(pw[:, 2] > 0.75 + 0.002, tol, 0.0)  # the table top (0.75 m) is background
    for n, k in IDS.items():
        T = gt[f"object_{n}"][i]
        d = trees[n].query((pw - T[:3, 3]) @ T[:3, :3], distance_upper_bound=tol)[0]
        on = d < best
        out[vu[on, 0], vu[on, 1]] = k
        best = np.minimum(best, d)
    return out


@pytest.fixture(scope="module")
def masked_demo(sync_demo, tmp_path_factory):
    """A copy of the sync demo with SAM-Track-style masks in <demo>/sam_track/00000.png ..."""
    root = tmp_path_factory.mktemp("masked") / "d"
    shutil.copytree(sync_demo.root, root)
    (root / "sam_track").mkdir()
    gt = sync_demo.ground_truth()
    trees = {n: cKDTree(trimesh.sample.sample_surface(sync_demo.mesh(n), 40000, seed=0)[0]) for n in IDS}
    for i in range(sync_demo.num_frames):
        save_palette_png(root / "sam_track" / f"{i:05d}.png", id_image(sync_demo, i, gt, trees))
    return open_demo(root)


def _context(demo):
    gt = demo.ground_truth()
    init = {n: gt[f"object_{n}"][0].copy() for n in demo.objects}
    init["peg"][:2, 3] += [0.01, -0.008]
    return {"init_poses": init, "table_top": 0.75,
            "hand_joints": np.stack([gt["left_joints3d"], gt["right_joints3d"]], 1)}


def test_loader_reads_palette_indices_and_reports_missing_and_wrong_size(masked_demo, tmp_path, caplog):
    d = masked_demo
    size = (d.camera.width, d.camera.height)
    m = load_sam_track_masks(d.root / "sam_track", d.num_frames, size, IDS)
    assert m.missing_frames == 0 and m.unknown_ids == []
    assert m.get("peg", 0).dtype == bool and m.get("peg", 0).shape == (size[1], size[0])
    assert m.get("peg", 0).sum() > 200 and m.get("base", 0).sum() > 200
    assert not (m.get("peg", 0) & m.get("base", 0)).any()

    folder = tmp_path / "masks"
    shutil.copytree(d.root / "sam_track", folder)
    (folder / "00003.png").unlink()
    ids3 = np.zeros((size[1], size[0]), np.uint8)
    ids3[10:20, 10:20] = 7  # an id no object maps to
    save_palette_png(folder / "00004.png", ids3)
    with caplog.at_level(logging.WARNING):
        m = load_sam_track_masks(folder, d.num_frames, size, IDS)
    assert m.missing_frames == 1 and m.get("peg", 3) is None and m.unknown_ids == [7]
    assert "map to no object" in caplog.text and "1 of" in caplog.text

    save_palette_png(folder / "00005.png", np.zeros((240, 320), np.uint8))
    with pytest.raises(DemoBotError, match=r"00005\.png: mask is 320x240, expected 640x480"):
        load_sam_track_masks(folder, d.num_frames, size, IDS)
    Image.fromarray(np.zeros((size[1], size[0], 3), np.uint8)).save(folder / "00005.png")
    with pytest.raises(DemoBotError, match=r"00005\.png: mask PNG is mode 'RGB'"):
        load_sam_track_masks(folder, d.num_frames, size, IDS)
    with pytest.raises(DemoBotError, match="mask folder not found"):
        load_sam_track_masks(tmp_path / "nope", d.num_frames, size, IDS)
    with pytest.raises(DemoBotError, match="masks: unknown keys"):
        DepthICP(masks={"dir": "sam_track", "idz": {}})


def test_icp_with_masks_tracks_at_least_as_well(masked_demo):
    d = masked_demo
    plain = DepthICP()
    err0 = _errors(d, plain.estimate(d, _context(d)))
    est = DepthICP(masks={"dir": "sam_track", "ids": IDS})
    tracks = est.estimate(d, _context(d))
    err1 = _errors(d, tracks)
    for n in IDS:
        print(n, "mm median/max without masks", np.median(err0[n]) * 1e3, err0[n].max() * 1e3,
              "with", np.median(err1[n]) * 1e3, err1[n].max() * 1e3, "valid", tracks[n].valid.mean())
        assert est.report[n]["mask_frames"] == d.num_frames and est.report[n]["own_segmentation_frames"] == 0
        assert tracks[n].valid.mean() > 0.9
        assert np.median(err1[n]) <= np.median(err0[n]) + 0.0005 and np.median(err1[n]) < 0.006
        assert err1[n].max() < 0.02
    assert est.report["missing_mask_frames"] == 0


def test_icp_falls_back_to_own_segmentation_without_a_mask_file(masked_demo, tmp_path):
    root = tmp_path / "d"
    shutil.copytree(masked_demo.root, root)
    for f in range(20, 30):
        (root / "sam_track" / f"{f:05d}.png").unlink()
    d = open_demo(root)
    est = DepthICP(masks={"dir": "sam_track", "ids": {"peg": 2}})  # base: no id, own segmentation throughout
    tracks = est.estimate(d, _context(d))
    err = _errors(d, tracks)
    assert est.report["peg"] == {"mask_frames": d.num_frames - 10, "own_segmentation_frames": 10,
                                 "frames_lost": int((~tracks["peg"].valid).sum())}
    assert est.report["base"]["own_segmentation_frames"] == d.num_frames and est.report["missing_mask_frames"] == 10
    for n in IDS:
        assert tracks[n].valid.mean() > 0.9 and np.median(err[n]) < 0.006


def test_foundationpose_import_flags_frames_the_masks_do_not_see(masked_demo, tmp_path):
    root = tmp_path / "d"
    shutil.copytree(masked_demo.root, root)
    gt = masked_demo.ground_truth()
    T_cw = np.linalg.inv(masked_demo.camera.T_world_cam)
    for n in IDS:
        out = root / "foundationpose" / n / "ob_in_cam"
        out.mkdir(parents=True)
        for f in range(masked_demo.num_frames):
            np.savetxt(out / f"{f:06d}.txt", T_cw @ gt[f"object_{n}"][f])
    for f in (8, 9):  # SAM-Track loses the peg in two frames
        a = np.asarray(Image.open(root / "sam_track" / f"{f:05d}.png"))
        save_palette_png(root / "sam_track" / f"{f:05d}.png", np.where(a == 2, 0, a))
    d = open_demo(root)
    est = FoundationPoseImport(masks={"dir": "sam_track", "ids": IDS})
    tracks = est.estimate(d)
    assert not tracks["peg"].valid[[8, 9]].any() and tracks["peg"].valid.sum() == d.num_frames - 2
    assert tracks["base"].valid.all()
    assert est.report["peg"]["frames_not_visible"] == 2 and est.report["base"]["frames_not_visible"] == 0
    print("mask IoU", {n: (r["mask_iou_mean"], r["mask_iou_median"]) for n, r in est.report.items()})
    assert est.report["base"]["mask_iou_median"] > 0.85 and est.report["peg"]["mask_iou_median"] > 0.8
    # a wrong pose gives a low IoU
    T = T_cw @ gt["object_peg"][0]
    m = load_sam_track_masks(root / "sam_track", 1, (d.camera.width, d.camera.height), IDS).get("peg", 0)
    T_off = T.copy()
    T_off[0, 3] += 0.03  # 3 cm sideways in the image
    size = (d.camera.width, d.camera.height)
    good, bad = (iou(m, silhouette(d.mesh("peg"), P, d.camera.K, size)) for P in (T, T_off))
    print("peg frame 0 IoU at the true pose", good, "3 cm off", bad)
    assert good > 0.7 and bad < 0.5 * good
