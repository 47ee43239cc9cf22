#!/usr/bin/env python3
"""Markdown tables of the crowd baselines from `qplan eval --json` summaries.

    python3 scripts/analysis/crowd_tables.py docs/results/crowd/baselines

Reads <folder>/<setting>-<baseline>.json (circle5, circle20, map-turtlebot3,
map-room32, fidelity-circle20); prints one table per setting.
Navigation time, path length and time ratio are means over the successes,
minimum separation and discomfort over all episodes. Standard library only.
"""

import json
import pathlib
import sys

BASELINES = ["straight_line", "orca", "social_force", "dwa"]


def main():
    folder = pathlib.Path(sys.argv[1])
    settings = [(f"circle{n}", BASELINES) for n in (5, 20)]
    settings += [(f"map-{m}", ["straight_line", "orca", "dwa"]) for m in ("turtlebot3", "room32")]
    settings += [("fidelity-circle20", ["orca", "social_force"])]
    for setting, baselines in settings:
        print(f"| {setting} | success [95% CI] | collision (human / wall) | timeout | navigation "
              "time, s | path, m | min. separation, m | discomfort | time ratio |")
        print("|---|---|---|---|---|---|---|---|---|")
        for b in baselines:
            j = json.loads((folder / f"{setting}-{b}.json").read_text())
            m = j["metrics"]

            def mean(key, successes=False):
                value = m[key]["success_mean" if successes else "mean"]
                return float("nan") if value is None else value

            ci = j["success_ci95"]
            print(f"| `{b}` | {j['success_rate']:.3f} [{ci[0]:.3f}, {ci[1]:.3f}] | "
                  f"{j['collision_rate']:.3f} ({mean('collision_human'):.3f} / "
                  f"{mean('collision_wall'):.3f}) | {j['truncation_rate']:.3f} | "
                  f"{mean('navigation_time', True):.2f} | {mean('path_length', True):.2f} | "
                  f"{mean('min_separation'):.3f} | {mean('discomfort_rate'):.3f} | "
                  f"{mean('time_ratio', True):.2f} |")
        print()


if __name__ == "__main__":
    main()
