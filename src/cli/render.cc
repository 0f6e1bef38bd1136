// lfgen render --spec SPEC --fidelity lf|hf [--task T.json] [--layout L.json] [--seed S]
//              [--beams] [--width PX] -o PICTURE.png
// A picture of a task's first state (like the paper's Fig. 2): arena, walls, items, the agent
// and its heading, and with --beams the agent's observation beams. Drawn with cairo.
#include <iostream>

#include <CLI/CLI.hpp>

#include "base/random.h"
#include "cli/command.h"
#include "cli/env_setup.h"
#include "env/canvas.h"

namespace lfgen::cli {
namespace {

struct RenderArgs {
  EnvRequest request;
  std::uint64_t seed = 0;
  bool beams = false;
  int width_px = 640;
  std::string out;
};

void run_render(const RenderArgs& args) {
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
  auto* cmd = app.add_subcommand("render", "draw a task's first state to a PNG picture");
  auto args = std::make_shared<RenderArgs>();
  add_env_request_options(*cmd, args->request);
  cmd->add_option("--seed", args->seed, "seed of the episode drawn");
  cmd->add_flag("--beams", args->beams, "draw the observation beams");
  cmd->add_option("--width", args->width_px, "picture width in pixels")
      ->check(CLI::Range(64, 8192));
  add_output_option(*cmd, "-o,--output,--out", args->out, "PNG file to write")->required();
  cmd->callback([args] { run_render(*args); });
}

}  // namespace

LFGEN_COMMAND("render", setup_render);

}  // namespace lfgen::cli
