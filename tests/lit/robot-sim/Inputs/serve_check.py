"""Starts robot-sim, waits for its ready line, sends it seeded garbage, checks that it still
accepts connections, then stops it with SIGTERM (tests/lit/robot-sim/serve.test)."""
import argparse
import os
import random
import re
import signal
import socket
import subprocess
import sys

p = argparse.ArgumentParser()
p.add_argument("--robot-sim", required=True)
p.add_argument("--task", required=True)
p.add_argument("--listen", required=True)
p.add_argument("--seed", type=int, default=13)
a = p.parse_args()

proc = subprocess.Popen([a.robot_sim, a.task, "--listen", a.listen], stderr=subprocess.PIPE, text=True)
line = proc.stderr.readline().rstrip("\n")
print("ready:", line)
m = re.search(r"listening on (\S+)", line)
if not m:
    proc.kill()
    sys.exit("no ready line")
address = m.group(1)


def connect():
    if address.startswith("unix:"):
        s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        s.connect(address[5:])
    else:
        host, port = address[4:].rsplit(":", 1)
        s = socket.create_connection((host, int(port)))
    s.settimeout(5)
    return s


s = connect()
s.sendall(random.Random(a.seed).randbytes(4096))
# The server closes (or, with our bytes still unread, resets) the connection.
try:
    while s.recv(4096):
        pass
except ConnectionResetError:
    pass
print("garbage: connection closed by the server")
s.close()
connect().close()
print("after garbage: accepting")
proc.send_signal(signal.SIGTERM)
print("exit after SIGTERM:", proc.wait(timeout=10))
if address.startswith("unix:"):
    print("socket removed:", not os.path.exists(address[5:]))
