// Bone surfaces and their contact trees, loaded and built once for the many compilations of
// one case's variants: a study (sweep, fit, diagnosis) keeps one cache, and the Model of every
// variant shares its meshes (read, reconstructed, placed and checked once) and its contact
// surfaces (proximity query and FCL tree, built once). A mesh is known by everything that
// makes it: the file (path, size, modification time), point cloud or mesh, unit, remeshing
// edge and placement; so a variant that changes the geometry gets its own. Thread-safe.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "contact/mesh_contact.hpp"
#include "mjm/core/trimesh.hpp"

namespace mjm {

struct GeometrySpec;

// Everything that makes g's surface, exactly: the file (path, size, modification time), cloud or
// mesh, unit, edge, fine boxes, digitiser and placement.
std::string SurfaceKey(const GeometrySpec& g);

class SurfaceCache {
 public:
  // The mesh of g, made by load() the first time (what load throws propagates, and nothing is
  // kept).
  std::shared_ptr<const TriMesh> Mesh(const GeometrySpec& g, const std::function<TriMesh()>& load);
  // The contact surface of a mesh this cache made (or of any other mesh, built each time).
  std::shared_ptr<const contact::ContactSurface> Contact(
      const std::shared_ptr<const TriMesh>& mesh);
  // The contact surface of the articular surface over a bone mesh this cache made, with the
  // layer it carries (contact::ArticularSurface; ContactLaw::layers_on_bone).
  std::shared_ptr<const contact::ContactSurface> Articular(
      const std::shared_ptr<const TriMesh>& bone, const contact::ContactLaw::Layer& layer);

  int meshes_loaded() const;   // load() calls that succeeded
  int surfaces_built() const;  // contact surfaces built

 private:
  // one of this cache's meshes (a surface of another mesh is not kept); the caller holds mutex_
  bool Made(const std::shared_ptr<const TriMesh>& mesh) const;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const TriMesh>> meshes_;
  std::map<const TriMesh*, std::shared_ptr<const contact::ContactSurface>> surfaces_;
  // keyed by the bone and the layer's values, exactly
  std::map<std::pair<const TriMesh*, std::vector<double>>,
           std::shared_ptr<const contact::ContactSurface>>
      articular_;
  int meshes_loaded_ = 0, surfaces_built_ = 0;
};

}  // namespace mjm
