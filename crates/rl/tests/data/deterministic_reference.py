"""Reference updates of TD3 and DDPG, written from the equations (SPEC.md Eq. 4.24-4.26) and
SB3 2.2.1's documented behaviour, in float64 numpy with hand-written backpropagation: no deep
learning library, so an independent truth for the Rust updates (crates/rl/src/algorithms/td3.rs, ddpg.rs).

    python3 crates/rl/tests/data/deterministic_reference.py > crates/rl/tests/data/deterministic_reference.json

What one update does (SB3 TD3.train; DDPG is TD3 with one critic, policy_delay 1 and no
target smoothing):
  y = r + gamma (1 - d) min_i Q'_i(s', mu'(s'))            (smoothing noise 0 here)
  critic loss  sum_i mean (Q_i(s, a) - y)^2, one Adam step on every critic
  every policy_delay-th update: actor loss -mean Q_1(s, mu(s)) with the updated critic,
  one Adam step on the actor, then theta' <- tau theta + (1 - tau) theta' for critics and actor.
Adam is PyTorch's: m = b1 m + (1-b1) g, v = b2 v + (1-b2) g^2,
p -= lr (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps).
Layers are y = x W + b with W of shape (in, out), Burn's layout; ReLU between layers; the actor
ends in tanh, the critics are linear at the output.
"""
import json

import numpy as np

OBS, ACT, HIDDEN, BATCH = 3, 2, [5, 4], 6
# Adam's epsilon is 1e-4 here, not PyTorch's 1e-8: a gradient that cancels to ~1e-8 (it
# happens: a ReLU unit active on few samples) makes Adam's step g / (|g| + eps) depend on the
# last digits of g, which float32 and float64 do not share. With 1e-4 the step is a smooth
# function of the gradient and the two agree to ~1e-7; the update's logic is the same.
B1, B2, EPS = 0.9, 0.999, 1e-4


def linear(rng, i, o):
    bound = 1.0 / np.sqrt(i)
    return {"w": rng.uniform(-bound, bound, (i, o)), "b": rng.uniform(-bound, bound, o)}


def mlp(rng, sizes):
    return [linear(rng, a, b) for a, b in zip(sizes[:-1], sizes[1:])]


def forward(net, x, tanh_out):
    hs, pre = [x], []
    for k, layer in enumerate(net):
        z = hs[-1] @ layer["w"] + layer["b"]
        pre.append(z)
        if k < len(net) - 1:
            hs.append(np.maximum(z, 0.0))
        else:
            hs.append(np.tanh(z) if tanh_out else z)
    return hs, pre


def backward(net, hs, pre, d_out, tanh_out):
    """Gradients of the layers and of the input, given dL/d(output)."""
    grads = [None] * len(net)
    d = d_out
    for k in reversed(range(len(net))):
        if k == len(net) - 1:
            if tanh_out:
                d = d * (1.0 - hs[k + 1] ** 2)
        else:
            d = d * (pre[k] > 0.0)
        grads[k] = {"w": hs[k].T @ d, "b": d.sum(axis=0)}
        d = d @ net[k]["w"].T
    return grads, d


class Adam:
    def __init__(self, net, lr):
        self.lr, self.t = lr, 0
        self.m = [{k: np.zeros_like(v) for k, v in layer.items()} for layer in net]
        self.v = [{k: np.zeros_like(v) for k, v in layer.items()} for layer in net]

    def step(self, net, grads):
        self.t += 1
        for layer, g, m, v in zip(net, grads, self.m, self.v):
            for k in layer:
                m[k] = B1 * m[k] + (1 - B1) * g[k]
                v[k] = B2 * v[k] + (1 - B2) * g[k] ** 2
                m_hat = m[k] / (1 - B1**self.t)
                v_hat = v[k] / (1 - B2**self.t)
                layer[k] = layer[k] - self.lr * m_hat / (np.sqrt(v_hat) + EPS)


def copy(net):
    return [{k: v.copy() for k, v in layer.items()} for layer in net]


def polyak(online, target, tau):
    for lo, lt in zip(online, target):
        for k in lt:
            lt[k] = tau * lo[k] + (1 - tau) * lt[k]


def as_json(net):
    return [{"w": layer["w"].ravel().tolist(), "b": layer["b"].tolist(),
             "in": layer["w"].shape[0], "out": layer["w"].shape[1]} for layer in net]


