"""Checks the dump (fmp-pb dump) of a trace whose robot failed in the middle of a run: at least one
trial ran, fewer than asked; the trials are 0 .. m in order; between 1 and THREADS of them (each
thread's robot fails in the trial it was running; the others may end theirs) ended
TRIAL_OUTCOME_ROBOT_FAILURE with the robot's error as their detail; with one thread, the last.

    check_robot_failure.py DUMP ASKED THREADS"""
import re
import sys

text = open(sys.argv[1]).read()
asked = int(sys.argv[2])
threads = int(sys.argv[3])
body = re.sub(r"(?ms)^header \{.*?^\}\n", "", text)
trials = re.findall(r"(?ms)^trials \{\n(.*?)^\}\n", body)
if not 0 < len(trials) < asked:
    sys.exit("expected between 1 and %d trials, got %d" % (asked - 1, len(trials)))
failed = []
for i, t in enumerate(trials):
    m = re.search(r"^  trial: (\d+)$", t, re.M)
    k = int(m.group(1)) if m else 0
    if k != i:
        sys.exit("trial %d is numbered %d" % (i, k))
    if "outcome: TRIAL_OUTCOME_ROBOT_FAILURE" in t:
        failed.append(i)
        if not re.search(r'detail: ".*(robot|connection)', t):
            sys.exit("trial %d: the detail does not name the robot's error:\n%s" % (i, t))
if not 1 <= len(failed) <= threads:
    sys.exit("expected 1 to %d robot failures, got %s" % (threads, failed))
if threads == 1 and failed != [len(trials) - 1]:
    sys.exit("one thread: the robot failure %s is not the last trial (%d)" % (failed, len(trials) - 1))
print("%d trials, robot failures in %s" % (len(trials), failed))
