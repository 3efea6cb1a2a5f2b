#!/usr/bin/env python3
"""What an independent expression classifier reads in played FAP streams.

Each stream is played with `fapkit play` (512x512, the full head; extra play options after
`--`, e.g. `-- --face target/fitted.json` or `-- --model candide3.wfm`), and face-api's
classifier (face-judge.cjs: trained on photographs of real faces, not used by fapkit) is
run on the apex frames: those at >= 80 % of the stream's largest expression-FAP magnitude
(FAPs 3-22, 31-47 and 51-68, what deforms the face; head rotation 48-50 and the eyeballs'
turns, thrusts and pupils 23-30 left out: angles and dilations in other units), as
apex_frames() in player/include/fapkit/player/face_judge.h. Prints, per stream, the class with the
highest mean probability over the apex frames, the expected class's mean probability when
the stream's name says which it is (anger.fap -> angry), and how many apex frames had a
face found.

  scripts/judge/expression-verdict.py OUT_DIR STREAM.fap... [-- PLAY_OPTIONS...]

Exit 0; 2 on bad usage; 3 when face-api is not installed (scripts/install-deps.sh).
"""
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
FAPKIT = os.environ.get("FAPKIT", os.path.join(ROOT, "build", "release", "cli", "fapkit"))
JUDGE = os.path.join(HERE, "face-judge.cjs")
EXPECTED = {"anger": "angry", "disgust": "disgusted", "fear": "fearful", "joy": "happy",
            "sadness": "sad", "surprise": "surprised"}


def magnitudes(fap_path, csv_path):
    """Per frame, the largest |value| of an expression FAP, read by fapkit itself (convert
    to CSV: frame, 4 viseme and 6 expression fields, then FAPs 3..68 by name)."""
    conv = subprocess.run([FAPKIT, "convert", fap_path, csv_path], capture_output=True, text=True)
    if conv.returncode != 0:
        raise SystemExit(conv.stdout + conv.stderr)
    rows = [l.split(",") for l in open(csv_path).read().splitlines() if l and not l.startswith("#")]
    header = rows[0]
    first = header.index("open_jaw")  # FAP 3
    cols = [c for c in range(first, len(header))
            if 3 <= c - first + 3 <= 22 or 31 <= c - first + 3 <= 47 or 51 <= c - first + 3 <= 68]
    return [max([abs(float(r[c])) for c in cols if c < len(r) and r[c] not in ("", "nan")],
                default=0.0) for r in rows[1:]]


def expected_class(stem):
    for name, cls in EXPECTED.items():
        if name in stem.lower():
            return cls
    return None


def main(argv):
    play_options = []
    if "--" in argv:
        play_options = argv[argv.index("--") + 1:]
        argv = argv[:argv.index("--")]
    if len(argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    out_dir, streams = argv[0], argv[1:]
    os.makedirs(out_dir, exist_ok=True)
    seen = set()
    for fap in streams:
        stem = os.path.splitext(os.path.basename(fap))[0]
        name = stem
        while name in seen:  # two joy.fap from different folders
            name += "+"
        seen.add(name)
        frames_dir = os.path.join(out_dir, name)
        play = subprocess.run([FAPKIT, "play", "--fap", fap, "--size", "512x512", "-o", frames_dir]
                              + play_options, capture_output=True, text=True)
        if play.returncode != 0:
            print(play.stdout + play.stderr, file=sys.stderr)
            return play.returncode
        m = magnitudes(fap, os.path.join(out_dir, name + ".csv"))
        top = max(m, default=0)
        frames = sorted(f for f in os.listdir(frames_dir) if f.endswith(".png"))
        apex = [os.path.join(frames_dir, frames[i]) for i, v in enumerate(m)
                if top > 0 and v >= 0.8 * top and i < len(frames)]
        judged = subprocess.run(["node", JUDGE] + apex, capture_output=True, text=True)
        if judged.returncode == 3:
            print(judged.stderr, file=sys.stderr)
            return 3
        results = [json.loads(l) for l in judged.stdout.splitlines() if l.strip()]
        found = [r for r in results if r["found"]]
        mean = {}
        for r in found:
            for cls, p in r["expressions"].items():
                mean[cls] = mean.get(cls, 0) + p / len(found)
        best = max(mean, key=mean.get) if mean else "no face"
        want = expected_class(stem)
        verdict = ""
        if want:
            verdict = f"  {want} {mean.get(want, 0):.2f} {'yes' if best == want else 'NO'}"
        print(f"{name:16s} {best} {mean.get(best, 0):.2f}{verdict}  "
              f"(face in {len(found)} of {len(apex)} apex frames)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
