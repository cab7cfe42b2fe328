# Issue 20, after v4 and v7 on the colour hash (docs/navigation.md): with the grey hash's 81,920
# steps, colour held the faint-tape lanes (v4: 14/40 approaches lost, grey 55/60) but lost more
# where grey sees the tape (26/48 against 21/72), and any-hue training tape (v7) took the told
# branch more often (21/31 reached) while losing the lane more (57/88). Both read as a budget
# too small for an input three times as large. v8 is v4 (palette tape) with one change: twice
# the steps (163,840). DAgger now keeps hashes sparse, so two such runs fit the machine's memory
# (~0.8 GiB each instead of ~23 GiB).
#   privnav train --config configs/navigate-v8.yaml --hash HASH --seed N --out runs/nav/NAME-v8-sN
task: network
command_head: branched
algo: dagger
total_steps: 163840
rooms: 32
n_envs: 2
vec_env: dummy
torch_threads: 1
features: cifar
checkpoint_every: 8192
env:
  junction_starts: 0.5
  max_steps: 300
dagger:
  steps_per_round: 2048
  command_weight: 4.0
  counterfactual: true
