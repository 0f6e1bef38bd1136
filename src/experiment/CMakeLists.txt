# Metrics and the experiment config are torch-free (lfgen); the runner trains agents (lfgen_rl).
target_sources(lfgen PRIVATE metrics.cc experiment_config.cc)
lfgen_test(experiment_test metrics_test.cc experiment_config_test.cc)
if(TARGET lfgen_rl)
  target_sources(lfgen_rl PRIVATE runner.cc)
endif()
