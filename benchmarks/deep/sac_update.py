#!/usr/bin/env python3
"""SAC gradient updates per second in PyTorch Python, CleanRL style (sac_continuous_action.py),
as the reference for bench_deep's BM_Update/sac.

Same problem as the C++ benchmark: obs dim 17, act dim 6 (cheetah-run), batch 256, twin critic
and tanh-Gaussian actor with hidden [256, 256] ReLU, log-std clipped to [-10, 2], Adam 3e-4 for
actor, critics and log α, auto-tuned α toward H̄ = -|A|, Polyak τ = 0.005 every update, γ = 0.99,
batches pre-sampled from a buffer of 10000 random transitions.

Differences from CleanRL's script, so that the FLOPs match the C++ SacLearner::update: the actor
and α are updated every step (CleanRL's policy_frequency = 2 runs 2 actor steps every 2nd
update, the same average), the α loss reuses the actor step's log π (CleanRL re-samples the
policy under no_grad), and log-std is clamped (CleanRL rescales a tanh).

Two variants are timed per thread count:
  cleanrl:    actor_loss.backward() (also computes the critics' weight gradients, then discarded);
  actor-grad: torch.autograd.grad(actor_loss, actor params) like the C++ code.

Prints one line per thread count:
  python_sac threads=N updates_per_s=X actor_grad_updates_per_s=Y
Needs Debian's python3-torch (/usr/bin/python3).
"""

import argparse
import math
import time

import torch
import torch.nn as nn
import torch.nn.functional as F

OBS, ACT, HIDDEN, BATCH, BUFFER = 17, 6, 256, 256, 10000
LR, GAMMA, TAU = 3e-4, 0.99, 0.005
LOG_STD_MIN, LOG_STD_MAX = -10.0, 2.0


class SoftQNetwork(nn.Module):
    def __init__(self):
        super().__init__()
        self.fc1 = nn.Linear(OBS + ACT, HIDDEN)
        self.fc2 = nn.Linear(HIDDEN, HIDDEN)
        self.fc3 = nn.Linear(HIDDEN, 1)

    def forward(self, x, a):
        x = torch.cat([x, a], 1)
        x = F.relu(self.fc1(x))
        x = F.relu(self.fc2(x))
        return self.fc3(x)


class Actor(nn.Module):
    def __init__(self):
        super().__init__()
        self.fc1 = nn.Linear(OBS, HIDDEN)
        self.fc2 = nn.Linear(HIDDEN, HIDDEN)
        self.fc_mean = nn.Linear(HIDDEN, ACT)
        self.fc_logstd = nn.Linear(HIDDEN, ACT)

    def forward(self, x):
        x = F.relu(self.fc1(x))
        x = F.relu(self.fc2(x))
        mean = self.fc_mean(x)
        log_std = torch.clamp(self.fc_logstd(x), LOG_STD_MIN, LOG_STD_MAX)
        return mean, log_std

    def get_action(self, x):
        mean, log_std = self(x)
        std = log_std.exp()
        normal = torch.distributions.Normal(mean, std)
        x_t = normal.rsample()
        y_t = torch.tanh(x_t)
        log_prob = normal.log_prob(x_t)
        log_prob -= torch.log(1 - y_t.pow(2) + 1e-6)
        return y_t, log_prob.sum(1, keepdim=True)


