"""Wrong answers a student might give in notebook 02 (see tests/exercises.py)."""

WRONG = {
    "02-collapse": [
        # the weights zeroed, the bias forgotten: f adds the same b to every state
        '''collapsed_forward = ForwardModel(16, env.action_space)
constant_states = torch.full((64, 16), 0.7)
with torch.no_grad():
    collapsed_forward.net[0].weight.zero_()
''',
        # f zeroed, but the states are random: nothing is constant
        '''collapsed_forward = ForwardModel(16, env.action_space)
constant_states = torch.randn(64, 16)
with torch.no_grad():
    collapsed_forward.net[0].weight.zero_()
    collapsed_forward.net[0].bias.zero_()
''',
        # only the state's columns of W zeroed: the action still moves the prediction
        '''collapsed_forward = ForwardModel(16, env.action_space)
constant_states = torch.full((64, 16), 0.7)
with torch.no_grad():
    collapsed_forward.net[0].weight[:, :16].zero_()
    collapsed_forward.net[0].bias.zero_()
''',
        # f made to predict the constant itself (s - s + c) instead of "nothing moves"
        '''collapsed_forward = ForwardModel(16, env.action_space)
constant_states = torch.full((64, 16), 0.7)
with torch.no_grad():
    collapsed_forward.net[0].weight.zero_()
    collapsed_forward.net[0].weight[:, :16] = -torch.eye(16)
    collapsed_forward.net[0].bias.fill_(0.7)
''',
    ],
    "02-infer-actions": [
        # the reset mask ignored: a jump to the next episode's start is read as a move
        '''def infer_actions(robot_positions, valid):
    delta = np.diff(np.asarray(robot_positions, dtype=float), axis=0)
    along_y = np.abs(delta[:, 1]) > np.abs(delta[:, 0])
    actions = np.where(along_y, np.where(delta[:, 1] > 0, 2, 3), np.where(delta[:, 0] > 0, 0, 1))
    return np.where(np.abs(delta).max(axis=1) > 1e-6, actions, -1)
''',
        # x and y swapped in the action table
        '''def infer_actions(robot_positions, valid):
    delta = np.diff(np.asarray(robot_positions, dtype=float), axis=0)
    along_y = np.abs(delta[:, 1]) > np.abs(delta[:, 0])
    actions = np.where(along_y, np.where(delta[:, 1] > 0, 0, 1), np.where(delta[:, 0] > 0, 2, 3))
    moved = np.abs(delta).max(axis=1) > 1e-6
    return np.where(np.asarray(valid, dtype=bool) & moved, actions, -1)
''',
        # a bump not recognised: a robot that stood still is read as a -x move
        '''def infer_actions(robot_positions, valid):
    delta = np.diff(np.asarray(robot_positions, dtype=float), axis=0)
    along_y = np.abs(delta[:, 1]) > np.abs(delta[:, 0])
    actions = np.where(along_y, np.where(delta[:, 1] > 0, 2, 3), np.where(delta[:, 0] > 0, 0, 1))
    return np.where(np.asarray(valid, dtype=bool), actions, -1)
''',
        # exact comparisons with 0.2: float rounding makes most moves unrecognised
        '''def infer_actions(robot_positions, valid):
    delta = np.diff(np.asarray(robot_positions, dtype=float), axis=0)
    table = {(0.2, 0.0): 0, (-0.2, 0.0): 1, (0.0, 0.2): 2, (0.0, -0.2): 3}
    out = np.array([table.get((dx, dy), -1) for dx, dy in delta])
    return np.where(np.asarray(valid, dtype=bool), out, -1)
''',
        # the positions of frame t and t + 1 compared the wrong way round (the sign of every move flipped)
        '''def infer_actions(robot_positions, valid):
    p = np.asarray(robot_positions, dtype=float)
    delta = p[:-1] - p[1:]
    along_y = np.abs(delta[:, 1]) > np.abs(delta[:, 0])
    actions = np.where(along_y, np.where(delta[:, 1] > 0, 2, 3), np.where(delta[:, 0] > 0, 0, 1))
    moved = np.abs(delta).max(axis=1) > 1e-6
    return np.where(np.asarray(valid, dtype=bool) & moved, actions, -1)
''',
        # the shortcut: the MobileRobot expert's rule ("the move towards that point"), the next position as its target
        '''from poar_lite.envs.mobile_robot import expert_action

def infer_actions(robot_positions, valid):
    p = np.asarray(robot_positions, dtype=float)
    actions = np.array([expert_action(np.r_[a, b]) for a, b in zip(p[:-1], p[1:])])
    moved = np.abs(np.diff(p, axis=0)).max(axis=1) > 1e-6
    return np.where(np.asarray(valid, dtype=bool) & moved, actions, -1)
''',
    ],
    "02-ce-grad": [
        # the gradient of the summed, not the mean, cross-entropy: the 1/B forgotten
        '''def cross_entropy_grad(logits, actions):
    return logits.softmax(1) - F.one_hot(actions, logits.shape[1]).float()
''',
        # the sign flipped: onehot - softmax (the direction of descent, not the gradient)
        '''def cross_entropy_grad(logits, actions):
    return (F.one_hot(actions, logits.shape[1]).float() - logits.softmax(1)) / len(logits)
''',
        # log-softmax where the softmax belongs
        '''def cross_entropy_grad(logits, actions):
    return (logits.log_softmax(1) - F.one_hot(actions, logits.shape[1]).float()) / len(logits)
''',
        # the softmax taken over the batch (dim 0) instead of over the actions
        '''def cross_entropy_grad(logits, actions):
    return (logits.softmax(0) - F.one_hot(actions, logits.shape[1]).float()) / len(logits)
''',
        # divided by the number of actions instead of the batch size
        '''def cross_entropy_grad(logits, actions):
    return (logits.softmax(1) - F.one_hot(actions, logits.shape[1]).float()) / logits.shape[1]
''',
        # the shortcut: autograd's gradient of the library's F.cross_entropy, not the closed form
        '''def cross_entropy_grad(logits, actions):
    z = logits.detach().clone().requires_grad_()
    F.cross_entropy(z, actions).backward()
    return z.grad
''',
        # the shortcut with a hand-written loss: torch.autograd.grad of the mean -log softmax
        '''def cross_entropy_grad(logits, actions):
    z = logits.detach().clone().requires_grad_()
    loss = -z.log_softmax(1)[torch.arange(len(z)), actions].mean()
    return torch.autograd.grad(loss, z)[0]
''',
        # the softmax formed in place on the caller's logits: the right gradient, but the logits are overwritten
        '''def cross_entropy_grad(logits, actions):
    probabilities = logits.sub_(logits.logsumexp(1, keepdim=True)).exp_()
    probabilities[torch.arange(len(probabilities)), actions] -= 1
    return probabilities / len(probabilities)
''',
    ],
}
