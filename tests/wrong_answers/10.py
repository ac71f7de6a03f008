"""Wrong answers a student might give in notebook 10 (see tests/exercises.py)."""

WRONG = {
    "10-shaping-total": [
        # the telescoped sum the wrong way round (last minus first)
        '''def shaping_total(distances, move_step):
    return 0.1 * (distances[-1] - distances[0]) / move_step
''',
        # the 0.1 forgotten
        '''def shaping_total(distances, move_step):
    return (distances[0] - distances[-1]) / move_step
''',
        # divided by the step count instead of the step length
        '''def shaping_total(distances, move_step):
    return 0.1 * (distances[0] - distances[-1]) / (len(distances) - 1)
''',
        # the sum of distances instead of the sum of their changes
        '''def shaping_total(distances, move_step):
    return 0.1 * float(np.sum(distances[:-1])) / move_step
''',
    ],
    "10-moves-to-button": [
        # rounding |e| / step, which the expert's half-step-plus-1.5-mm rule does not do
        '''def moves_to_button(ground_truth, move_step=0.03):
    tip, button = np.asarray(ground_truth[:3]), np.asarray(ground_truth[3:5])
    return int(np.round(np.abs(button - tip[:2]) / move_step).sum() + np.round((tip[2] - PRESS_Z) / move_step))
''',
        # the straight-line distance in steps instead of moves along the axes
        '''def moves_to_button(ground_truth, move_step=0.03):
    tip, button = np.asarray(ground_truth[:3]), np.asarray(ground_truth[3:5])
    return int(round(np.hypot(*(button - tip[:2])) / move_step) + round((tip[2] - PRESS_Z) / move_step))
''',
        # the layers down forgotten
        '''def moves_to_button(ground_truth, move_step=0.03):
    tip, button = np.asarray(ground_truth[:3]), np.asarray(ground_truth[3:5])
    return int(np.maximum(0, np.ceil((np.abs(button - tip[:2]) - move_step / 2 - 0.0015) / move_step)).sum())
''',
        # the height above the table counted instead of the layers above the lowest one
        '''def moves_to_button(ground_truth, move_step=0.03):
    tip, button = np.asarray(ground_truth[:3]), np.asarray(ground_truth[3:5])
    flat = np.maximum(0, np.ceil((np.abs(button - tip[:2]) - move_step / 2 - 0.0015) / move_step))
    return int(flat.sum() + np.round(tip[2] / move_step))
''',
        # the shortcut: the library's expert itself, stepped on an ideal tip until it pushes from the lowest layer
        '''from poar_lite.envs.arm_button import ACTION_DELTAS, expert_action


def moves_to_button(ground_truth, move_step=0.03):
    state = np.array(ground_truth, dtype=float)
    moves = 0
    while moves < 1000:
        action = expert_action(state, move_step)
        if action == 5 and state[2] <= PRESS_Z + move_step / 2:
            break
        state[:3] += ACTION_DELTAS[action] * move_step
        moves += 1
    return moves
''',
        # the expert's tolerance taken as half a step, without its 1.5 mm
        '''def moves_to_button(ground_truth, move_step=0.03):
    tip, button = np.asarray(ground_truth[:3], dtype=float), np.asarray(ground_truth[3:5], dtype=float)
    flat = np.maximum(0, np.ceil((np.abs(button - tip[:2]) - move_step / 2) / move_step - 1e-9))
    return int(flat.sum() + np.round((tip[2] - PRESS_Z) / move_step))
''',
    ],
}
