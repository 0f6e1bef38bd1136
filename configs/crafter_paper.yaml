# The paper's protocol on crafter: 10 seeds, the reference's beam search (15 candidates per
# node, width 4, depth 3), one LF search per seed. LF budgets as configs/crafter.yaml's (a node's
# target gets 400k LF steps: every searched curriculum that reached the LF target in the default
# experiment did so within that). Every HF run (PPO) covers 1M HF steps, its source tasks
# included (scratch reaches the threshold at about 350k). About an hour on 2 cores; spread it
# with --jobs and over machines with mpirun -np K.
spec: ../src/domains/crafter/crafter.yaml
seeds: 10
conditions: [scratch, lf_curriculum, lf_curriculum_noisy, handcrafted, random]
lf_optimization: per_seed
handcrafted: ../src/domains/crafter/handcrafted.json
noise_scale: 1.0
lf:
  algo: ppo
  beam: {candidates: 15, width: 4, depth: 3}
  source_steps: 200000
  target_steps: 400000
hf:
  algo: ppo
  source_steps: 500000     # per source task, each until its threshold
  target_steps: 1000000    # every run's HF steps, source steps included
  eval: {every: 25000, episodes: 32}
