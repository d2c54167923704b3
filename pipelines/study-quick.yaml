# The quick setting of the study (tests/lit/pipelines/study.test): two samples, few trials in two
# shards, a coarse margin, one small sweep; nothing written into docs/.
# A complete setting (the workflow reads pipelines/study.yaml only when no --configfile is given):
#   snakemake -s pipelines/Snakefile --configfile pipelines/study-quick.yaml --config out=DIR bin=BIN --cores 2
bin: build/bin
out: out/study-quick
docs: false
samples: [block-in-corner, l-peg]
seeds: [1]
trials: 6
shard: 3
keep: 1
threads: 1
execution:
  scales: [1, 0.1]
  modes: [plan, position]
curve:
  scales: [0.1, 1]
margin:
  grid: [0.05, 0.5, 5]
  precision: 0.5
sweeps:
  peg-in-hole-chamfer:
    template: pipelines/designs/peg-in-hole.txtpb.in
    parameter: chamfer_mm
    values: [1, 3]
    fixed: {clearance_mm: 0.5, hole_x_mm: 0}
