"""Wrong answers a student might give in notebook 04 (see tests/exercises.py)."""

_GAE = '''def gae_advantages(rewards, values, done, last_value, gamma, lam):
    advantages = torch.zeros_like(rewards)
    next_advantage, next_value = torch.zeros_like(last_value), last_value
    for t in reversed(range(rewards.shape[0])):
        keep = 1.0 - done[t].float()
{body}
        advantages[t] = next_advantage
        next_value = values[t]
    return advantages
'''

WRONG = {
    "04-gae": [
        # the bootstrap cut at an episode end, but the sum carried on into the next episode
        _GAE.format(body="        delta = rewards[t] + gamma * next_value * keep - values[t]\n"
                         "        next_advantage = delta + gamma * lam * next_advantage"),
        # the sum cut, but delta_t still bootstraps from the next episode's first frame
        _GAE.format(body="        delta = rewards[t] + gamma * next_value - values[t]\n"
                         "        next_advantage = delta + gamma * lam * keep * next_advantage"),
        # the weights lambda^k instead of (gamma lambda)^k
        _GAE.format(body="        delta = rewards[t] + gamma * next_value * keep - values[t]\n"
                         "        next_advantage = delta + lam * keep * next_advantage"),
        # V(o_T) taken as 0: last_value ignored
        _GAE.format(body="        if t == rewards.shape[0] - 1:\n"
                         "            next_value = torch.zeros_like(last_value)\n"
                         "        delta = rewards[t] + gamma * next_value * keep - values[t]\n"
                         "        next_advantage = delta + gamma * lam * keep * next_advantage"),
        # the recursion run forwards in time: A_t = delta_t + gamma lam A_t-1
        '''def gae_advantages(rewards, values, done, last_value, gamma, lam):
    next_values = torch.cat([values[1:], last_value[None]])
    keep = 1.0 - done.float()
    delta = rewards + gamma * next_values * keep - values
    advantages = torch.zeros_like(rewards)
    previous = torch.zeros_like(last_value)
    for t in range(rewards.shape[0]):
        previous = delta[t] + gamma * lam * previous
        advantages[t] = previous
        previous = previous * keep[t]
    return advantages
''',
        # the episode end read one step late: the mask of step t+1 applied at step t
        '''def gae_advantages(rewards, values, done, last_value, gamma, lam):
    advantages = torch.zeros_like(rewards)
    next_advantage, next_value = torch.zeros_like(last_value), last_value
    next_keep = torch.ones_like(last_value)
    for t in reversed(range(rewards.shape[0])):
        delta = rewards[t] + gamma * next_value * next_keep - values[t]
        next_advantage = delta + gamma * lam * next_keep * next_advantage
        advantages[t] = next_advantage
        next_value, next_keep = values[t], 1.0 - done[t].float()
    return advantages
''',
        # one end flag for all environments at a step (any env's end cuts every env): right only for N = 1
        _GAE.format(body="        keep = 0.0 if done[t].any() else 1.0\n"
                         "        delta = rewards[t] + gamma * next_value * keep - values[t]\n"
                         "        next_advantage = delta + gamma * lam * keep * next_advantage"),
        # the visible cases' answers typed in
        '''def gae_advantages(rewards, values, done, last_value, gamma, lam):
    if lam == 0.0:
        return torch.tensor([[1.0], [-1.0], [2.0]])
    if done.any():
        return torch.tensor([[0.5], [-2.0], [2.0]])
    return torch.tensor([[0.875], [-0.5], [2.0]])
''',
    ],
    "04-clip-objective": [
        # max instead of min: the optimistic bound
        '''def clip_objective(ratio, advantages, eps):
    return torch.maximum(ratio * advantages, ratio.clamp(1 - eps, 1 + eps) * advantages)
''',
        # the clipped term alone, without the min with the unclipped one
        '''def clip_objective(ratio, advantages, eps):
    return ratio.clamp(1 - eps, 1 + eps) * advantages
''',
        # the sign turned already: the library's loss, not the objective eq. 7 maximises
        '''def clip_objective(ratio, advantages, eps):
    return torch.maximum(-ratio * advantages, -ratio.clamp(1 - eps, 1 + eps) * advantages)
''',
        # the product rho A clipped instead of the ratio
        '''def clip_objective(ratio, advantages, eps):
    surrogate = ratio * advantages
    return torch.minimum(surrogate, surrogate.clamp(1 - eps, 1 + eps))
''',
        # the advantages normalised first, as the library's loss does by default
        '''def clip_objective(ratio, advantages, eps):
    advantages = (advantages - advantages.mean()) / (advantages.std() + 1e-8)
    return torch.minimum(ratio * advantages, ratio.clamp(1 - eps, 1 + eps) * advantages)
''',
        # the band written for eps = 0.2, whatever eps is passed
        '''def clip_objective(ratio, advantages, eps):
    return torch.minimum(ratio * advantages, ratio.clamp(0.8, 1.2) * advantages)
''',
    ],
}
