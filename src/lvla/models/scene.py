"""The object-centric scene description: one token per asset of the warehouse, and one for the start pad.

The paper's π0.5 grounds "the top of the blue shelf" with a pre-trained 2B VLM; a 64 px policy trained from
scratch on ~1k demonstrations does not (its chunks barely change when its images are swapped for another
warehouse's). This is the stand-in for that grounding (``policy.scene_input: assets | referenced``): each asset of the
scene description becomes a token made of the embeddings of its colour and kind words (the instruction's
own token embeddings, so "blue shelf" in the text and the blue shelf's token start alike) and its box,
normalised to the room. The start region S is a token with the words "start pad". Target boxes are not
given: where "the top of" or "the front of" an asset is must still be learned.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import torch

from lvla.models.tokenizer import Tokenizer
from lvla.scenes.model import Warehouse

BOX_DIM = 12  # lo, hi as fractions of the room, and lo − p, hi − p from the drone's position p (in RELATIVE_SCALE)
RELATIVE_SCALE = 5.0  # m: the drone-relative corners are divided by this
MAX_MENTIONS = 4  # the longest instruction names three targets and the start pad


@dataclass(frozen=True)
class SceneTokens:
    """One warehouse's assets: the (colour, kind) word ids (N, 2), the boxes (N, 2, 3) in metres, the room's
    corner and size (3,) each, and the phrases that name them ("blue shelf", "start pad"), in token order."""

    words: np.ndarray
    boxes: np.ndarray
    room_lo: np.ndarray
    room_size: np.ndarray
    phrases: tuple[str, ...] = ()

    def features(self, position: np.ndarray) -> np.ndarray:
        """(N, 12): each box in room fractions, and its corners relative to the drone at ``position`` (3,), in
        units of RELATIVE_SCALE: the chunk is an offset from the drone's position, so where an asset is from
        the drone is what the policy must turn into motion."""
        room = (self.boxes - self.room_lo) / self.room_size
        relative = (self.boxes - np.asarray(position, dtype=np.float64)) / RELATIVE_SCALE
        return np.concatenate([room.reshape(-1, 6), relative.reshape(-1, 6)], axis=1).astype(np.float32)

    def mentions(self, instruction: str) -> np.ndarray:
        """(N,) int: for each asset, the rank of its first mention in ``instruction`` (1 = named first), 0 if unnamed.

        The referenced variant of the stand-in (``scene_input: referenced``) gives the policy this resolution of
        the instruction's names to the scene's assets, which a VLM brings: where each named place is relative to
        its asset, and how to fly there, the policy still learns.
        """
        text = instruction.lower()
        found = {i: text.find(p) for i, p in enumerate(self.phrases) if p and text.find(p) >= 0}
        order = sorted(found, key=found.get)
        ranks = np.zeros(len(self.words), dtype=np.int64)
        for rank, index in enumerate(order[:MAX_MENTIONS], start=1):
            ranks[index] = rank
        return ranks

    @classmethod
    def of(cls, warehouse: Warehouse, tokenizer: Tokenizer) -> SceneTokens:
        lo, hi = np.asarray(warehouse.workspace_lo), np.asarray(warehouse.workspace_hi)
        words, boxes, phrases = [], [], []
        for colour, kind, b_lo, b_hi in [
            *((o.color, o.kind, o.lo, o.hi) for o in warehouse.obstacles),
            ("start", "pad", warehouse.start_lo, warehouse.start_hi),
        ]:
            words.append([tokenizer.index.get(colour, tokenizer.index["<unk>"]), tokenizer.index[kind]])
            boxes.append([b_lo, b_hi])
            phrases.append(f"{colour} {kind}")
        return cls(np.asarray(words, dtype=np.int64), np.asarray(boxes, dtype=np.float64), lo, hi - lo, tuple(phrases))


def scene_batch(
    scenes: Sequence[SceneTokens], positions: np.ndarray, instructions: Sequence[str] | None = None
) -> dict[str, torch.Tensor]:
    """Word ids (B, N, 2), box features (B, N, 12) seen from the drones at ``positions`` (B, 3), the mask of real
    tokens (B, N), right-padded to the largest, and with ``instructions`` each asset's mention rank (B, N)."""
    n = max(len(s.words) for s in scenes)
    words = torch.zeros(len(scenes), n, 2, dtype=torch.long)
    boxes = torch.zeros(len(scenes), n, BOX_DIM)
    mask = torch.zeros(len(scenes), n, dtype=torch.bool)
    ranks = torch.zeros(len(scenes), n, dtype=torch.long)
    for i, s in enumerate(scenes):
        words[i, : len(s.words)] = torch.from_numpy(s.words)
        boxes[i, : len(s.boxes)] = torch.from_numpy(s.features(positions[i]))
        mask[i, : len(s.words)] = True
        if instructions is not None:
            ranks[i, : len(s.words)] = torch.from_numpy(s.mentions(instructions[i]))
    out = {"scene_words": words, "scene_boxes": boxes, "scene_mask": mask}
    return out | ({"scene_mentions": ranks} if instructions is not None else {})
