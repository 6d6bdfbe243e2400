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
