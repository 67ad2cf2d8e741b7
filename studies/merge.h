// Combining shards (studies/merge.h; docs/studies.md): `starsim merge`.
#pragma once

#include <filesystem>
#include <vector>

namespace starsim::studies {

// Combines the records of shard directories into out_dir (study or dataset):
// every directory must hold the same study (same hash and software version),
// and every block must be present (a block in several must be identical).
void MergeShards(const std::vector<std::filesystem::path>& shard_dirs, const std::filesystem::path& out_dir);

}  // namespace starsim::studies
