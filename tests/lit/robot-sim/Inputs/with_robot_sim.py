"""Runs a command against a robot-sim of its own (for lit tests of robot clients such as
`execute --robot`):

    with_robot_sim.py [--listen ADDRESS] [--seed S] [--kill-after SECONDS] [--stop-after SECONDS]
                      [--arg=ARG ...] ROBOT_SIM TASK -- CMD...

starts `ROBOT_SIM TASK --listen ADDRESS` (default tcp:127.0.0.1:0; unix:PATH for a socket, "unix"
alone for one in a fresh /tmp directory), waits for its ready line, runs CMD with every {ADDRESS}
replaced by the address as bound, then stops robot-sim with SIGTERM. --kill-after SECONDS kills
robot-sim (SIGKILL) that long after CMD started: a server dying in the middle of a run;
--stop-after SECONDS stops it (SIGSTOP) instead: a server that no longer answers. --arg=ARG (any
number) is passed on to robot-sim. Exits with
CMD's exit code; 90 if robot-sim did not start or did not exit 0 on SIGTERM (when not killed)."""
import argparse
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading

p = argparse.ArgumentParser()
p.add_argument("--listen", default="tcp:127.0.0.1:0")
p.add_argument("--seed", default="0")
p.add_argument("--kill-after", type=float)
p.add_argument("--stop-after", type=float)
p.add_argument("--arg", action="append", default=[])
p.add_argument("robot_sim")
p.add_argument("task")
p.add_argument("cmd", nargs=argparse.REMAINDER)
a = p.parse_args()
cmd = a.cmd[1:] if a.cmd[:1] == ["--"] else a.cmd
if not cmd:
    sys.exit("with_robot_sim.py: no command")

tmp = None
listen = a.listen
if listen == "unix":
    tmp = tempfile.mkdtemp(prefix="fmp-robot-sim.", dir="/tmp")
    listen = "unix:" + os.path.join(tmp, "r.sock")
server = subprocess.Popen([a.robot_sim, a.task, "--listen", listen, "--seed", a.seed] + a.arg,
                          stderr=subprocess.PIPE, text=True)
line = server.stderr.readline()
m = re.search(r"listening on (\S+)", line)
if not m:
    server.kill()
    sys.stderr.write("with_robot_sim.py: robot-sim did not start: " + line + server.stderr.read())
    sys.exit(90)
address = m.group(1)
# Keep draining robot-sim's stderr (it may log) so that it never blocks on a full pipe.
threading.Thread(target=lambda: [sys.stderr.write(l) for l in server.stderr], daemon=True).start()

killer = None
if a.kill_after is not None:
    killer = threading.Timer(a.kill_after, server.kill)
    killer.start()
if a.stop_after is not None:
    killer = threading.Timer(a.stop_after, lambda: server.send_signal(signal.SIGSTOP))
    killer.start()
rc = subprocess.call([c.replace("{ADDRESS}", address) for c in cmd])
if killer:
    killer.cancel()
if server.poll() is None:
    if a.stop_after is not None:
        server.send_signal(signal.SIGCONT)
    server.send_signal(signal.SIGTERM)
    if server.wait(timeout=10) != 0:
        sys.stderr.write("with_robot_sim.py: robot-sim exited %d on SIGTERM\n" % server.returncode)
        rc = rc or 90
if tmp:
    shutil.rmtree(tmp, ignore_errors=True)
sys.exit(rc)
