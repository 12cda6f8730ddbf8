#!/usr/bin/env python3
"""Mean 3D error (mm) of results files: fingertips by each tip's state in the ground truth (seen,
hidden and not in contact, hidden and in contact), all tips, the wrist (theta's translation, the
kinematic pose) and the object's translation. docs/method.md compares perturbed-gt with the depth
tracker with it.
  scripts/tip_error_by_state.py SEQUENCE_FOLDER RESULTS.json [RESULTS.json ...]
A results argument may also be SEQUENCE_FOLDER:RESULTS.json, for a run of another sequence (the
same scenario generated with another sensor-noise seed); the table pools no rows, one per file."""
import json
import math
import sys


def load_truth(folder):
    path = f"{folder}/ground_truth.json"
    return path, {f["index"]: f for f in json.load(open(path))["frames"]}


def translation(pose):
    rows = pose if isinstance(pose[0], list) else [pose[0:4], pose[4:8], pose[8:12]]
    return [rows[0][3], rows[1][3], rows[2][3]]


def mean(values):
    return f"{sum(values) / len(values):.1f}" if values else "-"


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    truths = {}
    names = ["thumb", "index", "middle", "ring", "pinky"]
    states = ["seen", "hidden, no contact", "hidden, in contact"]
    print("| results | " + " | ".join(states) + " | all tips | wrist | object |")
    print("| --- " * (len(states) + 4) + "|")
    for argument in sys.argv[2:]:
        folder, path = argument.split(":", 1) if ":" in argument else (sys.argv[1], argument)
        if folder not in truths:
            truths[folder] = load_truth(folder)
        truth_path, truth = truths[folder]
        errors = {s: [] for s in states + ["all", "wrist", "object"]}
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
            theta = frame.get("theta_kinematic") or frame["theta"]
            errors["wrist"].append(1000.0 * math.dist(theta[:3], g["theta"][:3]))
            errors["object"].append(1000.0 * math.dist(translation(frame["object_pose"]), translation(g["object_pose"])))
        cells = [mean(errors[s]) for s in states + ["all", "wrist", "object"]]
        print(f"| {path} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
