#!/usr/bin/python3
"""zrak_farm.py: zrak's animations and long stills spread over a Dask cluster.

  zrak_farm.py render SCENE --frames all|A:B --out DIR [--size WxH] [--chunk N]
                     [--scheduler tcp://HOST:8786 | --local N]
  zrak_farm.py still SCENE --spp N --slices K -o OUT.exr [--size WxH] [--seed S] [--time T]
                     [--scheduler tcp://HOST:8786 | --local N] [--keep-slices]

Frames are independent, and so are a still's samples (zrak's pixel sums are fixed point and
add in any order): `render` gives each task a run of frames (`zrak bart` for BART's .aff
scenes, `zrak render --frames` for the others), `still` gives each task a slice of the
samples (`zrak render --samples A:B --sums F.zsum`) and adds them with `zrak merge`. Either
way the files are the ones one machine writes, bit for bit.

A shared file system is assumed: every worker runs the zrak binary, reads the scene and
writes its output at the same paths as the driver sees them. A task writes into a private
temporary directory under OUT/.zrak-farm/ and renames its files into place when zrak has
finished, so a file in OUT is always complete. The driver records each output's SHA-256 in a
manifest (OUT/farm-manifest.json); a rerun skips every output the manifest has and the disk
still matches, so an interrupted run resumes and a finished one does nothing. A worker that
dies mid-task loses only that task, which Dask's scheduler gives to another worker (up to
distributed.scheduler.allowed-failures times, 3 by default); a task whose zrak fails is tried
again --retries times. Any Dask cluster works: a scheduler started by hand
(`dask-scheduler`, `dask-worker tcp://HOST:8786 --nthreads 1` per node) given as
--scheduler, or --cluster slurm|pbs (dask-jobqueue) or kubernetes (dask-kubernetes), which
start the workers themselves (README, "Render farm"; those two are not tested here).

Test hook: ZRAK_FARM_TEST_KILL_ONCE=PATH makes the first task to start (whichever worker runs
it) create PATH, start zrak, and after a moment kill zrak and its own worker process (SIGKILL),
as a node that dies mid-frame; every later task sees PATH and runs normally.
"""

import argparse
import csv
import hashlib
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import uuid

MANIFEST = "farm-manifest.json"
TASKS_CSV = "farm-tasks.csv"
WORK = ".zrak-farm"  # under the output directory: attempts/ and tmp/


class FarmError(Exception):
    pass


# --- What runs on a worker (module-level: Dask pickles these functions by value) -----------

