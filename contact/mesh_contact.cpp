#include "contact/mesh_contact.hpp"

#include <chrono>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/narrowphase/collision.h>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <tuple>

namespace mjm::contact {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

// The tree, and a collision object holding it that every Data's objects are copied from. FCL's
// CollisionObject constructor recomputes the geometry's local AABB in place (BVHModel::
// computeLocalAABB accumulates aabb_radius in the member itself), so constructing one per Data
// would write the shared tree while other threads' computeAABB read that radius: a broad phase
// with a wrong box, found as two threads' runs that differ. Copying the prototype writes nothing.
struct ContactSurface::Tree {
  std::shared_ptr<Bvh> bvh;
  fcl::CollisionObjectd prototype;
};

ContactSurface::ContactSurface(std::shared_ptr<const TriMesh> mesh)
    : mesh_(std::move(mesh)), query_(*mesh_) {
  auto bvh = std::make_shared<Bvh>();
  std::vector<fcl::Vector3d> pts(mesh_->vertices.begin(), mesh_->vertices.end());
  std::vector<fcl::Triangle> tris;
  tris.reserve(mesh_->faces.size());
  for (const auto& f : mesh_->faces) tris.emplace_back(f[0], f[1], f[2]);
  bvh->beginModel();
  bvh->addSubModel(pts, tris);
  bvh->endModel();
  fcl::CollisionObjectd prototype(bvh);  // the one computeLocalAABB of this tree
  tree_ = std::make_unique<const Tree>(Tree{std::move(bvh), std::move(prototype)});
}

ContactSurface::~ContactSurface() = default;

struct MeshContact::Sample {
  Vec3 p_W, n_W, v_t;           // point, normal out of the other surface, tangential slip velocity
  double delta, rate, area, h;  // penetration [m], its rate [m/s], area [m²], layer [m]
  int vertex;                   // index in its own mesh
  int face;                     // the other surface's closest face
};

// What an evaluation changes, sized once per Data: the pair's collision objects (their poses)
// and broad phase, the search's stacks and stamps, the elements, and the per-vertex fields.
struct MeshContact::Scratch final : ElementScratch {
  // FCL's OBBRSS traversal only reads the trees, so the Datas of one Model share them; the
  // objects are copies of the surfaces' prototypes (see ContactSurface::Tree).
  Scratch(const ContactSurface& a, const ContactSurface& b, size_t na, size_t nb)
      : surface_a(&a),
        surface_b(&b),
        oa(std::make_unique<fcl::CollisionObjectd>(a.tree().prototype)),
        ob(std::make_unique<fcl::CollisionObjectd>(b.tree().prototype)),
        stamp_a(na, 0),
        stamp_b(nb, 0),
        pressure_a(na, 0.0),
        pressure_b(nb, 0.0),
        depth_a(na, 0.0),
        depth_b(nb, 0.0) {
    // made once per Data; per evaluation only the pose and the world AABB change
    manager.registerObject(oa.get());
    manager.registerObject(ob.get());
    manager.setup();
    stack.reserve(std::max(na, nb));
    samples_a.reserve(na);
    samples_b.reserve(nb);
  }
  // a copy: its own objects, fields and stamps (the broad phase is set up anew)
  Scratch(const Scratch& o)
      : Scratch(*o.surface_a, *o.surface_b, o.stamp_a.size(), o.stamp_b.size()) {
    pressure_a = o.pressure_a, pressure_b = o.pressure_b;
    depth_a = o.depth_a, depth_b = o.depth_b;
    samples_a = o.samples_a, samples_b = o.samples_b;
    outside_b = o.outside_b;
    stamp_a = o.stamp_a, stamp_b = o.stamp_b;
    epoch = o.epoch;
    coherence = o.coherence;
    detections = o.detections;
    last_full = o.last_full, R_BA_last = o.R_BA_last, p_BA_last = o.p_BA_last;
  }
  void Invalidate() override { coherence.valid = last_full = false; }
  std::unique_ptr<ElementScratch> Clone() const override {
    return std::make_unique<Scratch>(*this);
  }

