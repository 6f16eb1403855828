"""A small convolutional patch encoder: one camera frame to (R/16)² patch tokens.

Both cameras share the convolution weights; a learned camera embedding and a learned position
embedding per patch tell the tokens apart. Frames arrive as uint8 (B, H, W, 3) and are scaled to
[-1, 1] here.
"""

from __future__ import annotations

import torch
from torch import nn


class PatchEncoder(nn.Module):
    """uint8 frames (B, R, R, 3) -> tokens (B, (R/16)², width)."""

    def __init__(self, resolution: int, width: int, cameras: int = 2) -> None:
        super().__init__()
        if resolution % 16:
            raise ValueError(f"the frame resolution must be a multiple of 16, got {resolution}")
        self.stem = nn.Sequential(
            nn.Conv2d(3, 32, 5, stride=2, padding=2),
            nn.GELU(),
            nn.Conv2d(32, 64, 3, stride=2, padding=1),
            nn.GELU(),
            nn.Conv2d(64, width, 4, stride=4),
        )
        self.n_patches = (resolution // 16) ** 2
        self.position = nn.Parameter(torch.zeros(1, self.n_patches, width))
        self.camera = nn.Parameter(torch.zeros(cameras, 1, width))
        nn.init.normal_(self.position, std=0.02)
        nn.init.normal_(self.camera, std=0.02)

    def forward(self, frames: torch.Tensor, camera: int) -> torch.Tensor:
        x = frames.permute(0, 3, 1, 2).float() / 127.5 - 1.0
        tokens = self.stem(x).flatten(2).transpose(1, 2)  # (B, patches, width)
        return tokens + self.position + self.camera[camera]
