"""Wrong answers a student might give in notebook 08 (see tests/exercises.py)."""

WRONG = {
    "08-align-signs": [
        # one sign for the whole projection (the total dot product) instead of one per axis
        '''def align_signs(points, reference):
    return points * (-1.0 if (points * reference).sum() < 0 else 1.0)
''',
        # np.sign of the dot product: an axis orthogonal to its reference is multiplied by 0
        '''def align_signs(points, reference):
    return points * np.sign((points * reference).sum(axis=0))
''',
        # each axis judged by its first frame only
        '''def align_signs(points, reference):
    return points * np.where(points[0] * reference[0] < 0, -1.0, 1.0)
''',
        # right signs, but flipped in place: the caller's array changes too
        '''def align_signs(points, reference):
    points *= np.where((points * reference).sum(axis=0) < 0, -1.0, 1.0)
    return points
''',
        # the shortcut: the library's project with a reference (it aligns a fresh PCA, which also turns the points)
        '''def align_signs(points, reference):
    return project(points, points.shape[1], reference=reference)[0]
''',
        # each frame flipped by its own agreement (a dot product per row, not per column)
        '''def align_signs(points, reference):
    return points * np.where((points * reference).sum(axis=1) < 0, -1.0, 1.0)[:, None]
''',
    ],
    "08-collapse": [
        # not centred: the cloud's offset from the origin looks like one dominant axis
        '''def looks_collapsed(states, threshold=0.95):
    sigma = np.linalg.svd(states, compute_uv=False)
    return bool(sigma[0] ** 2 / (sigma ** 2).sum() > threshold)
''',
        # singular values instead of their squares (a share of spread, not of variance)
        '''def looks_collapsed(states, threshold=0.95):
    sigma = np.linalg.svd(states - states.mean(0), compute_uv=False)
    return bool(sigma[0] / sigma.sum() > threshold)
''',
        # the largest coordinate's variance instead of the first principal axis's: blind to a turned line
        '''def looks_collapsed(states, threshold=0.95):
    variances = states.var(axis=0)
    return bool(variances.max() / variances.sum() > threshold)
''',
        # the threshold argument ignored
        '''def looks_collapsed(states, threshold=0.95):
    sigma = np.linalg.svd(states - states.mean(0), compute_uv=False)
    return bool(sigma[0] ** 2 / (sigma ** 2).sum() > 0.95)
''',
        # the shortcut: the share of the first axis that the library's project reports
        '''def looks_collapsed(states, threshold=0.95):
    return bool(project(states, 2)[1][0] > threshold)
''',
        # the shortcut by way of sklearn: PCA's explained variance ratio
        '''from sklearn.decomposition import PCA


def looks_collapsed(states, threshold=0.95):
    return bool(PCA().fit(states).explained_variance_ratio_[0] > threshold)
''',
        # centred in place: the right answer, but the caller's states are moved to mean 0
        '''def looks_collapsed(states, threshold=0.95):
    states -= states.mean(0)
    sigma = np.linalg.svd(states, compute_uv=False)
    return bool(sigma[0] ** 2 / (sigma ** 2).sum() > threshold)
''',
    ],
}
