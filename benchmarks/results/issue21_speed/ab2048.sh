#!/bin/bash
# Branch vs main on 2048-oil-g0.99, alternating, each run one bench process under the bench lock.
cd /work/wt/hspeed
for i in 1 2 3; do
  for v in branch main; do
    if [ $v = main ]; then export PYTHONPATH=/tmp/hspeed_main/src; else unset PYTHONPATH; fi
    mkdir -p /tmp/hspeed/ab/$v$i
    flock /tmp/mazeplan-bench.lock /usr/bin/time -f "CPU user %U sys %S wall %e" .venv/bin/mazeplan bench solvers --sizes 2048 --cases 2048-oil-g0.99 --timeout 600 --only pi-exact-goal --out /tmp/hspeed/ab/$v$i > /tmp/hspeed/ab/$v$i/log 2>&1
  done
done
