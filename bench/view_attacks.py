#!/usr/bin/python3
"""The long version of View.SlowIdleOrEndlessRequestHeadsNeitherBlockOtherClientsNorFillMemory
(issue 36): starts `socnav view` on an evaluation folder and runs each attack of the
campaign against it, printing how long a normal request then takes and the server's
resident memory.

    /usr/bin/python3 bench/view_attacks.py EVAL_DIR [--socnav build/apps/socnav/socnav]

Attacks: 8 and 100 slowloris connections (a header byte each every second, for 12 s), 1,000
idle connections, 8 parallel requests for an oversized trajectory (the folder is copied and
one trajectory replaced by 17 MB), and one connection sending 200 MB of header lines.
Targets: a normal request within 1 s during each, resident memory under 300 MB.
"""
import argparse
import pathlib
import shutil
import socket
import subprocess
import tempfile
import threading
import time
import urllib.request


def normal_request_seconds(port):
    start = time.perf_counter()
    with urllib.request.urlopen(f"http://127.0.0.1:{port}/api/episodes", timeout=30) as r:
        r.read()
    return time.perf_counter() - start


def resident_mb(pid):
    for line in pathlib.Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def slowloris(port, connections, seconds):
    socks = []
    for _ in range(connections):
        s = socket.create_connection(("127.0.0.1", port))
        s.sendall(b"GET / HTTP/1.1\r\nX-a: ")
        socks.append(s)
    worst = 0.0
    end = time.time() + seconds
    while time.time() < end:
        for s in socks:
            try:
                s.send(b"a")
            except OSError:
                pass
        worst = max(worst, normal_request_seconds(port))
        time.sleep(1)
    for s in socks:
        s.close()
    return worst


def idle(port, connections):
    socks = [socket.create_connection(("127.0.0.1", port)) for _ in range(connections)]
    worst = max(normal_request_seconds(port) for _ in range(5))
    for s in socks:
        s.close()
    return worst


def header_flood(port, megabytes):
    s = socket.create_connection(("127.0.0.1", port))
    line = b"X-Padding: " + b"x" * 8000 + b"\r\n"
    s.sendall(b"GET / HTTP/1.1\r\n")
    sent = 0
    try:
        while sent < megabytes << 20:
            s.sendall(line)
            sent += len(line)
    except OSError:
        pass  # the server answered 431 and closed
    s.close()
    return sent


def oversized(port, episode, parallel):
    worst = [0.0]

    def one():
        try:
            urllib.request.urlopen(f"http://127.0.0.1:{port}/api/episode?id={episode}", timeout=60).read()
        except OSError:
            pass  # a 500 naming the size is the expected answer

    threads = [threading.Thread(target=one) for _ in range(parallel)]
    for t in threads:
        t.start()
    worst[0] = normal_request_seconds(port)
    for t in threads:
        t.join()
    return worst[0]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("eval_dir")
    parser.add_argument("--socnav", default="build/apps/socnav/socnav")
    parser.add_argument("--port", type=int, default=8479)
    args = parser.parse_args()
    work = pathlib.Path(tempfile.mkdtemp(prefix="socnav_view_attacks_"))
    folder = work / "eval"
    shutil.copytree(args.eval_dir, folder)
    trajectory = next(folder.glob("trajectories/*/*.json"))
    policy, stem = trajectory.parent.name, trajectory.stem
    scenario, seed = stem.rsplit("_", 1)
    trajectory.write_text(" " * (17 << 20))
    server = subprocess.Popen([args.socnav, "view", str(folder), "--port", str(args.port)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        for _ in range(100):
            try:
                normal_request_seconds(args.port)
                break
            except OSError:
                time.sleep(0.1)
        rows = [("quiet", normal_request_seconds(args.port))]
        rows.append(("8 slowloris connections", slowloris(args.port, 8, 12)))
        rows.append(("100 slowloris connections", slowloris(args.port, 100, 12)))
        rows.append(("1,000 idle connections", idle(args.port, 1000)))
        rows.append(("8 parallel oversized trajectories", oversized(args.port, f"test/{policy}/{scenario}/{seed}", 8)))
        flood_mb = header_flood(args.port, 200) / (1 << 20)
        rows.append((f"after a header flood ({flood_mb:.1f} MB accepted)", normal_request_seconds(args.port)))
        print(f"{'attack':<42} {'normal request, s':>18}")
        for name, seconds in rows:
            print(f"{name:<42} {seconds:>18.3f}")
        print(f"server resident memory: {resident_mb(server.pid):.0f} MB")
    finally:
        server.terminate()
        server.wait()
        shutil.rmtree(work)


if __name__ == "__main__":
    main()
