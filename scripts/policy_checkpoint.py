"""Write the policy-only copy of a training checkpoint (what stage=eval loads; small enough to come back
from a GPU call): python scripts/policy_checkpoint.py <run>/checkpoints/ckpt_000295.pt out/policy_000295.pt"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from demobot.rl.checkpoint import save_policy_checkpoint  # noqa: E402

if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    print(save_policy_checkpoint(sys.argv[1], sys.argv[2]))
