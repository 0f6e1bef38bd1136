"""PPO in PyTorch on lfgen.VectorEnv, in one file in the style of CleanRL's ppo.py.

Trains on the crafter LF gridworld (a navigate task in a 6 x 6 arena by default, the quick
start's task) until lfgen's stop criterion holds, with `lfgen train`'s PPO settings (64 envs x
128 steps a batch, 4 epochs of 4 minibatches, Adam 3e-4, gamma 0.99, GAE 0.95, clip 0.2, entropy
0.01, value 0.5, gradient norm 0.5, rewards divided by the running std of the discounted return
and clipped to +-10, two 64 x 64 ReLU MLPs). It prints one JSON line at the end: the steps to
the threshold, the final success rate, and the steps per second.

  PYTHONPATH=build/python /usr/bin/python3 examples/ppo_crafter.py [--steps N] [--seed S]
      [--task TASK.json] [--spec SPEC]

The stop criterion is lfgen's (src/rl/criterion.h): at least 30 episodes, and a success rate
above 0.85 over the last 10 and the last 40, the episodes taken in the order they started, each
once nothing that started at or before it is still running. Needs Debian's python3-torch.
"""
import argparse
import json
import os
import time

import numpy as np
import torch
import torch.nn as nn

import lfgen

HERE = os.path.dirname(os.path.abspath(__file__))
SPEC = os.path.join(HERE, "..", "src", "domains", "crafter", "crafter.yaml")
TASK = {"goal": "navigate",
        "objects": {"arena": {"class": "wall", "width": 6, "height": 6},
                    "trees": {"class": "tree", "count": 1}}}


class Criterion:
    """lfgen's stop criterion over the episodes in the order they started."""

    def __init__(self, num_envs, min_episodes=30, windows=(10, 40), threshold=0.85):
        self.start = np.zeros(num_envs, dtype=np.int64)  # running episodes' start steps
        self.pending = []  # (start, env, success) of ended episodes not yet released
        self.released = []
        self.min_episodes, self.windows, self.threshold = min_episodes, windows, threshold

    def update(self, step, ended, success):
        """After a batch step (`step` env steps taken so far): ended/success per env."""
        for i in np.flatnonzero(ended):
            self.pending.append((int(self.start[i]), int(i), bool(success[i])))
            self.start[i] = step
        oldest = self.start.min()
        ready = sorted(e for e in self.pending if e[0] < oldest)
        if ready:
            self.pending = [e for e in self.pending if e[0] >= oldest]
            self.released += [s for _, _, s in ready]

    def rate(self, window):
        last = self.released[-window:]
        return sum(last) / max(len(last), 1)

    def holds(self):
        return len(self.released) >= self.min_episodes and all(
            self.rate(w) > self.threshold for w in self.windows)


def mlp(inputs, outputs, std=np.sqrt(2)):
    def layer(i, o, s):
        lin = nn.Linear(i, o)
        nn.init.orthogonal_(lin.weight, s)
        nn.init.constant_(lin.bias, 0.0)
        return lin
    return nn.Sequential(layer(inputs, 64, std), nn.ReLU(), layer(64, 64, std), nn.ReLU(),
                         layer(64, outputs, 1.0 if outputs == 1 else 0.01))


class Agent(nn.Module):
    def __init__(self, obs_size, actions):
        super().__init__()
        self.critic = mlp(obs_size, 1)
        self.actor = mlp(obs_size, actions)

    def value(self, x):
        return self.critic(x).squeeze(-1)

    def act(self, x, action=None):
        dist = torch.distributions.Categorical(logits=self.actor(x))
        if action is None:
            action = dist.sample()
        return action, dist.log_prob(action), dist.entropy(), self.value(x)


