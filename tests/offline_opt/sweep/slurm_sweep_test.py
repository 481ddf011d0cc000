#!/usr/bin/python3
"""A real one-node Slurm (Debian's munge, slurmctld, slurmd on localhost) in a temp folder:
runs the same sweep spec through `cosmos_sweep run` (local pool) and `cosmos_sweep submit
--wait` (job array + dependent merge), checks that the merged report (timing fields aside),
gaits.jsonl and the header (its creation time aside) are identical, and prints the
throughput of both paths in gaits per CPU-hour.

usage: slurm_sweep_test.py --sweep CMD --spec SPEC --offline-opt EXE [--work DIR] [--keep]
Exit: 0 pass, 1 fail, 77 skipped (slurmctld cannot start here; the reason is printed).
"""
import argparse
import importlib.machinery
import json
import os
import pwd
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

SKIP = 77


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    p = s.getsockname()[1]
    s.close()
    return p


def tail(path, n=8):
    try:
        with open(path, errors="replace") as f:
            return "".join(f.readlines()[-n:])
    except OSError:
        return "(no %s)" % path


class Cluster:
    def __init__(self, root, cpus):
        self.root, self.cpus, self.procs = root, cpus, []
        self.conf = os.path.join(root, "slurm.conf")
        self.env = dict(os.environ, SLURM_CONF=self.conf)

    def start(self):
        """Returns None, or the reason the cluster could not start (the test is skipped)."""
        for tool in ("munged", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo"):
            if not shutil.which(tool, path=os.environ.get("PATH", "") + ":/usr/sbin:/usr/bin"):
                return "%s is not installed (scripts/debian-packages.txt: munge slurmctld slurmd slurm-client)" % tool
        if os.geteuid() != 0:
            return "not root: this one-node cluster runs slurmd as root (SlurmdUser=root)"
        try:
            mu = pwd.getpwnam("munge")
        except KeyError:
            return "no 'munge' user (the munge package creates it)"
        md = os.path.join(self.root, "munge")
        os.makedirs(md, mode=0o700)
        os.chown(md, mu.pw_uid, mu.pw_gid)
        key = os.path.join(md, "munge.key")
        with open(key, "wb") as f:
            f.write(os.urandom(1024))
        os.chown(key, mu.pw_uid, mu.pw_gid)
        os.chmod(key, 0o400)
        self.sock = os.path.join(md, "munge.socket")
        munged = shutil.which("munged", path="/usr/sbin:/usr/bin:" + os.environ.get("PATH", ""))
        self.procs.append(subprocess.Popen(
            [munged, "--foreground", "--force", "--socket=" + self.sock, "--key-file=" + key,
             "--pid-file=" + os.path.join(md, "munged.pid"), "--log-file=" + os.path.join(md, "munged.log"),
             "--seed-file=" + os.path.join(md, "munged.seed")],
            user=mu.pw_uid, group=mu.pw_gid, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT))
        for _ in range(50):
            if os.path.exists(self.sock):
                break
            time.sleep(0.1)
        else:
            raise RuntimeError("munged did not start: " + tail(os.path.join(md, "munged.log")))
        st = os.path.join(self.root, "state")
        sp = os.path.join(self.root, "spool")
        os.makedirs(st)
        os.makedirs(sp)
        self.ctl_log = os.path.join(self.root, "slurmctld.log")
        self.d_log = os.path.join(self.root, "slurmd.log")
        conf = f"""ClusterName=cosmostest
SlurmctldHost=localhost
SlurmctldPort={free_port()}
SlurmdPort={free_port()}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={self.sock}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
StateSaveLocation={st}
SlurmdSpoolDir={sp}
SlurmctldPidFile={self.root}/slurmctld.pid
SlurmdPidFile={self.root}/slurmd.pid
SlurmctldLogFile={self.ctl_log}
SlurmdLogFile={self.d_log}
SlurmctldDebug=info
SlurmdDebug=info
MinJobAge=300
NodeName=localhost NodeAddr=127.0.0.1 CPUs={self.cpus} State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
"""
        with open(self.conf, "w") as f:
            f.write(conf)
        self.procs.append(subprocess.Popen(["slurmctld", "-D", "-i", "-f", self.conf], env=self.env,
                                           stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT))
        t0 = time.time()
        while time.time() - t0 < 20:
            if self.procs[-1].poll() is not None:
                return "slurmctld exited (%d): %s" % (self.procs[-1].returncode, tail(self.ctl_log))
            r = subprocess.run(["sinfo", "-h", "-o", "%T"], env=self.env, capture_output=True, text=True)
            if r.returncode == 0:
                break
            time.sleep(0.5)
        else:
            return "slurmctld did not answer in 20 s: " + tail(self.ctl_log)
        self.procs.append(subprocess.Popen(["slurmd", "-D", "-N", "localhost", "-f", self.conf], env=self.env,
                                           stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT))
        t0 = time.time()
        while time.time() - t0 < 30:
            r = subprocess.run(["sinfo", "-h", "-o", "%T"], env=self.env, capture_output=True, text=True)
            if r.stdout.strip() == "idle":
                return None
            if self.procs[-1].poll() is not None:
                raise RuntimeError("slurmd exited: " + tail(self.d_log))
            time.sleep(0.5)
        raise RuntimeError("the node did not become idle in 30 s: " + tail(self.d_log))

    def stop(self):
        for p in reversed(self.procs):  # slurmd, slurmctld, munged: ours, by pid
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
                try:
                    p.wait(timeout=15)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()


def header_without_time(path):
    with open(path) as f:
        return "".join(l for l in f if not l.startswith("#define RTC_GAITLIB_CREATED_UTC"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sweep", required=True, help="offline_opt/sweep/cosmos_sweep")
    ap.add_argument("--spec", required=True)
    ap.add_argument("--offline-opt", required=True)
    ap.add_argument("--work", help="folder for the cluster and both runs (default: a temp folder)")
    ap.add_argument("--cpus", type=int, default=len(os.sched_getaffinity(0)))
    ap.add_argument("--keep", action="store_true", help="keep the work folder")
    ap.add_argument("--expect-converged", type=int, help="number of gaits that must converge")
    a = ap.parse_args()
    sys.dont_write_bytecode = True
    sw = importlib.machinery.SourceFileLoader("cosmos_sweep", a.sweep).load_module()
    root = a.work or tempfile.mkdtemp(prefix="cosmos_slurm_")
    os.makedirs(root, exist_ok=True)
    os.chmod(root, 0o755)
    cl = Cluster(os.path.join(root, "cluster"), a.cpus)
    ok = False
    try:
        os.makedirs(cl.root)
        why = cl.start()
        if why:
            print("SKIPPED: the one-node Slurm cannot start here: " + why.strip())
            return SKIP
        print("cluster up (%s)" % cl.conf, flush=True)
        py = "/usr/bin/python3"
        t0 = time.time()
        rl = subprocess.run([py, a.sweep, "run", a.spec, "--out", os.path.join(root, "local"),
                             "--offline-opt", a.offline_opt, "--jobs", str(a.cpus)], env=cl.env)
        t_local = time.time() - t0
        t0 = time.time()
        rs = subprocess.run([py, a.sweep, "submit", a.spec, "--out", os.path.join(root, "slurm"),
                             "--offline-opt", a.offline_opt, "--wait", "--interval", "2"], env=cl.env)
        t_slurm = time.time() - t0
        print("local exit %d in %.1f s; slurm exit %d in %.1f s" % (rl.returncode, t_local,
                                                                    rs.returncode, t_slurm))
        fails = []
        if rl.returncode != rs.returncode:
            fails.append("exit codes differ: local %d, slurm %d" % (rl.returncode, rs.returncode))
        reps = []
        for side in ("local", "slurm"):
            with open(os.path.join(root, side, "report.json")) as f:
                reps.append(json.load(f))
        if sw.strip_timing(reps[0]) != sw.strip_timing(reps[1]):
            fails.append("merged reports differ beyond timing fields")
        for name in ("gaits.jsonl",):
            b = [open(os.path.join(root, s, name), "rb").read() for s in ("local", "slurm")]
            if b[0] != b[1]:
                fails.append(name + " differs")
        hl = reps[0].get("header", {}).get("out")
        if hl:
            if header_without_time(os.path.join(root, "local", hl)) != \
                    header_without_time(os.path.join(root, "slurm", hl)):
                fails.append("headers differ beyond RTC_GAITLIB_CREATED_UTC")
        n_ok = reps[0]["converged"]
        if a.expect_converged is not None and n_ok != a.expect_converged:
            fails.append("%d gaits converged, expected %d" % (n_ok, a.expect_converged))
        with open(os.path.join(root, "local", "gaits.jsonl")) as f:
            lines = [json.loads(l) for l in f]
        if len(lines) != n_ok:
            fails.append("gaits.jsonl has %d gaits, report %d converged" % (len(lines), n_ok))
        with open(os.path.join(root, "slurm", "slurm.json")) as f:
            sj = json.load(f)
        with open(os.path.join(root, "slurm", "merge_status.json")) as f:
            ms = json.load(f)
        with open(os.path.join(root, "local", "local_run.json")) as f:
            lr = json.load(f)
        # CPU-hours: the CPUs each path holds for its whole wall time (local: the pool's
        # workers x cpus_per_task; Slurm: the node's CPUs, from submit to the merge's end).
        tp_local = n_ok / (lr["cpus"] * t_local / 3600)
        tp_slurm = n_ok / (a.cpus * t_slurm / 3600)
        print("throughput: local pool %.0f gaits/CPU-h (%d gaits, %d CPUs, %.1f s); one-node "
              "Slurm %.0f gaits/CPU-h (%d CPUs, %.1f s submit to merge; array %s, merge %s)"
              % (tp_local, n_ok, lr["cpus"], t_local, tp_slurm, a.cpus, t_slurm,
                 sj["array_job"], sj["merge_job"]))
        print("gait CPU sum: local %.1f s, slurm %.1f s" % (
            reps[0]["throughput"]["gait_cpu_s_sum"], reps[1]["throughput"]["gait_cpu_s_sum"]))
        if ms["exit_code"] != rs.returncode:
            fails.append("submit --wait returned %d, merge %d" % (rs.returncode, ms["exit_code"]))
        for f_ in fails:
            print("FAIL: " + f_)
        ok = not fails
        if ok:
            print("PASS: local pool and one-node Slurm gave identical results (%d gaits)" % n_ok)
        return 0 if ok else 1
    finally:
        cl.stop()
        if ok and not a.keep and not a.work:
            shutil.rmtree(root, ignore_errors=True)
        elif not ok:
            print("work folder kept: " + root)


if __name__ == "__main__":
    sys.exit(main())
