#!/usr/bin/env python3
"""Hostile input through the `leash` command, reader by reader: every file in
tests/datasets/recorded/reproducers/ (copies of ../shared/reproducers/, README.md there) and a few
generated ones (empty, random bytes, a folder, a missing file) must end in exit 2 with a message naming
the file, never "internal error", within a time and memory limit.

The reader is chosen by the file name (the rules in READERS); a reproducer no rule takes fails the test,
so a new one cannot be skipped by accident. An episode's `episode.json` is read when a `kind: follow`
spec with a recorded source is validated; its PCD scans are read only while a run replays the episode
(a failed run, exit 1), so `*.pcd` reproducers are the business of test_recorded_episode
(HANDLED_ELSEWHERE).

Usage: test_reproducers_cli.py LEASH_EXE SOURCE_DIR
"""
import os
import random
import resource
import shutil
import subprocess
import sys
import tempfile
import unittest

LEASH, SRC = sys.argv[1], sys.argv[2]
REPRODUCERS = os.path.join(SRC, "tests", "datasets", "recorded", "reproducers")
SIGMF_DATA = os.path.join(SRC, "datasets", "recorded", "data", "aoa_demo_open_space.sigmf-data")
AOA_SPEC = os.path.join(SRC, "experiments", "specs", "aoa_recorded.yaml")
CROWD_SPEC = os.path.join(SRC, "experiments", "specs", "scenes", "crowd_ethucy.yaml")
FOLLOW_SPEC = os.path.join(SRC, "experiments", "specs", "follow_beacon.yaml")
SEED_EPISODE = os.path.join(SRC, "tests", "fuzz", "episode")  # a valid episode folder (README.md there)
TIME_LIMIT_S = 60  # each command; the sanitizer build is the slow one (a few seconds)
MEMORY_LIMIT_KB = 1536 * 1024  # peak resident set of each command (ASan included)


def bag_command(path, work):
    """A ROS1 bag: import it."""
    return [LEASH, "import-ros1", path, "--out", os.path.join(work, "episode")], path


def sigmf_command(path, work):
    """A SigMF metadata file: beside a copy of the shipped recording's data (same base name), validated
    as the source of the recorded-AoA spec."""
    base = os.path.basename(path)[: -len(".sigmf-meta")] if path.endswith(".sigmf-meta") else "input"
    meta = os.path.join(work, base + ".sigmf-meta")
    if os.path.isdir(path):
        os.mkdir(meta)
    elif os.path.exists(path):
        shutil.copyfile(path, meta)
    os.symlink(SIGMF_DATA, os.path.join(work, base + ".sigmf-data"))
    return [LEASH, "validate", AOA_SPEC, "--set", "source.path=" + meta], meta


def ethucy_command(path, work):
    """An ETH/UCY file: the crowd of the shipped crowd scene, with a window over the whole file."""
    return [LEASH, "validate", CROWD_SPEC, "--set", "scene.people.replay.path=" + path,
            "--set", "scene.people.replay.file.time_window_start_s=0",
            "--set", "scene.people.replay.file.time_window_end_s=-1"], path


def episode_json_command(path, work):
    """An episode's episode.json: in place of that of a copy of the fuzz seed episode, which is validated
    as the recorded source of the follow spec (without an episode.json, the message names the folder)."""
    episode = os.path.join(work, "episode")
    shutil.copytree(SEED_EPISODE, episode)
    meta = os.path.join(episode, "episode.json")
    os.remove(meta)
    if os.path.isdir(path):
        os.mkdir(meta)
    elif os.path.exists(path):
        shutil.copyfile(path, meta)
    else:
        meta = episode
    return [LEASH, "validate", FOLLOW_SPEC, "--set", "source.type=recorded", "--set", "source.path=" + episode], meta


# (file name suffix, what it is, command builder); the first matching suffix wins.
READERS = [
    (".bag", "ROS1 bag", bag_command),
    (".episode.json", "episode", episode_json_command),
    (".sigmf-meta", "SigMF", sigmf_command),
    (".txt", "ETH/UCY", ethucy_command),
]
HANDLED_ELSEWHERE = {
    ".pcd": "test_recorded_episode EpisodeTest.FuzzedPcdFilesAreReadByTheReaderNotPcl",
    ".md": "documentation",
}


def reader_of(name):
    for suffix, what, command in READERS:
        if name.endswith(suffix):
            return what, command
    return None


class HostileInput(unittest.TestCase):
    def run_leash(self, command, named):
        """Runs one command, checks exit 2, a message naming `named`, no internal error, the limits."""
        try:
            r = subprocess.run(command, capture_output=True, timeout=TIME_LIMIT_S)
        except subprocess.TimeoutExpired:
            self.fail("took more than %d s: %s" % (TIME_LIMIT_S, " ".join(command)))
        # ru_maxrss of the children is the largest peak of any command so far; each one is checked
        # right after it ran, so an excess belongs to this one.
        peak_kb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
        self.assertLess(peak_kb, MEMORY_LIMIT_KB, "peak memory %d MB: %s" % (peak_kb // 1024, " ".join(command)))
        stderr = r.stderr.decode("utf-8", errors="replace")
        self.assertNotIn("internal error", stderr, " ".join(command))
        self.assertEqual(r.returncode, 2, "exit %d, stderr: %s" % (r.returncode, stderr))
        self.assertIn("leash: " + named, stderr)

    def test_every_reproducer_is_bad_input(self):
        names = sorted(os.listdir(REPRODUCERS))
        self.assertGreater(len(names), 5)
        walked = 0
        for name in names:
            with self.subTest(reproducer=name), tempfile.TemporaryDirectory() as work:
                if any(name.endswith(s) for s in HANDLED_ELSEWHERE):
                    continue
                found = reader_of(name)
                self.assertIsNotNone(found, "no reader rule for reproducer %s (add one to READERS)" % name)
                command, named = found[1](os.path.join(REPRODUCERS, name), work)
                self.run_leash(command, named)
                walked += 1
        self.assertGreater(walked, 5)

    def test_generated_hostile_files_are_bad_input(self):
        rng = random.Random(7)
        garbage = bytes(rng.randrange(256) for _ in range(4096))
        cases = {"empty": b"", "garbage": garbage, "text": b"#ROSBAG V2.0\n{\"global\": [\n0 1.0 x y\n"}
        for suffix, what, command_of in READERS:
            for label, content in list(cases.items()) + [("folder", None), ("missing", None)]:
                with self.subTest(reader=what, input=label), tempfile.TemporaryDirectory() as work:
                    src = os.path.join(work, "in")
                    os.mkdir(src)
                    path = os.path.join(src, label + suffix)
                    if label == "folder":
                        os.mkdir(path)
                    elif label != "missing":
                        with open(path, "wb") as f:
                            f.write(content)
                    command, named = command_of(path, work)
                    self.run_leash(command, named)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
