#!/usr/bin/env python3
"""SHA-256 of the whole recorded episode of every shipped scene, to show that a change to the simulator
leaves every output bit unchanged (LiDAR scans, depth images, detections, AoA IQ, odometry, truth).

For each spec in experiments/specs/scenes/*.yaml it runs `leash record SPEC --out TMP` (every case, the
spec's first seed, no picture) and hashes each case's episode folder: every file's relative path, size
and bytes, in sorted order. One hash per part (lidar/, depth/, detections.jsonl, aoa.*, odometry.csv,
truth*, the rest) tells which output changed.

Usage:
  tests/datasets/sim/episode_hashes.py --leash build/bin/leash --write hashes.json   # before the change
  tests/datasets/sim/episode_hashes.py --leash build/bin/leash --check hashes.json   # after: exit 1 if any differs
In a git worktree whose ../shared is not the shared folder (crowd_ethucy reads
../shared/datasets/ethucy/ relative to the repository), add --shared /path/to/shared: the specs are then
recorded from a copy of the scenes folder placed so that that path resolves to it.
Exit codes: 0 all equal (or written), 1 a hash differs or a recording failed, 2 bad arguments.
"""

import argparse
import hashlib
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

REPO = pathlib.Path(__file__).resolve().parents[3]


def part_of(rel):
    """Which output a file of an episode folder belongs to (for telling what changed)."""
    head = rel.split("/", 1)[0]
    if head in ("lidar", "lidar.csv"):
        return "lidar"
    if head in ("depth", "depth.csv"):
        return "depth"
    if head.startswith("detections"):
        return "detections"
    if head.startswith("aoa"):
        return "aoa"
    if head.startswith("odometry"):
        return "odometry"
    if head.startswith("truth"):
        return "truth"
    return "other"


TEXT_SUFFIXES = (".json", ".jsonl", ".csv", ".sigmf-meta")


def hash_episode(folder, roots):
    """{"all": sha, "<part>": sha, ...} of one episode folder. In its text files each of `roots` (folders
    whose paths the episode may name, e.g. a replay file's) reads as "<root>", so the hash does not depend
    on where the repository or the temporary folder is."""
    files = sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file())
    total = hashlib.sha256()
    parts = {}
    for rel in files:
        if rel == "scene.png":  # the picture is matplotlib's, not a simulator output
            continue
        data = (folder / rel).read_bytes()
        if rel.endswith(TEXT_SUFFIXES):
            for root in roots:
                data = data.replace(str(root).encode(), b"<root>")
        header = f"{rel}\0{len(data)}\0".encode()
        for h in (total, parts.setdefault(part_of(rel), hashlib.sha256())):
            h.update(header)
            h.update(data)
    out = {"all": total.hexdigest()}
    out.update({k: v.hexdigest() for k, v in sorted(parts.items())})
    return out


def record_scene(leash, spec, tmp):
    """Hashes of every case of one scene spec: {case: {...}}; raises RuntimeError if recording fails."""
    out_dir = pathlib.Path(tmp) / spec.stem
    cmd = [str(leash), "record", str(spec), "--out", str(out_dir), "--set", "output.picture=false"]
    proc = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited {proc.returncode}: {proc.stderr.strip()}")
    result = {}
    roots = sorted({str(pathlib.Path(tmp)), str(REPO)}, key=len, reverse=True)
    for case in sorted(p for p in out_dir.iterdir() if p.is_dir()):
        result[case.name] = hash_episode(case, roots)
    shutil.rmtree(out_dir)
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--leash", default=str(REPO / "build" / "bin" / "leash"), help="the leash executable")
    ap.add_argument("--scenes", default=str(REPO / "experiments" / "specs" / "scenes"),
                    help="folder of scene specs (every *.yaml in it)")
    ap.add_argument("--shared", help="the shared folder the specs' ../../../../shared paths should reach")
    group = ap.add_mutually_exclusive_group(required=True)
    group.add_argument("--write", help="write the hashes to this JSON file")
    group.add_argument("--check", help="compare with the hashes in this JSON file")
    args = ap.parse_args()
    if not os.access(args.leash, os.X_OK):
        print(f"episode_hashes: --leash {args.leash}: not an executable file", file=sys.stderr)
        return 2
    specs = sorted(pathlib.Path(args.scenes).glob("*.yaml"))
    if not specs:
        print(f"episode_hashes: --scenes {args.scenes}: no *.yaml files", file=sys.stderr)
        return 2
    expected = None
    if args.check:
        try:
            expected = json.loads(pathlib.Path(args.check).read_text())
        except (OSError, ValueError) as e:
            print(f"episode_hashes: --check {args.check}: {e}", file=sys.stderr)
            return 2
    if args.shared and not pathlib.Path(args.shared, "datasets").is_dir():
        print(f"episode_hashes: --shared {args.shared}: no datasets/ folder in it", file=sys.stderr)
        return 2
    hashes = {}
    failed = False
    with tempfile.TemporaryDirectory(prefix="leash_episode_hashes_") as tmp:
        if args.shared:
            # <tmp>/repo/experiments/specs/scenes/../../../../shared is <tmp>/shared.
            scenes = pathlib.Path(tmp, "repo", "experiments", "specs", "scenes")
            scenes.mkdir(parents=True)
            for spec in specs:
                shutil.copy(spec, scenes / spec.name)
            os.symlink(os.path.abspath(args.shared), pathlib.Path(tmp, "shared"))
            specs = sorted(scenes.glob("*.yaml"))
        for spec in specs:
            try:
                scene = record_scene(args.leash, spec, tmp)
            except RuntimeError as e:
                print(f"{spec.stem}: FAILED: {e}")
                failed = True
                continue
            hashes[spec.stem] = scene
            for case, h in scene.items():
                status = ""
                if expected is not None:
                    want = expected.get(spec.stem, {}).get(case)
                    if want is None:
                        status = "  (not in the reference)"
                        failed = True
                    elif want != h:
                        differing = sorted(k for k in set(want) | set(h) if want.get(k) != h.get(k) and k != "all")
                        status = "  DIFFERS: " + ", ".join(differing)
                        failed = True
                    else:
                        status = "  same"
                print(f"{spec.stem}/{case}: {h['all']}{status}", flush=True)
    if expected is not None:
        for scene, cases in expected.items():
            for case in cases:
                if case not in hashes.get(scene, {}):
                    print(f"{scene}/{case}: in the reference but not recorded")
                    failed = True
    if args.write:
        pathlib.Path(args.write).write_text(json.dumps(hashes, indent=1, sort_keys=True) + "\n")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
