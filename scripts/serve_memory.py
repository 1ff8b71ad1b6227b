#!/usr/bin/env python3
"""The server's memory after many large /api/playback answers.

A plan file is stretched to 2000 s (its velocities dropped) and sent 100 times one after
another, then 160 times 16 at a time; the server's RSS is printed after each and once more
when it is idle.

    build/tangle plan takeout -o /tmp/takeout.json
    scripts/serve_memory.py build/tangle /tmp/takeout.json [--port 8765]
"""
import argparse
import json
import re
import subprocess
import threading
import time
import urllib.request


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("tangle")
    ap.add_argument("plan")
    ap.add_argument("--port", type=int, default=8765)
    a = ap.parse_args()
    plan = json.load(open(a.plan))
    k = 2000.0 / plan["segments"][-1]["waypoints"][-1]["time"]
    for s in plan["segments"]:
        for w in s["waypoints"]:
            w["time"] *= k
            w.pop("qd", None)
            w.pop("qdd", None)
    body = json.dumps(plan).encode()
    base = f"http://127.0.0.1:{a.port}"
    server = subprocess.Popen([a.tangle, "serve", "--port", str(a.port)], stdout=subprocess.DEVNULL,
                              stderr=subprocess.STDOUT)
    try:
        for _ in range(100):
            try:
                token = json.load(urllib.request.urlopen(base + "/api/session"))["token"]
                break
            except OSError:
                time.sleep(0.1)

        def rss():
            status = open(f"/proc/{server.pid}/status").read()
            return int(re.search(r"VmRSS:\s+(\d+)", status).group(1)) // 1024

        def ask():
            request = urllib.request.Request(base + "/api/playback", data=body, headers={
                "Content-Type": "application/json", "X-Tangle-Token": token})
            return len(urllib.request.urlopen(request).read())

        print(f"idle {rss()} MB; one answer {ask() / 1e6:.1f} MB")
        for _ in range(100):
            ask()
        print(f"after 100 one after another: {rss()} MB")
        for _ in range(10):
            threads = [threading.Thread(target=ask) for _ in range(16)]
            for t in threads:
                t.start()
            for t in threads:
                t.join()
        print(f"after 160 more, 16 at a time: {rss()} MB")
        time.sleep(3)
        print(f"idle 3 s later: {rss()} MB")
    finally:
        server.terminate()
        server.wait()


if __name__ == "__main__":
    main()
