// lfgen render --spec SPEC --fidelity lf|hf [--task T.json] [--layout L.json] [--seed S]
//              [--beams] [--width PX] -o PICTURE.png
// A picture of a task's first state (like the paper's Fig. 2): arena, walls, items, the agent
// and its heading, and with --beams the agent's observation beams. Drawn with cairo (the HF
// arm's adds MuJoCo's own view below, as wide as the picture: PX x 3PX/4).
// lfgen render --policy RUN_DIR [--episodes N] [--stochastic] [--seed S] [--width PX] [--fps F]
//              -o VIDEO.mp4|VIDEO.gif
// A video of a trained policy (render_video.h).
#include <iostream>

#include <CLI/CLI.hpp>

#include "base/error.h"
#include "base/random.h"
#include "cli/command.h"
#include "cli/env_setup.h"
#include "cli/render_video.h"
#include "cli/video.h"
#include "env/canvas.h"

namespace lfgen::cli {
namespace {

struct RenderArgs {
  EnvRequest request;
  std::uint64_t seed = 0;
  bool beams = false;
  int width_px = 640;
  std::string out;
  std::string policy;  // a run directory: a video of its policy
  int episodes = 1;
  bool stochastic = false;
  int fps = 10;
};

void run_render(const RenderArgs& args) {
  if (!args.policy.empty()) {
    if (names_an_env(args.request) || args.beams) {
      throw Error(
          "render --policy plays the run's own task in its own env: leave out --spec, --task, "
          "--fidelity, --layout and --beams");
    }
#ifdef LFGEN_WITH_TORCH
    render_policy_video({args.policy, args.out, args.episodes, args.stochastic, args.seed,
                         args.width_px, args.fps});
    return;
#else
    throw Error("render --policy needs the RL agents: rebuild with -DLFGEN_WITH_TORCH=ON");
#endif
  }
  if (args.request.spec_path.empty() || args.request.fidelity.empty()) {
    throw Error("render needs --spec and --fidelity (or --policy RUN_DIR for a video)");
  }
  if (VideoWriter::is_video_path(args.out)) {
    throw Error("render -o " + args.out +
                ": a video needs --policy RUN_DIR (a trained run); a picture is a .png");
  }
  BuiltEnv built = build_env(args.request);
  std::vector<float> obs(built.env->observation_space().flat_size());
  // The same seed as episode 0 of `lfgen rollout --seed S`.
  built.env->reset(derive_seed(args.seed, 0), obs);
  const env::WorldBox box = built.env->world_box();
  env::Canvas canvas(args.width_px, box.x0, box.y0, box.x1, box.y1);
  built.env->draw(canvas, args.beams);
  canvas.write_png(args.out);
  std::cout << args.out << "\n";
}

void setup_render(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "render",
      "draw a task's first state to a PNG picture, or (--policy) a trained policy's episodes "
      "to an MP4 or GIF video");
  auto args = std::make_shared<RenderArgs>();
  add_env_request_options(*cmd, args->request, /*required=*/false);
  cmd->add_option("--seed", args->seed, "seed of the episode drawn");
  cmd->add_flag("--beams", args->beams, "draw the observation beams");
  cmd->add_option("--width", args->width_px, "picture width in pixels")
      ->check(CLI::Range(64, 8192));
  cmd->add_option("--policy", args->policy,
                  "run directory of `lfgen train` (or an experiment's run): play its policy in "
                  "its task's env (LF or HF) into a video");
  cmd->add_option("--episodes", args->episodes, "episodes in the video (--policy)")
      ->check(CLI::Range(1, 1000));
  cmd->add_flag("--stochastic", args->stochastic,
                "sample the policy's actions (default: greedy, the most likely or mean action)");
  cmd->add_option("--fps", args->fps, "video frames per second")->check(CLI::Range(1, 120));
  add_output_option(*cmd, "-o,--output,--out", args->out,
                    "PNG file to write (with --policy: .mp4 or .gif)")
      ->required();
  cmd->callback([args] { run_render(*args); });
}

}  // namespace

LFGEN_COMMAND("render", setup_render);

}  // namespace lfgen::cli
