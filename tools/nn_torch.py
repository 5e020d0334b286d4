#!/usr/bin/python3
"""Arbor's policy-value network rebuilt in PyTorch from an Arbor weight file.

Checks that both compute the same function (outputs agree to 1e-4 on random
positions) and measures both on this machine, one figure after the other,
with one thread each. Used by tools/bench_nn_vs_torch; needs Debian's
python3-torch and python3-numpy (for this tool only, not for Arbor).
"""
import argparse
import os
import re
import struct
import subprocess
import sys
import tempfile
import time

import numpy as np
import torch
import torch.nn as tnn
import torch.nn.functional as F

FIELDS = ["input_planes", "height", "width", "num_actions", "blocks", "channels",
          "policy_channels", "value_channels", "value_hidden"]


def read_weights(path):
    data = open(path, "rb").read()
    if data[:8] != b"ARBORNN\0":
        sys.exit(f"{path}: not an Arbor weight file")
    pos = 20
    def u32():
        nonlocal pos
        v = struct.unpack_from("<I", data, pos)[0]
        pos += 4
        return v
    count = u32()
    config = {FIELDS[i]: u32() for i in range(count)}
    tag_len = u32()
    pos += tag_len
    tensors = {}
    for _ in range(u32()):
        name_len = u32()
        name = data[pos:pos + name_len].decode()
        pos += name_len
        shape = [u32() for _ in range(u32())]
        n = int(np.prod(shape))
        tensors[name] = np.frombuffer(data, dtype="<f4", count=n, offset=pos).reshape(shape).copy()
        pos += 4 * n
    return config, tensors


class Block(tnn.Module):
    def __init__(self, c):
        super().__init__()
        self.conv1 = tnn.Conv2d(c, c, 3, padding=1, bias=False)
        self.bn1 = tnn.BatchNorm2d(c)
        self.conv2 = tnn.Conv2d(c, c, 3, padding=1, bias=False)
        self.bn2 = tnn.BatchNorm2d(c)

    def forward(self, x):
        y = F.relu(self.bn1(self.conv1(x)))
        return F.relu(self.bn2(self.conv2(y)) + x)


class Net(tnn.Module):
    def __init__(self, cfg):
        super().__init__()
        c, area = cfg["channels"], cfg["height"] * cfg["width"]
        pc, vc = cfg["policy_channels"], cfg["value_channels"]
        self.stem = tnn.Conv2d(cfg["input_planes"], c, 3, padding=1, bias=False)
        self.stem_bn = tnn.BatchNorm2d(c)
        self.blocks = tnn.ModuleList([Block(c) for _ in range(cfg["blocks"])])
        self.policy_conv = tnn.Conv2d(c, pc, 1, bias=False)
        self.policy_bn = tnn.BatchNorm2d(pc)
        self.policy_fc = tnn.Linear(pc * area, cfg["num_actions"])
        self.value_conv = tnn.Conv2d(c, vc, 1, bias=False)
        self.value_bn = tnn.BatchNorm2d(vc)
        self.value_fc1 = tnn.Linear(vc * area, cfg["value_hidden"])
        self.value_fc2 = tnn.Linear(cfg["value_hidden"], 1)

    def forward(self, x):
        x = F.relu(self.stem_bn(self.stem(x)))
        for b in self.blocks:
            x = b(x)
        # Arbor's fully connected layers read position-major features.
        p = F.relu(self.policy_bn(self.policy_conv(x))).permute(0, 2, 3, 1).flatten(1)
        v = F.relu(self.value_bn(self.value_conv(x))).permute(0, 2, 3, 1).flatten(1)
        v = torch.tanh(self.value_fc2(F.relu(self.value_fc1(v))))
        return self.policy_fc(p), v.squeeze(1)

    def load_arbor(self, t):
        def bn(mod, prefix):
            mod.weight.data = torch.from_numpy(t[prefix + ".gamma"])
            mod.bias.data = torch.from_numpy(t[prefix + ".beta"])
            mod.running_mean.data = torch.from_numpy(t[prefix + ".mean"])
            mod.running_var.data = torch.from_numpy(t[prefix + ".var"])
        self.stem.weight.data = torch.from_numpy(t["stem.conv.weight"])
        bn(self.stem_bn, "stem.bn")
        for i, b in enumerate(self.blocks):
            b.conv1.weight.data = torch.from_numpy(t[f"block{i}.conv1.weight"])
            bn(b.bn1, f"block{i}.bn1")
            b.conv2.weight.data = torch.from_numpy(t[f"block{i}.conv2.weight"])
            bn(b.bn2, f"block{i}.bn2")
        self.policy_conv.weight.data = torch.from_numpy(t["policy.conv.weight"])
        bn(self.policy_bn, "policy.bn")
        self.policy_fc.weight.data = torch.from_numpy(t["policy.fc.weight"])
        self.policy_fc.bias.data = torch.from_numpy(t["policy.fc.bias"])
        self.value_conv.weight.data = torch.from_numpy(t["value.conv.weight"])
        bn(self.value_bn, "value.bn")
        self.value_fc1.weight.data = torch.from_numpy(t["value.fc1.weight"])
        self.value_fc1.bias.data = torch.from_numpy(t["value.fc1.bias"])
        self.value_fc2.weight.data = torch.from_numpy(t["value.fc2.weight"])
        self.value_fc2.bias.data = torch.from_numpy(t["value.fc2.bias"])


