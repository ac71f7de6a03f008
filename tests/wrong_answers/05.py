"""Wrong answers a student might give in notebook 05 (see tests/exercises.py)."""

WRONG = {
    "05-chance-level": [
        # ln K whatever the counts: right only when the actions are uniform
        '''def chance_cross_entropy(counts):
    return float(np.log(len(counts)))
''',
        # ln of the number of actions that occur: right for equal counts only
        '''def chance_cross_entropy(counts):
    return float(np.log(np.count_nonzero(counts)))
''',
        # 0 ln 0 left in the sum: nan as soon as one action never occurs
        '''def chance_cross_entropy(counts):
    p = np.asarray(counts, dtype=float) / np.sum(counts)
    return float(-(p * np.log(p)).sum())
''',
        # in bits (log base 2) instead of nats
        '''def chance_cross_entropy(counts):
    counts = np.asarray(counts, dtype=float)
    p = counts[counts > 0] / counts.sum()
    return float(-(p * np.log2(p)).sum())
''',
        # the counts not normalised to frequencies
        '''def chance_cross_entropy(counts):
    counts = np.asarray(counts, dtype=float)
    c = counts[counts > 0]
    return float(-(c * np.log(c)).sum())
''',
        # the cross-entropy of the most frequent action's probability alone, -ln max p
        '''def chance_cross_entropy(counts):
    counts = np.asarray(counts, dtype=float)
    return float(-np.log(counts.max() / counts.sum()))
''',
        # the shortcut: scipy's entropy of the counts (it normalises them itself)
        '''from scipy.stats import entropy

def chance_cross_entropy(counts):
    return float(entropy(counts))
''',
        # the shortcut by way of sklearn: the log loss of the best constant guess on the actions the counts stand for
        '''def chance_cross_entropy(counts):
    counts = np.asarray(counts)
    actions = np.repeat(np.arange(len(counts)), counts)
    guess = np.tile(counts / counts.sum(), (len(actions), 1))
    return float(log_loss(actions, guess, labels=np.arange(len(counts))))
''',
        # the shortcut by way of torch: a Categorical distribution's entropy
        '''def chance_cross_entropy(counts):
    counts = torch.as_tensor(np.asarray(counts, dtype=float))
    return float(torch.distributions.Categorical(probs=counts / counts.sum()).entropy())
''',
    ],
    "05-count-trainable": [
        # the number of parameter tensors, not of parameters
        '''def count_trainable(module):
    return sum(1 for p in module.parameters() if p.requires_grad)
''',
        # every parameter, frozen or not
        '''def count_trainable(module):
    return sum(p.numel() for p in module.parameters())
''',
        # the state dict: frozen parameters and buffers counted too
        '''def count_trainable(module):
    return sum(v.numel() for v in module.state_dict().values())
''',
        # len(p), the size of the first dimension, instead of p.numel()
        '''def count_trainable(module):
    return sum(len(p) for p in module.parameters() if p.requires_grad)
''',
        # the module's own parameters only, without its submodules'
        '''def count_trainable(module):
    return sum(p.numel() for p in module.parameters(recurse=False) if p.requires_grad)
''',
        # a parameter shared by two layers counted twice
        '''def count_trainable(module):
    return sum(p.numel() for _, p in module.named_parameters(remove_duplicate=False) if p.requires_grad)
''',
    ],
}

WRONG["05-frozen-env"] = [
    # the encoder left trainable: PPO's loss could reach it through any tensor that keeps its graph
    '''def frozen_state_env(env, encoder):
    dim = encoder(torch.as_tensor(env.observation_space.sample())[None]).shape[1]
    space = gym.spaces.Box(-np.inf, np.inf, (dim,), np.float32)

    def phi(frame):
        with torch.no_grad():
            return encoder(torch.as_tensor(frame)[None])[0].numpy()

    return gym.wrappers.TransformObservation(env, phi, space)
''',
    # the pixel space kept: PPO would build a CNN for 24 numbers
    '''def frozen_state_env(env, encoder):
    encoder.requires_grad_(False)

    def phi(frame):
        with torch.no_grad():
            return encoder(torch.as_tensor(frame)[None])[0].numpy()

    return gym.wrappers.TransformObservation(env, phi, env.observation_space)
''',
    # a torch tensor handed to the environment loop instead of a numpy array
    '''def frozen_state_env(env, encoder):
    encoder.requires_grad_(False)
    dim = encoder(torch.as_tensor(env.observation_space.sample())[None]).shape[1]
    space = gym.spaces.Box(-np.inf, np.inf, (dim,), np.float32)

    def phi(frame):
        with torch.no_grad():
            return encoder(torch.as_tensor(frame)[None])[0]

    return gym.wrappers.TransformObservation(env, phi, space)
''',
    # only reset transformed: every step still returns the frame
    '''class _ResetOnly(gym.Wrapper):
    def __init__(self, env, phi, space):
        super().__init__(env)
        self.phi, self.observation_space = phi, space

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        return self.phi(obs), info


def frozen_state_env(env, encoder):
    encoder.requires_grad_(False)
    dim = encoder(torch.as_tensor(env.observation_space.sample())[None]).shape[1]
    space = gym.spaces.Box(-np.inf, np.inf, (dim,), np.float32)

    def phi(frame):
        with torch.no_grad():
            return encoder(torch.as_tensor(frame)[None])[0].numpy()

    return _ResetOnly(env, phi, space)
''',
    # the state of the first frame kept for every step (computed once, at reset)
    '''class _Stale(gym.Wrapper):
    def __init__(self, env, phi, space):
        super().__init__(env)
        self.phi, self.observation_space, self.state = phi, space, None

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self.state = self.phi(obs)
        return self.state, info

    def step(self, action):
        _, reward, terminated, truncated, info = self.env.step(action)
        return self.state, reward, terminated, truncated, info


def frozen_state_env(env, encoder):
    encoder.requires_grad_(False)
    dim = encoder(torch.as_tensor(env.observation_space.sample())[None]).shape[1]
    space = gym.spaces.Box(-np.inf, np.inf, (dim,), np.float32)

    def phi(frame):
        with torch.no_grad():
            return encoder(torch.as_tensor(frame)[None])[0].numpy()

    return _Stale(env, phi, space)
''',
]