  const ContactSurface *surface_a, *surface_b;  // the element's
  std::unique_ptr<fcl::CollisionObjectd> oa, ob;
  // broad phase over the pair's objects (a Model-wide manager would cull across pairs too)
  fcl::DynamicAABBTreeCollisionManagerd manager;
  // narrow phase for a pair the broad phase reports: all intersecting triangle pairs of a
  // against b, whichever order the manager passes them in. Kept across evaluations: the
  // contact list keeps its capacity, so a step does not allocate.
  struct Query {
    const fcl::CollisionObjectd *a, *b;
    fcl::CollisionRequestd request{1 << 20, false};  // no FCL contact geometry
    fcl::CollisionResultd result;
    bool near = false;
  };
  Query query;
  static bool NarrowPhase(fcl::CollisionObjectd*, fcl::CollisionObjectd*, void* data) {
    auto* q = static_cast<Query*>(data);
    q->near = true;
    fcl::collide(q->a, q->b, q->request, q->result);
    return true;  // the only pair: done
  }
  std::vector<int> stamp_a, stamp_b;  // vertex visited in evaluation `epoch`
  int epoch = 0;
  std::vector<std::pair<int, int>> stack, seeds_a, seeds_b;  // (vertex, a face near it)
  std::vector<Sample> samples_a, samples_b;
  std::vector<double> pressure_a, pressure_b, depth_a, depth_b;
  // The temporal coherence (mesh_contact.hpp): what the last full detection left.
  struct Candidate {
    int vertex, hint;  // the vertex, the other surface's closest face then
    double d0;         // its signed distance then (< 0 inside) [m]
  };
  // b's vertices a full detection found inside a but outside the region (box in a's frame): b
  // moves relative to the box, a's vertices never do, so only b's can enter it
  std::vector<Candidate> outside_b;
  struct Coherence {
    bool valid = false;
    Mat3 R_BA0 = Mat3::Identity();  // a's pose in b's frame at the detection
    Vec3 p_BA0 = Vec3::Zero();      // [m]
    double clearance = 0;           // motion below which the lists are complete [m]
    std::vector<Candidate> a, b;    // by vertex index
  };
  Coherence coherence;
  long detections = 0;
  // the previous evaluation was a full detection, at this pose of a in b: the lists are made
  // on the second full detection in a row near one pose, so that a single evaluation (a
  // compile's check, a static Newton step) does not pay for lists it will not use
  bool last_full = false;
  Mat3 R_BA_last = Mat3::Identity();
  Vec3 p_BA_last = Vec3::Zero();
  std::vector<int> near_faces_a, near_faces_b;
  // Prepare ran for the coming Apply (ahead, on a worker thread, or by Apply itself), and did
  // a full detection
  bool prepared = false, full_now = false;
};

namespace {
// Largest displacement [m] of a point of a surface (bounding sphere centre c, radius r, own
// frame) placed in the other body's frame by (R, p) against (R0, p0):
//   |(R − R0) q + p − p0| ≤ |R − R0|_F r + |(R − R0) c + p − p0|  for |q − c| ≤ r
// (the Frobenius norm bounds the spectral one, and unlike an angle it does not round to 0).
double Displacement(const Mat3& R, const Vec3& p, const Mat3& R0, const Vec3& p0, const Vec3& c,
                    double r) {
  const Mat3 dR = R - R0;
  return dR.norm() * r + (dR * c + p - p0).norm();
}

// Body b's frame in the world, as FCL takes it.
fcl::Transform3d PoseOf(const Model& m, const Data& d, int b) {
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.linear() = d.kin[b].R_WB;
  X.translation() = OriginPosition(m.bodies[b], d.kin[b]);
  return X;
}

// Bounding sphere of a mesh's vertices about their box centre (own frame) [m].
std::pair<Vec3, double> BoundingSphere(const MeshQuery& q) {
  const Vec3 c = q.BoxCentre();
  double r2 = 0;
  for (const Vec3& v : q.mesh().vertices) r2 = std::max(r2, (v - c).squaredNorm());
  return {c, std::sqrt(r2)};
}
}  // namespace

namespace {
// Blankevoort et al. (1991)'s nonlinear foundation p = −K ln(1 − x), x = δ/h, diverges as the
// layer closes; from x_c = 0.99 on it continues along its tangent (slope K/(1 − x_c) = 100 K per
// unit x), so the pressure keeps rising, with a continuous slope, as the bones meet, and the
// energy stays its integral.
constexpr double kNonlinearCap = 0.99;  // [-] δ/h
}  // namespace

double ContactLaw::Elastic(double d, double h) const {
  if (d <= 0) return 0.0;
  const double K = youngs_modulus * (1 - poisson) / ((1 + poisson) * (1 - 2 * poisson));
  switch (kind) {
    case Kind::kPenalty:
      return stiffness * d;
    case Kind::kElasticFoundation:
      return K * d / h;
    case Kind::kElasticFoundationNonlinear: {
      const double x = d / h, xc = kNonlinearCap;
      if (x <= xc) return -K * std::log(1 - x);
      return K * (-std::log(1 - xc) + (x - xc) / (1 - xc));
    }
    case Kind::kHuntCrossley:
      return stiffness * d * std::sqrt(d);
  }
  return 0.0;
}

double ContactLaw::Energy(double d, double h) const {
  if (d <= 0) return 0.0;
  const double K = youngs_modulus * (1 - poisson) / ((1 + poisson) * (1 - 2 * poisson));
  switch (kind) {
    case Kind::kPenalty:
      return 0.5 * stiffness * d * d;
    case Kind::kElasticFoundation:
      return 0.5 * K * d * d / h;
    case Kind::kElasticFoundationNonlinear: {
      // h ∫ p dx: K h ((1 − x) ln(1 − x) + x), then the tangent's integral beyond x_c
      const double x = d / h, xc = kNonlinearCap;
      if (x <= xc) return K * h * ((1 - x) * std::log(1 - x) + x);
      const double e = x - xc;
      return K * h *
             ((1 - xc) * std::log(1 - xc) + xc - std::log(1 - xc) * e + 0.5 * e * e / (1 - xc));
    }
    case Kind::kHuntCrossley:
      return 0.4 * stiffness * d * d * std::sqrt(d);
  }
  return 0.0;
}

double ContactLaw::ThinnestLayer() const {
  double h = thickness;
  for (const Layer* l : {&layer_a, &layer_b})
    h += l->per_vertex.empty() ? l->thickness
                               : *std::min_element(l->per_vertex.begin(), l->per_vertex.end());
  return h;
}

void ContactLaw::Check() const {
  auto nonneg = [](double v, const char* what) {
    if (!(v >= 0) || !std::isfinite(v))
      throw std::invalid_argument(std::string(what) + " must be finite and >= 0");
  };
  nonneg(dissipation, "dissipation");
  nonneg(friction, "friction");
  if (!(slip_velocity > 0)) throw std::invalid_argument("slip_velocity must be positive");
  if (kind == Kind::kPenalty || kind == Kind::kHuntCrossley) {
    if (!(stiffness > 0)) throw std::invalid_argument("stiffness must be positive");
  } else {
    if (!(youngs_modulus > 0)) throw std::invalid_argument("youngs_modulus must be positive");
    if (!(poisson >= 0 && poisson < 0.5))
      throw std::invalid_argument("poisson must be in [0, 0.5)");
    for (const Layer* l : {&layer_a, &layer_b}) {
      for (double v : l->per_vertex)
        if (!(v >= 0) || !std::isfinite(v))
          throw std::invalid_argument("a per-vertex layer thickness is negative or not finite");
      if (!(l->thickness >= 0)) throw std::invalid_argument("a layer thickness is negative");
    }
    if (!(thickness >= 0)) throw std::invalid_argument("thickness must be >= 0");
    if (layers_on_bone && layer_a.empty() && layer_b.empty())
      throw std::invalid_argument(
          "surfaces: bone needs the layers the bones carry (thickness1, thickness2)");
    if (!(ThinnestLayer() > 0))
      throw std::invalid_argument(
          "the layer thickness (thickness + both surfaces' layers) must be positive everywhere");
  }
}

std::shared_ptr<const TriMesh> ArticularSurface(const TriMesh& bone,
                                                const ContactLaw::Layer& layer) {
  if (!layer.per_vertex.empty() && layer.per_vertex.size() != bone.vertices.size())
    throw std::invalid_argument("a per-vertex layer of " + std::to_string(layer.per_vertex.size()) +
                                " values for a mesh of " + std::to_string(bone.vertices.size()) +
                                " vertices");
  auto out = std::make_shared<TriMesh>(bone);
  const MeshQuery q(bone);
  for (size_t v = 0; v < bone.vertices.size(); ++v)
    out->vertices[v] +=
        (layer.per_vertex.empty() ? layer.thickness : layer.per_vertex[v]) * q.vertex_normal()[v];
  return out;
}

MeshContact::MeshContact(std::string name, const Model& model, int body_a, int body_b,
                         const ContactLaw& law, std::shared_ptr<const ContactSurface> surface_a,
                         std::shared_ptr<const ContactSurface> surface_b)
    : ForceElement(std::move(name)), a_(body_a), b_(body_b), law_(law) {
  law_.Check();
  if (body_a == body_b) throw std::invalid_argument("a contact pair needs two different bodies");
  const std::shared_ptr<const TriMesh>&ma = model.bodies.at(body_a).mesh,
                              &mb = model.bodies.at(body_b).mesh;
  if (!ma || !mb)
    throw std::invalid_argument(
        "both bodies of a contact pair need a mesh (body geometry: {mesh: …})");
  auto fits = [&](const std::shared_ptr<const ContactSurface>& s, const TriMesh* m) {
    return !s || (law_.layers_on_bone
                      ? &s->mesh() != m && s->mesh().vertices.size() == m->vertices.size() &&
                            s->mesh().faces.size() == m->faces.size()
                      : &s->mesh() == m);
  };
  if (!fits(surface_a, ma.get()) || !fits(surface_b, mb.get()))
    throw std::logic_error("a contact surface given for a body that has another mesh");
  for (const auto& [l, mesh, which] :
       {std::tuple{&law_.layer_a, ma.get(), "body1"}, std::tuple{&law_.layer_b, mb.get(), "body2"}})
    if (!l->per_vertex.empty() && l->per_vertex.size() != mesh->vertices.size())
      throw std::invalid_argument(std::string("the per-vertex layer thickness of ") + which +
                                  " has " + std::to_string(l->per_vertex.size()) +
                                  " values for a mesh of " + std::to_string(mesh->vertices.size()) +
                                  " vertices");
  auto make = [&](const std::shared_ptr<const TriMesh>& m, const ContactLaw::Layer& l) {
    return std::make_shared<const ContactSurface>(law_.layers_on_bone ? ArticularSurface(*m, l)
                                                                      : m);
  };
  surface_a_ = surface_a ? std::move(surface_a) : make(ma, law_.layer_a);
  surface_b_ = surface_b ? std::move(surface_b) : make(mb, law_.layer_b);
  mesh_a_ = &surface_a_->mesh();
  mesh_b_ = &surface_b_->mesh();
  query_a_ = &surface_a_->query();
  query_b_ = &surface_b_->query();
  std::tie(centre_a_, radius_a_) = BoundingSphere(*query_a_);
  std::tie(centre_b_, radius_b_) = BoundingSphere(*query_b_);
  if (std::isnan(law_.coherence_margin))
    throw std::invalid_argument("coherence_margin must be a number");
  margin_ = law_.coherence_margin >= 0 ? law_.coherence_margin
                                       : 0.02 * std::min(query_a_->BoxHalfExtent().norm(),
                                                         query_b_->BoxHalfExtent().norm());
}

long MeshContact::Detections(const Data& data) const {
  return data.Scratch<Scratch>(*this).detections;
}

MeshContact::~MeshContact() = default;

std::unique_ptr<ElementScratch> MeshContact::MakeScratch(const Model&) const {
  return std::make_unique<Scratch>(*surface_a_, *surface_b_, mesh_a_->vertices.size(),
                                   mesh_b_->vertices.size());
}

const std::vector<double>& MeshContact::VertexPressure(const Data& data, int side) const {
  const Scratch& s = data.Scratch<Scratch>(*this);
  return side == 0 ? s.pressure_a : s.pressure_b;
}
const std::vector<double>& MeshContact::VertexPenetration(const Data& data, int side) const {
  const Scratch& s = data.Scratch<Scratch>(*this);
  return side == 0 ? s.depth_a : s.depth_b;
}

double MeshContact::LayerAt(const ContactLaw::Layer& l, int vertex) {
  return l.per_vertex.empty() ? l.thickness : l.per_vertex[vertex];
}

// Linear interpolation of the vertex values over the face: barycentric weights of p's
// projection onto the face's plane (p is the closest point, so it lies on the face).
double MeshContact::LayerAt(const ContactLaw::Layer& l, const TriMesh& mesh, int face,
                            const Vec3& p) {
  if (l.per_vertex.empty() || face < 0) return l.thickness;
  const auto& f = mesh.faces[face];
  const Vec3 &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &c = mesh.vertices[f[2]];
  const Vec3 n = (b - a).cross(c - a);
  const double n2 = n.squaredNorm();
  if (!(n2 > 0)) return l.per_vertex[f[0]];
  const double wb = (p - a).cross(c - a).dot(n) / n2, wc = (b - a).cross(p - a).dot(n) / n2;
  return (1 - wb - wc) * l.per_vertex[f[0]] + wb * l.per_vertex[f[1]] + wc * l.per_vertex[f[2]];
}

void MeshContact::Collect(const Model& m, const Data& d, Scratch& s, int body, int other,
                          const MeshQuery& own, const MeshQuery& theirs,
                          const std::vector<std::pair<int, int>>& seeds,
                          std::vector<Sample>& out) const {
  out.clear();
  if (body == b_) s.outside_b.clear();
  const BodyKinematics& ko = d.kin[body];
  const BodyKinematics& kt = d.kin[other];
  const Vec3 p_WOo = OriginPosition(m.bodies[body], ko),
             p_WTo = OriginPosition(m.bodies[other], kt);
  std::vector<int>& stamp = body == a_ ? s.stamp_a : s.stamp_b;
  const TriMesh& mesh = own.mesh();
  s.stack.clear();
  for (const auto& [v, hint] : seeds)
    if (stamp[v] != s.epoch) stamp[v] = s.epoch, s.stack.push_back({v, hint});
  while (!s.stack.empty()) {
    const auto [v, hint] = s.stack.back();
    s.stack.pop_back();
    const Vec3 p_W = p_WOo + ko.R_WB * mesh.vertices[v];
    const Vec3 p_T = kt.R_WB.transpose() * (p_W - p_WTo);
    const MeshQuery::Closest c = theirs.Query(p_T, 1e300, hint);
    const double delta = -c.signed_distance;
    if (delta <= 0) continue;  // outside: the region ends here
    for (int nb : own.vertex_neighbours()[v])
      if (stamp[nb] != s.epoch) stamp[nb] = s.epoch, s.stack.push_back({nb, c.face});
    // outside the region (and its fade): not an element, but the region may continue beyond
    // it, and the vertex may move into the box while inside (the coherence lists keep it)
    const double w =
        law_.region.active ? law_.region.Weight(body == a_ ? mesh.vertices[v] : p_T) : 1.0;
    if (w == 0) {
      if (body == b_) s.outside_b.push_back({v, c.face, c.signed_distance});
      continue;
    }
    out.push_back(MakeSample(ko, kt, body, v, p_W, p_T, theirs, c, w));
  }
}

MeshContact::Sample MeshContact::MakeSample(const BodyKinematics& ko, const BodyKinematics& kt,
                                            int body, int v, const Vec3& p_W, const Vec3& p_T,
                                            const MeshQuery& theirs, const MeshQuery::Closest& c,
                                            double weight) const {
  // The normal is the signed distance's gradient: the feature's pseudonormal in a face's
  // interior (and at a flat edge or vertex), elsewhere the unit vector from the closest point to
  // the vertex, reversed inside. It is continuous where the closest point passes from a face onto
  // an edge or a vertex, where the pseudonormal (which gives the sign) jumps, so that an
  // element's force, −∂U/∂x of its elastic energy U(δ), is continuous in the pose (Newton's
  // method and the adaptive step then meet no jumps). At a zero distance, the pseudonormal.
  Vec3 n_T = c.normal;
  if (!c.smooth) {
    const Vec3 d_T = p_T - c.point;
    const double dist = d_T.norm();
    if (dist > 0) n_T = (c.signed_distance < 0 ? -1.0 : 1.0) / dist * d_T;
  }
  const Vec3 n_W = kt.R_WB * n_T;
  const Vec3 v_rel = ko.PointVelocityW(ko.R_WB.transpose() * (p_W - ko.p_WBcm)) -
                     kt.PointVelocityW(kt.R_WB.transpose() * (p_W - kt.p_WBcm));
  const double rate = -v_rel.dot(n_W);
  const ContactLaw::Layer& lo = body == a_ ? law_.layer_a : law_.layer_b;
  const ContactLaw::Layer& lt = body == a_ ? law_.layer_b : law_.layer_a;
  const double h = law_.thickness + LayerAt(lo, v) + LayerAt(lt, theirs.mesh(), c.face, c.point);
  const MeshQuery& own = body == a_ ? *query_a_ : *query_b_;
  return {
      p_W, n_W,   v_rel + rate * n_W, -c.signed_distance, rate, weight * own.vertex_area()[v], h,
      v,   c.face};
}

void MeshContact::Remember(Scratch& s, const Mat3& R_BA, const Vec3& p_BA, double box_gap) const {
  Scratch::Coherence& co = s.coherence;
  co.valid = true;
  co.R_BA0 = R_BA;
  co.p_BA0 = p_BA;
  co.a.clear();
  co.b.clear();
  s.near_faces_a.clear();
  s.near_faces_b.clear();
  const Mat3 R_AB = R_BA.transpose();
  const Vec3 p_AB = -(R_AB * p_BA);
  if (box_gap < margin_)
    query_a_->NearFaces(*query_b_, R_AB, p_AB, margin_, s.near_faces_a, s.near_faces_b);
  ++s.epoch;  // the stamps now mark the listed vertices
  for (int side = 0; side < 2; ++side) {
    const std::vector<Sample>& S = side == 0 ? s.samples_a : s.samples_b;
    std::vector<Scratch::Candidate>& list = side == 0 ? co.a : co.b;
    std::vector<int>& stamp = side == 0 ? s.stamp_a : s.stamp_b;
    const TriMesh& mesh = side == 0 ? *mesh_a_ : *mesh_b_;
    const MeshQuery& theirs = side == 0 ? *query_b_ : *query_a_;
    const Mat3& R = side == 0 ? R_BA : R_AB;  // own vertices into the other's frame
    const Vec3& p = side == 0 ? p_BA : p_AB;
    for (const Sample& e : S)
      stamp[e.vertex] = s.epoch, list.push_back({e.vertex, e.face, -e.delta});
    if (side == 1)
      for (const Scratch::Candidate& c : s.outside_b) stamp[c.vertex] = s.epoch, list.push_back(c);
    for (int f : side == 0 ? s.near_faces_a : s.near_faces_b)
      for (int v : mesh.faces[f]) {
        if (stamp[v] == s.epoch) continue;
        stamp[v] = s.epoch;
        const MeshQuery::Closest c = theirs.Query(R * mesh.vertices[v] + p, margin_);
        if (c.face >= 0 && c.signed_distance < margin_)
          list.push_back({v, c.face, c.signed_distance});
      }
    std::sort(list.begin(), list.end(),
              [](const auto& x, const auto& y) { return x.vertex < y.vertex; });
  }
  // no vertex within m: the pair is at least its boxes' gap apart
  co.clearance = co.a.empty() && co.b.empty() ? std::max(margin_, box_gap) : margin_;
}

void MeshContact::Coherent(const Model& m, const Data& d, Scratch& s, double Da, double Db) const {
  for (int side = 0; side < 2; ++side) {
    const int body = side == 0 ? a_ : b_, other = side == 0 ? b_ : a_;
    const BodyKinematics& ko = d.kin[body];
    const BodyKinematics& kt = d.kin[other];
    const Vec3 p_WOo = OriginPosition(m.bodies[body], ko),
               p_WTo = OriginPosition(m.bodies[other], kt);
    const TriMesh& mesh = side == 0 ? *mesh_a_ : *mesh_b_;
    const MeshQuery& theirs = side == 0 ? *query_b_ : *query_a_;
    const double moved = side == 0 ? Da : Db;
    std::vector<Sample>& out = side == 0 ? s.samples_a : s.samples_b;
    out.clear();
    // the vertices' pose in the other body at the detection (R0, p0) and now (R1, p1)
    const Mat3 R_T0 = side == 0 ? s.coherence.R_BA0 : Mat3(s.coherence.R_BA0.transpose());
    const Vec3 p_T0 = side == 0 ? s.coherence.p_BA0 : Vec3(-(R_T0 * s.coherence.p_BA0));
    const Mat3 R_T1 = kt.R_WB.transpose() * ko.R_WB;
    const Vec3 p_T1 = kt.R_WB.transpose() * (p_WOo - p_WTo);
    const Mat3 dR = R_T1 - R_T0;
    const Vec3 dp = p_T1 - p_T0;
    for (Scratch::Candidate& c : side == 0 ? s.coherence.a : s.coherence.b) {
      if (c.d0 > moved) continue;  // outside by more than any vertex can have moved
      // outside by more than this one has moved (the signed distance is 1-Lipschitz; the
      // slack covers the round-off of the two poses)
      const Vec3& v = mesh.vertices[c.vertex];
      if (c.d0 > (dR * v + dp).norm() + 1e-12) continue;
      const Vec3 p_W = p_WOo + ko.R_WB * v;
      const Vec3 p_T = kt.R_WB.transpose() * (p_W - p_WTo);
      // as Collect: the region counts only the elements inside its box and fade
      const double w = law_.region.active ? law_.region.Weight(side == 0 ? v : p_T) : 1.0;
      if (w == 0) continue;
      const MeshQuery::Closest q = theirs.Query(p_T, 1e300, c.hint);
      c.hint = q.face;  // the answer does not depend on the hint; a nearer one prunes more
      if (-q.signed_distance <= 0) continue;
      out.push_back(MakeSample(ko, kt, body, c.vertex, p_W, p_T, theirs, q, w));
    }
  }
}

double MeshContact::PeakDepth(const Model& m, const Data& d, int body, int other,
                              const MeshQuery& own, const MeshQuery& theirs,
                              const Sample& e) const {
  const BodyKinematics& ko = d.kin[body];
  const BodyKinematics& kt = d.kin[other];
  const Vec3 p_WOo = OriginPosition(m.bodies[body], ko),
             p_WTo = OriginPosition(m.bodies[other], kt);
  // tangent basis of the contact normal
  const Vec3 t1 = e.n_W.unitOrthogonal(), t2 = e.n_W.cross(t1);
  // the two-ring of the vertex (no allocation beyond a small fixed buffer)
  constexpr int kMax = 64;
  int ring[kMax], n = 0;
  ring[n++] = e.vertex;
  for (int k = 0; k < n && n < kMax; ++k) {
    if (k > 0 && ring[k] != e.vertex) {
      bool first_ring = false;
      for (int nb : own.vertex_neighbours()[e.vertex]) first_ring |= nb == ring[k];
      if (!first_ring) continue;  // grow from the centre and its one-ring only
    }
    for (int nb : own.vertex_neighbours()[ring[k]]) {
      bool seen = false;
      for (int j = 0; j < n; ++j) seen |= ring[j] == nb;
      if (!seen && n < kMax) ring[n++] = nb;
    }
  }
  if (n < 8) return e.delta;
  Eigen::Matrix<double, kMax, 6> A;
  Eigen::Matrix<double, kMax, 1> b;
  double r2max = 0;
  for (int j = 0; j < n; ++j) {
    const Vec3 p_W = p_WOo + ko.R_WB * own.mesh().vertices[ring[j]];
    const double depth = -theirs.Query(kt.R_WB.transpose() * (p_W - p_WTo)).signed_distance;
    const double u = (p_W - e.p_W).dot(t1), v = (p_W - e.p_W).dot(t2);
    A.row(j) << 1, u, v, u * u, u * v, v * v;
    b[j] = depth;
    r2max = std::max(r2max, u * u + v * v);
  }
  const Eigen::Matrix<double, 6, 1> c =
      A.topRows(n).colPivHouseholderQr().solve(b.head(n));  // δ = c0 + c1 u + … + c5 v²
  Eigen::Matrix2d H;
  H << 2 * c[3], c[4], c[4], 2 * c[5];
  const Eigen::Vector2d g(c[1], c[2]);
  if (!(H.determinant() > 0 && H(0, 0) < 0)) return e.delta;  // no maximum
  const Eigen::Vector2d x = -H.inverse() * g;
  if (!(x.squaredNorm() < r2max)) return e.delta;  // the peak lies beyond the data
  const double peak = c[0] + 0.5 * g.dot(x);
  return std::isfinite(peak) ? std::max(peak, e.delta) : e.delta;
}

void MeshContact::Prepare(const Model& m, const Data& d) const {
  Scratch& s = d.Scratch<Scratch>(*this);
  ++s.epoch;
  const BodyKinematics& ka = d.kin[a_];
  const BodyKinematics& kb = d.kin[b_];
  // a's pose in b's frame, and the motion of each surface relative to the other since the
  // last full detection
  const Mat3 R_BA = kb.R_WB.transpose() * ka.R_WB;
  const Vec3 p_BA =
      kb.R_WB.transpose() * (OriginPosition(m.bodies[a_], ka) - OriginPosition(m.bodies[b_], kb));
  // the largest motion of a's and b's vertices relative to the other since pose (R0, p0)
  auto moved = [&](const Mat3& R0, const Vec3& p0, double& Da, double& Db) {
    Da = Displacement(R_BA, p_BA, R0, p0, centre_a_, radius_a_);
    Db = Displacement(R_BA.transpose(), -(R_BA.transpose() * p_BA), R0.transpose(),
                      -(R0.transpose() * p0), centre_b_, radius_b_);
  };
  bool coherent = false;
  double Da = 0, Db = 0;
  if (margin_ > 0 && s.coherence.valid) {
    moved(s.coherence.R_BA0, s.coherence.p_BA0, Da, Db);
    coherent = Da < s.coherence.clearance && Db < s.coherence.clearance;
  }
  for (const Sample& e : s.samples_a) s.pressure_a[e.vertex] = s.depth_a[e.vertex] = 0;
  for (const Sample& e : s.samples_b) s.pressure_b[e.vertex] = s.depth_b[e.vertex] = 0;
  s.prepared = true;
  s.full_now = !coherent;
  if (coherent) {
    Coherent(m, d, s, Da, Db);
    s.last_full = false;
    return;
  }
  FullDetection(m, d, s, PoseOf(m, d, a_), PoseOf(m, d, b_));
  ++s.detections;
  double La = 0, Lb = 0;
  if (s.last_full) moved(s.R_BA_last, s.p_BA_last, La, Lb);
  s.coherence.valid = false;
  if (margin_ > 0 && s.last_full && La < margin_ && Lb < margin_) {
    const fcl::AABBd &ba = s.oa->getAABB(), &bb = s.ob->getAABB();
    const Vec3 gap = (ba.min_ - bb.max_).cwiseMax(bb.min_ - ba.max_).cwiseMax(0.0);
    Remember(s, R_BA, p_BA, gap.norm());
  }
  s.last_full = true, s.R_BA_last = R_BA, s.p_BA_last = p_BA;
}

ElementEnergy MeshContact::Apply(const Model& m, Data& d, const double*, double*,
                                 double* out) const {
  Scratch& s = d.Scratch<Scratch>(*this);
  if (!s.prepared) {  // not done ahead on the worker threads (Evaluate): here, and timed
    const auto t0 = d.profile.timing ? std::chrono::steady_clock::now()
                                     : std::chrono::steady_clock::time_point{};
    Prepare(m, d);
    if (d.profile.timing)  // detection = FCL phases + the penetration search; the rest is forces
      d.profile.pending_detection +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  s.prepared = false;
  ++d.profile.contact_evaluations;
  if (s.full_now) ++d.profile.full_detections;
  return Forces(m, d, s, PoseOf(m, d, a_), out);
}

void MeshContact::FullDetection(const Model& m, const Data& d, Scratch& s,
                                const Eigen::Isometry3d& Xa, const Eigen::Isometry3d& Xb) const {
  const BodyKinematics& ka = d.kin[a_];
  const BodyKinematics& kb = d.kin[b_];
  fcl::CollisionObjectd &oa = *s.oa, &ob = *s.ob;
  oa.setTransform(Xa);
  ob.setTransform(Xb);
  oa.computeAABB();
  ob.computeAABB();
  // broad phase: the FCL manager's AABB tree; apart, nothing can touch or enclose
  s.manager.update();
  Scratch::Query& q = s.query;
  q.a = &oa;
  q.b = &ob;
  q.near = false;
  q.result.clear();
  s.manager.collide(&q, &Scratch::NarrowPhase);
  const bool near = q.near;
  const fcl::CollisionResultd& res = q.result;
  s.seeds_a.clear();
  s.seeds_b.clear();
  for (size_t i = 0; i < res.numContacts(); ++i) {
    const fcl::Contactd& c = res.getContact(i);
    for (int v : mesh_a_->faces[c.b1]) s.seeds_a.push_back({v, c.b2});
    for (int v : mesh_b_->faces[c.b2]) s.seeds_b.push_back({v, c.b1});
  }
  if (near && res.numContacts() == 0) {  // no crossing surfaces: one inside the other, or apart
    if (query_b_->Inside(kb.R_WB.transpose() * (Xa * mesh_a_->vertices[0] - Xb.translation())))
      s.seeds_a.push_back({0, -1});
    if (query_a_->Inside(ka.R_WB.transpose() * (Xb * mesh_b_->vertices[0] - Xa.translation())))
      s.seeds_b.push_back({0, -1});
  }
  Collect(m, d, s, a_, b_, *query_a_, *query_b_, s.seeds_a, s.samples_a);
  Collect(m, d, s, b_, a_, *query_b_, *query_a_, s.seeds_b, s.samples_b);
  // in vertex order, as the coherent evaluations list them: the sums do not depend on the
  // order the growth found the elements in
  for (std::vector<Sample>* S : {&s.samples_a, &s.samples_b})
    std::sort(S->begin(), S->end(),
              [](const Sample& x, const Sample& y) { return x.vertex < y.vertex; });
}

ElementEnergy MeshContact::Forces(const Model& m, Data& d, Scratch& s, const Eigen::Isometry3d& Xa,
                                  double* out) const {
  const bool both = !s.samples_a.empty() && !s.samples_b.empty();
  const double wa = both ? 0.5 : 1.0, wb = both ? 0.5 : 1.0;

  Vec3 F = Vec3::Zero(), M = Vec3::Zero(), cop = Vec3::Zero();
  double fsum = 0, area = 0, p_max = 0, pen = 0, V = 0, diss = 0, p_area = 0;
  auto friction = [&](double fn, const Vec3& vt) -> Vec3 {
    if (law_.friction <= 0) return Vec3::Zero();
    return -law_.friction * fn * vt /
           std::sqrt(vt.squaredNorm() + law_.slip_velocity * law_.slip_velocity);
  };
  const Vec3 p_WM = Xa * law_.p_AoM_A;  // the moment point
  // f: force on the body whose vertex the element is; s = +1 for a's vertices, −1 for b's
  auto apply = [&](int own, int other, const Vec3& p, const Vec3& f, double sign) {
    d.AddForce(own, kContact, f, p);
    d.AddForce(other, kContact, -f, p);
    F += sign * f;
    M += sign * (p - p_WM).cross(f);
  };
  if (law_.kind == ContactLaw::Kind::kHuntCrossley) {
    // pair-level law on the deepest element (of either surface)
    const Sample* deepest = nullptr;
    bool on_a = true;
    for (const Sample& e : s.samples_a)
      if (!deepest || e.delta > deepest->delta) deepest = &e, on_a = true;
    for (const Sample& e : s.samples_b)
      if (!deepest || e.delta > deepest->delta) deepest = &e, on_a = false;
    for (const Sample& e : s.samples_a) area += wa * e.area, s.depth_a[e.vertex] = e.delta;
    for (const Sample& e : s.samples_b) area += wb * e.area, s.depth_b[e.vertex] = e.delta;
    if (deepest) {
      const double delta = on_a ? PeakDepth(m, d, a_, b_, *query_a_, *query_b_, *deepest)
                                : PeakDepth(m, d, b_, a_, *query_b_, *query_a_, *deepest);
      const double fe = law_.Elastic(delta, deepest->h);
      const double fn = std::max(0.0, fe * (1 + 1.5 * law_.dissipation * deepest->rate));
      const Vec3 ft = friction(fn, deepest->v_t);
      apply(on_a ? a_ : b_, on_a ? b_ : a_, deepest->p_W, fn * deepest->n_W + ft,
            on_a ? 1.0 : -1.0);
      V = law_.Energy(delta, deepest->h);
      diss = (fn - fe) * deepest->rate - ft.dot(deepest->v_t);
      cop = deepest->p_W * fn;
      fsum = p_area = fn;
      pen = delta;
      p_max = area > 0 ? fn / area : 0;
    }
  } else {
    for (int side = 0; side < 2; ++side) {
      const std::vector<Sample>& S = side == 0 ? s.samples_a : s.samples_b;
      const double w = side == 0 ? wa : wb;
      const int own = side == 0 ? a_ : b_, other = side == 0 ? b_ : a_;
      for (const Sample& e : S) {
        const double pe = law_.Elastic(e.delta, e.h);
        const double p = std::max(0.0, pe * (1 + law_.dissipation * e.rate));
        (side == 0 ? s.pressure_a : s.pressure_b)[e.vertex] = p;
        (side == 0 ? s.depth_a : s.depth_b)[e.vertex] = e.delta;
        const double fn = w * p * e.area;
        const Vec3 ft = friction(fn, e.v_t);
        apply(own, other, e.p_W, fn * e.n_W + ft, side == 0 ? 1.0 : -1.0);
        cop += fn * e.p_W;
        fsum += fn;
        area += w * e.area;
        p_area += w * p * e.area;
        p_max = std::max(p_max, p);
        pen = std::max(pen, e.delta);
        V += w * e.area * law_.Energy(e.delta, e.h);
        diss += (p - pe) * w * e.area * e.rate - ft.dot(e.v_t);
      }
    }
  }
  if (fsum > 0) cop /= fsum;
  double* o = out;
  for (double v : {F.x(), F.y(), F.z(), F.norm(), M.x(), M.y(), M.z(), cop.x(), cop.y(), cop.z(),
                   area, p_max, area > 0 ? p_area / area : 0.0, pen,
                   static_cast<double>(s.samples_a.size() + s.samples_b.size())})
    *o++ = v;
  return {V, diss, 0.0};
}

void MeshContact::StiffnessLinks(const Model&, std::vector<StiffnessLink>& links) const {
  // Stiffness of a patch of 1 % of the smaller surface at a penetration of 1 % of its size.
  const double area =
      0.01 *
      std::min(
          std::accumulate(query_a_->vertex_area().begin(), query_a_->vertex_area().end(), 0.0),
          std::accumulate(query_b_->vertex_area().begin(), query_b_->vertex_area().end(), 0.0));
  const double size = std::sqrt(area / 0.01);
  const double d = 0.01 * size, h = 1e-6 * size;
  // the thinnest layer is the stiffest
  const double layer = law_.ThinnestLayer();
  const double dd = law_.UsesThickness() ? std::min(d, 0.5 * layer) : d;
  double k = (law_.Elastic(dd + h, layer) - law_.Elastic(dd - h, layer)) / (2 * h);
  if (law_.kind != ContactLaw::Kind::kHuntCrossley) k *= area;
  StiffnessLink l;
  l.body_a = a_;
  l.body_b = b_;
  l.k = k;
  links.push_back(l);
}

}  // namespace mjm::contact
