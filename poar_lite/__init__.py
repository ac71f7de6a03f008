"""poar_lite: POAR (policy optimization with online abstract state representation learning), rebuilt to be read.

The course's concepts, one file each (the notebook that teaches it in brackets): ``encoder`` phi and
``autoencoder`` psi (01); the priors ``forward``, ``inverse``, ``reward`` (02); ``layout`` and ``srl``, the SRL model
(02, 03), trained offline by ``srl_training``; ``ppo`` (04); ``decoupled`` (05); ``poar`` and ``schedules`` (06);
``mmd`` and ``demos`` (07); ``state_graph`` (08); ``metrics`` (01-02, 09); ``augmentation`` and
``self_predictive``, what came after POAR (11). The machinery lives apart: ``common/``
(the training loop, checkpoints, checks, speed-ups), ``experiments/`` (methods by name, run folders, the grid,
results, evaluation, the command line) and ``bench/`` (the benchmarks).

Importing the package registers the three robot environments with Gymnasium
(``poar_lite/MobileRobot-v0``, ``poar_lite/OmniRobotCircle-v0``, ``poar_lite/ArmButton-v0``).
"""
from . import envs  # noqa: F401  (registers the environments)
from .augmentation import DrACPOAR, DrACPPO, NaiveAugmentedPPO, drac_regularisers, random_shift
from .autoencoder import MLPDecoder, PixelDecoder, make_decoder, reconstruction_loss
from .common.checkpoints import read as read_checkpoint
from .common.learner import Learner, NonFiniteLossError
from .decoupled import Decoupled, DecoupledConfig
from .demos import Demonstrations, demo_path, load_demos
from .encoder import MLPEncoder, PixelEncoder, make_encoder, masked_mean, scale_pixels
from .experiments.methods import METHODS, make_model, method_config
from .forward import ForwardModel
from .inverse import InverseModel
from .layout import DEFAULT_LAYOUT, PriorSpec, StateLayout
from .metrics import ground_truth_correlation, knn_mse, policy_regret
from .mmd import gaussian_kernel_matrix, mmd2
from .poar import POAR, POARConfig, poar_step
from .ppo import PPO, PPOConfig, Rollout, clipped_losses, gae
from .reward import RewardModel
from .self_predictive import SelfPredictiveModel, ema_update
from .schedules import rl_learning_rate, srl_learning_rate
from .srl import SRLConfig, SRLModel
from .srl_training import Transitions, collect_random_transitions, train_srl
from .state_graph import StateGraph

__version__ = "0.1.0"

__all__ = [
    "PPO", "PPOConfig", "Rollout", "gae", "clipped_losses",
    "POAR", "POARConfig", "poar_step", "Decoupled", "DecoupledConfig", "Learner", "NonFiniteLossError",
    "SRLModel", "SRLConfig", "StateLayout", "PriorSpec", "DEFAULT_LAYOUT",
    "PixelEncoder", "MLPEncoder", "make_encoder", "PixelDecoder", "MLPDecoder", "make_decoder", "scale_pixels",
    "masked_mean", "reconstruction_loss", "ForwardModel", "InverseModel", "RewardModel", "mmd2",
    "gaussian_kernel_matrix", "Demonstrations", "demo_path", "load_demos", "Transitions",
    "collect_random_transitions", "train_srl", "rl_learning_rate", "srl_learning_rate", "ground_truth_correlation",
    "knn_mse", "policy_regret", "StateGraph", "METHODS", "make_model", "method_config", "read_checkpoint",
    "random_shift", "drac_regularisers", "DrACPPO", "NaiveAugmentedPPO", "DrACPOAR", "SelfPredictiveModel",
    "ema_update",
]
