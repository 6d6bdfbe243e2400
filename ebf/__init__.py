"""ebf — a reference implementation of belief function theory (Reineking 2014)."""
from .errors import *  # noqa: F401,F403
from .frame import Frame, masks_to_bool, bool_to_masks, popcount
from .mass import MassFunction
from .rules import *  # noqa: F401,F403
from .conditioning import *  # noqa
from .conditional import *  # noqa
from .product import *  # noqa
from .independence import *  # noqa
from .gbt import *  # noqa
from .decision import *  # noqa
from .uncertainty import *  # noqa
from .discounting import *  # noqa
from .distance import *  # noqa
from .sampling import *  # noqa
from .filtering import *  # noqa
from .particles import *  # noqa
from .bayes_particles import *  # noqa
# Chapter 4: evidential grid maps, sonar models, motion model, evidential FastSLAM
from . import gridmap, sonar, motion, slam  # noqa: E402,F401
from .gridmap import GridSpec, vacuous_map, combine_cells, normalized_cells, pignistic_occupancy, map_to_rgb  # noqa: E402,F401
from .sonar import SonarModel, importance_weight, inverse_model, sonar_cones  # noqa: E402,F401
from .motion import MotionModel, motion_g, sample_motion, sample_paths  # noqa: E402,F401
from .slam import EvidentialFastSLAM, run_slam, map_accuracy, position_errors  # noqa: E402,F401
# Chapter 5: belief functions from data, evidential inference, information gain, active recognition
from . import learning, inference, information_gain, recognition  # noqa: E402,F401
from .inference import update_exact, update_sampled, quantized_focal_sets, gbt_pignistic, gbt_pignistic_entropy  # noqa: E402,F401
from .information_gain import expected_gain, expected_gain_sampled, gbt_expected_gain, choose_action  # noqa: E402,F401
from .recognition import recognize, sensorimotor_model, RecognitionRun  # noqa: E402,F401
