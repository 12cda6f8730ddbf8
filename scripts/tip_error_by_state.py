#!/usr/bin/env python3
"""Mean 3D fingertip error (mm) of results files by each tip's state in the ground truth: seen,
hidden and not in contact, hidden and in contact (the table of docs/method.md, perturbed-gt).
  scripts/tip_error_by_state.py SEQUENCE_FOLDER RESULTS.json [RESULTS.json ...]"""
import json
import math
import sys


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    truth_path = f"{sys.argv[1]}/ground_truth.json"
    truth = {f["index"]: f for f in json.load(open(truth_path))["frames"]}
    names = ["thumb", "index", "middle", "ring", "pinky"]
    states = ["seen", "hidden, no contact", "hidden, in contact"]
    print("| results | " + " | ".join(states) + " | all tips |")
    print("| --- " * (len(states) + 2) + "|")
    for path in sys.argv[2:]:
        errors = {s: [] for s in states + ["all"]}
        for frame in json.load(open(path))["frames"]:
            g = truth.get(frame["index"])
            if g is None:
                sys.exit(f"{path}: frame {frame['index']} is not in {truth_path}")
            touching = {c["finger"]: c["in_contact"] for c in g["contacts"]}
            for t, name in enumerate(names):
                e = 1000.0 * math.dist(frame["tips_m"][t], g["tips_m"][t])
                state = "seen" if g["tips_visible"][t] else ("hidden, in contact" if touching.get(name) else "hidden, no contact")
                errors[state].append(e)
                errors["all"].append(e)
        cells = [f"{sum(v) / len(v):.1f}" if v else "-" for v in (errors[s] for s in states + ["all"])]
        print(f"| {path} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
