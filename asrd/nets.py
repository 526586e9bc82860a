"""Batched MLPs: one independent network per member, stacked along a leading member axis.

A batched linear layer holds weights ``(M, in, out)`` and biases ``(M, 1, out)`` and maps
``(M, B, in)`` to ``(M, B, out)`` with one ``baddbmm``. Member m's output depends only on member
m's parameters and inputs, so M networks train as M independent runs. Initialisation follows
PyTorch's ``nn.Linear`` default (weights and biases uniform in ±1/sqrt(in)), drawn per member from
that member's own generator.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np
import torch


def init_linear(generators: Sequence[torch.Generator], n_in: int, n_out: int) -> tuple[torch.Tensor, torch.Tensor]:
    """Weights ``(M, n_in, n_out)`` and biases ``(M, 1, n_out)``, member m drawn from generators[m]."""
    bound = 1.0 / math.sqrt(n_in)
    weights, biases = [], []
    for gen in generators:
        weights.append((torch.rand(n_out, n_in, generator=gen) * 2 - 1).mul_(bound).T.contiguous())
        biases.append((torch.rand(1, n_out, generator=gen) * 2 - 1).mul_(bound))
    return torch.stack(weights), torch.stack(biases)


def init_mlp(generators: Sequence[torch.Generator], sizes: Sequence[int]) -> list[torch.Tensor]:
    """Parameters ``[W0, b0, W1, b1, ...]`` of a batched MLP with layer sizes ``sizes``."""
    params: list[torch.Tensor] = []
    for n_in, n_out in zip(sizes[:-1], sizes[1:]):
        w, b = init_linear(generators, n_in, n_out)
        params += [w, b]
    return params


def mlp_forward(params: Sequence[torch.Tensor], x: torch.Tensor, n_layers: int | None = None) -> torch.Tensor:
    """ReLU MLP over ``(M, B, in)``; the last layer has no activation.

    ``n_layers`` limits the pass to the first layers (all of them followed by ReLU), which gives
    the shared body of the actor.
    """
    n = len(params) // 2 if n_layers is None else n_layers
    last = len(params) // 2 - 1
    for i in range(n):
        x = torch.baddbmm(params[2 * i + 1], x, params[2 * i])
        if n_layers is not None or i < last:
            x = torch.relu(x)
    return x


def mlp_forward_numpy(params: Sequence[np.ndarray], x: np.ndarray, n_layers: int | None = None) -> np.ndarray:
    """The same MLP in numpy, for acting one step at a time without autograd overhead."""
    n = len(params) // 2 if n_layers is None else n_layers
    last = len(params) // 2 - 1
    for i in range(n):
        x = np.matmul(x, params[2 * i]) + params[2 * i + 1]
        if n_layers is not None or i < last:
            np.maximum(x, 0.0, out=x)
    return x
