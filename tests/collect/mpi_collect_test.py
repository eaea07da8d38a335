"""`socnav collect` across MPI ranks (ctest runs it when CMake found MPI, mpiexec and h5py).

  - `mpiexec -np 2` x 1 worker thread writes the data set that 1 process x 2 threads
    writes: every group, dataset (dtype, shape, bytes) and attribute equal. Nothing is
    excluded: the writer stores no durations or thread and rank counts, and both runs
    read the same config file (`--threads` does not enter the file). The files are then
    compared byte for byte too (the writer keeps no timestamps in object headers).
  - A stop asked on rank 1 alone (SIGINT, as mpirun's signals reach every rank) stops
    every rank with a valid `.partial`, which `--resume` under mpiexec completes into
    the same content.
  - A rank that fails ends the job at once: a bad config (every rank fails) and an
    output that exists (rank 0 alone fails while rank 1 waits for it).

usage: mpi_collect_test.py SOCNAV MPIEXEC CONFIG WORKDIR
"""

import os
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

SOCNAV, MPIEXEC, CONFIG, WORKDIR = sys.argv[1:5]
# a failing rank must end the job within this; a tiny collection takes a few seconds
TIMEOUT_S = 60
# mpirun refuses root without these (containers, CI); they change nothing for other users
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def mpi(ranks, *args):
    return [MPIEXEC, "-np", str(ranks), "--oversubscribe", SOCNAV, *args]


def run(command, expect_ok=True):
    start = time.monotonic()
    done = subprocess.run(command, env=ENV, capture_output=True, text=True, timeout=TIMEOUT_S)
    took = time.monotonic() - start
    if expect_ok and done.returncode != 0:
        sys.exit(f"FAIL: {' '.join(command)} exited {done.returncode}:\n{done.stdout}{done.stderr}")
    print(f"{took:5.1f} s  exit {done.returncode}  {' '.join(command)}")
    return done


def collect(out, ranks, threads, *more):
    args = ["collect", "--config", CONFIG, "--out", out, "--threads", str(threads), *more]
    return run(mpi(ranks, *args) if ranks > 1 else [SOCNAV, *args])


def contents(path):
    """Every object of the file by name: (kind, attributes, dtype, shape, bytes)."""
    items = {}

    def attributes(obj):
        return {k: np.asarray(v).tobytes() + str(np.asarray(v).dtype).encode() for k, v in obj.attrs.items()}

    def visit(name, obj):
        if isinstance(obj, h5py.Dataset):
            items[name] = ("dataset", attributes(obj), obj.dtype.str, obj.shape, obj[()].tobytes())
        else:
            items[name] = ("group", attributes(obj))

    with h5py.File(path, "r") as f:
        items["/"] = ("group", attributes(f))
        f.visititems(visit)
    return items


def expect_same(a_path, b_path, same_bytes=True):
    a, b = contents(a_path), contents(b_path)
    if a.keys() != b.keys():
        sys.exit(f"FAIL: {a_path} and {b_path} hold different objects: {sorted(a.keys() ^ b.keys())}")
    for name in sorted(a):
        if a[name][1] != b[name][1]:
            keys = a[name][1].keys() | b[name][1].keys()
            differ = sorted(k for k in keys if a[name][1].get(k) != b[name][1].get(k))
            sys.exit(f"FAIL: {a_path} and {b_path} differ in the attributes {differ} of {name}")
        if a[name] != b[name]:
            sys.exit(f"FAIL: {a_path} and {b_path} differ in dataset {name}")
    # content first, for a message that names what differs; then the whole file
    if same_bytes:
        with open(a_path, "rb") as fa, open(b_path, "rb") as fb:
            if fa.read() != fb.read():
                sys.exit(f"FAIL: {a_path} and {b_path} hold the same content in different bytes")
    print(f"same content ({len(a)} objects){' and bytes' if same_bytes else ''}: {a_path} {b_path}")


def rank_pid(mpirun, rank):
    """The pid of a rank that mpirun started (mpirun starts local ranks as its children)."""
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                parent = int(f.read().rsplit(")", 1)[1].split()[1])
            if parent != mpirun.pid:
                continue
            with open(f"/proc/{entry}/environ", "rb") as f:
                if f"OMPI_COMM_WORLD_RANK={rank}".encode() in f.read().split(b"\0"):
                    return int(entry)
        except (OSError, IndexError, ValueError):
            continue
    return None


def stop_on_rank_1(out):
    """Starts the collection on 2 ranks and asks rank 1 alone to stop, once rank 0 writes."""
    command = mpi(2, "collect", "--config", CONFIG, "--out", out, "--threads", "1")
    mpirun = subprocess.Popen(command, env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + TIMEOUT_S
    while not os.path.exists(out + ".partial") and mpirun.poll() is None and time.monotonic() < deadline:
        time.sleep(0.005)
    # Rank 0 is held (SIGSTOP) as soon as it has opened the file, so the run cannot end
    # before the stop lands however fast this machine is; meanwhile rank 1 finishes its
    # set-up (signal handling included) and waits for rank 0 in the first exchange.
    pid0 = rank_pid(mpirun, 0)
    if pid0 is not None:
        os.kill(pid0, signal.SIGSTOP)
    time.sleep(0.3)
    pid = rank_pid(mpirun, 1)
    if pid is None or pid0 is None:
        mpirun.kill()
        sys.exit(f"FAIL: found no rank 0 or 1 of {' '.join(command)} (exit {mpirun.poll()})")
    os.kill(pid, signal.SIGINT)
    time.sleep(0.1)
    os.kill(pid0, signal.SIGCONT)
    stdout, stderr = mpirun.communicate(timeout=TIMEOUT_S)
    print(f"stopped on rank 1: exit {mpirun.returncode}")
    if mpirun.returncode == 0 or "socnav: interrupted: collect stopped after" not in stderr:
        sys.exit(f"FAIL: a stop on rank 1 did not stop the run (exit {mpirun.returncode}):\n{stdout}{stderr}")
    if os.path.exists(out) or not os.path.exists(out + ".partial"):
        sys.exit(f"FAIL: the stopped run left no .partial file, or a complete {out}")


def expect_fails_fast(command, what):
    done = run(command, expect_ok=False)
    if done.returncode == 0:
        sys.exit(f"FAIL: {what}: exited 0:\n{done.stdout}{done.stderr}")


def main():
    shutil.rmtree(WORKDIR, ignore_errors=True)
    os.makedirs(WORKDIR)
    one, two, resumed = (os.path.join(WORKDIR, n) for n in ("one.h5", "two.h5", "resumed.h5"))
    collect(one, 1, 2)
    collect(two, 2, 1)
    expect_same(one, two)
    stop_on_rank_1(resumed)
    collect(resumed, 2, 1, "--resume")
    # a file reopened to append lays its HDF5 metadata out otherwise: the same content only
    expect_same(one, resumed, same_bytes=False)
    expect_fails_fast(mpi(2, "collect", "--config", os.path.join(WORKDIR, "nonexistent.yaml"), "--out",
                          os.path.join(WORKDIR, "never.h5")), "a missing config on every rank")
    expect_fails_fast(mpi(2, "collect", "--config", CONFIG, "--out", one), "an existing output (rank 0 fails alone)")
    shutil.rmtree(WORKDIR)


if __name__ == "__main__":
    main()
