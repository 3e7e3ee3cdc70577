"""benchmarks/gpu_eval_sides.sh with a stand-in python3 on PATH (it records its arguments and writes an eval.md):
every side of SIDES runs once with EXTRA and its own overrides, its eval.md comes back as $OUT/<name>.md, and
everything is packed into $OUT/evals.tgz; without POLICY the script stops with one line naming it."""
import os
import shutil
import subprocess
import tarfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
FAKE_PYTHON = """#!/usr/bin/env bash
# the stand-in: pip installs nothing; `-m demobot ... hydra.run.dir=D` writes D/args.txt and D/eval.md
for a in "$@"; do case "$a" in hydra.run.dir=*) d=${a#hydra.run.dir=};; esac; done
[ -n "${d:-}" ] || exit 0
mkdir -p "$d" && echo "$@" > "$d/args.txt"
printf '# Eval\\n\\n| 1.00 +- 0.00 / 5 | 0 %% |\\n' > "$d/eval.md"
"""


def _root(tmp_path: Path) -> tuple[Path, dict]:
    root = tmp_path / "repo"
    (root / "benchmarks").mkdir(parents=True)
    for f in ("gpu_common.sh", "gpu_eval_sides.sh"):
        shutil.copy(REPO / "benchmarks" / f, root / "benchmarks")
    (root / "policy.pt").write_bytes(b"p")
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    (bin_dir / "python3").write_text(FAKE_PYTHON)
    (bin_dir / "python3").chmod(0o755)
    env = {**os.environ, "PATH": f"{bin_dir}:{os.environ['PATH']}", "OUT": str(tmp_path / "out"),
           "RUNS_DIR": str(tmp_path / "runs"), "SIM": "mujoco", "DEVICE": "cpu",
           "GPU_PREPARED_MARK": str(tmp_path / "prepared")}
    (tmp_path / "out").mkdir()
    return root, env


def test_every_side_runs_with_its_overrides_and_comes_back(tmp_path):
    root, env = _root(tmp_path)
    env.update(POLICY="policy.pt", TASK="single_one_step", EPISODES="8", EXTRA="ppo.obs_clip=10",
               SIDES="plain: ; arm: env.arm_on_prior=[insert] eval.thresholds=trained")
    subprocess.run(["bash", "benchmarks/gpu_eval_sides.sh"], cwd=root, env=env, check=True, capture_output=True)
    out, runs = tmp_path / "out", tmp_path / "runs"
    assert sorted(p.name for p in out.iterdir()) == ["arm.md", "evals.tgz", "plain.md"]
    plain, arm = ((runs / n / "args.txt").read_text().split() for n in ("plain", "arm"))
    for args in (plain, arm):
        assert {"+task=single_one_step", "ppo.obs_clip=10", "stage=eval", "eval.episodes=8"} <= set(args)
        assert f"eval.checkpoint={(root / 'policy.pt').resolve()}" in args
    assert "env.arm_on_prior=[insert]" in arm and "eval.thresholds=trained" in arm
    assert "env.arm_on_prior=[insert]" not in plain
    assert (tmp_path / "prepared").exists()  # the mark is the test's, not this machine's
    with tarfile.open(out / "evals.tgz") as t:
        assert {"./plain/args.txt", "./arm/eval.md", "./card.txt"} <= set(t.getnames())


def test_without_a_policy_it_says_so(tmp_path):
    root, env = _root(tmp_path)
    env["SIDES"] = "plain: "
    r = subprocess.run(["bash", "benchmarks/gpu_eval_sides.sh"], cwd=root, env=env, capture_output=True, text=True)
    assert r.returncode != 0 and "POLICY" in r.stderr
    assert not any((tmp_path / "out").iterdir())
