#include "fcl/agp_fcl/fcl_checker.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <algorithm>

#include "agp/collision/collision_checker.hpp"
#include "agp/core/error.hpp"
#include "agp/model/data.hpp"
#include "agp/model/kinematics.hpp"

namespace agp {

namespace {

std::shared_ptr<fcl::CollisionGeometryd> make_shape(const Geometry& g) {
  switch (g.type) {
    case GeometryType::kBox:
      return std::make_shared<fcl::Boxd>(g.size.x(), g.size.y(), g.size.z());
    case GeometryType::kSphere:
      return std::make_shared<fcl::Sphered>(g.radius);
    case GeometryType::kCylinder:
      return std::make_shared<fcl::Cylinderd>(g.radius, g.length);
    case GeometryType::kCapsule:
      return std::make_shared<fcl::Capsuled>(g.radius, g.length);
  }
  AGP_THROW("FCL oracle: unknown geometry type");
}

struct Object {
  std::string name;
  int link = -1;  // owning link, -1 for obstacles and the attached object
  Iso3 X_LG = Iso3::Identity();
  std::unique_ptr<fcl::CollisionObjectd> fcl;
};

Object make_object(const std::string& name, int link, const Geometry& g) {
  Object o;
  o.name = name;
  o.link = link;
  o.X_LG = g.X_LG;
  o.fcl = std::make_unique<fcl::CollisionObjectd>(make_shape(g), fcl::Transform3d::Identity());
  return o;
}

void place(Object& o, const Iso3& X_WL) {
  o.fcl->setTransform(X_WL * o.X_LG);
  o.fcl->computeAABB();
}

bool collide(const Object& a, const Object& b) {
  // The AABB test first: FCL's narrow phase is the slow part of the oracle.
  if (!a.fcl->getAABB().overlap(b.fcl->getAABB())) return false;
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(a.fcl.get(), b.fcl.get(), request, result);
  return result.isCollision();
}

}  // namespace

struct FclChecker::Impl {
  Model model;
  Group group;
  Data data;
  VecX q_full;
  std::vector<std::pair<int, int>> pairs;
  std::vector<Object> links;                   // every link geometry
  std::vector<std::vector<int>> link_objects;  // per link: indices into links
  std::vector<Object> obstacles;
  std::vector<std::vector<std::string>> allowed;  // per obstacle: link / object names
  std::optional<AttachedObject> attached;
  std::optional<Object> attached_object;
  std::vector<char> moving;  // per link: moves with the group
  // Contacts that do not depend on the configuration (static links and an object attached to
  // a static link against the obstacles), found once per environment.
  std::vector<std::pair<std::string, std::string>> static_contacts;

  Impl(const Model& m, const Group& g) : model(m), group(g), data(model), q_full(g.fixed_posture) {}

  bool allowed_contact(std::size_t obstacle, const std::string& name) const {
    const auto& v = allowed[obstacle];
    return std::find(v.begin(), v.end(), name) != v.end();
  }
  bool object_touches(int link) const {
    if (!attached) return false;
    if (link == attached->link) return true;
    return std::find(attached->touch_links.begin(), attached->touch_links.end(), link) !=
           attached->touch_links.end();
  }

  void update(ConfigView q) {
    AGP_DEMAND(static_cast<int>(q.size()) == group.nq,
               "FCL oracle: configuration has " << q.size() << " values, group '" << group.name
                                                << "' has nq = " << group.nq);
    group.to_full(model, q, q_full);
    forward_kinematics(model, ConfigView(q_full.data(), static_cast<std::size_t>(q_full.size())),
                       data);
    for (Object& o : links)
      if (moving[static_cast<std::size_t>(o.link)])
        place(o, data.X_WL[static_cast<std::size_t>(o.link)]);
    if (attached_object)
      place(*attached_object, data.X_WL[static_cast<std::size_t>(attached->link)]);
  }

  bool attached_moving() const {
    return attached && moving[static_cast<std::size_t>(attached->link)];
  }

  // Poses of everything at the held posture, and the constant contacts.
  void update_static() {
    group.to_full(model, ConfigView(q_group_zero.data(), q_group_zero.size()), q_full);
    forward_kinematics(model, ConfigView(q_full.data(), static_cast<std::size_t>(q_full.size())),
                       data);
    for (Object& o : links) place(o, data.X_WL[static_cast<std::size_t>(o.link)]);
    if (attached_object)
      place(*attached_object, data.X_WL[static_cast<std::size_t>(attached->link)]);
    static_contacts.clear();
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      for (const Object& l : links)
        if (!moving[static_cast<std::size_t>(l.link)] && !allowed_contact(i, l.name) &&
            collide(l, obstacles[i]))
          static_contacts.emplace_back(l.name, obstacles[i].name);
      if (attached_object && !attached_moving() && !allowed_contact(i, attached_object->name) &&
          collide(*attached_object, obstacles[i]))
        static_contacts.emplace_back(attached_object->name, obstacles[i].name);
    }
  }
  std::vector<double> q_group_zero;

