"""Wrong answers a student might give in notebook 03 (see tests/exercises.py)."""

WRONG = {
    "03-slices-by-hand": [
        # -1 read as a dim like any other: an empty, backwards slice
        '''def slices_by_hand(text):
    slices, start = {}, 0
    for item in text.split():
        name, _weight, dim = item.split(":")
        slices[name] = (start, start + int(dim))
        start += int(dim)
    return slices
''',
        # -1 shares the first item's slice, not the previous one's
        '''def slices_by_hand(text):
    slices, start, first = {}, 0, None
    for item in text.split():
        name, _weight, dim = item.split(":")
        if int(dim) == -1:
            slices[name] = first
        else:
            slices[name] = (start, start + int(dim))
            first = first or slices[name]
            start += int(dim)
    return slices
''',
        # -1 shares the previous slice but still moves the start on by its size
        '''def slices_by_hand(text):
    slices, start, previous = {}, 0, None
    for item in text.split():
        name, _weight, dim = item.split(":")
        if int(dim) == -1:
            slices[name] = previous
            start += previous[1] - previous[0]
        else:
            previous = (start, start + int(dim))
            slices[name] = previous
            start += int(dim)
    return slices
''',
        # stop written as the last coordinate (inclusive), not Python's exclusive bound
        '''def slices_by_hand(text):
    slices, start, previous = {}, 0, None
    for item in text.split():
        name, _weight, dim = item.split(":")
        if int(dim) == -1:
            slices[name] = previous
        else:
            previous = (start, start + int(dim) - 1)
            slices[name] = previous
            start += int(dim)
    return slices
''',
        # the fields read as name:dim:weight
        '''def slices_by_hand(text):
    slices, start, previous = {}, 0, None
    for item in text.split():
        name, dim, _weight = item.split(":")
        dim = int(float(dim))
        if dim == -1:
            slices[name] = previous
        else:
            previous = (start, start + dim)
            slices[name] = previous
            start += dim
    return slices
''',
        # the shortcut: the library's parser, its slices turned into (start, stop)
        '''def slices_by_hand(text):
    layout = StateLayout.parse(text)
    return {name: (part.start, part.stop) for name, part in layout.slices.items()}
''',
        # the shortcut by way of the constructor: StateLayout(text) parses the text too
        '''def slices_by_hand(text):
    return {name: (part.start, part.stop) for name, part in StateLayout(text).slices.items()}
''',
    ],
    "03-coordinates-reached": [
        # the layout read instead of measured: the decoder's reading of the whole state is missed
        '''def coordinates_reached(model, prior, obs_seq, actions, rewards):
    part = model.layout.slices[prior]
    return list(range(part.start, part.stop))
''',
        # the gradient of the total L_SRL, not of the one prior's loss
        '''def coordinates_reached(model, prior, obs_seq, actions, rewards):
    states = model.encode(torch.as_tensor(obs_seq)).detach().requires_grad_()
    total, _ = model.loss_on_states(states[None], torch.as_tensor(obs_seq)[None], torch.as_tensor(actions)[None],
                                    torch.as_tensor(rewards)[None])
    (gradient,) = torch.autograd.grad(total, states)
    return sorted(int(j) for j in torch.nonzero(gradient.abs().sum(0) > 0).flatten())
''',
        # only the first frame looked at, and only positive derivatives (the sign dropped the wrong way)
        '''def coordinates_reached(model, prior, obs_seq, actions, rewards):
    states = model.encode(torch.as_tensor(obs_seq)).detach().requires_grad_()
    _, losses = model.loss_on_states(states[None], torch.as_tensor(obs_seq)[None], torch.as_tensor(actions)[None],
                                     torch.as_tensor(rewards)[None])
    (gradient,) = torch.autograd.grad(losses[prior], states)
    return sorted(int(j) for j in torch.nonzero(gradient[0] > 0).flatten())
''',
        # the state's own values looked at instead of the gradient
        '''def coordinates_reached(model, prior, obs_seq, actions, rewards):
    with torch.no_grad():
        states = model.encode(torch.as_tensor(obs_seq))
    return sorted(int(j) for j in torch.nonzero(states.abs().sum(0) > 0).flatten())
''',
    ],
    "03-shared-by": [
        # the union: every parameter that either loss reaches
        '''def shared_by(model, loss_a, loss_b):
    names, params = zip(*model.named_parameters())
    grads_a = torch.autograd.grad(loss_a, params, retain_graph=True, allow_unused=True)
    grads_b = torch.autograd.grad(loss_b, params, retain_graph=True, allow_unused=True)
    return {name for name, ga, gb in zip(names, grads_a, grads_b)
            if (ga is not None and ga.abs().sum() > 0) or (gb is not None and gb.abs().sum() > 0)}
''',
        # the parameters of loss_a only
        '''def shared_by(model, loss_a, loss_b):
    names, params = zip(*model.named_parameters())
    grads_a = torch.autograd.grad(loss_a, params, retain_graph=True, allow_unused=True)
    return {name for name, ga in zip(names, grads_a) if ga is not None and ga.abs().sum() > 0}
''',
        # "has a gradient" taken as "is not None": a parameter used with weight 0 counts
        '''def shared_by(model, loss_a, loss_b):
    names, params = zip(*model.named_parameters())
    grads_a = torch.autograd.grad(loss_a, params, retain_graph=True, allow_unused=True)
    grads_b = torch.autograd.grad(loss_b, params, retain_graph=True, allow_unused=True)
    return {name for name, ga, gb in zip(names, grads_a, grads_b) if ga is not None and gb is not None}
''',
        # the answer looked up instead of measured: the encoder's parameters, whatever the losses
        '''def shared_by(model, loss_a, loss_b):
    return {name for name, _ in model.named_parameters() if name.startswith("encoder.")}
''',
        # the encoder's own names, without the "encoder." prefix that model.named_parameters() gives
        '''def shared_by(model, loss_a, loss_b):
    names, params = zip(*model.encoder.named_parameters())
    grads_a = torch.autograd.grad(loss_a, params, retain_graph=True, allow_unused=True)
    grads_b = torch.autograd.grad(loss_b, params, retain_graph=True, allow_unused=True)
    return {name for name, ga, gb in zip(names, grads_a, grads_b)
            if ga is not None and gb is not None and ga.abs().sum() > 0 and gb.abs().sum() > 0}
''',
    ],
}
