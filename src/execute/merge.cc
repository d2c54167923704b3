#include "execute/merge.h"

#include <algorithm>
#include <map>

#include "common/error.h"
#include "io/artefact.h"

namespace fmp::execute {

namespace {

std::string Range(const fmp::v1::Trace& t) {
  return std::to_string(t.first_trial()) + " .. " + std::to_string(t.first_trial() + t.trials_size() - 1);
}

// The shard's options that must agree between shards, by name.
std::map<std::string, std::string> RunOptions(const fmp::v1::Header& h) {
  std::map<std::string, std::string> out;
  for (const auto& o : h.options())
    if (!IsRangeOrHowOption(o.name())) out[o.name()] = o.value();
  return out;
}

const fmp::v1::InputDigest* CommandsInput(const Shard& s) {
  for (const auto& in : s.trace.header().inputs())
    if (in.role() == "commands") return &in;
  throw Error(ExitCode::kDataError, s.path, "the trace names no commands among its inputs: not a trace of execute");
}

// Refuses what makes a shard unfit for a merge by itself: a replay, a run stopped short.
void CheckShard(const Shard& s) {
  const auto& t = s.trace;
  if (t.header().producer() != "execute")
    throw Error(ExitCode::kDataError, s.path, "produced by '" + t.header().producer() + "', not by execute");
  std::string trials;
  for (const auto& o : t.header().options()) {
    if (o.name() == "trial")
      throw Error(ExitCode::kDataError, s.path,
                  "the replay of trial " + o.value() + " (execute --trial), not a shard: run --first-trial " +
                      o.value() + " --trials 1 for a shard of that trial");
    if (o.name() == "trials") trials = o.value();
  }
  if (trials != std::to_string(t.trials_size()))
    throw Error(ExitCode::kDataError, s.path,
                "holds " + std::to_string(t.trials_size()) + " trials of the " + trials +
                    " it was run for (a robot failure stopped it): run that shard again");
  for (const auto& trial : t.trials())
    if (trial.outcome() == fmp::v1::TRIAL_OUTCOME_ROBOT_FAILURE)
      throw Error(ExitCode::kDataError, s.path,
                  "trial " + std::to_string(trial.trial()) + " was stopped by a robot failure: run that shard again");
}

// Refuses a shard of another run than `ref`'s: other commands, seed, options or settings.
void CheckSameRun(const Shard& ref, const Shard& s) {
  const fmp::v1::InputDigest* a = CommandsInput(ref);
  const fmp::v1::InputDigest* b = CommandsInput(s);
  if (a->sha256() != b->sha256())
    throw Error(ExitCode::kLineageMismatch, s.path,
                "a shard of other commands than " + ref.path + "'s (commands digest " + b->sha256() + ", not " +
                    a->sha256() + ")");
  if (ref.trace.seed() != s.trace.seed())
    throw Error(ExitCode::kDataError, s.path,
                "seed " + std::to_string(s.trace.seed()) + ", but " + ref.path + "'s is " +
                    std::to_string(ref.trace.seed()) + ": the shards of one run have one seed");
  const auto oa = RunOptions(ref.trace.header()), ob = RunOptions(s.trace.header());
  for (const auto& [name, value] : oa) {
    auto it = ob.find(name);
    if (it == ob.end() || it->second != value)
      throw Error(ExitCode::kDataError, s.path,
                  "option --" + name + " is " + (it == ob.end() ? "not given" : "'" + it->second + "'") + ", but " +
                      ref.path + "'s is '" + value + "': the shards of one run have the same options");
  }
  for (const auto& [name, value] : ob)
    if (!oa.count(name))
      throw Error(ExitCode::kDataError, s.path,
                  "option --" + name + " is '" + value + "', but " + ref.path +
                      " was run without it: the shards of one run have the same options");
  // The run's settings as the trace states them (implied by the commands and options above, so a
  // difference here is a trace written otherwise): everything but the header and the trials.
  fmp::v1::Trace x = ref.trace, y = s.trace;
  for (fmp::v1::Trace* t : {&x, &y}) t->clear_header(), t->clear_trials(), t->clear_series(), t->clear_first_trial();
  if (io::ContentDigest(x) != io::ContentDigest(y))
    throw Error(ExitCode::kDataError, s.path,
                "the run's settings (task, plan flag, mode, scale, limits) differ from " + ref.path + "'s");
}

}  // namespace

bool IsRangeOrHowOption(const std::string& name) {
  // The budgets only refuse a run before it starts: how it ran, not what.
  return name == "trials" || name == "first-trial" || name == "threads" || name == "json" || name == "robot" ||
         name == "robot-timeout" || name == "max-periods" || name == "max-trace-mb";
}

fmp::v1::Trace MergeShards(const std::vector<Shard>& shards) {
  if (shards.empty()) throw Error(ExitCode::kUsage, "", "no shard to merge");
  for (const Shard& s : shards) CheckShard(s);
  std::vector<const Shard*> order;
  for (const Shard& s : shards) order.push_back(&s);
  std::stable_sort(order.begin(), order.end(),
                   [](const Shard* a, const Shard* b) { return a->trace.first_trial() < b->trace.first_trial(); });
  for (std::size_t i = 1; i < order.size(); ++i) {
    const Shard& prev = *order[i - 1];
    const Shard& s = *order[i];
    CheckSameRun(*order[0], s);
    const int end = prev.trace.first_trial() + prev.trace.trials_size();
    if (s.trace.first_trial() < end)
      throw Error(ExitCode::kDataError, s.path,
                  "trials " + Range(s.trace) + " overlap " + prev.path + "'s " + Range(prev.trace));
    if (s.trace.first_trial() > end)
      throw Error(ExitCode::kDataError, s.path,
                  "trials " + std::to_string(end) + " .. " + std::to_string(s.trace.first_trial() - 1) +
                      " are missing: " + prev.path + " ends at trial " + std::to_string(end - 1) + ", " + s.path +
                      " starts at " + std::to_string(s.trace.first_trial()));
  }
  fmp::v1::Trace merged = order[0]->trace;
  merged.clear_trials();
  merged.clear_series();
  for (const Shard* s : order) {
    for (const auto& t : s->trace.trials()) *merged.add_trials() = t;
    for (const auto& t : s->trace.series()) *merged.add_series() = t;
  }
  // The header of the first shard, for the union's range.
  const std::string trials = std::to_string(merged.trials_size());
  auto* options = merged.mutable_header()->mutable_options();
  for (int i = options->size() - 1; i >= 0; --i) {
    auto* o = options->Mutable(i);
    if (o->name() == "trials") o->set_value(trials);
    if (o->name() == "first-trial" && merged.first_trial() == 0) options->DeleteSubrange(i, 1);
  }
  merged.mutable_header()->clear_payload_sha256();
  return merged;
}

}  // namespace fmp::execute
