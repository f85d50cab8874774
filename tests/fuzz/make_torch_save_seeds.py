# Writes the torch.save seeds of fuzz_torch_save into seeds/torch_save/ (committed; run from
# tests/fuzz with Debian's python3-torch: /usr/bin/python3 make_torch_save_seeds.py): a plain
# dict of tensors, an OrderedDict state_dict as T2M-GPT's checkpoints hold, and a checkpoint
# dict with nested values. Kept tiny so the fuzzer mutates structure, not tensor bytes.
import collections
import os

import torch

os.chdir(os.path.join(os.path.dirname(os.path.abspath(__file__)), "seeds", "torch_save"))
torch.manual_seed(0)
torch.save({"w": torch.arange(6, dtype=torch.float32).reshape(2, 3), "b": torch.zeros(2)},
           "dict.pth")
state = collections.OrderedDict()
state["net.weight"] = torch.randn(3, 2)
state["net.bias"] = torch.randn(3).half()
state["steps"] = torch.tensor([7], dtype=torch.int64)
torch.save(state, "state_dict.pth")
torch.save({"net": state, "it": 300, "lr": 2e-4, "name": "t2m", "flags": (True, None)},
           "checkpoint.pth")
