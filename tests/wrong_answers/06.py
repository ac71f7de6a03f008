"""Wrong answers a student might give in notebook 06 (see tests/exercises.py)."""

_UPDATE = '''def poar_update(rl_loss, srl_loss, shared, optimizer_1, optimizer_2, alpha):
    params_1, params_2 = parameters_of(optimizer_1), parameters_of(optimizer_2)
    rl_grads = torch.autograd.grad(rl_loss, params_1, retain_graph=True)
    srl_grads = torch.autograd.grad(srl_loss, params_2)
    shared_ids = {{id(p) for p in shared}}
    for p, grad in zip(params_1, rl_grads):
        p.grad = {rl}
    optimizer_1.step()
    for p, grad in zip(params_2, srl_grads):
        p.grad = {srl}
    optimizer_2.step()
'''

WRONG = {
    "06-joint-step": [
        # the shortcut: the library's joint step, with no gradient clipping
        '''def poar_update(rl_loss, srl_loss, shared, optimizer_1, optimizer_2, alpha):
    from poar_lite.poar import poar_step
    poar_step(rl_loss, srl_loss, optimizer_1, optimizer_2, shared, alpha, float("inf"))
''',
        # alpha forgotten: optimizer 1 follows the full RL gradient on phi
        _UPDATE.format(rl="grad", srl="grad"),
        # alpha on every parameter of optimizer 1, PPO's heads included
        _UPDATE.format(rl="alpha * grad", srl="grad"),
        # alpha on the SRL gradient of phi instead of on the RL one
        _UPDATE.format(rl="grad", srl="alpha * grad if id(p) in shared_ids else grad"),
        # one backward pass through L_RL + L_SRL: each optimizer follows both losses' gradients
        '''def poar_update(rl_loss, srl_loss, shared, optimizer_1, optimizer_2, alpha):
    optimizer_1.zero_grad()
    optimizer_2.zero_grad()
    (rl_loss + srl_loss).backward()
    for p in shared:
        p.grad *= alpha
    optimizer_1.step()
    optimizer_2.step()
''',
        # backward() twice without clearing .grad in between: phi's SRL gradient still holds the RL one
        '''def poar_update(rl_loss, srl_loss, shared, optimizer_1, optimizer_2, alpha):
    params_1, params_2 = parameters_of(optimizer_1), parameters_of(optimizer_2)
    rl_loss.backward(retain_graph=True)
    rl_grads = [p.grad.clone() for p in params_1]
    srl_loss.backward()
    srl_grads = [p.grad.clone() for p in params_2]
    shared_ids = {id(p) for p in shared}
    for p, grad in zip(params_1, rl_grads):
        p.grad = alpha * grad if id(p) in shared_ids else grad
    optimizer_1.step()
    for p, grad in zip(params_2, srl_grads):
        p.grad = grad
    optimizer_2.step()
''',
        # optimizer 1 steps before the SRL gradient is taken (phi has moved: autograd refuses)
        '''def poar_update(rl_loss, srl_loss, shared, optimizer_1, optimizer_2, alpha):
    optimizer_1.zero_grad()
    rl_loss.backward(retain_graph=True)
    for p in shared:
        p.grad *= alpha
    optimizer_1.step()
    optimizer_2.zero_grad()
    srl_loss.backward()
    optimizer_2.step()
''',
        # shared parameters recognised with `p in shared`, which compares tensors by value: breaks on tensors of
        # more than one entry
        _UPDATE.format(rl="alpha * grad if p in shared else grad", srl="grad"),
    ],
    "06-adam-step": [
        # the shortcut: one step of torch's Adam from zero state
        '''def adam_step(grad, lr, eps):
    probe = torch.zeros_like(grad, requires_grad=True)
    optimizer = torch.optim.Adam([probe], lr=lr, eps=eps)
    probe.grad = grad.clone()
    optimizer.step()
    return probe.detach()
''',
        # SGD's step: lr g, no normalisation
        '''def adam_step(grad, lr, eps):
    return -lr * grad
''',
        # eps forgotten: lr times the sign, even for a gradient far below eps
        '''def adam_step(grad, lr, eps):
    return -lr * torch.sign(grad)
''',
        # eps inside the square root
        '''def adam_step(grad, lr, eps):
    return -lr * grad / torch.sqrt(grad ** 2 + eps)
''',
        # the step along the gradient instead of against it
        '''def adam_step(grad, lr, eps):
    return lr * grad / (grad.abs() + eps)
''',
        # without the bias corrections: m = (1 - beta1) g and v = (1 - beta2) g^2 after one step
        '''def adam_step(grad, lr, eps):
    m, v = 0.1 * grad, 0.001 * grad ** 2
    return -lr * m / (v.sqrt() + eps)
''',
        # |g| written as g: wrong for negative gradients
        '''def adam_step(grad, lr, eps):
    return -lr * grad / (grad + eps)
''',
    ],
    "06-paper-srl-lr": [
        # the shortcut: the library's schedule in its "paper" form
        '''def paper_srl_lr(lr2_0, update, n_updates, beta=20.0):
    return srl_learning_rate("paper", lr2_0, update, n_updates, beta)
''',
        # the original code's decaying form instead of the printed one
        '''def paper_srl_lr(lr2_0, update, n_updates, beta=20.0):
    return float(lr2_0 * np.exp(-beta * (update - 1) / n_updates))
''',
        # r = 1 - n / N: off by one update
        '''def paper_srl_lr(lr2_0, update, n_updates, beta=20.0):
    r = 1 - update / n_updates
    return float(lr2_0 * max(np.exp(-beta * r), 0.001 * r))
''',
        # min instead of max
        '''def paper_srl_lr(lr2_0, update, n_updates, beta=20.0):
    r = 1 - (update - 1) / n_updates
    return float(lr2_0 * min(np.exp(-beta * r), 0.001 * r))
''',
        # lr2_0 on the exponential only, the floor left unscaled
        '''def paper_srl_lr(lr2_0, update, n_updates, beta=20.0):
    r = 1 - (update - 1) / n_updates
    return float(max(lr2_0 * np.exp(-beta * r), 0.001 * r))
''',
        # beta = 20 written in, whatever beta is passed
        '''def paper_srl_lr(lr2_0, update, n_updates, beta=20.0):
    r = 1 - (update - 1) / n_updates
    return float(lr2_0 * max(np.exp(-20.0 * r), 0.001 * r))
''',
    ],
}
