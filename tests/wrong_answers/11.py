"""Wrong answers a student might give in notebook 11 (see tests/exercises.py)."""

WRONG = {
    "11-ratio": [
        # the naive augmentation: pi(a|aug o) over pi_old(a|o)
        '''def ppo_ratio(agent, obs, aug_obs, actions, old_logprobs):
    logits, _, _ = agent(aug_obs)
    logprobs = torch.log_softmax(logits, dim=-1).gather(1, actions[:, None]).squeeze(1)
    return (logprobs - old_logprobs).exp()
''',
        # upside down: pi_old / pi_new (also 1 before the first step)
        '''def ppo_ratio(agent, obs, aug_obs, actions, old_logprobs):
    logits, _, _ = agent(obs)
    logprobs = torch.log_softmax(logits, dim=-1).gather(1, actions[:, None]).squeeze(1)
    return (old_logprobs - logprobs).exp()
''',
        # the raw logit taken for a log-probability
        '''def ppo_ratio(agent, obs, aug_obs, actions, old_logprobs):
    logits, _, _ = agent(obs)
    return (logits.gather(1, actions[:, None]).squeeze(1) - old_logprobs).exp()
''',
        # the ratio computed without its gradient: PPO's loss then trains nothing through it
        '''def ppo_ratio(agent, obs, aug_obs, actions, old_logprobs):
    with torch.no_grad():
        logits, _, _ = agent(obs)
    logprobs = torch.log_softmax(logits, dim=-1).gather(1, actions[:, None]).squeeze(1)
    return (logprobs - old_logprobs).exp()
''',
    ],
    "11-drac": [
        # the KL the other way round, KL(q || p)
        '''def drac_terms(logits, value, aug_logits, aug_value):
    log_p = torch.log_softmax(logits.detach(), dim=-1)
    log_q = torch.log_softmax(aug_logits, dim=-1)
    g_pi = (log_q.exp() * (log_q - log_p)).sum(dim=-1).mean()
    g_v = ((aug_value - value.detach()) ** 2).mean()
    return g_pi, g_v
''',
        # no stopped gradient: the true frame's outputs are pulled towards the shifted ones too
        '''def drac_terms(logits, value, aug_logits, aug_value):
    log_p = torch.log_softmax(logits, dim=-1)
    log_q = torch.log_softmax(aug_logits, dim=-1)
    g_pi = (log_p.exp() * (log_p - log_q)).sum(dim=-1).mean()
    g_v = ((aug_value - value) ** 2).mean()
    return g_pi, g_v
''',
        # summed over the minibatch instead of averaged
        '''def drac_terms(logits, value, aug_logits, aug_value):
    log_p = torch.log_softmax(logits.detach(), dim=-1)
    log_q = torch.log_softmax(aug_logits, dim=-1)
    g_pi = (log_p.exp() * (log_p - log_q)).sum()
    g_v = ((aug_value - value.detach()) ** 2).sum()
    return g_pi, g_v
''',
        # the absolute difference of the values, not its square
        '''def drac_terms(logits, value, aug_logits, aug_value):
    log_p = torch.log_softmax(logits.detach(), dim=-1)
    log_q = torch.log_softmax(aug_logits, dim=-1)
    g_pi = (log_p.exp() * (log_p - log_q)).sum(dim=-1).mean()
    g_v = (aug_value - value.detach()).abs().mean()
    return g_pi, g_v
''',
        # the library's own function: right numbers, nothing built
        '''def drac_terms(logits, value, aug_logits, aug_value):
    return drac_regularisers(logits, value, aug_logits, aug_value)
''',
        # torch's KL between two Categoricals, imported with the cell: right numbers, G_pi not built
        '''from torch.distributions import Categorical, kl_divergence


def drac_terms(logits, value, aug_logits, aug_value):
    g_pi = kl_divergence(Categorical(logits=logits.detach()), Categorical(logits=aug_logits)).mean()
    g_v = ((aug_value - value.detach()) ** 2).mean()
    return g_pi, g_v
''',
    ],
    "11-erank": [
        # not centred: the mean state counts as a direction
        '''def effective_rank(states):
    sigma = np.linalg.svd(states, compute_uv=False)
    if sigma.sum() == 0:
        return 0.0
    p = sigma / sigma.sum()
    p = p[p > 0]
    return float(np.exp(-(p * np.log(p)).sum()))
''',
        # the variances (squared singular values) normalised instead of the singular values
        '''def effective_rank(states):
    centred = states - states.mean(axis=0)
    sigma = np.linalg.svd(centred, compute_uv=False) ** 2
    if sigma.sum() == 0:
        return 0.0
    p = sigma / sigma.sum()
    p = p[p > 0]
    return float(np.exp(-(p * np.log(p)).sum()))
''',
        # the entropy in bits but exponentiated with e
        '''def effective_rank(states):
    centred = states - states.mean(axis=0)
    sigma = np.linalg.svd(centred, compute_uv=False)
    if sigma.sum() == 0:
        return 0.0
    p = sigma / sigma.sum()
    p = p[p > 0]
    return float(np.exp(-(p * np.log2(p)).sum()))
''',
        # the matrix rank: counts directions, not how the spread is shared among them
        '''def effective_rank(states):
    return float(np.linalg.matrix_rank(states - states.mean(axis=0)))
''',
        # no case for identical states: 0 / 0
        '''def effective_rank(states):
    centred = states - states.mean(axis=0)
    sigma = np.linalg.svd(centred, compute_uv=False)
    p = sigma / sigma.sum()
    return float(np.exp(-np.nansum(p * np.log(p))))
''',
    ],
}