def torch_forward_rate(net, cfg, batch, seconds):
    x = torch.from_numpy(np.random.default_rng(1).integers(0, 2, size=(
        batch, cfg["input_planes"], cfg["height"], cfg["width"])).astype(np.float32))
    with torch.no_grad():
        net(x)
        done, t0 = 0, time.perf_counter()
        while time.perf_counter() - t0 < seconds:
            net(x)
            done += batch
    return done / (time.perf_counter() - t0)


def torch_train_rate(cfg, tensors, batch, seconds):
    net = Net(cfg)
    net.load_arbor(tensors)
    net.train()
    rng = np.random.default_rng(2)
    x = torch.from_numpy(rng.integers(0, 2, size=(batch, cfg["input_planes"], cfg["height"],
                                                  cfg["width"])).astype(np.float32))
    target = torch.from_numpy(rng.integers(0, cfg["num_actions"], size=batch))
    z = torch.from_numpy(rng.choice([-1.0, 1.0], size=batch).astype(np.float32))
    opt = torch.optim.SGD(net.parameters(), lr=0.01, momentum=0.9, weight_decay=2e-4)
    def step():
        logits, v = net(x)
        loss = F.mse_loss(v, z) + F.cross_entropy(logits, target)
        opt.zero_grad()
        loss.backward()
        opt.step()
    step()
    done, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        step()
        done += batch
    return done / (time.perf_counter() - t0)


def arbor_figure(arbor, args, preset, batches, train_batch):
    out = subprocess.run([arbor, "bench", "nn", "--preset", preset, "--size", str(args.size),
                          "--planes", str(args.planes), "--batches", batches,
                          "--train-batch", str(train_batch), "--seconds", str(args.seconds)],
                         check=True, capture_output=True, text=True).stdout
    rows = re.findall(r"^\S+\s+\S+\s+(forward|train)\s+(\d+)\s+(\d+)", out, re.M)
    return {(kind, int(b)): float(rate) for kind, b, rate in rows}


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--arbor", required=True)
    ap.add_argument("--preset", default="small")
    ap.add_argument("--size", type=int, default=9)
    ap.add_argument("--planes", type=int, default=17)
    ap.add_argument("--batches", default="1,8,32,128")
    ap.add_argument("--train-batch", type=int, default=256)
    ap.add_argument("--seconds", type=float, default=2.0)
    args = ap.parse_args()
    torch.set_num_threads(1)
    with tempfile.TemporaryDirectory() as tmp:
        weights = os.path.join(tmp, "net.arbnn")
        subprocess.run([args.arbor, "nn", "init", "--out", weights, "--preset", args.preset,
                        "--planes", str(args.planes), "--size", str(args.size), "--seed", "7",
                        "--random-statistics"], check=True, capture_output=True)
        cfg, tensors = read_weights(weights)
        net = Net(cfg)
        net.load_arbor(tensors)
        net.eval()
        # Same function: 64 random positions through both.
        x = np.random.default_rng(3).integers(0, 2, size=(
            64, cfg["input_planes"], cfg["height"], cfg["width"])).astype("<f4")
        x.tofile(os.path.join(tmp, "in.bin"))
        subprocess.run([args.arbor, "nn", "eval", "--model", weights, "--inputs",
                        os.path.join(tmp, "in.bin"), "--out", os.path.join(tmp, "out.bin")],
                       check=True, capture_output=True)
        theirs = np.fromfile(os.path.join(tmp, "out.bin"), dtype="<f4").reshape(64, -1)
        with torch.no_grad():
            logits, values = net(torch.from_numpy(x))
        dl = float(np.abs(theirs[:, :-1] - logits.numpy()).max())
        dv = float(np.abs(theirs[:, -1] - values.numpy()).max())
        print(f"net: {args.preset} ({cfg['blocks']}x{cfg['channels']}), {args.planes} planes, "
              f"{args.size}x{args.size}; torch {torch.__version__}, 1 thread each")
        print(f"outputs agree: max |logit diff| {dl:.2e}, max |value diff| {dv:.2e} "
              f"({'ok' if max(dl, dv) <= 1e-4 else 'MISMATCH'})")
        if max(dl, dv) > 1e-4:
            return 1
        print(f"{'work':<10} {'batch':>6} {'arbor /s':>12} {'torch /s':>12} {'ratio':>8}")
        for b in [int(s) for s in args.batches.split(",")]:
            ours = arbor_figure(args.arbor, args, args.preset, str(b), 0)[("forward", b)]
            theirs_rate = torch_forward_rate(net, cfg, b, args.seconds)
            print(f"{'forward':<10} {b:>6} {ours:>12.0f} {theirs_rate:>12.0f} {ours / theirs_rate:>8.2f}")
        if args.train_batch > 0:
            ours = arbor_figure(args.arbor, args, args.preset, "1", args.train_batch)[
                ("train", args.train_batch)]
            theirs_rate = torch_train_rate(cfg, tensors, args.train_batch, args.seconds)
            print(f"{'train':<10} {args.train_batch:>6} {ours:>12.0f} {theirs_rate:>12.0f} "
                  f"{ours / theirs_rate:>8.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
