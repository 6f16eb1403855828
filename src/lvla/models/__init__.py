"""Neural models: the STL encoder E_STL and the auxiliary networks of its pre-training."""

from lvla.models.stl_encoder import EncoderConfig, STLEncoder
from lvla.models.trajectory_encoder import RobustnessHead, TrajectoryEncoder

__all__ = ["EncoderConfig", "RobustnessHead", "STLEncoder", "TrajectoryEncoder"]
