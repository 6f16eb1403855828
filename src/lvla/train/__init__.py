"""Training loops: STL encoder pre-training on robust semantics."""

from lvla.train.pretrain import PretrainConfig, huber, load_encoder, pretrain_encoder, save_encoder

__all__ = ["PretrainConfig", "huber", "load_encoder", "pretrain_encoder", "save_encoder"]
