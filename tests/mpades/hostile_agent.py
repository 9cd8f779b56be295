#!/usr/bin/env python3
"""A protocol client that misbehaves on purpose, for the reliability tests.

Standard library only.  ``argv[1]`` picks the misbehaviour; each answers the
first think request with a framed but malformed ``done`` message, or forks
children that try to outlive the run:

    deep        actions nested 100 000 levels deep
    bigint      a 5 000-digit integer as cpu_ns
    agentlist   an ``agent`` field that is a list
    cpu_huge    cpu_ns = 10**4000
    fork-sleep  fork a grandchild that sleeps (its pid in argv[2])
    fork-daemon double-fork a grandchild that sleeps (its pid in argv[2])
    fork-popen  start ``sleep`` with subprocess (its pid in argv[2])
    fuzz        answer every think request with a randomly mutated ``done``
                (seeded by argv[2]), correctly framed
"""

import json
import os
import random
import struct
import subprocess
import sys
import time

HEADER = struct.Struct(">I")


def read_exact(n):
    data = b""
    while len(data) < n:
        chunk = os.read(0, n - len(data))
        if not chunk:
            return None
        data += chunk
    return data


def send_raw(body):
    os.write(1, HEADER.pack(len(body)) + body)


def grandchild(mode, pid_file):
    if mode == "fork-popen":
        pid = subprocess.Popen(["sleep", "120"]).pid
    elif mode == "fork-sleep":
        pid = os.fork()
        if pid == 0:
            time.sleep(120)
            os._exit(0)
    else:  # fork-daemon: the middle process exits, the grandchild is re-parented
        r, w = os.pipe()
        if os.fork() == 0:
            inner = os.fork()
            if inner == 0:
                time.sleep(120)
                os._exit(0)
            os.write(w, str(inner).encode())
            os._exit(0)
        os.wait()
        pid = int(os.read(r, 32))
    with open(pid_file + ".tmp", "w") as f:
        f.write(str(pid))
    os.replace(pid_file + ".tmp", pid_file)


def mutated(rng, body):
    for _ in range(rng.randint(1, 3)):
        i = rng.randint(0, len(body))
        kind = rng.randrange(4)
        if kind == 0:
            body = body[:i] + bytes([rng.randrange(256)]) + body[i + 1:]
        elif kind == 1:
            piece = rng.choice([b"[", b"]", b"{", b"-1", b"1e999", b'"', b"null", b"9" * 30])
            body = body[:i] + piece + body[i:]
        elif kind == 2:
            body = body[:i] + body[i + rng.randint(1, 10):]
        else:
            body = body[:i]
    return body


def main(argv):
    mode = argv[1]
    rng = random.Random(int(argv[2])) if mode == "fuzz" else None
    if mode.startswith("fork-"):
        grandchild(mode, argv[2])
    while True:
        header = read_exact(4)
        if header is None:
            return 0
        body = read_exact(HEADER.unpack(header)[0])
        if body is None:
            return 0
        msg = json.loads(body)
        if msg["type"] == "init":
            names = [a["name"] for a in msg["agents"]]
            send_raw(json.dumps({"type": "ready", "protocol": 1, "agents": names}).encode())
        elif msg["type"] == "shutdown":
            return 0
        elif msg["type"] == "think":
            done = {"type": "done", "agent": msg["agent"], "cycle": msg["cycle"],
                    "actions": [], "wakes": [], "cpu_ns": 1, "spent": 0}
            body = json.dumps(done)
            if mode == "deep":
                body = body.replace('"actions": []', '"actions": ' + "[" * 100_000 + "]" * 100_000)
            elif mode == "bigint":
                body = body.replace('"cpu_ns": 1', '"cpu_ns": ' + "7" * 5000)
            elif mode == "agentlist":
                body = body.replace(json.dumps(msg["agent"]), '["x"]', 1)
            elif mode == "cpu_huge":
                done["cpu_ns"] = 10**4000 if hasattr(sys, "set_int_max_str_digits") else 0
                sys.set_int_max_str_digits(0)
                body = json.dumps(done)
            elif mode == "fuzz":
                done["actions"] = [[1, 0, msg["sensation"]]]
                send_raw(mutated(rng, json.dumps(done).encode()))
                continue
            send_raw(body.encode())


if __name__ == "__main__":
    sys.exit(main(sys.argv))
