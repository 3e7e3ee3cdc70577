"""``python -m demobot.report <sweep folder> [--out DIR]``: figure 6, table 3, per-ablation tables, report.md/json."""
from __future__ import annotations

import argparse
import sys

from demobot.errors import DemoBotError


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m demobot.report", description=__doc__.split(":", 1)[1].strip())
    p.add_argument("sweep", help="a sweep folder (<sweep>/<task>/<ablation>/seed<N>/) or an outputs folder "
                                 "(<outputs>/<task>/<ablation>/seed<N>/<time>/)")
    p.add_argument("--out", help="where to write the report (default <sweep>/report)")
    p.add_argument("--smooth", type=int, default=5, help="rolling mean over this many iterations (default 5)")
    p.add_argument("--last", type=int, default=5,
                   help="final sub-goals: mean of each seed's last this many iterations (default 5)")
    p.add_argument("--strict", action="store_true", help="exit with status 1 when any job is missing or incomplete")
    args = p.parse_args(argv)
    try:
        from demobot.report.build import build_report

        report = build_report(args.sweep, args.out, smooth=args.smooth, last=args.last)
    except DemoBotError as e:
        print(f"demobot.report: error: {e}", file=sys.stderr)
        return 2
    missing = report["missing"]
    print(f"report: {report['out']}/report.md ({len(report['jobs'])} jobs, {len(missing)} missing or incomplete)")
    for m in missing:
        print(f"  missing: {m['task']}/{m['ablation']}/seed{m['seed']}: {'; '.join(m['why'])}")
    return 1 if args.strict and missing else 0


if __name__ == "__main__":
    sys.exit(main())
