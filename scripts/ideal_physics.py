#!/usr/bin/env python3
"""What an ideal Stage II-III would make of a run's fingertip pixel error (docs/benchmarks.md).

    scripts/ideal_physics.py SEQ RESULTS.json [RESULTS.json ...]

SEQ is a generated sequence (its ground_truth.json has the contacts, their normals and the object
poses). For each results file this prints the mean fingertip pixel error over all frames and tips, as
`hoi eval` does, and two ideal variants that change only the tips the physics works on: tips that touch the
object in the ground truth, are hidden from the depth camera, in frames where the results ran the
physics (`physics_active`).
  A: their error along the true contact normal removed (a perfect Stage II, Eqs. 5-11);
  B: A, and each such tip held in the object's frame from the first frame of its contact, its
     tangential error frozen at that frame's and carried with the true object motion (a perfect
     slide prevention, Eqs. 13-14: the ground-truth contacts of the generated scenarios never slide).
Every other tip keeps its error. They are what the paper's two mechanisms would give if each did its
job perfectly with the kinematics it is handed, not bounds: removing one component of an error can
lengthen its projection, and B keeps the first contact's error for good, which is worse than the
kinematics wherever that first error is the larger one. B also assumes contacts that do not slide: in
the generated scenarios they stay put in the object's frame, but for the middle finger of
rotatebottle and handletoy (7 and 11 mm).
"""
import json
import math
import sys


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        sys.exit(f'{path}: {e.strerror} (check the path)')
    except json.JSONDecodeError as e:
        sys.exit(f'{path}: not valid JSON ({e})')


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    folder = argv[1]
    info = load(f'{folder}/sequence.json')
    truth = load(f'{folder}/ground_truth.json')['frames']
    colour = info['color']
    to_colour = info.get('depth_to_color', [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])

    def project(p):  # depth-camera point -> colour pixel
        q = [sum(to_colour[r][c] * p[c] for c in range(3)) + to_colour[r][3] for r in range(3)]
        return (colour['fx'] * q[0] / q[2] + colour['cx'], colour['fy'] * q[1] / q[2] + colour['cy'])

    def dot(a, b):
        return sum(x * y for x, y in zip(a, b))

    by_index = {f['index']: f for f in truth}
    for path in argv[2:]:
        results = load(path)
        if 'frames' not in results:
            sys.exit(f'{path}: has no frames (is it a results.json of hoi run?)')
        total = ideal_a = ideal_b = 0.0
        count = 0
        frozen = [None] * 5  # tangential error in the object's frame, from the contact's first frame
        for frame in results['frames']:
            if not all(key in frame for key in ('index', 'tips_m', 'tips_px')):
                sys.exit(f'{path}: a frame lacks index, tips_m or tips_px (is it a results.json of hoi run?)')
            g = by_index.get(frame['index'])
            if g is None:
                continue
            rotation = [row[:3] for row in g['object_pose'][:3]]
            for k in range(5):
                count += 1
                error_px = math.dist(frame['tips_px'][k], g['tips_px'][k])
                total += error_px
                contact = g['contacts'][k]
                if not (contact['in_contact'] and not g['tips_visible'][k] and frame.get('physics_active', False)):
                    frozen[k] = None
                    ideal_a += error_px
                    ideal_b += error_px
                    continue
                n = contact['normal']
                length = math.sqrt(dot(n, n))
                n = [x / length for x in n]
                e = [a - b for a, b in zip(frame['tips_m'][k], g['tips_m'][k])]
                along = dot(e, n)
                tangential = [x - along * y for x, y in zip(e, n)]
                ideal_a += math.dist(project([t + x for t, x in zip(g['tips_m'][k], tangential)]), g['tips_px'][k])
                if frozen[k] is None:  # R^T e: into the object's frame
                    frozen[k] = [sum(rotation[c][r] * tangential[c] for c in range(3)) for r in range(3)]
                held = [sum(rotation[r][c] * frozen[k][c] for c in range(3)) for r in range(3)]
                along = dot(held, n)
                held = [x - along * y for x, y in zip(held, n)]
                ideal_b += math.dist(project([t + x for t, x in zip(g['tips_m'][k], held)]), g['tips_px'][k])
        if count == 0:
            sys.exit(f'{path}: shares no frame index with {folder}/ground_truth.json')
        print(f'{path}: {results.get("mode", "?")} {total / count:.2f} px; ideal A (no normal error) '
              f'{ideal_a / count:.2f} px; ideal B (A, and no slide) {ideal_b / count:.2f} px')


if __name__ == '__main__':
    main(sys.argv)