class Sac:
    def __init__(self, actor_grad_only):
        self.actor_grad_only = actor_grad_only
        self.actor = Actor()
        self.qf1, self.qf2 = SoftQNetwork(), SoftQNetwork()
        self.qf1_target, self.qf2_target = SoftQNetwork(), SoftQNetwork()
        self.qf1_target.load_state_dict(self.qf1.state_dict())
        self.qf2_target.load_state_dict(self.qf2.state_dict())
        for p in list(self.qf1_target.parameters()) + list(self.qf2_target.parameters()):
            p.requires_grad_(False)
        self.q_optimizer = torch.optim.Adam(
            list(self.qf1.parameters()) + list(self.qf2.parameters()), lr=LR)
        self.actor_optimizer = torch.optim.Adam(list(self.actor.parameters()), lr=LR)
        self.target_entropy = -float(ACT)
        self.log_alpha = torch.zeros(1, requires_grad=True)
        self.alpha = self.log_alpha.exp().item()
        self.a_optimizer = torch.optim.Adam([self.log_alpha], lr=LR)
        self.actor_params = list(self.actor.parameters())
        self.pairs = list(zip(
            list(self.qf1.parameters()) + list(self.qf2.parameters()),
            list(self.qf1_target.parameters()) + list(self.qf2_target.parameters())))

    def update(self, obs, actions, rewards, next_obs, dones):
        with torch.no_grad():
            next_actions, next_log_pi = self.actor.get_action(next_obs)
            qf1_next = self.qf1_target(next_obs, next_actions)
            qf2_next = self.qf2_target(next_obs, next_actions)
            min_qf_next = torch.min(qf1_next, qf2_next) - self.alpha * next_log_pi
            next_q = rewards.flatten() + (1 - dones.flatten()) * GAMMA * min_qf_next.view(-1)

        qf1_a = self.qf1(obs, actions).view(-1)
        qf2_a = self.qf2(obs, actions).view(-1)
        qf_loss = F.mse_loss(qf1_a, next_q) + F.mse_loss(qf2_a, next_q)
        self.q_optimizer.zero_grad()
        qf_loss.backward()
        self.q_optimizer.step()

        with torch.no_grad():
            for param, target_param in self.pairs:
                target_param.data.mul_(1 - TAU).add_(param.data, alpha=TAU)

        pi, log_pi = self.actor.get_action(obs)
        min_qf_pi = torch.min(self.qf1(obs, pi), self.qf2(obs, pi))
        actor_loss = ((self.alpha * log_pi) - min_qf_pi).mean()
        self.actor_optimizer.zero_grad()
        if self.actor_grad_only:
            grads = torch.autograd.grad(actor_loss, self.actor_params)
            for p, g in zip(self.actor_params, grads):
                p.grad = g
        else:
            actor_loss.backward()
        self.actor_optimizer.step()

        alpha_loss = (-self.log_alpha.exp() * (log_pi.detach() + self.target_entropy)).mean()
        self.a_optimizer.zero_grad()
        alpha_loss.backward()
        self.a_optimizer.step()
        self.alpha = self.log_alpha.exp().item()


def random_batches(n_batches):
    g = torch.Generator().manual_seed(20260705)
    obs = torch.randn(BUFFER, OBS, generator=g)
    act = torch.rand(BUFFER, ACT, generator=g) * 2 - 1
    nxt = obs + 0.1 * torch.randn(BUFFER, OBS, generator=g)
    rew = torch.rand(BUFFER, generator=g)
    done = (torch.rand(BUFFER, generator=g) < 0.01).float()
    out = []
    for _ in range(n_batches):
        i = torch.randint(0, BUFFER, (BATCH,), generator=g)
        out.append((obs[i], act[i], rew[i], nxt[i], done[i]))
    return out


def time_updates(actor_grad_only, batches, warmup, seconds):
    torch.manual_seed(1)
    sac = Sac(actor_grad_only)
    # Warm-up: `warmup` updates or 2 s, whichever comes first (an oversubscribed 2-thread run can
    # be slower than 1 update/s).
    start = time.perf_counter()
    for k in range(warmup):
        sac.update(*batches[k % len(batches)])
        if time.perf_counter() - start > 2.0:
            break
    n, start = 0, time.perf_counter()
    while True:
        sac.update(*batches[n % len(batches)])
        n += 1
        elapsed = time.perf_counter() - start
        if elapsed >= seconds and n >= 3:
            return n / elapsed


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--seconds", type=float, default=3.0, help="timed seconds per variant")
    parser.add_argument("--warmup", type=int, default=20)
    args = parser.parse_args()
    batches = random_batches(32)
    print(f"# torch {torch.__version__}, cpu capability {torch.backends.cpu.get_cpu_capability()}"
          if hasattr(torch.backends, "cpu") else f"# torch {torch.__version__}")
    for threads in args.threads:
        torch.set_num_threads(threads)
        cleanrl = time_updates(False, batches, args.warmup, args.seconds)
        actor_grad = time_updates(True, batches, args.warmup, args.seconds)
        assert math.isfinite(cleanrl) and math.isfinite(actor_grad)
        print(f"python_sac threads={torch.get_num_threads()} updates_per_s={cleanrl:.1f} "
              f"actor_grad_updates_per_s={actor_grad:.1f}", flush=True)


if __name__ == "__main__":
    main()
