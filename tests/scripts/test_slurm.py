#!/usr/bin/env python3
"""scripts/slurm/ on a real single-node Slurm: starts munged, slurmctld and slurmd on localhost with their
own key, configuration, ports, state and logs in a temporary folder (nothing of /etc or /run is used),
submits a small spec as a job array of 4 shards and the dependent merge job with scripts/slurm/submit.sh,
waits for both, and checks that the merged summary equals a single-machine run of the same spec and seeds
(runtime metrics and context aside). Every daemon it started is stopped, by its pid, on success, failure,
SIGTERM or its own deadline (which comes before CTest's timeout).

Exit code: 0 pass, 1 fail, 77 skipped (CTest SKIP_RETURN_CODE) with the reason on stdout, only where the
daemons cannot start: Slurm or munge not installed, not root, or a daemon that does not come up (its log
is printed).

Usage: test_slurm.py LEASH_EXE SOURCE_DIR
"""
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

LEASH, SRC = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
SPEC = os.path.join(SRC, "tests", "experiments", "fixtures", "tiny_aoa.yaml")
RUN_OPTIONS = ["--seeds", "3", "--set", "protocol.duration_s=1", "--set", "protocol.bias_floor_step_deg=0"]
SHARDS = 4
DEADLINE_S = 50  # the whole test; CTest's TIMEOUT is larger, so cleanup always runs
SKIP = 77
DAEMONS = {"munged": "/usr/sbin/munged", "slurmctld": "/usr/sbin/slurmctld", "slurmd": "/usr/sbin/slurmd"}
CLIENTS = ["sbatch", "squeue", "sinfo", "scancel", "scontrol", "munge"]

start = time.monotonic()


class Skip(Exception):
    pass


def remaining():
    return DEADLINE_S - (time.monotonic() - start)


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def tail(path, lines=15):
    try:
        with open(path, errors="replace") as f:
            return "".join(f.readlines()[-lines:])
    except OSError:
        return "(no log)\n"


class Cluster:
    """The daemons of a one-node cluster in `root`; stop() ends the ones it started."""

    def __init__(self, root):
        self.root = root
        self.procs = []  # (name, Popen)
        self.env = dict(os.environ, SLURM_CONF=os.path.join(root, "slurm.conf"))
        self.socket = os.path.join(root, "munge", "munge.socket")

    def start(self):
        munge_dir = os.path.join(self.root, "munge")
        os.makedirs(munge_dir, mode=0o755)
        key = os.path.join(munge_dir, "munge.key")
        with open(key, "wb") as f:
            f.write(os.urandom(1024))
        os.chmod(key, 0o400)
        self.spawn("munged", [DAEMONS["munged"], "--foreground", "--force", "--key-file=" + key,
                              "--socket=" + self.socket, "--pid-file=" + os.path.join(munge_dir, "munged.pid"),
                              "--seed-file=" + os.path.join(munge_dir, "munged.seed"),
                              "--log-file=" + os.path.join(self.root, "munged.log")])
        self.wait_for("munged", lambda: subprocess.run(["munge", "-n", "-S", self.socket], capture_output=True)
                      .returncode == 0, os.path.join(self.root, "munged.stderr"))
        host = socket.gethostname()
        for d in ("state", "spool"):
            os.makedirs(os.path.join(self.root, d))
        conf = {
            "ClusterName": "leashtest",
            "SlurmctldHost": "%s(127.0.0.1)" % host,
            "SlurmctldPort": free_port(),
            "SlurmdPort": free_port(),
            "SlurmUser": "root",
            "SlurmdUser": "root",
            "AuthType": "auth/munge",
            "CredType": "cred/munge",
            "AuthInfo": "socket=" + self.socket,
            "ProctrackType": "proctrack/linuxproc",
            "TaskPlugin": "task/none",
            "SelectType": "select/cons_tres",
            "SelectTypeParameters": "CR_Core",
            "SchedulerType": "sched/builtin",
            "ReturnToService": 2,
            "JobAcctGatherType": "jobacct_gather/none",
            "AccountingStorageType": "accounting_storage/none",
            "MpiDefault": "none",
            "MailProg": "/bin/true",
            "KillWait": 2,
            "InactiveLimit": 0,
            "StateSaveLocation": os.path.join(self.root, "state"),
            "SlurmdSpoolDir": os.path.join(self.root, "spool"),
            "SlurmctldPidFile": os.path.join(self.root, "slurmctld.pid"),
            "SlurmdPidFile": os.path.join(self.root, "slurmd.pid"),
            "SlurmctldLogFile": os.path.join(self.root, "slurmctld.log"),
            "SlurmdLogFile": os.path.join(self.root, "slurmd.log"),
        }
        with open(self.env["SLURM_CONF"], "w") as f:
            for k, v in conf.items():
                f.write("%s=%s\n" % (k, v))
            f.write("NodeName=%s NodeAddr=127.0.0.1 CPUs=2 RealMemory=1000 State=UNKNOWN\n" % host)
            f.write("PartitionName=leash Nodes=ALL Default=YES MaxTime=INFINITE State=UP\n")
        self.spawn("slurmctld", [DAEMONS["slurmctld"], "-D", "-i", "-f", self.env["SLURM_CONF"]])
        self.wait_for("slurmctld", lambda: self.run(["scontrol", "ping"]).returncode == 0,
                      os.path.join(self.root, "slurmctld.log"))
        self.spawn("slurmd", [DAEMONS["slurmd"], "-D", "-f", self.env["SLURM_CONF"]])
        self.wait_for("slurmd", self.node_idle, os.path.join(self.root, "slurmd.log"))

    def run(self, argv, **kw):
        return subprocess.run(argv, capture_output=True, text=True, env=self.env, timeout=max(1, remaining()), **kw)

    def node_idle(self):
        r = self.run(["sinfo", "-h", "-o", "%t"])
        return r.returncode == 0 and r.stdout.strip() in ("idle", "mix", "alloc")

    def spawn(self, name, argv):
        log = open(os.path.join(self.root, name + ".stderr"), "w")
        p = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, env=self.env, start_new_session=True)
        log.close()
        self.procs.append((name, p))

    def wait_for(self, name, ready, log, timeout_s=15):
        until = time.monotonic() + min(timeout_s, remaining())
        proc = dict(self.procs)[name]
        while time.monotonic() < until:
            if proc.poll() is not None:
                break
            if ready():
                return
            time.sleep(0.2)
        why = "exited with code %s" % proc.returncode if proc.poll() is not None else "not ready after %d s" % timeout_s
        raise Skip("%s cannot start (%s); its log:\n%s%s" % (
            name, why, tail(log), tail(os.path.join(self.root, name + ".stderr"))))

    def stop(self):
        if any(name == "slurmctld" and p.poll() is None for name, p in self.procs):
            try:
                self.run(["scancel", "--full", "--user=root"])
                until = time.monotonic() + 5
                while time.monotonic() < until:
                    r = self.run(["squeue", "-h"])
                    if r.returncode != 0 or not r.stdout.strip():
                        break
                    time.sleep(0.2)
            except (subprocess.SubprocessError, OSError):
                pass
        for name, p in reversed(self.procs):
            if p.poll() is None:
                p.terminate()
                try:
                    p.wait(timeout=5)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()
        self.procs = []


