# The experiment config is torch-free (lfgen); the metrics (which replay the trainer's stop
# criterion, rl/criterion.h) and the runner are in lfgen_rl.
target_sources(lfgen PRIVATE experiment_config.cc)
lfgen_test(experiment_config_test experiment_config_test.cc)
if(TARGET lfgen_rl)
  target_sources(lfgen_rl PRIVATE metrics.cc runner.cc spec_optimize.cc spec_train.cc)
  lfgen_test(experiment_test metrics_test.cc LIBS lfgen_rl)
endif()
