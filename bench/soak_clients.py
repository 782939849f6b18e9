#!/usr/bin/python3
"""Hostile and honest clients for bench/soak.sh (issue 38, 4): IDLE idle connections from 40
loopback addresses and RECONNECTING idle ones from the prober's own address (127.0.0.1), each
reopened as soon as the server closes it, while a prober asks GET /api/v1/health every 0.25 s
with a 1 s limit. The daemon is killed and restarted under them on the same port: a probe whose
connection is refused (no daemon listening) is counted apart; one that connects and gets no
answer within 1 s is a failure. Runs until SIGTERM, then prints one JSON line.
    bench/soak_clients.py PORT [IDLE] [RECONNECTING]
"""
import json
import selectors
import signal
import socket
import sys
import time

port = int(sys.argv[1])
idle_count = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
reconnecting_count = int(sys.argv[3]) if len(sys.argv) > 3 else 32
stop = False


def on_term(*_):
    global stop
    stop = True


signal.signal(signal.SIGTERM, on_term)
signal.signal(signal.SIGINT, on_term)
sel = selectors.DefaultSelector()
slots = [f"127.0.5.{1 + i % 40}" for i in range(idle_count)] + ["127.0.0.1"] * reconnecting_count
open_socks = {}  # slot index -> socket
retry_at = {}  # slot index -> when to connect again
reopened = 0


def connect(i):
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    s.setblocking(False)
    try:
        s.bind((slots[i], 0))
        s.connect_ex(("127.0.0.1", port))
    except OSError:
        s.close()
        return
    open_socks[i] = s
    sel.register(s, selectors.EVENT_READ, i)


def probe():
    """(outcome, ms): 'ok', 'refused' (nothing listening) or 'failed' (no answer within 1 s)."""
    t0 = time.monotonic()
    try:
        c = socket.create_connection(("127.0.0.1", port), timeout=1.0)
    except ConnectionRefusedError:
        return "refused", 0.0
    except OSError:
        return "failed", 1000.0
    try:
        c.settimeout(max(0.01, 1.0 - (time.monotonic() - t0)))
        c.sendall(b"GET /api/v1/health HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")
        head = c.recv(64)
        ms = 1000 * (time.monotonic() - t0)
        if head.startswith(b"HTTP/1.1 200"):
            return "ok", ms
        return ("refused", 0.0) if not head else ("failed", ms)
    except ConnectionResetError:
        return "refused", 0.0  # the daemon died under this probe
    except OSError:
        return "failed", 1000.0
    finally:
        c.close()


for i in range(len(slots)):
    connect(i)
outcomes = {"ok": 0, "refused": 0, "failed": 0}
latencies = []
held = []
next_probe = time.monotonic()
while not stop:
    now = time.monotonic()
    for key, _ in sel.select(timeout=0.05):
        i = key.data
        s = open_socks.pop(i)
        sel.unregister(s)
        refused = s.getsockopt(socket.SOL_SOCKET, socket.SO_ERROR) != 0
        s.close()
        if refused:
            retry_at[i] = now + 0.5  # nothing listening (the daemon is down): a moment later
        else:
            reopened += 1
            connect(i)  # closed by the server: at once, as a hostile client would
    for i in [i for i, t in retry_at.items() if t <= now]:
        del retry_at[i]
        connect(i)
    for i in range(len(slots)):
        if i not in open_socks and i not in retry_at:
            retry_at[i] = now + 0.5
    if time.monotonic() >= next_probe:
        outcome, ms = probe()
        outcomes[outcome] += 1
        if outcome == "ok":
            latencies.append(ms)
        held.append(len(open_socks))
        next_probe = time.monotonic() + 0.25
latencies.sort()


def pct(p):
    return round(latencies[min(len(latencies) - 1, int(p * len(latencies)))], 1) if latencies else None


print(json.dumps({"probes": sum(outcomes.values()), "answered": outcomes["ok"],
                  "refused_daemon_down": outcomes["refused"], "failed": outcomes["failed"],
                  "health_ms_p50": pct(0.5), "health_ms_p99": pct(0.99),
                  "health_ms_max": round(latencies[-1], 1) if latencies else None,
                  "idle": idle_count, "reconnecting": reconnecting_count,
                  "reopened": reopened, "held_median": sorted(held)[len(held) // 2] if held else 0}))
