// What every harness shares: the fuzzer's bytes as a file, for loaders that take a path (and check
// it through core/input_file), in a private folder of this process whose `worlds` entry is the
// shipped scenarios/worlds folder, so seeds that include `world: worlds/...` load as they do
// from scenarios/.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace rvp::fuzz {

// Writes the bytes to <folder>/<name> (the same file every call: one input at a time) and returns
// its path. The folder is made on the first call; RVP_SOURCE_DIR names the tree whose
// scenarios/worlds it links.
std::string input_file(const std::uint8_t* data, std::size_t size, const std::string& name);

}  // namespace rvp::fuzz
