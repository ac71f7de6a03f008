"""Wrong answers a student might give in notebook 00 (see tests/exercises.py)."""

WRONG = {
    "00-mobile-reward": [
        # the rim left out: a strict < where the environment says "within 0.4, rim included"
        '''def mobile_reward(robot, target, bumped, reach_radius=0.4):
    distance = np.hypot(robot[0] - target[0], robot[1] - target[1])
    if distance < reach_radius:
        return 1.0
    return -1.0 if bumped else 0.0
''',
        # the bump tested first: a robot inside the radius that bumps a wall gets -1
        '''def mobile_reward(robot, target, bumped, reach_radius=0.4):
    if bumped:
        return -1.0
    distance = np.hypot(robot[0] - target[0], robot[1] - target[1])
    return 1.0 if distance <= reach_radius + 1e-9 else 0.0
''',
        # the squared distance compared with the radius (reaches 0.63 instead of 0.4)
        '''def mobile_reward(robot, target, bumped, reach_radius=0.4):
    squared = (robot[0] - target[0]) ** 2 + (robot[1] - target[1]) ** 2
    if squared <= reach_radius + 1e-9:
        return 1.0
    return -1.0 if bumped else 0.0
''',
        # a square target, as it is drawn: |dx| and |dy| each within the radius
        '''def mobile_reward(robot, target, bumped, reach_radius=0.4):
    if abs(robot[0] - target[0]) <= reach_radius + 1e-9 and abs(robot[1] - target[1]) <= reach_radius + 1e-9:
        return 1.0
    return -1.0 if bumped else 0.0
''',
        # the bump penalty added on top of the reach reward (inside and bumped: 0)
        '''def mobile_reward(robot, target, bumped, reach_radius=0.4):
    distance = np.hypot(robot[0] - target[0], robot[1] - target[1])
    return (1.0 if distance <= reach_radius + 1e-9 else 0.0) - (1.0 if bumped else 0.0)
''',
        # the shortcut: the environment's own step, on a scratch environment with the robot placed and the move faked
        '''def mobile_reward(robot, target, bumped, reach_radius=0.4):
    world = gym.make("poar_lite/MobileRobot-v0", obs_mode="state", reach_radius=reach_radius).unwrapped
    world.reset(seed=0)
    world.target = np.asarray(target, dtype=float)
    world.arena.place(robot)
    world.arena.move = lambda delta: bumped  # stays where it is, bumped as told
    return world.step(0)[1]
''',
        # the reach_radius argument ignored: 0.4 written in
        '''def mobile_reward(robot, target, bumped, reach_radius=0.4):
    distance = np.hypot(robot[0] - target[0], robot[1] - target[1])
    if distance <= 0.4 + 1e-9:
        return 1.0
    return -1.0 if bumped else 0.0
''',
    ],
    "00-clockwise-expert": [
        # the anticlockwise tangent kept: goes round, but the wrong way
        '''from poar_lite.envs.arena2d import MOVES

def clockwise_expert(ground_truth, radius=0.6125, gain=4.0):
    z = np.asarray(ground_truth[:2], dtype=float)
    dist = max(np.linalg.norm(z), 1e-6)
    outward = z / dist
    tangent = np.array([-outward[1], outward[0]])
    return int(np.argmax(MOVES @ (tangent + gain * (radius - dist) * outward)))
''',
        # the tangent flipped, and the pull back to the circle flipped with it: drifts into the walls
        '''from poar_lite.envs.arena2d import MOVES

def clockwise_expert(ground_truth, radius=0.6125, gain=4.0):
    z = np.asarray(ground_truth[:2], dtype=float)
    dist = max(np.linalg.norm(z), 1e-6)
    outward = z / dist
    tangent = np.array([outward[1], -outward[0]])
    return int(np.argmax(MOVES @ (tangent + gain * (dist - radius) * outward)))
''',
        # the tangent alone, no pull back to the circle
        '''from poar_lite.envs.arena2d import MOVES

def clockwise_expert(ground_truth, radius=0.6125, gain=4.0):
    z = np.asarray(ground_truth[:2], dtype=float)
    outward = z / max(np.linalg.norm(z), 1e-6)
    return int(np.argmax(MOVES @ np.array([outward[1], -outward[0]])))
''',
        # a reflection (y negated) instead of a quarter turn
        '''from poar_lite.envs.arena2d import MOVES

def clockwise_expert(ground_truth, radius=0.6125, gain=4.0):
    z = np.asarray(ground_truth[:2], dtype=float)
    dist = max(np.linalg.norm(z), 1e-6)
    outward = z / dist
    tangent = np.array([outward[0], -outward[1]])
    return int(np.argmax(MOVES @ (tangent + gain * (radius - dist) * outward)))
''',
        # the shortcut: the library's anticlockwise expert run on the mirror image (y -> -y), its move mirrored back
        '''def clockwise_expert(ground_truth, radius=0.6125, gain=4.0):
    mirrored = np.array([ground_truth[0], -ground_truth[1], 0.0, 0.0])
    return (0, 1, 3, 2)[get_expert("poar_lite/OmniRobotCircle-v0")(mirrored, radius, gain)]
''',
        # the gain argument ignored: 4 written in
        '''from poar_lite.envs.arena2d import MOVES

def clockwise_expert(ground_truth, radius=0.6125, gain=4.0):
    z = np.asarray(ground_truth[:2], dtype=float)
    dist = max(np.linalg.norm(z), 1e-6)
    outward = z / dist
    tangent = np.array([outward[1], -outward[0]])
    return int(np.argmax(MOVES @ (tangent + 4.0 * (radius - dist) * outward)))
''',
    ],
    "00-episode-returns": [
        # every episode assumed 250 steps long
        '''def episode_returns(rewards, episode_starts):
    return np.asarray(rewards, dtype=float).reshape(-1, 250).sum(axis=1)
''',
        # np.split at every start, the first one (index 0) included: an empty episode comes first
        '''def episode_returns(rewards, episode_starts):
    return np.array([chunk.sum() for chunk in np.split(np.asarray(rewards, float), np.flatnonzero(episode_starts))])
''',
        # sums only between consecutive starts: the last episode is lost
        '''def episode_returns(rewards, episode_starts):
    starts = np.flatnonzero(episode_starts)
    return np.array([np.sum(rewards[a:b]) for a, b in zip(starts[:-1], starts[1:])], dtype=float)
''',
        # episode index off by one: the cumulative count of starts used without subtracting 1
        '''def episode_returns(rewards, episode_starts):
    return np.bincount(np.cumsum(episode_starts), weights=rewards)
''',
        # the shortcut: the demonstrations' own episode_returns, on a copy of them holding these arrays
        '''import dataclasses

def episode_returns(rewards, episode_starts):
    holder = dataclasses.replace(demos["poar_lite/MobileRobot-v0"], rewards=np.asarray(rewards, dtype=float),
                                 episode_starts=np.asarray(episode_starts, dtype=bool))
    return holder.episode_returns
''',
    ],
}