def case(seed, n_critics, policy_delay, updates, gamma=0.9, tau=0.1, lr=1e-2):
    rng = np.random.default_rng(seed)
    actor = mlp(rng, [OBS] + HIDDEN + [ACT])
    critics = [mlp(rng, [OBS + ACT] + HIDDEN + [1]) for _ in range(n_critics)]
    out = {"gamma": gamma, "tau": tau, "learning_rate": lr, "adam_epsilon": EPS,
           "n_critics": n_critics, "policy_delay": policy_delay, "hidden": HIDDEN,
           "obs_dim": OBS, "act_dim": ACT,
           "actor": as_json(actor), "critics": [as_json(c) for c in critics]}
    actor_t, critics_t = copy(actor), [copy(c) for c in critics]
    actor_opt = Adam(actor, lr)
    critic_opts = [Adam(c, lr) for c in critics]
    batches, steps = [], []
    for n in range(1, updates + 1):
        obs = rng.uniform(-1, 1, (BATCH, OBS))
        next_obs = rng.uniform(-1, 1, (BATCH, OBS))
        actions = rng.uniform(-1, 1, (BATCH, ACT))
        rewards = rng.uniform(-1, 0, BATCH)
        terminated = (rng.uniform(0, 1, BATCH) < 0.3).astype(float)
        batches.append({"obs": obs.ravel().tolist(), "next_obs": next_obs.ravel().tolist(),
                        "actions": actions.ravel().tolist(), "rewards": rewards.tolist(),
                        "terminated": terminated.tolist()})
        # Targets (Eq. 4.26 with zero smoothing noise; DDPG Eq. 4.24 with one critic).
        next_a = np.clip(forward(actor_t, next_obs, True)[0][-1], -1, 1)
        x_next = np.concatenate([next_obs, next_a], axis=1)
        next_q = np.min([forward(c, x_next, False)[0][-1] for c in critics_t], axis=0)[:, 0]
        y = rewards + gamma * (1 - terminated) * next_q
        # Critics.
        x = np.concatenate([obs, actions], axis=1)
        critic_loss = 0.0
        for c, opt in zip(critics, critic_opts):
            hs, pre = forward(c, x, False)
            q = hs[-1][:, 0]
            critic_loss += np.mean((q - y) ** 2)
            grads, _ = backward(c, hs, pre, (2.0 * (q - y) / BATCH)[:, None], False)
            opt.step(c, grads)
        step = {"critic_loss": critic_loss, "actor_loss": None}
        # Delayed actor and targets.
        if n % policy_delay == 0:
            hs_a, pre_a = forward(actor, obs, True)
            pi = hs_a[-1]
            hs_q, pre_q = forward(critics[0], np.concatenate([obs, pi], axis=1), False)
            step["actor_loss"] = -np.mean(hs_q[-1])
            _, d_x = backward(critics[0], hs_q, pre_q, np.full((BATCH, 1), -1.0 / BATCH), False)
            grads, _ = backward(actor, hs_a, pre_a, d_x[:, OBS:], True)
            actor_opt.step(actor, grads)
            for c, ct in zip(critics, critics_t):
                polyak(c, ct, tau)
            polyak(actor, actor_t, tau)
        steps.append(step)
    out.update({"batches": batches, "steps": steps, "final": {
        "actor": as_json(actor), "actor_target": as_json(actor_t),
        "critics": [as_json(c) for c in critics],
        "critic_targets": [as_json(c) for c in critics_t]}})
    return out


def check_backward():
    """The hand-written backward agrees with central differences (so the reference is right)."""
    rng = np.random.default_rng(0)
    for tanh_out in (False, True):
        net = mlp(rng, [OBS + ACT] + HIDDEN + [2])
        x = rng.uniform(-1, 1, (BATCH, OBS + ACT))
        w_out = rng.uniform(-1, 1, (BATCH, 2))
        loss = lambda n, x_: np.sum(forward(n, x_, tanh_out)[0][-1] * w_out)
        hs, pre = forward(net, x, tanh_out)
        grads, d_x = backward(net, hs, pre, w_out, tanh_out)
        h = 1e-6
        for k, layer in enumerate(net):
            for name in layer:
                it = np.nditer(layer[name], flags=["multi_index"])
                for _ in it:
                    idx = it.multi_index
                    plus, minus = copy(net), copy(net)
                    plus[k][name][idx] += h
                    minus[k][name][idx] -= h
                    fd = (loss(plus, x) - loss(minus, x)) / (2 * h)
                    assert abs(fd - grads[k][name][idx]) < 1e-6, (k, name, idx)
        for idx in np.ndindex(x.shape):
            plus, minus = x.copy(), x.copy()
            plus[idx] += h
            minus[idx] -= h
            fd = (loss(net, plus) - loss(net, minus)) / (2 * h)
            assert abs(fd - d_x[idx]) < 1e-6, idx


check_backward()
print(json.dumps({"td3": case(1, n_critics=2, policy_delay=2, updates=6),
                  "ddpg": case(2, n_critics=1, policy_delay=1, updates=4)}, indent=None))
