// The merge of execute's shards (execute --merge; docs/EXECUTION.md "Shards and replay"): traces of
// trial ranges of one run (execute --first-trial K --trials N, the same commands, seed and options)
// joined in trial order into the trace of their union. Trial k's world depends only on the seed and
// k, so the merge of shards covering trials 0 .. n-1 has the payload of the run of n trials, byte for
// byte, and the report of the merged trace is that run's. Shards of different commands, seeds or
// options, overlapping or leaving a gap, a replay of one trial (--trial) and a shard stopped by a
// robot failure are refused, naming the shard and what differs.
#pragma once

#include <string>
#include <vector>

#include "trace.pb.h"

namespace fmp::execute {

struct Shard {
  std::string path;  // for messages
  fmp::v1::Trace trace;
};

// Options of a shard's header that say how it ran, not what: they may differ between the shards of
// one run. trials and first-trial are the range itself.
bool IsRangeOrHowOption(const std::string& name);

// The trace of every shard's trials in trial order (shards in any order), its header made for the
// merged range: the header of the shard with the first trials, with trials and first-trial set to
// the union's (first-trial absent when it is 0, as in a run of the whole range). Throws
// fmp::Error: kLineageMismatch for shards of different commands, kDataError for any other
// mismatch, overlap or gap.
fmp::v1::Trace MergeShards(const std::vector<Shard>& shards);

}  // namespace fmp::execute
