#!/usr/bin/env python3
"""signal_during_write.py SIGNAL DIR CMD...: runs CMD with FMP_TEST_WRITE_DELAY_S=30 (the tool
waits with its temporary output file written, not yet renamed), waits until DIR holds a
temporary file *.tmp.*, sends SIGNAL (TERM, INT or HUP) and prints how CMD ended and what is left
in DIR, for FileCheck."""
import os
import signal
import subprocess
import sys
import time

sig = getattr(signal, "SIG" + sys.argv[1])
directory = sys.argv[2]
env = dict(os.environ, FMP_TEST_WRITE_DELAY_S="30")
# A fresh process group and SIGINT at its default disposition, as in a terminal.
proc = subprocess.Popen(sys.argv[3:], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
deadline = time.time() + 20
while not any(".tmp." in name for name in os.listdir(directory)):
    if time.time() > deadline or proc.poll() is not None:
        proc.kill()
        sys.exit("signal_during_write.py: error: no temporary file appeared in %s" % directory)
    time.sleep(0.02)
print("temporary file seen")
proc.send_signal(sig)
code = proc.wait(timeout=20)
print("ended by %s" % (signal.Signals(-code).name if code < 0 else "exit %d" % code))
print("left: %s" % (" ".join(sorted(os.listdir(directory))) or "nothing"))
