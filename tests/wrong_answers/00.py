"""Wrong answers a student might give in notebook 00 (see tests/exercises.py)."""

WRONG = {
    "clockwise-expert": [
        # the anticlockwise tangent kept: goes round, but the wrong way
        '''from poar_lite.envs.arena2d import MOVES

def clockwise_expert(ground_truth, radius=0.6125, gain=4.0):
    z = np.asarray(ground_truth[:2], dtype=float)
    dist = max(np.linalg.norm(z), 1e-6)
    outward = z / dist
    tangent = np.array([-outward[1], outward[0]])
    return int(np.argmax(MOVES @ (tangent + gain * (radius - dist) * outward)))
''',
    ],
}
