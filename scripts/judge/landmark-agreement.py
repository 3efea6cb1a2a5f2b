#!/usr/bin/python3
"""How well a fapkit track of a real video lies on the face, judged by a detector fapkit
does not use (face-api, through face-judge.cjs), beside dlib's own per-frame landmarks
(`fapkit landmarks`) judged the same way.

    scripts/judge/landmark-agreement.py --video V.mp4 --track T.json [--dlib L.json]
                                        [--every 5] [--jitter-frames 150] [--json out.json]
                                        [--cache faceapi.json]

Compared points: eye corners (3.12, 3.8, 3.11, 3.7), mouth corners (8.4, 8.3), nose tip
and base (9.3, 9.15); per frame the mean distance over the reference's inter-ocular
distance (outer eye corners). Printed per source: the median, the share of frames above
0.10, the median per 600-frame block and the worst block over the first, and the jitter:
over the first --jitter-frames frames (every frame), the median error of the frame-to-frame
motion against the reference's, over the inter-ocular distance.

Needs Debian's python3-opencv and numpy, and the npm packages scripts/install-deps.sh puts
in build/node.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import cv2
import numpy as np

# FDP point -> the iBUG indices whose mean it is (face/include/fapkit/face/landmark_track.h).
POINTS = {"3.12": [36], "3.8": [39], "3.11": [42], "3.7": [45], "8.4": [48], "8.3": [54],
          "9.3": [30], "9.15": [33]}
JUDGE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "face-judge.cjs")


def fdp_from_68(points):
    return np.array([np.mean([points[i] for i in idx], axis=0) for idx in POINTS.values()])


def iod(points):
    return float(np.linalg.norm(np.array(points[36]) - np.array(points[45])))


def read_track(path):
    with open(path) as f:
        t = json.load(f)
    out = []
    for k, fr in enumerate(t["frames"]):
        fdp = fr.get("fdp")
        if fdp is None:
            sys.exit(f"{path}: frame {k} has no \"fdp\" positions")
        out.append(np.array([fdp[name] for name in POINTS]))
    return out


def read_dlib(path):
    with open(path) as f:
        d = json.load(f)
    out = {}
    for fr in d if isinstance(d, list) else d["frames"]:
        out[int(fr["frame"])] = fdp_from_68(fr["points"])
    return out


def judge(video, frames, cache=None):
    """face-api's 68 points on the given frame numbers: {frame: (points, iod)}. With a
    cache file, the frames it holds are read from it and the others added to it."""
    known = {}
    if cache and os.path.exists(cache):
        with open(cache) as f:
            known = {int(k): (np.array(v[0]), v[1]) if v else None for k, v in json.load(f).items()}
    todo = [k for k in frames if k not in known]
    if todo:
        known.update(judge_frames(video, todo))
        if cache:
            with open(cache, "w") as f:
                json.dump({k: [v[0].tolist(), v[1]] if v else None for k, v in known.items()}, f)
    return {k: known[k] for k in frames if known.get(k) is not None}


def judge_frames(video, frames):
    """face-api on the frames: {frame: (points, iod) or None where it found no face}."""
    cap = cv2.VideoCapture(video)
    wanted = set(frames)
    with tempfile.TemporaryDirectory() as tmp:
        files = {}
        k = 0
        while wanted:
            ok, img = cap.read()
            if not ok:
                break
            if k in wanted:
                files[k] = os.path.join(tmp, f"frame_{k:06d}.png")
                cv2.imwrite(files[k], img)
                wanted.discard(k)
            k += 1
        out = {}
        order = sorted(files)
        for start in range(0, len(order), 200):
            batch = order[start:start + 200]
            res = subprocess.run(["node", JUDGE] + [files[k] for k in batch], capture_output=True,
                                 text=True, check=True)
            for k, line in zip(batch, res.stdout.splitlines()):
                r = json.loads(line)
                out[k] = (fdp_from_68(r["landmarks"]), iod(r["landmarks"])) if r["found"] else None
        return out


def summary(errors, frames, block=600):
    e = np.array(errors)
    blocks = {}
    for f, v in zip(frames, errors):
        blocks.setdefault(f // block, []).append(v)
    medians = [float(np.median(blocks[b])) for b in sorted(blocks)]
    return {"median": float(np.median(e)), "above_010": float(np.mean(e > 0.10)),
            "blocks": medians, "worst_block_over_first": max(medians) / medians[0]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--video", required=True)
    ap.add_argument("--track", required=True)
    ap.add_argument("--dlib")
    ap.add_argument("--every", type=int, default=5)
    ap.add_argument("--jitter-frames", type=int, default=150)
    ap.add_argument("--json")
    ap.add_argument("--cache", help="face-api's points per frame, kept between runs (JSON)")
    a = ap.parse_args()
    track = read_track(a.track)
    dlib = read_dlib(a.dlib) if a.dlib else {}
    n = len(track)
    frames = sorted(set(range(0, n, a.every)) | set(range(min(a.jitter_frames, n))))
    ref = judge(a.video, frames, a.cache)
    report = {"frames_judged": len(frames), "reference_found": len(ref)}
    sources = {"fapkit": {k: track[k] for k in range(n)}}
    if dlib:
        sources["dlib"] = dlib
    for name, pts in sources.items():
        fs = [k for k in range(0, n, a.every) if k in ref and k in pts]
        errors = [float(np.mean(np.linalg.norm(pts[k] - ref[k][0], axis=1))) / ref[k][1] for k in fs]
        s = summary(errors, fs)
        jit = [k for k in range(1, min(a.jitter_frames, n)) if all(j in ref and j in pts for j in (k, k - 1))]
        motion = [float(np.median(np.linalg.norm((pts[k] - pts[k - 1]) - (ref[k][0] - ref[k - 1][0]),
                                                 axis=1))) / ref[k][1] for k in jit]
        s["jitter"] = float(np.median(motion)) if motion else None
        s["frames"] = len(fs)
        report[name] = s
        print(f"{name:7s} median {s['median']:.4f}  above 0.10 {100 * s['above_010']:.1f} %  "
              f"worst block / first {s['worst_block_over_first']:.2f}  jitter {s['jitter']:.4f}  "
              f"({len(fs)} frames; blocks {' '.join(f'{b:.3f}' for b in s['blocks'])})")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(report, f, indent=1)


if __name__ == "__main__":
    main()
