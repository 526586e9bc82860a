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


def mlp_forward(params: Sequence[torch.Tensor], x: torch.Tensor) -> torch.Tensor:
    """ReLU MLP over ``(M, B, in)``; the last layer has no activation."""
    n = len(params) // 2
    for i in range(n):
        x = torch.baddbmm(params[2 * i + 1], x, params[2 * i])
        if i < n - 1:
            x = x.relu_()
    return x


def mlp_forward_numpy(params: Sequence[np.ndarray], x: np.ndarray) -> np.ndarray:
    """The same MLP in numpy, for acting one step at a time without autograd overhead."""
    n = len(params) // 2
    for i in range(n):
        x = np.matmul(x, params[2 * i]) + params[2 * i + 1]
        if i < n - 1:
            np.maximum(x, 0.0, out=x)
    return x


def mlp_forward_cached(params: Sequence[torch.Tensor], x: torch.Tensor) -> tuple[torch.Tensor, list[torch.Tensor]]:
    """ReLU MLP over ``(M, B, in)`` that also returns each layer's input, for ``mlp_backward``."""
    inputs = [x]
    n = len(params) // 2
    for i in range(n - 1):
        x = torch.baddbmm(params[2 * i + 1], x, params[2 * i]).relu_()
        inputs.append(x)
    return torch.baddbmm(params[-1], x, params[-2]), inputs


def mlp_backward(weights_t: Sequence[torch.Tensor], inputs: Sequence[torch.Tensor], grad_out: torch.Tensor,
                 input_columns: slice | None = None,
                 param_grads: bool = True) -> tuple[list[torch.Tensor] | None, torch.Tensor | None]:
    """Hand-written backward pass of ``mlp_forward_cached``.

    ``weights_t`` are the layers' weights transposed, ``(M, out, in)`` each. Returns the parameter
    gradients ``[dW0, db0, ...]`` each flattened to ``(M, size)`` (None when ``param_grads`` is
    false) and, if ``input_columns`` is given, the gradient with respect to those columns of the
    input. A ReLU passes gradient where its output is positive, as autograd's does.
    """
    n = len(weights_t)
    grads: list[torch.Tensor] = [torch.empty(0)] * (2 * n)
    dz = grad_out
    grad_input = None
    m = grad_out.shape[0]
    for i in reversed(range(n)):
        if param_grads:
            grads[2 * i] = torch.bmm(inputs[i].transpose(1, 2), dz).reshape(m, -1)
            grads[2 * i + 1] = dz.sum(dim=1)
        if i > 0:
            dz = torch.ops.aten.threshold_backward(torch.bmm(dz, weights_t[i]), inputs[i], 0.0)
        elif input_columns is not None:
            grad_input = torch.bmm(dz, weights_t[0][:, :, input_columns])
    return (grads if param_grads else None), grad_input
