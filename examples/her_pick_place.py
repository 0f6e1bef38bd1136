"""Hindsight experience replay over lfgen's GoalEnv, in PyTorch: DQN + HER ('future' relabelling)
on the pick-and-place LF gridworld (Discrete(7) actions, dict observations), in a 4 x 4 x 2-cell
workspace with one cube; the goal `reach` by default.

  PYTHONPATH=build/python /usr/bin/python3 examples/her_pick_place.py [--steps N] [--seed S]
      [--goal reach|pick|pick_and_place]

The loop is Gymnasium-Robotics' GoalEnv protocol: observations {"observation", "achieved_goal",
"desired_goal"}, and env.compute_reward(achieved, desired, info) recomputes the reward of a
relabelled transition (batched over rows), which equals the reward step() gave for the real
goal. Transitions are stored with their episode; a minibatch transition (of a finished
episode) has its goal replaced, with probability 0.8, by a goal achieved later in the same
episode. Evaluations run the greedy
policy on fixed seeds. It prints one JSON line at the end: steps, greedy success rate, steps
per second. Needs Debian's python3-torch.
"""
import argparse
import copy
import json
import os
import time

import numpy as np
import torch
import torch.nn as nn

import lfgen

HERE = os.path.dirname(os.path.abspath(__file__))
SPEC = os.path.join(HERE, "..", "src", "domains", "pick_place", "pick_place.yaml")


def flat(o):
    return np.concatenate([o["observation"], o["desired_goal"]]).astype(np.float32)


def evaluate(env, q, episodes=20):
    wins = 0
    for k in range(episodes):
        o, _ = env.reset(seed=10_000 + k)
        while True:
            with torch.no_grad():
                a = int(q(torch.from_numpy(flat(o))).argmax())
            o, _, terminated, truncated, info = env.step(a)
            if terminated or truncated:
                wins += bool(info["success"])
                break
    return wins / episodes


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--spec", default=SPEC)
    p.add_argument("--goal", default="reach", choices=["reach", "pick", "pick_and_place"])
    p.add_argument("--steps", type=int, default=30_000)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args()
    torch.manual_seed(args.seed)
    torch.set_num_threads(1)
    rng = np.random.default_rng(args.seed)
    task = {"goal": args.goal, "objects": {
        "workspace": {"class": "wall", "length": 4, "width": 4, "height": 2},
        "cubes": {"class": "object", "count": 1}}}
    env = lfgen.make(args.spec, "lf", task=task, seed=args.seed)
    eval_env = lfgen.make(args.spec, "lf", task=task)
    o, _ = env.reset()
    obs_size, goal_size = o["observation"].size, o["desired_goal"].size
    n_actions = env.action_space.n
    q = nn.Sequential(nn.Linear(obs_size + goal_size, 128), nn.ReLU(), nn.Linear(128, 128),
                      nn.ReLU(), nn.Linear(128, n_actions))
    target = copy.deepcopy(q)
    optimizer = torch.optim.Adam(q.parameters(), lr=1e-3)
    gamma, batch, k_future, tau = 0.98, 128, 4, 0.05
    # The replay: transitions in flat arrays, each with the index one past its episode's last
    # transition (for 'future' goals), filled episode by episode.
    cap = 200_000
    buf = {"o": np.zeros((cap, obs_size), np.float32), "dg": np.zeros((cap, goal_size), np.float32),
           "a": np.zeros(cap, np.int64), "o2": np.zeros((cap, obs_size), np.float32),
           "ag2": np.zeros((cap, goal_size), np.float32), "end": np.zeros(cap, np.int64)}
    size, episode_start = 0, 0
    step, start, successes = 0, time.perf_counter(), []
    while step < args.steps and size < cap:
        eps = max(0.05, 1.0 - step / (0.3 * args.steps))
        if rng.random() < eps:
            a = int(rng.integers(n_actions))
        else:
            with torch.no_grad():
                a = int(q(torch.from_numpy(flat(o))).argmax())
        o2, _, terminated, truncated, info = env.step(a)
        step += 1
        for key, v in (("o", o["observation"]), ("dg", o["desired_goal"]), ("a", a),
                       ("o2", o2["observation"]), ("ag2", o2["achieved_goal"])):
            buf[key][size] = v
        size += 1
        o = o2
        if terminated or truncated:
            buf["end"][episode_start:size] = size
            episode_start = size
            successes.append(bool(info["success"]))
            o, _ = env.reset()
        if len(successes) < 4 or step % 2:
            continue
        # A minibatch of finished episodes' transitions, with hindsight goals: with probability
        # k / (k + 1) the goal achieved at a random later step of the same episode.
        idx = rng.integers(episode_start, size=batch)
        future = rng.integers(idx, buf["end"][idx])
        relabel = rng.random(batch) < k_future / (k_future + 1.0)
        r = {k: buf[k][idx] for k in ("o", "dg", "a", "o2", "ag2")}
        r["dg"] = np.where(relabel[:, None], buf["ag2"][future], r["dg"])
        reward = env.compute_reward(r["ag2"], r["dg"], None)  # the env's own reward, relabelled
        done = env.compute_terminated(r["ag2"], r["dg"], None)  # LF episodes end at success
        x = torch.from_numpy(np.concatenate([r["o"], r["dg"]], 1).astype(np.float32))
        x2 = torch.from_numpy(np.concatenate([r["o2"], r["dg"]], 1).astype(np.float32))
        with torch.no_grad():
            best = q(x2).argmax(1, keepdim=True)  # double Q-learning
            # Rewards -1 a step, +1000 at the goal: scaled to -0.001 / 1.
            y = torch.as_tensor(reward, dtype=torch.float32) / 1000.0 + gamma * (
                1.0 - torch.as_tensor(done, dtype=torch.float32)) * target(x2).gather(1, best).squeeze(1)
        pred = q(x).gather(1, torch.as_tensor(r["a"]).long().unsqueeze(1)).squeeze(1)
        loss = nn.functional.smooth_l1_loss(pred, y)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        with torch.no_grad():
            for pt, pq in zip(target.parameters(), q.parameters()):
                pt.mul_(1 - tau).add_(tau * pq)
    seconds = time.perf_counter() - start
    print(json.dumps({"steps": step, "goal": args.goal, "episodes": len(successes),
                      "training_success_last_100": round(float(np.mean(successes[-100:] or [0])), 3),
                      "greedy_success": evaluate(eval_env, q),
                      "steps_per_second": round(step / seconds, 1)}))


if __name__ == "__main__":
    main()
