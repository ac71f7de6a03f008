"""Wrong answers a student might give in notebook 09 (see tests/exercises.py)."""

WRONG = {
    "09-normalised-regrets": [
        # the shortcut: the tuned tier's function of the same name (its default seeds are 0-9, so pass none)
        '''def normalised_regrets(runs, env, label, reference="ppo-pixels", budget=None):
    from poar_lite.experiments import tiers
    return tiers.normalised_regrets(runs, env, label, seeds=None, reference=reference, reference_seeds=None,
                                    budget=budget)
''',
        # not normalised: the raw regrets, in return x steps
        '''def normalised_regrets(runs, env, label, reference="ppo-pixels", budget=None):
    return np.array([one.regret(budget) for one in select(runs, env, label)])
''',
        # each seed divided by the reference's seed of the same number: pixel PPO becomes 1, 1, 1
        '''def normalised_regrets(runs, env, label, reference="ppo-pixels", budget=None):
    refs = select(runs, env, reference)
    return np.array([one.regret(budget) / ref.regret(budget) for one, ref in zip(select(runs, env, label), refs)])
''',
        # the budget applied to the method but not to the reference, which keeps its full 100k steps
        '''def normalised_regrets(runs, env, label, reference="ppo-pixels", budget=None):
    reference_mean = np.mean([ref.regret() for ref in select(runs, env, reference)])
    return np.array([one.regret(budget) for one in select(runs, env, label)]) / reference_mean
''',
        # divided by the reference's best (lowest) seed instead of its mean
        '''def normalised_regrets(runs, env, label, reference="ppo-pixels", budget=None):
    best = np.min([ref.regret(budget) for ref in select(runs, env, reference)])
    return np.array([one.regret(budget) for one in select(runs, env, label)]) / best
''',
        # divided by the method's own mean: every method then averages 1
        '''def normalised_regrets(runs, env, label, reference="ppo-pixels", budget=None):
    regrets = np.array([one.regret(budget) for one in select(runs, env, label)])
    return regrets / regrets.mean()
''',
    ],
    "09-always-below": [
        # the means compared: hides a failed seed
        '''def always_below(runs, env, a, b, budget=None):
    return bool(np.mean(normalised_regrets(runs, env, a, budget=budget))
                < np.mean(normalised_regrets(runs, env, b, budget=budget)))
''',
        # seeds matched by number and compared pair by pair
        '''def always_below(runs, env, a, b, budget=None):
    return bool(np.all(normalised_regrets(runs, env, a, budget=budget) < normalised_regrets(runs, env, b, budget=budget)))
''',
        # the best seeds compared: a's best below b's best
        '''def always_below(runs, env, a, b, budget=None):
    return bool(normalised_regrets(runs, env, a, budget=budget).min() < normalised_regrets(runs, env, b, budget=budget).min())
''',
        # the final greedy returns compared instead of the regrets (every seed of a ending higher)
        '''def always_below(runs, env, a, b, budget=None):
    finals_a = [one.summary["eval_return_mean"] for one in select(runs, env, a)]
    finals_b = [one.summary["eval_return_mean"] for one in select(runs, env, b)]
    return bool(min(finals_a) > max(finals_b))
''',
    ],
}
