# The experiment layer: the RL trainer behind the curriculum search (curriculum_trainer.h), the
# spec-level train and optimize requests the CLI and Python share, the campaign (campaign.h) that
# the experiment runner and the fidelity report are run plans on, and their metrics (which
# replay the trainer's stop criterion, rl/criterion.h). The top library layer.
lfgen_layer(experiment DEPS lfgen_rl lfgen_curriculum lfgen_domains PRIVATE_DEPS fmt::fmt yaml-cpp)
lfgen_folder(TARGET lfgen_experiment)
