"""scripts/restage_gpu_wheels.sh on a stand-in of ../shared/device/stage.sh's output: the four parts join
back to the same compressed warp.so, install.sh joins all four, an older checkout's three parts are re-cut
into four, a second run changes nothing, and a run stopped while it moved the parts is finished by the next."""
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
    blob = os.urandom(100_003)  # not a multiple of 4: the last part is the short one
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


def _parts(w: Path) -> list:
    return [w / "s1" / "warp.so.xz.part00", w / "s1b" / "warp.so.xz.part01", w / "s1c" / "warp.so.xz.part02",
            w / "s1d" / "warp.so.xz.part03"]


def test_four_parts_join_back_and_install_joins_all(tmp_path):
    blob = _stage(tmp_path)
    _run(tmp_path)
    w = tmp_path / ".whl"
    parts = _parts(w)
    assert b"".join(p.read_bytes() for p in parts) == blob
    assert max(p.stat().st_size for p in parts) <= (len(blob) + 3) // 4  # each call carries a quarter
    assert sorted(p.name for p in (w / "s1").iterdir()) == ["warp.so.xz.part00"]  # the wheels went to s2
    assert (w / "s2" / "a-1.0-py3-none-any.whl").is_file()
    assert "part00 warp.so.xz.part01 warp.so.xz.part02 warp.so.xz.part03 | xz" in (w / "s2" / "install.sh").read_text()
    assert not (w / "tmp4").exists()


def test_an_older_checkouts_three_parts_are_recut_into_four(tmp_path):
    blob = _stage(tmp_path)
    w = tmp_path / ".whl"
    # sessions 22-24's layout: thirds in s1, s1b, s1c, the wheels in s2, install.sh joining three
    third = (len(blob) + 2) // 3
    (w / "s2" / "warp.so.xz.part01").unlink()
    (w / "s1" / "a-1.0-py3-none-any.whl").rename(w / "s2" / "a-1.0-py3-none-any.whl")
    for i, d in enumerate(("s1", "s1b", "s1c")):
        (w / d).mkdir(exist_ok=True)
        (w / d / f"warp.so.xz.part0{i}").write_bytes(blob[i * third:(i + 1) * third])
    (w / "s2" / "install.sh").write_text("set -e\n" + INSTALL_LINE.replace("part01 |", "part01 warp.so.xz.part02 |"))
    _run(tmp_path)
    assert b"".join(p.read_bytes() for p in _parts(w)) == blob
    assert "part02 warp.so.xz.part03 | xz" in (w / "s2" / "install.sh").read_text()


def test_second_run_changes_nothing(tmp_path):
    _stage(tmp_path)
    _run(tmp_path)
    before = _snapshot(tmp_path)
    _run(tmp_path)
    assert _snapshot(tmp_path) == before


def test_run_stopped_during_the_moves_is_finished_by_the_next(tmp_path):
    blob = _stage(tmp_path)
    w = tmp_path / ".whl"
    # the state a stop leaves after the split, the old parts' removal and the first move: part00 already a
    # quarter in s1, the other three still in tmp4
    quarter = (len(blob) + 3) // 4
    (w / "s2" / "warp.so.xz.part01").unlink()
    (w / "s1" / "a-1.0-py3-none-any.whl").rename(w / "s2" / "a-1.0-py3-none-any.whl")
    (w / "s1" / "warp.so.xz.part00").write_bytes(blob[:quarter])
    tmp4 = w / "tmp4"
    tmp4.mkdir()
    for i in (1, 2, 3):
        (tmp4 / f"warp.so.xz.part0{i}").write_bytes(blob[i * quarter:(i + 1) * quarter])
    (tmp4 / "complete").touch()
    _run(tmp_path)
    assert b"".join(p.read_bytes() for p in _parts(w)) == blob
    assert not tmp4.exists()
