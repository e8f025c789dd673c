#!/usr/bin/python3
"""Tiny TorchScript models for a3syn's libtorch tests (issue 13), and what Python's torch
computes with them, so the C++ side is checked against an independent implementation.

Usage: make_tiny_torch_models.py OUT_DIR [CLIP_TOKEN_VECTORS_JSON]
Needs Debian's python3-torch (run with /usr/bin/python3). Deterministic: fixed seeds.
"""
import json
import os
import sys

import torch
import torch.nn.functional as F


class PoolFeatures(torch.nn.Module):
    """Mean of each 14 px patch plus a constant channel: shows normalisation and padding."""

    def forward(self, x):
        p = F.avg_pool2d(x, 14)
        return torch.cat([p, torch.ones_like(p[:, :1])], dim=1)


class ConvFeatures(torch.nn.Module):
    """A random 14 px patch embedding, [1, C, g, g]."""

    def __init__(self):
        super().__init__()
        torch.manual_seed(7)
        self.conv = torch.nn.Conv2d(3, 24, kernel_size=14, stride=14)

    def forward(self, x):
        return self.conv(x)


class TokenFeatures(torch.nn.Module):
    """The same embedding as ViT tokens [1, 1 + g*g, C] with a leading class token."""

    def __init__(self, conv):
        super().__init__()
        self.conv = conv.conv

    def forward(self, x):
        t = self.conv(x).flatten(2).transpose(1, 2)
        cls = torch.full_like(t[:, :1], 100.0)
        return torch.cat([cls, t], dim=1)


class TinyClip(torch.nn.Module):
    def __init__(self):
        super().__init__()
        torch.manual_seed(11)
        self.image = torch.nn.Linear(3 * 8 * 8, 16)
        self.text = torch.nn.Embedding(49408, 16)

    @torch.jit.export
    def encode_image(self, x):
        return self.image(F.adaptive_avg_pool2d(x, 8).flatten(1))

    @torch.jit.export
    def encode_text(self, t):
        return self.text(t).mean(dim=1)

    def forward(self, x):
        return self.encode_image(x)


def test_image(side, phase):
    """The pattern the C++ test builds: (x * 7 + y * 13 + c * 50 + phase) % 256."""
    ys, xs = torch.meshgrid(torch.arange(side), torch.arange(side), indexing="ij")
    chans = [((xs * 7 + ys * 13 + c * 50 + phase) % 256).float() for c in range(3)]
    return torch.stack(chans)[None] / 255.0


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    torch.jit.script(PoolFeatures()).save(os.path.join(out, "features_pool.pt"))
    conv = ConvFeatures().eval()
    torch.jit.script(conv).save(os.path.join(out, "features_conv.pt"))
    torch.jit.script(TokenFeatures(conv).eval()).save(os.path.join(out, "features_tokens.pt"))
    clip = TinyClip().eval()
    torch.jit.script(clip).save(os.path.join(out, "clip_tiny.pt"))
    expected = {}
    if len(sys.argv) > 2 and os.path.exists(sys.argv[2]):
        with open(sys.argv[2]) as f:
            ids = json.load(f)["vectors"][0]["ids"]
        text = torch.tensor([ids + [0] * (77 - len(ids))])
        mean = torch.tensor([0.48145466, 0.4578275, 0.40821073])[None, :, None, None]
        std = torch.tensor([0.26862954, 0.26130258, 0.27577711])[None, :, None, None]
        with torch.no_grad():
            tv = clip.encode_text(text)
            scores = []
            for phase in (0, 90):
                iv = clip.encode_image((test_image(224, phase) - mean) / std)
                scores.append(F.cosine_similarity(iv, tv).item())
        expected = {"prompt_ids": ids, "clip_scores": scores}
    with open(os.path.join(out, "expected.json"), "w") as f:
        json.dump(expected, f)


if __name__ == "__main__":
    main()
