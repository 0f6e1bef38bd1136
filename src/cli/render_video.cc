#include "cli/render_video.h"

#include <iostream>
#include <vector>

#include "base/error.h"
#include "base/json.h"
#include "base/random.h"
#include "cli/video.h"
#include "env/canvas.h"
#include "rl/run_policy.h"

namespace lfgen::cli {

void render_policy_video(const PolicyVideoArgs& args) {
  if (!VideoWriter::is_video_path(args.out)) {
    throw Error("render --policy -o " + args.out + ": a video is a file ending in .mp4 or .gif");
  }
  rl::RunPolicy policy = rl::load_run_policy(args.run_dir);
  const auto env = policy.request.make();
  std::vector<float> obs(env->observation_space().flat_size());
  std::vector<float> action(env->action_space().flat_size());
  policy.agent->reseed(args.seed);
  const env::WorldBox box = env->world_box();
  std::vector<unsigned char> rgb;
  std::unique_ptr<VideoWriter> video;
  auto frame = [&] {
    env::Canvas canvas(args.width_px, box.x0, box.y0, box.x1, box.y1);
    env->draw(canvas, false);
    if (!video) {
      video =
          std::make_unique<VideoWriter>(args.out, canvas.width_px(), canvas.height_px(), args.fps);
      rgb.resize(std::size_t(canvas.width_px()) * canvas.height_px() * 3);
    }
    canvas.read_rgb(rgb);
    video->add(rgb);
  };
  Json episodes = Json::array();
  for (int k = 0; k < args.episodes; ++k) {
    env->reset(derive_seed(args.seed, k), obs);
    frame();
    double ret = 0;
    int length = 0;
    for (;;) {
      policy.agent->act(obs, action, !args.stochastic);
      const env::StepResult r = env->step(action, obs);
      ret += r.reward;
      ++length;
      frame();
      if (r.done()) {
        episodes.push_back({{"length", length}, {"return", ret}, {"success", r.success}});
        break;
      }
    }
  }
  video->finish();
  std::cout << Json{{"video", args.out},
                    {"env", policy.request.env},
                    {"policy", args.stochastic ? "stochastic" : "greedy"},
                    {"final_policy", policy.finished},
                    {"episodes", episodes}}
                   .dump()
            << "\n";
}

}  // namespace lfgen::cli