class ReturnNormalizer:
    """Rewards divided by the running std of the discounted return, then clipped."""

    def __init__(self, n, gamma, clip=10.0):
        self.ret = np.zeros(n)
        self.count, self.mean, self.var = 1e-4, 0.0, 1.0
        self.gamma, self.clip = gamma, clip

    def __call__(self, reward, done):
        self.ret = self.ret * self.gamma + reward
        b_mean, b_var, b_count = self.ret.mean(), self.ret.var(), len(self.ret)
        delta, total = b_mean - self.mean, self.count + b_count
        self.mean += delta * b_count / total
        self.var = (self.var * self.count + b_var * b_count + delta**2 * self.count * b_count / total) / total
        self.count = total
        self.ret[done] = 0.0
        return np.clip(reward / np.sqrt(self.var + 1e-8), -self.clip, self.clip)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--spec", default=SPEC)
    p.add_argument("--task", help="task file (JSON); default: navigate in 6 x 6, one tree")
    p.add_argument("--steps", type=int, default=400_000, help="env step budget")
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args()
    num_envs, rollout, epochs, minibatches = 64, 128, 4, 4
    gamma, lam, clip, ent_coef, vf_coef, max_grad = 0.99, 0.95, 0.2, 0.01, 0.5, 0.5
    torch.manual_seed(args.seed)
    torch.set_num_threads(1)  # as `lfgen train` (one intra-op thread)

    task = TASK if args.task is None else lfgen.Task.load(args.task)
    envs = lfgen.VectorEnv(args.spec, "lf", num_envs=num_envs, task=task, seed=args.seed)
    obs_size = envs.single_observation_space.shape[0]
    agent = Agent(obs_size, envs.single_action_space.n)
    optimizer = torch.optim.Adam(agent.parameters(), lr=3e-4, eps=1e-5)
    normalize = ReturnNormalizer(num_envs, gamma)
    criterion = Criterion(num_envs)

    obs_buf = torch.zeros((rollout, num_envs, obs_size))
    act_buf = torch.zeros((rollout, num_envs), dtype=torch.long)
    logp_buf, rew_buf, done_buf, val_buf = (torch.zeros((rollout, num_envs)) for _ in range(4))
    next_obs = torch.from_numpy(envs.reset()[0])
    step, start = 0, time.perf_counter()
    while step < args.steps and not criterion.holds():
        for t in range(rollout):
            obs_buf[t] = next_obs
            with torch.no_grad():
                action, logp, _, value = agent.act(next_obs)
            obs, reward, terminated, truncated, info = envs.step(action.numpy())
            step += num_envs
            done = terminated | truncated
            reward = normalize(reward, done)
            if truncated.any():  # bootstrap from the truncated episodes' last observations
                idx = np.flatnonzero(truncated)
                final = torch.from_numpy(np.stack(info["final_obs"][idx]))
                with torch.no_grad():
                    reward[idx] += gamma * agent.value(final).numpy()
            act_buf[t], logp_buf[t], val_buf[t] = action, logp, value
            rew_buf[t] = torch.as_tensor(reward, dtype=torch.float32)
            done_buf[t] = torch.as_tensor(done, dtype=torch.float32)
            next_obs = torch.from_numpy(obs)
            if done.any():
                criterion.update(step, done, info["episode"]["success"])
        # GAE over the rollout (same-step autoreset: done[t] ends the episode of step t).
        with torch.no_grad():
            next_value = agent.value(next_obs)
            adv = torch.zeros_like(rew_buf)
            last = torch.zeros(num_envs)
            for t in reversed(range(rollout)):
                nv = next_value if t == rollout - 1 else val_buf[t + 1]
                nonterminal = 1.0 - done_buf[t]
                delta = rew_buf[t] + gamma * nv * nonterminal - val_buf[t]
                last = delta + gamma * lam * nonterminal * last
                adv[t] = last
            ret = adv + val_buf
        b_obs, b_act = obs_buf.reshape(-1, obs_size), act_buf.reshape(-1)
        b_logp, b_adv, b_ret = logp_buf.reshape(-1), adv.reshape(-1), ret.reshape(-1)
        batch = rollout * num_envs
        size = batch // minibatches
        for _ in range(epochs):
            order = torch.randperm(batch)
            for k in range(0, batch, size):
                mb = order[k:k + size]
                _, logp, entropy, value = agent.act(b_obs[mb], b_act[mb])
                ratio = (logp - b_logp[mb]).exp()
                a = b_adv[mb]
                a = (a - a.mean()) / (a.std() + 1e-8)
                pg = torch.max(-a * ratio, -a * ratio.clamp(1 - clip, 1 + clip)).mean()
                v_loss = 0.5 * ((value - b_ret[mb]) ** 2).mean()
                loss = pg + vf_coef * v_loss - ent_coef * entropy.mean()
                optimizer.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(agent.parameters(), max_grad)
                optimizer.step()
    seconds = time.perf_counter() - start
    print(json.dumps({"steps": step, "reached_threshold": criterion.holds(),
                      "episodes": len(criterion.released),
                      "success_rate_last_40": round(criterion.rate(40), 3),
                      "steps_per_second": round(step / seconds, 1)}))


if __name__ == "__main__":
    main()
