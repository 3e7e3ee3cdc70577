"""scripts/restage_gpu_wheels.sh on a stand-in of ../shared/device/stage.sh's output: the three parts join
back to the same compressed warp.so, install.sh joins all three, a second run changes nothing, and a run
stopped while it moved the parts is finished by the next one."""
import os
import shutil
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
INSTALL_LINE = 'cat warp.so.xz.part00 warp.so.xz.part01 | xz -d -T0 > "$S/warp/bin/warp.so"\n'


def _stage(root: Path) -> bytes:
    """stage.sh's layout: .whl/s1 = part00 + some wheels, .whl/s2 = part01 + the other wheels + install.sh."""
    (root / "scripts").mkdir()
    shutil.copy(REPO / "scripts" / "restage_gpu_wheels.sh", root / "scripts")
    s1, s2 = root / ".whl" / "s1", root / ".whl" / "s2"
    s1.mkdir(parents=True)
    s2.mkdir()
    blob = os.urandom(100_003)  # not a multiple of 3: the last part is the short one
    (s1 / "warp.so.xz.part00").write_bytes(blob[:50_000])
    (s2 / "warp.so.xz.part01").write_bytes(blob[50_000:])
    (s1 / "a-1.0-py3-none-any.whl").write_bytes(b"a")
    (s2 / "b-1.0-py3-none-any.whl").write_bytes(b"b")
    (s2 / "install.sh").write_text("set -e\n" + INSTALL_LINE)
    return blob


def _run(root: Path) -> None:
    subprocess.run(["bash", str(root / "scripts" / "restage_gpu_wheels.sh")], check=True, capture_output=True)


def _snapshot(root: Path) -> dict:
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted((root / ".whl").rglob("*")) if p.is_file()}


def test_three_parts_join_back_and_install_joins_all(tmp_path):
    blob = _stage(tmp_path)
    _run(tmp_path)
    w = tmp_path / ".whl"
    parts = [w / "s1" / "warp.so.xz.part00", w / "s1b" / "warp.so.xz.part01", w / "s1c" / "warp.so.xz.part02"]
    assert b"".join(p.read_bytes() for p in parts) == blob
    assert max(p.stat().st_size for p in parts) <= (len(blob) + 2) // 3  # each call carries a third
    assert sorted(p.name for p in (w / "s1").iterdir()) == ["warp.so.xz.part00"]  # the wheels went to s2
    assert (w / "s2" / "a-1.0-py3-none-any.whl").is_file()
    assert "part00 warp.so.xz.part01 warp.so.xz.part02 | xz" in (w / "s2" / "install.sh").read_text()
    assert not (w / "tmp3").exists()


def test_second_run_changes_nothing(tmp_path):
    _stage(tmp_path)
    _run(tmp_path)
    before = _snapshot(tmp_path)
    _run(tmp_path)
    assert _snapshot(tmp_path) == before


def test_run_stopped_during_the_moves_is_finished_by_the_next(tmp_path):
    blob = _stage(tmp_path)
    w = tmp_path / ".whl"
    # the state a stop leaves after the split and the first move: part00 already a third, part01 still a half
    tmp3 = w / "tmp3"
    tmp3.mkdir()
    third = (len(blob) + 2) // 3
    (w / "s1b").mkdir()  # what the run did before the split
    (w / "s2" / "warp.so.xz.part01").rename(w / "s1b" / "warp.so.xz.part01")
    (w / "s1" / "a-1.0-py3-none-any.whl").rename(w / "s2" / "a-1.0-py3-none-any.whl")
    (w / "s1" / "warp.so.xz.part00").write_bytes(blob[:third])
    (tmp3 / "warp.so.xz.part01").write_bytes(blob[third:2 * third])
    (tmp3 / "warp.so.xz.part02").write_bytes(blob[2 * third:])
    (tmp3 / "complete").touch()
    _run(tmp_path)
    parts = [w / "s1" / "warp.so.xz.part00", w / "s1b" / "warp.so.xz.part01", w / "s1c" / "warp.so.xz.part02"]
    assert b"".join(p.read_bytes() for p in parts) == blob
    assert not tmp3.exists()