def deterministic(summary_path):
    with open(summary_path) as f:
        s = json.load(f)
    del s["context"]
    for c in s["cases"]:
        for name in [n for n in c["metrics"] if s["metrics_info"][n]["runtime"]]:
            del c["metrics"][name]
    return s


def test(cluster, root):
    out = os.path.join(root, "sweep")
    r = cluster.run([os.path.join(SRC, "scripts", "slurm", "submit.sh"), "-l", LEASH, SPEC, out, str(SHARDS),
                     *RUN_OPTIONS], cwd=root)
    assert r.returncode == 0, "submit.sh failed:\n" + r.stdout + r.stderr
    array_id, merge_id = r.stdout.split()
    while True:
        q = cluster.run(["squeue", "-h", "-j", "%s,%s" % (array_id, merge_id), "-o", "%i %T"])
        if q.returncode == 0 and not q.stdout.strip():
            break
        assert remaining() > 5, "jobs not done before the deadline:\n" + q.stdout + tail(
            os.path.join(root, "slurmctld.log"))
        time.sleep(0.3)
    merge_log = os.path.join(out, "slurm-%s-merge.out" % merge_id)
    assert os.path.exists(os.path.join(out, "merged", "summary.json")), "no merged summary; merge job log:\n" + tail(merge_log)
    for k in range(1, SHARDS + 1):
        with open(os.path.join(out, "shard-%d-of-%d" % (k, SHARDS), "summary.json")) as f:
            assert json.load(f)["context"]["shard"] == "%d/%d" % (k, SHARDS)
    with open(merge_log) as f:
        text = f.read()
    assert text == "leash: merged 4 shards, 12 runs, 0 failed; summary: %s/merged/summary.json\n" % out, text
    single = os.path.join(root, "single")
    r = subprocess.run([LEASH, "run", SPEC, "--out", single, "--jobs", "1", "--no-progress", *RUN_OPTIONS],
                       capture_output=True, text=True, timeout=max(1, remaining()))
    assert r.returncode == 0, r.stdout + r.stderr
    merged, expected = deterministic(os.path.join(out, "merged", "summary.json")), \
        deterministic(os.path.join(single, "summary.json"))
    assert merged == expected, "merged summary differs from the single-machine run"
    assert sum(c["seeds"] for c in merged["cases"]) == 12


def main():
    missing = [n for n, p in DAEMONS.items() if not os.access(p, os.X_OK)] + \
        [c for c in CLIENTS if shutil.which(c) is None]
    if missing:
        print("SKIP: Slurm / munge not installed (missing %s; scripts/install_deps.sh installs slurm-wlm and munge)"
              % ", ".join(missing))
        return SKIP
    if os.geteuid() != 0:
        print("SKIP: the single-node Slurm needs root (slurmd runs jobs as their user)")
        return SKIP
    root = tempfile.mkdtemp(prefix="leash_slurm_")
    os.chmod(root, 0o755)
    cluster = Cluster(root)

    def on_signal(signum, frame):
        raise SystemExit("stopped by signal %d" % signum)
    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGALRM, on_signal)
    signal.alarm(DEADLINE_S + 5)
    code = 1
    try:
        cluster.start()
        test(cluster, root)
        print("PASS: %d shards on Slurm merged equal the single-machine run (%.1f s)" % (
            SHARDS, time.monotonic() - start))
        code = 0
    except Skip as e:
        print("SKIP: %s" % e)
        code = SKIP
    except AssertionError as e:
        print("FAIL: %s" % e)
        for log in ("slurmctld.log", "slurmd.log"):
            print("--- %s\n%s" % (log, tail(os.path.join(root, log))))
    finally:
        cluster.stop()
        signal.alarm(0)
        if code == 0:
            shutil.rmtree(root, ignore_errors=True)
        else:
            print("logs kept in %s" % root)
    return code


if __name__ == "__main__":
    sys.exit(main())
