// Reads a state dict out of a zip-format `torch.save` file as Python wrote it: the file is
// mapped, data.pkl unpickled (torch_pickle.h), and every tensor rebuilt from its storage record
// "data/<key>" with its dtype, shape, strides and storage offset honoured.
//
// T2M-GPT saves {'net': state_dict} (VQ-VAE) and {'trans': state_dict} (GPT); `entry` picks
// that key of the top-level dict. Plain dicts and OrderedDicts both work.
//
// Ownership: the returned tensors own their memory (copied out of the mapping, contiguous, in
// the dtype they were saved in); the file is closed on return.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <torch/torch.h>

#include "runtime/core/result.h"

namespace t2mx::import_t2mgpt {

// Entries in the order the file lists them.
using StateDict = std::vector<std::pair<std::string, torch::Tensor>>;

// Errors: kNotFound / kIoError for the file; kInvalidFile for a non-zip or legacy (pre-1.6)
// file, a missing data.pkl or storage record, a top level that is not a dict or lacks `entry`
// (listing the keys it has), a state-dict value that is not a tensor (naming the key), a
// tensor view outside its storage, a big-endian file; kUnsupportedVersion for constructs
// outside torch_pickle.h's subset.
Result<StateDict> read_torch_state_dict(const std::string& path, const std::string& entry);

}  // namespace t2mx::import_t2mgpt