def sha256_file(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def run_task(key, command, outputs, work_dir, kill_once=None):
    """Runs `command` (zrak, writing into the placeholder {tmp}, a fresh directory) and
    renames each of `outputs` (names inside {tmp}) to its final path. Returns what it did and
    its times. Every attempt leaves a marker in work_dir/attempts/ (the driver counts them)."""
    started = time.time()
    worker = "?"
    try:
        from distributed import get_worker
        worker = get_worker().name
    except Exception:  # not on a Dask worker (a test calling it directly)
        pass
    attempts = os.path.join(work_dir, "attempts")
    os.makedirs(attempts, exist_ok=True)
    attempt = "%s.%s" % (key, uuid.uuid4().hex[:12])
    open(os.path.join(attempts, attempt), "w").close()
    tmp = os.path.join(work_dir, "tmp", attempt)
    os.makedirs(tmp)
    argv = [a.replace("{tmp}", tmp) for a in command]
    kill_now = False
    if kill_once:
        try:
            os.close(os.open(kill_once, os.O_CREAT | os.O_EXCL | os.O_WRONLY))
            kill_now = True
        except FileExistsError:
            pass
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if kill_now:  # a node dying mid-frame: zrak and the worker process go at once
        time.sleep(0.3)
        proc.kill()
        proc.wait()
        os.kill(os.getpid(), signal.SIGKILL)
    out, err = proc.communicate()
    finished = time.time()
    if proc.returncode != 0:
        shutil.rmtree(tmp, ignore_errors=True)
        last = (err.strip().splitlines() or ["(no message)"])[-1]
        raise RuntimeError("%s: zrak exited with %d: %s" % (key, proc.returncode, last))
    done = []
    for name, final in outputs:
        src = os.path.join(tmp, name)
        if not os.path.isfile(src):
            shutil.rmtree(tmp, ignore_errors=True)
            raise RuntimeError("%s: zrak wrote no %s" % (key, name))
        digest = sha256_file(src)
        os.replace(src, final)  # same file system: the final name appears complete or not at all
        done.append((final, digest, os.path.getsize(final)))
    shutil.rmtree(tmp, ignore_errors=True)
    setup_ms = None
    m = re.search(r"load ([0-9.]+) ms, setup \(.*?\) ([0-9.]+) ms", out)
    if m:
        setup_ms = float(m.group(1)) + float(m.group(2))
    return {"key": key, "worker": worker, "host": socket.gethostname(), "pid": os.getpid(),
            "start": started, "end": finished, "seconds": finished - started, "setup_ms": setup_ms,
            "outputs": done}


# --- The driver ---------------------------------------------------------------------------

def default_zrak():
    here = os.path.dirname(os.path.abspath(__file__))
    built = os.path.join(os.path.dirname(here), "build", "tools", "zrak", "zrak")
    return built if os.path.isfile(built) else (shutil.which("zrak") or built)


def zrak_output(zrak, args):
    r = subprocess.run([zrak] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        raise FarmError((r.stderr.strip() or r.stdout.strip() or "zrak exited with %d" % r.returncode).splitlines()[-1])
    return r.stdout


def parse_frames(spec, count):
    if spec == "all":
        return 0, count - 1
    m = re.fullmatch(r"(\d+)(?::(\d+))?", spec)
    if not m:
        raise FarmError("--frames '%s': expected all, A:B (B included, as zrak's --frames) or N" % spec)
    a = int(m.group(1))
    b = int(m.group(2)) if m.group(2) is not None else a
    if a > b or b >= count:
        raise FarmError("--frames '%s': the scene has frames 0:%d" % (spec, count - 1))
    return a, b


def load_manifest(path, job):
    if not os.path.exists(path):
        return {"job": job, "outputs": {}}
    try:
        with open(path) as f:
            m = json.load(f)
    except (OSError, ValueError) as e:
        raise FarmError("%s: not a readable manifest (%s); remove it to start again" % (path, e))
    if m.get("job") != job:
        raise FarmError("%s was written for another job (%s); give another output or --restart"
                        % (path, json.dumps(m.get("job"), sort_keys=True)))
    return m


def save_manifest(path, manifest):
    tmp = "%s.tmp-%d" % (path, os.getpid())
    with open(tmp, "w") as f:
        json.dump(manifest, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(tmp, path)


def complete(manifest, final):
    entry = manifest["outputs"].get(os.path.basename(final))
    return entry is not None and os.path.isfile(final) and sha256_file(final) == entry["sha256"]


class Progress:
    def __init__(self, total, what):
        self.total, self.what, self.done, self.t0 = total, what, 0, time.time()
        self.tty = sys.stderr.isatty()

    def step(self, n, note=""):
        self.done += n
        elapsed = time.time() - self.t0
        eta = elapsed / self.done * (self.total - self.done) if self.done else 0.0
        width = 30
        filled = int(width * self.done / max(1, self.total))
        line = "[%s%s] %d/%d %s, %.1f s, ETA %.1f s%s" % ("#" * filled, "." * (width - filled), self.done,
                                                         self.total, self.what, elapsed, eta, note)
        sys.stderr.write(("\r" + line + " " * 8) if self.tty else (line + "\n"))
        if self.tty and self.done >= self.total:
            sys.stderr.write("\n")
        sys.stderr.flush()


def open_client(args):
    from distributed import Client, LocalCluster
    if args.scheduler:
        return Client(args.scheduler, timeout="30s"), None
    if args.cluster:  # the batch systems' and Kubernetes' Dask clusters: the same tasks (not tested here)
        try:
            if args.cluster in ("slurm", "pbs"):
                import dask_jobqueue
                kind = dask_jobqueue.SLURMCluster if args.cluster == "slurm" else dask_jobqueue.PBSCluster
                # One worker process of one thread per job: zrak uses every core of its node itself.
                cluster = kind(processes=1, cores=1, memory=args.job_memory, walltime=args.job_walltime,
                               job_extra_directives=args.job_extra or [])
            else:
                try:
                    from dask_kubernetes.operator import KubeCluster  # dask-kubernetes 2022.10 and later
                except ImportError:
                    from dask_kubernetes import KubeCluster
                cluster = KubeCluster(name="zrak-farm", image=args.image, n_workers=0)
        except ImportError as e:
            raise FarmError("--cluster %s needs %s (%s)" % (
                args.cluster, "dask-jobqueue" if args.cluster != "kubernetes" else "dask-kubernetes", e))
        cluster.scale(args.workers)
        client = Client(cluster)
        client.wait_for_workers(1, timeout=args.wait)
        return client, cluster
    # Forked from the driver, which has imported everything they need: 1 s to start two workers
    # on this project's loaded 2-core machines, where Dask's default (spawn: a fresh Python
    # importing Dask again) took 7 s. The nanny forks a worker that died again the same way.
    import dask
    dask.config.set({"distributed.worker.multiprocessing-method": "fork"})
    cluster = LocalCluster(n_workers=args.local, threads_per_worker=1, processes=True, host="127.0.0.1",
                           scheduler_port=0, dashboard_address=None, silence_logs=40)
    return Client(cluster), cluster


def run_tasks(args, tasks, manifest, manifest_path, work_dir, what, units):
    """tasks: [(key, command, [(name in tmp, final path)], units)]. Submits them, records
    each finished one in the manifest, and returns the results (None where a task failed)."""
    from distributed import as_completed
    kill_once = os.environ.get("ZRAK_FARM_TEST_KILL_ONCE") or None
    if kill_once:
        kill_once = os.path.abspath(kill_once)
    client, cluster = open_client(args)
    results, failures = [], []
    try:
        workers = len(client.scheduler_info()["workers"])
        print("zrak_farm: %d task%s (%d %s) on %d worker%s (%s)" % (
            len(tasks), "" if len(tasks) == 1 else "s", units, what, workers, "" if workers == 1 else "s",
            args.scheduler or (args.cluster and args.cluster + " cluster") or "local cluster on 127.0.0.1"), flush=True)
        t0 = time.time()
        futures = {}
        for key, command, outputs, n in tasks:
            f = client.submit(run_task, key, command, outputs, work_dir, kill_once, key=key, pure=False,
                              retries=args.retries)
            futures[f] = n
        bar = Progress(units, what)
        for f in as_completed(list(futures)):
            try:
                r = f.result()
            except Exception as e:  # zrak failed (after the retries) or the task's workers kept dying
                failures.append(str(e).splitlines()[0] if str(e) else type(e).__name__)
                bar.step(futures[f], "  FAILED: " + failures[-1])
                continue
            for final, digest, size in r["outputs"]:
                manifest["outputs"][os.path.basename(final)] = {"sha256": digest, "bytes": size,
                                                                "worker": r["worker"], "host": r["host"]}
            save_manifest(manifest_path, manifest)
            results.append(r)
            bar.step(futures[f], "  (%s: %s)" % (r["key"], r["worker"]))
        wall = time.time() - t0
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    if failures:
        raise FarmError("%d of %d tasks failed; the first: %s" % (len(failures), len(tasks), failures[0]))
    return results, wall


def report(results, wall, work_dir, out_dir, what):
    """The table of work per worker, the retries, the speed-up over one worker; the CSV."""
    attempts = {}
    adir = os.path.join(work_dir, "attempts")
    for name in (os.listdir(adir) if os.path.isdir(adir) else []):
        key = name.rsplit(".", 1)[0]
        attempts[key] = attempts.get(key, 0) + 1
    per = {}
    for r in results:
        w = per.setdefault(r["worker"], {"tasks": 0, "units": 0, "seconds": 0.0, "host": r["host"]})
        w["tasks"] += 1
        w["units"] += len(r["outputs"])
        w["seconds"] += r["seconds"]
    busy = sum(r["seconds"] for r in results)
    print("%-12s %-16s %7s %7s %9s" % ("worker", "host", "tasks", what, "busy s"))
    for name in sorted(per, key=str):
        w = per[name]
        print("%-12s %-16s %7d %7d %9.2f" % (name, w["host"][:16], w["tasks"], w["units"], w["seconds"]))
    retried = sorted(k for k, n in attempts.items() if n > 1)
    if retried:
        print("retried (a worker died or zrak failed): %s" % ", ".join(
            "%s ×%d" % (k, attempts[k]) for k in retried))
    if wall > 0 and results:
        # One worker would have run the same tasks one after the other: their summed time. That
        # holds where workers share no cores; workers on one machine slow each other's tasks
        # down, and the figure then overstates the gain (README, "Render farm": measured).
        print("wall %.2f s; the tasks' work %.2f s: speed-up over one worker %.2f× on %d worker%s "
              "(where the workers share no cores)" % (wall, busy, busy / wall, len(per), "" if len(per) == 1 else "s"))
    with open(os.path.join(out_dir, TASKS_CSV), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["task", "worker", "host", "pid", "start", "end", "seconds", "setup_ms", "outputs", "attempts"])
        for r in sorted(results, key=lambda r: r["start"]):
            w.writerow([r["key"], r["worker"], r["host"], r["pid"], "%.3f" % r["start"], "%.3f" % r["end"],
                        "%.3f" % r["seconds"], "" if r["setup_ms"] is None else "%.1f" % r["setup_ms"],
                        len(r["outputs"]), attempts.get(r["key"], 1)])


def prepare_work_dir(out_dir):
    work_dir = os.path.join(out_dir, WORK)
    shutil.rmtree(work_dir, ignore_errors=True)  # an earlier run's attempts and leftovers
    os.makedirs(os.path.join(work_dir, "tmp"))
    return work_dir


def cmd_render(args):
    zrak = os.path.abspath(args.zrak)
    scene = os.path.abspath(args.scene)
    out_dir = os.path.abspath(args.out)
    try:
        info = zrak_output(zrak, ["frames", scene])
    except FarmError as e:
        if "nothing in it moves" in str(e):
            raise FarmError("%s; for one image in slices of samples: zrak_farm.py still" % e)
        raise
    m = re.match(r"(\d+) frames", info)
    if not m:
        raise FarmError("zrak frames %s: unexpected answer '%s'" % (scene, info.strip()))
    first, last = parse_frames(args.frames, int(m.group(1)))
    bart = scene.lower().endswith(".aff")
    extra = (["--size", args.size] if args.size else []) + (["--device", args.device] if args.device else [])
    job = {"mode": "render", "scene": scene, "size": args.size, "verb": "bart" if bart else "render"}
    os.makedirs(out_dir, exist_ok=True)
    manifest_path = os.path.join(out_dir, MANIFEST)
    if args.restart and os.path.exists(manifest_path):
        os.remove(manifest_path)
    manifest = load_manifest(manifest_path, job)
    name = lambda f: "frame_%04d.png" % f
    todo = [f for f in range(first, last + 1) if not complete(manifest, os.path.join(out_dir, name(f)))]
    frames = last - first + 1
    if not todo:
        print("zrak_farm: all %d frames (%d:%d) are complete in %s (%s): nothing to do"
              % (frames, first, last, out_dir, MANIFEST))
        return 0
    if len(todo) < frames:
        print("zrak_farm: %d of %d frames already complete (%s), %d to render" % (frames - len(todo), frames,
                                                                              MANIFEST, len(todo)))
    # Runs of consecutive frames, at most --chunk long: a task loads the scene once for its run.
    runs, start = [], None
    for i, f in enumerate(todo):
        if start is None:
            start = f
        end_here = i + 1 == len(todo) or todo[i + 1] != f + 1 or f - start + 1 == args.chunk
        if end_here:
            runs.append((start, f))
            start = None
    work_dir = prepare_work_dir(out_dir)
    tasks = []
    for a, b in runs:
        span = "%d:%d" % (a, b)
        if bart:
            command = [zrak, "bart", scene, "--frames", span, "--out", "{tmp}"] + extra
        else:
            command = [zrak, "render", scene, "--frames", span, "-o", os.path.join("{tmp}", "frame_%04d.png")] + extra
        outputs = [(name(f), os.path.join(out_dir, name(f))) for f in range(a, b + 1)]
        tasks.append(("frames-%04d-%04d" % (a, b), command, outputs, b - a + 1))
    results, wall = run_tasks(args, tasks, manifest, manifest_path, work_dir, "frames", len(todo))
    report(results, wall, work_dir, out_dir, "frames")
    shutil.rmtree(work_dir, ignore_errors=True)
    return 0


def cmd_still(args):
    zrak = os.path.abspath(args.zrak)
    scene = os.path.abspath(args.scene)
    out = os.path.abspath(args.o)
    if args.slices < 1 or args.slices > args.spp:
        raise FarmError("--slices %d: expected 1 … --spp (%d)" % (args.slices, args.spp))
    out_dir = out + ".farm"  # the slices and the manifest, beside the image
    extra = (["--size", args.size] if args.size else []) + (["--seed", str(args.seed)] if args.seed is not None else []) \
        + (["--time", args.time] if args.time is not None else []) + (["--device", args.device] if args.device else [])
    job = {"mode": "still", "scene": scene, "spp": args.spp, "slices": args.slices, "size": args.size,
           "seed": args.seed, "time": args.time, "out": os.path.basename(out)}
    os.makedirs(out_dir, exist_ok=True)
    manifest_path = os.path.join(out_dir, MANIFEST)
    if args.restart and os.path.exists(manifest_path):
        os.remove(manifest_path)
    manifest = load_manifest(manifest_path, job)
    image = manifest.get("image")
    if image and os.path.isfile(out) and sha256_file(out) == image["sha256"]:
        print("zrak_farm: %s is complete (%s): nothing to do" % (out, os.path.join(out_dir, MANIFEST)))
        return 0
    bounds = [i * args.spp // args.slices for i in range(args.slices + 1)]
    slices = [(bounds[i], bounds[i + 1]) for i in range(args.slices)]
    name = lambda a, b: "slice_%06d_%06d.zsum" % (a, b)
    todo = [(a, b) for a, b in slices if not complete(manifest, os.path.join(out_dir, name(a, b)))]
    work_dir = prepare_work_dir(out_dir)
    results, wall = [], 0.0
    if todo:
        if len(todo) < len(slices):
            print("zrak_farm: %d of %d slices already complete, %d to render" % (len(slices) - len(todo),
                                                                              len(slices), len(todo)))
        tasks = []
        for a, b in todo:
            command = [zrak, "render", scene, "--spp", str(args.spp), "--samples", "%d:%d" % (a, b),
                       "--sums", os.path.join("{tmp}", name(a, b))] + extra
            tasks.append(("samples-%d-%d" % (a, b), command, [(name(a, b), os.path.join(out_dir, name(a, b)))], 1))
        results, wall = run_tasks(args, tasks, manifest, manifest_path, work_dir, "slices", len(todo))
    parts = [os.path.join(out_dir, name(a, b)) for a, b in slices]
    sys.stdout.write(zrak_output(zrak, ["merge"] + parts + ["-o", out]))
    manifest["image"] = {"sha256": sha256_file(out), "bytes": os.path.getsize(out)}
    if not args.keep_slices:  # the image is what was asked for; the slices can be big (24 bytes a pixel)
        for p in parts:
            os.remove(p)
            manifest["outputs"].pop(os.path.basename(p), None)
    save_manifest(manifest_path, manifest)
    if results:
        report(results, wall, work_dir, out_dir, "slices")
    shutil.rmtree(work_dir, ignore_errors=True)
    return 0


def main(argv):
    p = argparse.ArgumentParser(prog="zrak_farm.py", description=__doc__.split("\n\n")[1],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="mode", required=True)

    def common(q):
        where = q.add_mutually_exclusive_group()
        where.add_argument("--scheduler", help="a Dask scheduler's address, tcp://HOST:8786")
        where.add_argument("--local", type=int, metavar="N", default=None,
                           help="start a local cluster of N worker processes on 127.0.0.1 (default: one per core)")
        where.add_argument("--cluster", choices=["slurm", "pbs", "kubernetes"],
                           help="start --workers workers as Slurm or PBS jobs (dask-jobqueue) or Kubernetes pods "
                                "(dask-kubernetes, --image); untested here")
        q.add_argument("--workers", type=int, default=4, help="with --cluster: how many workers (default 4)")
        q.add_argument("--job-memory", default="16GB", help="with --cluster slurm|pbs: memory per job")
        q.add_argument("--job-walltime", default="04:00:00", help="with --cluster slurm|pbs: wall time per job")
        q.add_argument("--job-extra", action="append", help="with --cluster slurm|pbs: a scheduler directive "
                                                            "(e.g. --job-extra=--partition=gpu), repeatable")
        q.add_argument("--image", help="with --cluster kubernetes: a container image with zrak and Dask")
        q.add_argument("--wait", type=float, default=600, help="with --cluster: seconds to wait for a first worker")
        q.add_argument("--zrak", default=default_zrak(), help="the zrak binary, at a path every worker sees")
        q.add_argument("--size", help="image size WxH (default: the scene's)")
        q.add_argument("--device", help="zrak's --device on every worker")
        q.add_argument("--retries", type=int, default=1, help="tries again a task whose zrak failed (default 1)")
        q.add_argument("--restart", action="store_true", help="forget the manifest: render everything again")

    r = sub.add_parser("render", help="frames of an animated scene into DIR/frame_NNNN.png")
    r.add_argument("scene")
    r.add_argument("--frames", default="all", help="all, A:B (B included) or N")
    r.add_argument("--out", required=True, help="the directory of the frames (and of the manifest)")
    r.add_argument("--chunk", type=int, default=1, help="consecutive frames per task (default 1)")
    common(r)
    s = sub.add_parser("still", help="one image, its samples in slices merged exactly")
    s.add_argument("scene")
    s.add_argument("--spp", type=int, required=True, help="samples per pixel of the whole image")
    s.add_argument("--slices", type=int, required=True, help="tasks, each a slice of the samples")
    s.add_argument("-o", required=True, metavar="OUT", help="the image (.exr, .pfm, .png, …)")
    s.add_argument("--seed", type=int)
    s.add_argument("--time", help="the animation's time in seconds (AFF scenes, characters)")
    s.add_argument("--keep-slices", action="store_true", help="keep the .zsum slices in OUT.farm/")
    common(s)
    args = p.parse_args(argv)
    if args.cluster == "kubernetes" and not args.image:
        p.error("--cluster kubernetes needs --image (a container image with zrak, Python and Dask)")
    if args.local is None and not args.scheduler and not args.cluster:
        args.local = os.cpu_count() or 1
    if args.local is not None and args.local < 1:
        p.error("--local N: N must be at least 1")
    if getattr(args, "chunk", 1) < 1:
        p.error("--chunk N: N must be at least 1")
    import importlib.util
    if importlib.util.find_spec("distributed") is None:  # imported only when there are tasks (seconds)
        print("zrak_farm.py: error: Dask's distributed is not installed for %s (Debian: python3-distributed, "
              "tools/install-deps.sh; it runs under /usr/bin/python3)" % sys.executable, file=sys.stderr)
        return 1
    try:
        return cmd_render(args) if args.mode == "render" else cmd_still(args)
    except FarmError as e:
        print("zrak_farm.py: error: %s" % e, file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