  // Visits colliding pairs; stops when `visit` returns true.
  template <class Visit>
  void run(Visit&& visit) {
    for (const auto& [a, b] : static_contacts)
      if (visit(a, b)) return;
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      for (const Object& l : links) {
        if (!moving[static_cast<std::size_t>(l.link)] || allowed_contact(i, l.name)) continue;
        if (collide(l, obstacles[i]) && visit(l.name, obstacles[i].name)) return;
      }
      if (attached_moving() && !allowed_contact(i, attached_object->name) &&
          collide(*attached_object, obstacles[i]) &&
          visit(attached_object->name, obstacles[i].name))
        return;
    }
    for (const auto& [a, b] : pairs) {
      for (int ia : link_objects[static_cast<std::size_t>(a)])
        for (int ib : link_objects[static_cast<std::size_t>(b)]) {
          const Object& A = links[static_cast<std::size_t>(ia)];
          const Object& B = links[static_cast<std::size_t>(ib)];
          if (collide(A, B) && visit(A.name, B.name)) return;
        }
    }
    if (attached_object) {
      for (const Object& l : links) {
        if (object_touches(l.link)) continue;
        if (collide(*attached_object, l) && visit(attached_object->name, l.name)) return;
      }
    }
  }
};

FclChecker::FclChecker(const Model& model, const Group& group,
                       std::vector<std::pair<int, int>> checked_pairs)
    : impl_(std::make_unique<Impl>(model, group)) {
  Impl& im = *impl_;
  im.link_objects.resize(static_cast<std::size_t>(model.num_links()));
  im.moving.assign(static_cast<std::size_t>(model.num_links()), 0);
  for (int k : group.joints)
    if (model.joint(k).type != JointType::kFixed) im.moving[static_cast<std::size_t>(k)] = 1;
  for (int k = 1; k < model.num_links(); ++k)
    if (im.moving[static_cast<std::size_t>(model.parent_link(k))])
      im.moving[static_cast<std::size_t>(k)] = 1;
  // Any group configuration serves to pose the static links: the held posture decides them.
  im.q_group_zero.assign(static_cast<std::size_t>(group.nq), 0.0);
  group.from_full(model, group.fixed_posture, im.q_group_zero);
  for (int k = 0; k < model.num_links(); ++k) {
    for (const Geometry& g : model.link(k).collision) {
      im.link_objects[static_cast<std::size_t>(k)].push_back(static_cast<int>(im.links.size()));
      im.links.push_back(make_object(model.link(k).name, k, g));
    }
  }
  for (const auto& [a, b] : checked_pairs)
    AGP_DEMAND(a >= 0 && a < model.num_links() && b >= 0 && b < model.num_links(),
               "FCL oracle: pair (" << a << ", " << b << ") out of range");
  im.pairs = std::move(checked_pairs);
  im.update_static();
}

FclChecker::FclChecker(const CollisionChecker& checker)
    : FclChecker(checker.model(), checker.group(), checker.checked_pairs()) {
  set_attached(checker.attached());
  set_environment(checker.environment());
}

FclChecker::~FclChecker() = default;
FclChecker::FclChecker(FclChecker&&) noexcept = default;
FclChecker& FclChecker::operator=(FclChecker&&) noexcept = default;

void FclChecker::set_environment(const Environment& environment) {
  Impl& im = *impl_;
  im.obstacles.clear();
  im.allowed.assign(environment.obstacles.size(), {});
  for (const Obstacle& o : environment.obstacles) {
    validate_geometry(o.geometry, "obstacle '" + o.name + "'");
    Geometry g = o.geometry;
    Object obj = make_object(o.name, -1, g);
    obj.X_LG = Iso3::Identity();
    obj.fcl->setTransform(o.geometry.X_LG);
    obj.fcl->computeAABB();
    im.obstacles.push_back(std::move(obj));
  }
  for (const AllowedContact& c : environment.allowed)
    for (std::size_t i = 0; i < environment.obstacles.size(); ++i)
      if (environment.obstacles[i].name == c.obstacle) im.allowed[i].push_back(c.link);
  im.update_static();
}

void FclChecker::set_attached(std::optional<AttachedObject> object) {
  Impl& im = *impl_;
  im.attached_object.reset();
  if (object) {
    AGP_DEMAND(object->link >= 0 && object->link < im.model.num_links(),
               "FCL oracle: attached object '" << object->name << "' link " << object->link
                                               << " out of range");
    validate_geometry(object->geometry, "attached object '" + object->name + "'");
    im.attached_object = make_object(object->name, -1, object->geometry);
  }
  im.attached = std::move(object);
  im.update_static();
}

bool FclChecker::in_collision(ConfigView q) {
  impl_->update(q);
  bool hit = false;
  impl_->run([&](const std::string&, const std::string&) { return hit = true; });
  return hit;
}

std::vector<std::pair<std::string, std::string>> FclChecker::contacts(ConfigView q) {
  impl_->update(q);
  std::vector<std::pair<std::string, std::string>> out;
  impl_->run([&](const std::string& a, const std::string& b) {
    out.emplace_back(a, b);
    return false;
  });
  return out;
}

}  // namespace agp
