// Reconstructed bone surfaces kept on disk across runs. A cloud's reconstruction costs seconds a
// bone (the anatomical neck's nine: about a minute at every compile), and two processes may not
// give the same surface bit for bit (CGAL's triangulation follows the heap's layout: docs/
// user-guide.md, "Thin plates"); the store gives every later run the first run's surface exactly.
// A surface is stored under everything that makes it — the case's geometry key (file identity,
// unit, edge, fine boxes, digitiser, placement) and the identity of the binary that reconstructed
// it (its file's size and modification time): a rebuilt program reconstructs again.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "mjm/core/trimesh.hpp"

namespace mjm {

// The folder the surfaces are kept in: MJM_SURFACE_CACHE if set ("off" or empty: none), else
// $XDG_CACHE_HOME/mjm/surfaces, else $HOME/.cache/mjm/surfaces; none without either variable.
std::optional<std::filesystem::path> ReconstructionStoreDir();

// The surface stored under key in dir (read back bit for bit), else make()'s, then stored. A file
// that is not a whole store of this key (another key with the same hash, a truncated write) is
// made again and replaced; a folder that cannot be written is skipped. Files are written whole
// under a temporary name and renamed, so concurrent runs never read half a surface. Only the
// vertices and faces are kept (source and attribution are the caller's).
// *read (if given) says whether the surface came from the store.
TriMesh StoredReconstruction(const std::optional<std::filesystem::path>& dir,
                             const std::string& key, const std::function<TriMesh()>& make,
                             bool* read = nullptr);

// The file StoredReconstruction uses for key in dir.
std::filesystem::path StoredReconstructionFile(const std::filesystem::path& dir,
                                               const std::string& key);

}  // namespace mjm
