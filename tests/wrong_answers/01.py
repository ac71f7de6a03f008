"""Wrong answers a student might give in notebook 01 (see tests/exercises.py)."""

WRONG = {
    "01-decoder-paddings": [
        # the 64-pixel answer of the text, kept for every size
        '''def decoder_paddings(size):
    return 1, 0
''',
        # the remainders of the size itself, not of what the convolutions left over
        '''def decoder_paddings(size):
    return size % 2, size % 4
''',
        # the two paddings in the wrong order
        '''def decoder_paddings(size):
    after_conv1 = (size - 8) // 4 + 1
    after_conv2 = (after_conv1 - 4) // 2 + 1
    return size - ((after_conv1 - 1) * 4 + 8), after_conv1 - ((after_conv2 - 1) * 2 + 4)
''',
        # the encoder's sides rounded up instead of down
        '''def decoder_paddings(size):
    after_conv1 = -(-(size - 8) // 4) + 1
    after_conv2 = -(-(after_conv1 - 4) // 2) + 1
    return after_conv1 - ((after_conv2 - 1) * 2 + 4), size - ((after_conv1 - 1) * 4 + 8)
''',
        # the shortcut: the paddings the library's PixelDecoder picked for this size, read off its layers
        '''def decoder_paddings(size):
    with torch.random.fork_rng():  # building a decoder draws its initial weights
        deconvs = PixelDecoder(1, (size, size, 3)).deconvs
    return deconvs[3].output_padding[0], deconvs[5].output_padding[0]
''',
    ],
    "01-reconstruction": [
        # the frames left in 0..255, not brought to the decoder's [-1, 1]
        '''def reconstruction_by_hand(decoded_t, obs_t, decoded_next, obs_next):
    return 0.5 * (((decoded_t - obs_t.float()) ** 2).mean() + ((decoded_next - obs_next.float()) ** 2).mean())
''',
        # the frames scaled to [0, 1] (o / 255) instead of [-1, 1]
        '''def reconstruction_by_hand(decoded_t, obs_t, decoded_next, obs_next):
    return 0.5 * (((decoded_t - obs_t.float() / 255) ** 2).mean() + ((decoded_next - obs_next.float() / 255) ** 2).mean())
''',
        # the paper's squared norm, summed over the picture and not divided by the number of entries
        '''def reconstruction_by_hand(decoded_t, obs_t, decoded_next, obs_next):
    def squared_norm(decoded, obs):
        return ((decoded - (obs.float() / 127.5 - 1)) ** 2).flatten(1).sum(1).mean()
    return 0.5 * (squared_norm(decoded_t, obs_t) + squared_norm(decoded_next, obs_next))
''',
        # the two frames added without the 1/2
        '''def reconstruction_by_hand(decoded_t, obs_t, decoded_next, obs_next):
    def mean_squared(decoded, obs):
        return ((decoded - (obs.float() / 127.5 - 1)) ** 2).mean()
    return mean_squared(decoded_t, obs_t) + mean_squared(decoded_next, obs_next)
''',
        # the shortcut: the library's reconstruction_loss, the form the cell above checked against
        '''def reconstruction_by_hand(decoded_t, obs_t, decoded_next, obs_next):
    return 0.5 * (reconstruction_loss(decoded_t, obs_t) + reconstruction_loss(decoded_next, obs_next))
''',
        # the shortcut by way of torch: F.mse_loss against the scaled frames
        '''def reconstruction_by_hand(decoded_t, obs_t, decoded_next, obs_next):
    return 0.5 * (F.mse_loss(decoded_t, scale_pixels(obs_t)) + F.mse_loss(decoded_next, scale_pixels(obs_next)))
''',
        # the shortcut by way of the cell above: its squared_norm, divided by the entries of one frame
        '''def reconstruction_by_hand(decoded_t, obs_t, decoded_next, obs_next):
    entries = decoded_t[0].numel()
    return 0.5 * (squared_norm(decoded_t, obs_t).mean() + squared_norm(decoded_next, obs_next).mean()) / entries
''',
        # the error formed in place: the right loss, but the caller's decoded pictures are overwritten
        '''def reconstruction_by_hand(decoded_t, obs_t, decoded_next, obs_next):
    error_t = decoded_t.sub_(obs_t.float() / 127.5 - 1.0)
    error_next = decoded_next.sub_(obs_next.float() / 127.5 - 1.0)
    return 0.5 * ((error_t ** 2).mean() + (error_next ** 2).mean())
''',
    ],
    "01-gtc-by-hand": [
        # the signed correlation: a state that is minus a coordinate counts as unrelated
        '''def gtc_by_hand(states, ground_truth):
    d = states.shape[1]
    with np.errstate(invalid="ignore", divide="ignore"):
        correlations = np.corrcoef(np.asarray(states, float).T, np.asarray(ground_truth, float).T)
    return np.nan_to_num(correlations[d:, :d]).max(axis=1)
''',
        # the maximum taken over the wrong axis: one value per state column
        '''def gtc_by_hand(states, ground_truth):
    d = states.shape[1]
    with np.errstate(invalid="ignore", divide="ignore"):
        correlations = np.corrcoef(np.asarray(states, float).T, np.asarray(ground_truth, float).T)
    return np.nan_to_num(np.abs(correlations[d:, :d])).max(axis=0)
''',
        # covariance instead of correlation: depends on the scale of the state
        '''def gtc_by_hand(states, ground_truth):
    d = states.shape[1]
    covariances = np.cov(np.asarray(states, float).T, np.asarray(ground_truth, float).T)
    return np.abs(covariances[d:, :d]).max(axis=1)
''',
        # state column i matched with ground-truth column i only
        '''def gtc_by_hand(states, ground_truth):
    g = ground_truth.shape[1]
    return np.array([abs(np.corrcoef(states[:, i % states.shape[1]], ground_truth[:, i])[0, 1]) for i in range(g)])
''',
        # right, except that a constant column gives nan instead of 0
        '''def gtc_by_hand(states, ground_truth):
    d = states.shape[1]
    with np.errstate(invalid="ignore", divide="ignore"):
        correlations = np.corrcoef(np.asarray(states, float).T, np.asarray(ground_truth, float).T)
    return np.abs(correlations[d:, :d]).max(axis=1)
''',
        # the shortcut: the library's ground_truth_correlation, its per-coordinate values
        '''def gtc_by_hand(states, ground_truth):
    return ground_truth_correlation(states, ground_truth)[1]
''',
        # centred in place: the right values, but the caller's arrays are shifted to mean 0
        '''def gtc_by_hand(states, ground_truth):
    states, ground_truth = np.asarray(states, dtype=float), np.asarray(ground_truth, dtype=float)
    states -= states.mean(0)
    ground_truth -= ground_truth.mean(0)
    norms = np.outer(np.linalg.norm(ground_truth, axis=0), np.linalg.norm(states, axis=0))
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.nan_to_num(np.abs(ground_truth.T @ states) / norms).max(axis=1)
''',
        # the cosine of the raw columns, not centred first: an offset (the + 7 of the check) changes it
        '''def gtc_by_hand(states, ground_truth):
    states, ground_truth = np.asarray(states, dtype=float), np.asarray(ground_truth, dtype=float)
    norms = np.outer(np.linalg.norm(ground_truth, axis=0), np.linalg.norm(states, axis=0))
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.nan_to_num(np.abs(ground_truth.T @ states) / norms).max(axis=1)
''',
    ],
}
