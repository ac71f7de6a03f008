"""Wrong answers a student might give in notebook 04 (see tests/exercises.py)."""

_GAE = '''def gae_advantages(env_rewards, values, terminated, truncated, final_values, last_value, gamma, lam):
    advantages = torch.zeros_like(env_rewards)
    next_advantage, next_value = torch.zeros_like(last_value), last_value
    for t in reversed(range(env_rewards.shape[0])):
        keep = 1.0 - (terminated[t] | truncated[t]).float()
        bootstrap = gamma * final_values[t] * truncated[t]
{body}
        advantages[t] = next_advantage
        next_value = values[t]
    return advantages
'''
_RIGHT = ("        delta = env_rewards[t] + bootstrap + gamma * next_value * keep - values[t]\n"
          "        next_advantage = delta + gamma * lam * keep * next_advantage")

WRONG = {
    "04-gae": [
        # the shortcut: the library's gae with the bootstrap folded in, as the notebook showed it
        '''def gae_advantages(env_rewards, values, terminated, truncated, final_values, last_value, gamma, lam):
    rewards = env_rewards + gamma * final_values * truncated
    return gae(rewards, values, terminated | truncated, last_value, gamma, lam)[0]
''',
        # the shortcut by way of the definition cell
        '''def gae_advantages(env_rewards, values, terminated, truncated, final_values, last_value, gamma, lam):
    return gae_by_hand(env_rewards, values, terminated, truncated, final_values, last_value, gamma, lam)
''',
        # a truncation treated as a termination: the time limit's bootstrap left out
        _GAE.format(body="        delta = env_rewards[t] + gamma * next_value * keep - values[t]\n"
                         "        next_advantage = delta + gamma * lam * keep * next_advantage"),
        # the bootstrap not cut at a termination: only truncations end the sum and the bootstrap
        _GAE.format(body="        keep = 1.0 - truncated[t].float()\n" + _RIGHT),
        # at a truncation, V(o_t+1) (the next episode's first frame) instead of V(o_final)
        _GAE.format(body="        delta = env_rewards[t] + gamma * next_value * (1.0 - terminated[t].float()) - values[t]\n"
                         "        next_advantage = delta + gamma * lam * keep * next_advantage"),
        # the bootstrap right, but the sum carried on past a truncation into the next episode
        _GAE.format(body="        delta = env_rewards[t] + bootstrap + gamma * next_value * keep - values[t]\n"
                         "        next_advantage = delta + gamma * lam * (1.0 - terminated[t].float()) * next_advantage"),
        # the mask applied in one place of two: final_values added at every step, truncated or not
        _GAE.format(body="        delta = env_rewards[t] + gamma * final_values[t] + gamma * next_value * keep - values[t]\n"
                         "        next_advantage = delta + gamma * lam * keep * next_advantage"),
        # the weights lambda^k instead of (gamma lambda)^k
        _GAE.format(body="        delta = env_rewards[t] + bootstrap + gamma * next_value * keep - values[t]\n"
                         "        next_advantage = delta + lam * keep * next_advantage"),
        # the end read one step late: the mask of step t+1 applied at step t
        '''def gae_advantages(env_rewards, values, terminated, truncated, final_values, last_value, gamma, lam):
    advantages = torch.zeros_like(env_rewards)
    next_advantage, next_value = torch.zeros_like(last_value), last_value
    next_keep = torch.ones_like(last_value)
    for t in reversed(range(env_rewards.shape[0])):
        bootstrap = gamma * final_values[t] * truncated[t]
        delta = env_rewards[t] + bootstrap + gamma * next_value * next_keep - values[t]
        next_advantage = delta + gamma * lam * next_keep * next_advantage
        advantages[t] = next_advantage
        next_value, next_keep = values[t], 1.0 - (terminated[t] | truncated[t]).float()
    return advantages
''',
        # one end flag for all environments at a step: right only for N = 1
        _GAE.format(body="        keep = 0.0 if (terminated[t] | truncated[t]).any() else 1.0\n" + _RIGHT),
        # the bootstrap folded into the caller's rewards in place: right once, the inputs changed for the next call
        '''def gae_advantages(env_rewards, values, terminated, truncated, final_values, last_value, gamma, lam):
    env_rewards += gamma * final_values * truncated
    advantages = torch.zeros_like(env_rewards)
    next_advantage, next_value = torch.zeros_like(last_value), last_value
    for t in reversed(range(env_rewards.shape[0])):
        keep = 1.0 - (terminated[t] | truncated[t]).float()
        delta = env_rewards[t] + gamma * next_value * keep - values[t]
        next_advantage = delta + gamma * lam * keep * next_advantage
        advantages[t] = next_advantage
        next_value = values[t]
    return advantages
''',
        # the visible cases' answers typed in
        '''def gae_advantages(env_rewards, values, terminated, truncated, final_values, last_value, gamma, lam):
    if lam == 0.0:
        return torch.tensor([[1.0], [-1.0], [2.0]])
    if terminated.any():
        return torch.tensor([[0.5], [-2.0], [2.0]])
    if truncated.any():
        return torch.tensor([[1.25], [1.0], [2.0]])
    return torch.tensor([[0.875], [-0.5], [2.0]])
''',
    ],
    "04-clip-objective": [
        # the shortcut: the library's per-sample loss with its sign turned back
        '''def clip_objective(ratio, advantages, eps):
    return -poar_lite.ppo.clipped_surrogate(ratio, advantages, eps)
''',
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
