# The study of `make study` (pipelines/Snakefile, docs/STUDIES.md). bin and out are relative to the
# workflow's working directory (the repository's top directory, or snakemake -d DIR), the sweeps'
# templates to the repository. Another setting: `--configfile OTHER.yaml` (a complete one, e.g.
# pipelines/study-quick.yaml, the CI setting); one key: `--config key=value`.

bin: build/bin    # the tools (each rule depends on its tool's binary)
out: out/study    # every artefact of the study
docs: true        # write the tables and plots into docs/ (EXECUTION.md's and STUDIES.md's blocks)

samples: [block-in-corner, chamfered-peg-in-hole, l-peg, peg-in-hole, pocket-field]

seeds: [1]        # worlds of seed S: trial k's world depends on S and k only
trials: 1000      # trials per seed for every execution
shard: 500        # trials per execute job (the shards of one execution are merged exactly)
threads: 1        # execute --threads per job (jobs run side by side: snakemake --cores)
keep: 2           # execute --keep: the time series of the first trials, in each merged trace

# docs/EXECUTION.md's table: every sample's plan at these scales, run with these modes.
execution:
  scales: [1, 0.1]
  modes: [plan, translation-only, no-estimate, position]

# Success against uncertainty scale: every sample's plan at these scales, the plan's commands and
# the position baseline in the same worlds.
curve:
  scales: [0.02, 0.05, 0.1, 0.2, 0.5, 1, 2]

# The tolerance margin (pipelines/study/margin.py): plan-synth's flag on the grid, then bisection
# of the largest bracket whose lower end is FREE or GUARANTEED, to the relative precision.
margin:
  grid: [0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10]
  precision: 0.01

# Design sweeps: a task template (pipelines/study/expand.py) over one parameter, the others fixed.
# A design is named SWEEP-VALUE (e.g. peg-in-hole-chamfer-2); its margin is found as a sample's.
sweeps:
  peg-in-hole-chamfer:
    template: pipelines/designs/peg-in-hole.txtpb.in
    parameter: chamfer_mm
    values: [0.25, 0.5, 1, 2, 3, 4]
    fixed: {clearance_mm: 0.5, hole_x_mm: 0}
  peg-in-hole-clearance:
    template: pipelines/designs/peg-in-hole.txtpb.in
    parameter: clearance_mm
    values: [0.1, 0.25, 0.5, 1, 2]
    fixed: {chamfer_mm: 1, hole_x_mm: 0}
