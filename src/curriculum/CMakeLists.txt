# The curriculum layer: task space, ACuTE beam search and schema transfer, over an abstract
# Trainer (experiment/curriculum_trainer.h gives it the RL agents). Its tests use the domains' envs.
lfgen_folder(TARGET lfgen_curriculum TEST_LIBS lfgen_domains)
