#!/usr/bin/env python3
"""Whether a running `tangle serve` still answers while N clients hold connections.

`slow` clients trickle a header byte every 3 s; `keepalive` clients send a request on a kept
connection every 4.5 s. Meanwhile /api/session is asked 5 times (10 s timeout each).

    build/tangle serve --port 8766 &
    scripts/slow_clients.py 8766 slow 120
"""
import socket
import sys
import threading
import time
import urllib.request


def main():
    port, mode, n = int(sys.argv[1]), sys.argv[2], int(sys.argv[3])
    stop = threading.Event()
    host = b"Host: 127.0.0.1:%d\r\n" % port

    def slow():
        s = socket.create_connection(("127.0.0.1", port))
        s.sendall(b"GET /api/scene HTTP/1.1\r\n" + host)
        while not stop.is_set():
            try:
                s.sendall(b"X")
                time.sleep(3)
            except OSError:
                return

    def keepalive():
        s = socket.create_connection(("127.0.0.1", port))
        while not stop.is_set():
            try:
                s.sendall(b"GET /api/session HTTP/1.1\r\n" + host + b"\r\n")
                s.recv(65536)
                time.sleep(4.5)
            except OSError:
                try:
                    s = socket.create_connection(("127.0.0.1", port))
                except OSError:
                    time.sleep(0.5)

    for _ in range(n):
        threading.Thread(target=slow if mode == "slow" else keepalive, daemon=True).start()
    time.sleep(6)
    answered, slowest = 0, 0.0
    for _ in range(5):
        t0 = time.time()
        try:
            urllib.request.urlopen(f"http://127.0.0.1:{port}/api/session", timeout=10).read()
            answered += 1
        except OSError:
            pass
        slowest = max(slowest, time.time() - t0)
        time.sleep(1)
    print(f"{mode} x{n}: {answered}/5 answered, slowest {slowest:.2f} s")
    stop.set()


if __name__ == "__main__":
    main()
