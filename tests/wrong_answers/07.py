"""Wrong answers a student might give in notebook 07 (see tests/exercises.py)."""

WRONG = {
    "07-mean-embedding": [
        # the cross terms without their sqrt(2): phi(a).phi(b) = 1 + a1 b1 + a2 b2 + ..., not (1 + a.b)^2
        '''def phi(a):
    a1, a2 = a[:, 0], a[:, 1]
    return np.stack([np.ones_like(a1), a1, a2, a1**2, a1 * a2, a2**2], axis=1)


def mmd2_embedding(x, y):
    gap = phi(x).mean(axis=0) - phi(y).mean(axis=0)
    return float(gap @ gap)
''',
        # the features of the mean point instead of the mean of the features
        '''def phi(a):
    a1, a2 = a[:, 0], a[:, 1]
    root2 = np.sqrt(2.0)
    return np.stack([np.ones_like(a1), root2 * a1, root2 * a2, a1**2, root2 * a1 * a2, a2**2], axis=1)


def mmd2_embedding(x, y):
    gap = phi(x.mean(axis=0, keepdims=True))[0] - phi(y.mean(axis=0, keepdims=True))[0]
    return float(gap @ gap)
''',
        # the constant 1 of the expansion dropped: that is the kernel (1 + a.b)^2 - 1
        '''def phi(a):
    a1, a2 = a[:, 0], a[:, 1]
    root2 = np.sqrt(2.0)
    return np.stack([root2 * a1, root2 * a2, a1**2, root2 * a1 * a2, a2**2], axis=1)


def mmd2_embedding(x, y):
    gap = phi(x).mean(axis=0) - phi(y).mean(axis=0)
    return float(gap @ gap)
''',
        # the features of the linear kernel: MMD then only sees the means
        '''def phi(a):
    return np.asarray(a, dtype=float)


def mmd2_embedding(x, y):
    gap = phi(x).mean(axis=0) - phi(y).mean(axis=0)
    return float(gap @ gap)
''',
        # the shortcut: sklearn's polynomial kernel (1 + a.b)^2 and the all-pairs MMD, not the mean features
        '''from sklearn.metrics.pairwise import polynomial_kernel

def phi(a):
    a1, a2 = a[:, 0], a[:, 1]
    root2 = np.sqrt(2.0)
    return np.stack([np.ones_like(a1), root2 * a1, root2 * a2, a1**2, root2 * a1 * a2, a2**2], axis=1)


def mmd2_embedding(x, y):
    k = lambda a, b: polynomial_kernel(a, b, degree=2, gamma=1.0, coef0=1.0)  # noqa: E731
    return float(k(x, x).mean() + k(y, y).mean() - 2 * k(x, y).mean())
''',
        # the shortcut for phi: sklearn's degree-2 monomials, weighted by sqrt 2 where the expansion doubles a term
        '''from sklearn.preprocessing import PolynomialFeatures


def phi(a):
    return PolynomialFeatures(degree=2).fit_transform(a) * np.sqrt([1.0, 2.0, 2.0, 1.0, 2.0, 1.0])


def mmd2_embedding(x, y):
    gap = phi(x).mean(axis=0) - phi(y).mean(axis=0)
    return float(gap @ gap)
''',
        # the kernel trick forwards: kernel matrices of (1 + a.b)^2 written out, phi never used
        '''def phi(a):
    a1, a2 = a[:, 0], a[:, 1]
    root2 = np.sqrt(2.0)
    return np.stack([np.ones_like(a1), root2 * a1, root2 * a2, a1**2, root2 * a1 * a2, a2**2], axis=1)


def mmd2_embedding(x, y):
    k = lambda a, b: (1 + a @ b.T) ** 2  # noqa: E731
    return float(k(x, x).mean() + k(y, y).mean() - 2 * k(x, y).mean())
''',
    ],
    "07-linear-mmd": [
        # the all-pairs unbiased estimate: the same expectation, n^2 kernel values, not the linear-time estimate
        '''def linear_mmd2(x, y, sigmas=DEFAULT_BANDWIDTHS):
    return torch.tensor(mmd2_by_hand(x.numpy(), y.numpy(), sigmas, unbiased=True))
''',
        # each x compared with the y of its own sample instead of the other one of the pair
        '''def linear_mmd2(x, y, sigmas=DEFAULT_BANDWIDTHS):
    x1, x2, y1, y2 = x[0::2], x[1::2], y[0::2], y[1::2]
    k = lambda a, b: sum(torch.exp(-((a - b) ** 2).sum(-1) / (2 * s**2)) for s in sigmas)  # noqa: E731
    return (k(x1, x2) + k(y1, y2) - k(x1, y1) - k(x2, y2)).mean()
''',
        # overlapping pairs (0, 1), (1, 2), (2, 3), ... instead of disjoint ones
        '''def linear_mmd2(x, y, sigmas=DEFAULT_BANDWIDTHS):
    x1, x2, y1, y2 = x[:-1], x[1:], y[:-1], y[1:]
    k = lambda a, b: sum(torch.exp(-((a - b) ** 2).sum(-1) / (2 * s**2)) for s in sigmas)  # noqa: E731
    return (k(x1, x2) + k(y1, y2) - k(x1, y2) - k(x2, y1)).mean()
''',
        # the sum over pairs, without the 2/n
        '''def linear_mmd2(x, y, sigmas=DEFAULT_BANDWIDTHS):
    x1, x2, y1, y2 = x[0::2], x[1::2], y[0::2], y[1::2]
    k = lambda a, b: sum(torch.exp(-((a - b) ** 2).sum(-1) / (2 * s**2)) for s in sigmas)  # noqa: E731
    return (k(x1, x2) + k(y1, y2) - k(x1, y2) - k(x2, y1)).sum()
''',
        # only the first bandwidth's Gaussian, not the sum over sigmas
        '''def linear_mmd2(x, y, sigmas=DEFAULT_BANDWIDTHS):
    s = sigmas[0]
    x1, x2, y1, y2 = x[0::2], x[1::2], y[0::2], y[1::2]
    k = lambda a, b: torch.exp(-((a - b) ** 2).sum(-1) / (2 * s**2))  # noqa: E731
    return (k(x1, x2) + k(y1, y2) - k(x1, y2) - k(x2, y1)).mean()
''',
        # numpy's exp: the right numbers, but the gradient is gone (POAR could not train with it)
        '''def linear_mmd2(x, y, sigmas=DEFAULT_BANDWIDTHS):
    x1, x2, y1, y2 = (part.detach().numpy() for part in (x[0::2], x[1::2], y[0::2], y[1::2]))
    k = lambda a, b: sum(np.exp(-((a - b) ** 2).sum(-1) / (2 * s**2)) for s in sigmas)  # noqa: E731
    return torch.tensor(np.mean(k(x1, x2) + k(y1, y2) - k(x1, y2) - k(x2, y1)))
''',
        # the pairs' kernel values read off the diagonals of the library's all-pairs kernel matrices: n^2 work
        '''def linear_mmd2(x, y, sigmas=DEFAULT_BANDWIDTHS):
    x1, x2, y1, y2 = x[0::2], x[1::2], y[0::2], y[1::2]
    k = lambda a, b: gaussian_kernel_matrix(a, b, sigmas).diagonal()  # noqa: E731
    return (k(x1, x2) + k(y1, y2) - k(x1, y2) - k(x2, y1)).mean()
''',
        # the shortcut through the library's mmd2: each h from four one-point MMDs, mmd2({a}, {b}) = 2K - 2 k(a, b)
        '''def linear_mmd2(x, y, sigmas=DEFAULT_BANDWIDTHS):
    one = lambda a, b: mmd2(a[None], b[None], sigmas)  # noqa: E731
    h = [(one(x[i], y[i + 1]) + one(x[i + 1], y[i]) - one(x[i], x[i + 1]) - one(y[i], y[i + 1])) / 2
         for i in range(0, min(len(x), len(y)) - 1, 2)]
    return torch.stack(h).mean()
''',
    ],
}
