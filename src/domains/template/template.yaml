# The template domain (see template.h): a corridor the agent walks to its far end. Copy this
# file and template.cc to start a domain of your own.
domain: template
# The registered env serving each fidelity (names given in template.cc's EnvInfo).
envs: {hf: template_track, lf: template_line}
goals: [reach_end]
classes:
  # One class, one continuous parameter: LF_Gen discretizes it (its cardinality is infinite).
  corridor: {length: {range: [0.5, 2.0], unit: m}}
target:
  goal: reach_end
  objects:
    hall: {class: corridor, length: 2.0}
lf_gen:
  max_cardinality: 10                        # n: discrete ranges this small stay as they are
  discretization: {corridor.length: 0.1}     # X: metres per LF cell (LF lengths 5..20)
# Env options per fidelity; the envs refuse names they do not declare.
env:
  lf: {max_steps: 50}
  hf: {max_steps: 100}
