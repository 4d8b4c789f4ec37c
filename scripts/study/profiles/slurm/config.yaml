# Snakemake profile for a Slurm cluster: every design point a batch job (Snakemake's own
# Slurm executor, `--slurm`).  Pass a partition/account for your site, e.g.
#   lensvp sweep STUDY.yaml --profile scripts/study/profiles/slurm -- --default-resources slurm_partition=short slurm_account=me
# The lensvp binary and the output directory must be on a file system the nodes share.
slurm: true
jobs: 200
latency-wait: 30
keep-going: true
rerun-incomplete: true
default-resources:
  - runtime=30
  - mem_mb=1000
