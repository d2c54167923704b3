"""Prints the "Job stats" table of a Snakemake (dry) run's log as `rule count` lines."""
import sys

lines = open(sys.argv[1]).read().splitlines()
start = lines.index("Job stats:")
for line in lines[start + 3:]:
    parts = line.split()
    if len(parts) < 2:
        break
    print(parts[0], parts[1])
    if parts[0] == "total":
        break
