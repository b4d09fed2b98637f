#!/usr/bin/env bash
# Slurm and munge from the distribution's packages (slurm-wlm) when `sbatch`, `slurmctld` or
# `munged` is missing, as root or through sudo: the cluster test's (tests/slurm/run.sh) one
# install step, apart so that tests/run.sh can run it while cargo compiles.
set -euo pipefail
as_root=()
if [ "$(id -u)" -ne 0 ]; then as_root=(sudo); fi
if ! command -v sbatch >/dev/null || ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    echo "slurm test: installing slurm-wlm and munge from the package registry"
    "${as_root[@]}" apt-get update -q
    "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive \
        apt-get install -y -q --no-install-recommends slurm-wlm munge
fi
