"""Checks that a replay trace (execute --trial K) holds exactly trial K of a whole run: the same
summary and, when the whole run kept it, the same time series, field for field (the traces as JSON,
fmp-pb convert --to json).

    check_replay.py WHOLE.json REPLAY.json K"""
import json
import sys

whole, replay, k = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), int(sys.argv[3])
trials = replay.get("trials", [])
assert len(trials) == 1, f"the replay holds {len(trials)} trials, not 1"
assert int(replay.get("firstTrial", replay.get("first_trial", 0))) == k, replay.get("firstTrial")
want = [t for t in whole["trials"] if int(t.get("trial", 0)) == k]
assert len(want) == 1, f"the whole run has no trial {k}"
assert trials[0] == want[0], f"trial {k} differs:\n{trials[0]}\n{want[0]}"
series = replay.get("series", [])
assert len(series) == 1 and int(series[0].get("trial", 0)) == k, "the replay keeps no series of its trial"
kept = [s for s in whole.get("series", []) if int(s.get("trial", 0)) == k]
if kept:
    assert series[0] == kept[0], f"the series of trial {k} differs"
    print(f"trial {k}: the same summary and series ({len(series[0]['samples'])} samples)")
else:
    print(f"trial {k}: the same summary ({len(series[0]['samples'])} samples replayed)")
