// URDF loader (issue item 2). Two passes over the same file: our own validation of the raw XML
// (urdfdom accepts cycles, two parents, lower > upper, zero axes, negative sizes, and silently
// drops what it cannot read), then urdfdom's model for the joint data. Collision geometry comes
// from the validated XML because urdfdom has no capsule.

#include "agp/io/urdf.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <regex>

#include "agp/core/error.hpp"
#include "urdf_xml.hpp"

namespace agp {

namespace {

using io_detail::XmlElement;
using io_detail::XmlReader;

struct RawLink {
  std::string name;
  int line = 0;
  std::vector<Geometry> collision;
  bool massless = true;  // no <inertial> or mass 0
  int parent_joint = -1;
  std::vector<int> child_joints;  // document order
};

struct RawJoint {
  std::string name;
  int line = 0;
  JointType type = JointType::kFixed;
  int parent = -1, child = -1;  // raw link indices
  Iso3 X_PJ = Iso3::Identity();
  Vec3 axis = Vec3::UnitX();
  double lower = 0.0, upper = 0.0, velocity = 0.0;
  BallLimits ball;
  std::vector<std::string> merged_from;
  std::vector<Vec3> merged_axes;
  bool removed = false;  // absorbed into a ball joint
};

struct RawModel {
  std::string name;
  std::vector<RawLink> links;
  std::vector<RawJoint> joints;
  int root = -1;
};

// ------------------------------------------------------------------------------ validation

Geometry read_geometry(const XmlReader& r, const XmlElement& collision, const std::string& ctx) {
  const XmlElement* geom = collision.first_child("geometry");
  AGP_DEMAND(geom != nullptr, r.where(collision) << ctx << ": <collision> has no <geometry>");
  AGP_DEMAND(geom->children.size() == 1,
             r.where(*geom) << ctx << ": <geometry> must hold exactly one shape, found "
                            << geom->children.size());
  const XmlElement& shape = geom->children[0];
  Geometry g;
  g.X_LG = r.origin(collision, ctx);
  if (shape.name == "box") {
    g.type = GeometryType::kBox;
    AGP_DEMAND(shape.attribute("size") != nullptr, r.where(shape)
                                                       << ctx << ": <box> has no 'size' attribute");
    g.size = r.vec3(shape, "size", ctx, Vec3::Zero());
    AGP_DEMAND((g.size.array() > 0.0).all(), r.where(shape)
                                                 << ctx << ": box size must be positive, got ("
                                                 << g.size.transpose() << ")");
  } else if (shape.name == "sphere") {
    g.type = GeometryType::kSphere;
    g.radius = r.number(shape, "radius", ctx, true);
    AGP_DEMAND(g.radius > 0.0, r.where(shape)
                                   << ctx << ": sphere radius must be positive, got " << g.radius);
  } else if (shape.name == "cylinder" || shape.name == "capsule") {
    const bool capsule = shape.name == "capsule";
    g.type = capsule ? GeometryType::kCapsule : GeometryType::kCylinder;
    g.radius = r.number(shape, "radius", ctx, true);
    g.length = r.number(shape, "length", ctx, true);
    AGP_DEMAND(g.radius > 0.0, r.where(shape) << ctx << ": " << shape.name
                                              << " radius must be positive, got " << g.radius);
    AGP_DEMAND(g.length > 0.0 || (capsule && g.length == 0.0),
               r.where(shape) << ctx << ": " << shape.name << " length must be positive, got "
                              << g.length);
  } else if (shape.name == "mesh") {
    AGP_THROW(r.where(shape) << ctx
                             << ": collision mesh geometry is not supported (agp checks "
                                "collisions on boxes, cylinders, spheres and capsules)");
  } else {
    AGP_THROW(r.where(shape) << ctx << ": unknown collision geometry <" << shape.name << ">");
  }
  return g;
}

JointType parse_joint_type(const XmlReader& r, const XmlElement& e, const std::string& ctx) {
  const std::string& t = r.required(e, "type", ctx);
  if (t == "revolute") return JointType::kRevolute;
  if (t == "continuous") return JointType::kContinuous;
  if (t == "prismatic") return JointType::kPrismatic;
  if (t == "fixed") return JointType::kFixed;
  if (t == "floating" || t == "planar")
    AGP_THROW(r.where(e) << ctx << ": " << t << " joints are not supported");
  AGP_THROW(r.where(e) << ctx << ": unknown joint type '" << t << "'");
}

const std::string& link_attribute(const XmlReader& r, const XmlElement& joint, const char* which,
                                  const std::string& ctx) {
  const auto found = joint.children_named(which);
  AGP_DEMAND(found.size() == 1, r.where(joint) << ctx << ": needs exactly one <" << which
                                               << " link=...>, found " << found.size());
  return r.required(*found[0], "link", ctx);
}

RawModel validate(const XmlElement& doc, const XmlReader& r) {
  AGP_DEMAND(doc.name == "robot", r.where(doc)
                                      << "root element is <" << doc.name << ">, expected <robot>");
  RawModel m;
  m.name = r.required(doc, "name", "robot");
  std::map<std::string, int> link_of;
  for (const XmlElement* le : doc.children_named("link")) {
    RawLink l;
    l.name = r.required(*le, "name", "link");
    l.line = le->line;
    const std::string ctx = "link '" + l.name + "'";
    const auto [it, fresh] = link_of.emplace(l.name, static_cast<int>(m.links.size()));
    AGP_DEMAND(fresh, r.where(*le) << ctx << " defined twice (first at line "
                                   << m.links[static_cast<std::size_t>(it->second)].line << ")");
    for (const XmlElement* ce : le->children_named("collision"))
      l.collision.push_back(read_geometry(r, *ce, ctx));
    if (const XmlElement* in = le->first_child("inertial")) {
      r.origin(*in, ctx);  // numbers checked even though unused
      if (const XmlElement* mass = in->first_child("mass")) {
        const double value = r.number(*mass, "value", ctx, true);
        AGP_DEMAND(value >= 0.0, r.where(*mass) << ctx << ": mass must be >= 0, got " << value);
        l.massless = value == 0.0;
      }
    }
    m.links.push_back(std::move(l));
  }
  AGP_DEMAND(!m.links.empty(), r.where(doc) << "robot '" << m.name << "' has no <link>");

  std::map<std::string, int> joint_line;
  for (const XmlElement* je : doc.children_named("joint")) {
    RawJoint j;
    j.name = r.required(*je, "name", "joint");
    j.line = je->line;
    const std::string ctx = "joint '" + j.name + "'";
    const auto [it, fresh] = joint_line.emplace(j.name, je->line);
    AGP_DEMAND(fresh, r.where(*je) << ctx << " defined twice (first at line " << it->second << ")");
    j.type = parse_joint_type(r, *je, ctx);
    const std::string& parent = link_attribute(r, *je, "parent", ctx);
    const std::string& child = link_attribute(r, *je, "child", ctx);
    const auto p = link_of.find(parent);
    AGP_DEMAND(p != link_of.end(), r.where(*je)
                                       << ctx << ": parent link '" << parent << "' is not defined");
    const auto c = link_of.find(child);
    AGP_DEMAND(c != link_of.end(), r.where(*je)
                                       << ctx << ": child link '" << child << "' is not defined");
    AGP_DEMAND(p->second != c->second, r.where(*je)
                                           << ctx << ": link '" << parent << "' is its own parent");
    j.parent = p->second;
    j.child = c->second;
    j.X_PJ = r.origin(*je, ctx);
    const bool moves = j.type != JointType::kFixed;
    if (const XmlElement* ax = je->first_child("axis")) {
      j.axis = r.vec3(*ax, "xyz", ctx, Vec3::UnitX());
      AGP_DEMAND(!moves || j.axis.norm() > 1e-9,
                 r.where(*ax) << ctx << ": axis is zero (" << j.axis.transpose() << ")");
    }
    const XmlElement* lim = je->first_child("limit");
    if (j.type == JointType::kRevolute || j.type == JointType::kPrismatic) {
      AGP_DEMAND(lim != nullptr, r.where(*je) << ctx << ": a " << *je->attribute("type")
                                              << " joint needs a <limit>");
    }
    if (lim != nullptr) {
      j.lower = r.number(*lim, "lower", ctx, false, 0.0);
      j.upper = r.number(*lim, "upper", ctx, false, 0.0);
      j.velocity = r.number(*lim, "velocity", ctx, moves, 0.0);
      const double effort = r.number(*lim, "effort", ctx, moves, 0.0);
      AGP_DEMAND(j.velocity >= 0.0,
                 r.where(*lim) << ctx << ": velocity limit must be >= 0, got " << j.velocity);
      AGP_DEMAND(effort >= 0.0, r.where(*lim)
                                    << ctx << ": effort limit must be >= 0, got " << effort);
      if (j.type != JointType::kContinuous) {
        AGP_DEMAND(j.lower <= j.upper, r.where(*lim) << ctx << ": lower limit " << j.lower
                                                     << " > upper limit " << j.upper);
      }
    }
    if (const XmlElement* dyn = je->first_child("dynamics")) {
      r.number(*dyn, "damping", ctx, false);
      r.number(*dyn, "friction", ctx, false);
    }
    RawLink& cl = m.links[static_cast<std::size_t>(j.child)];
    const int index = static_cast<int>(m.joints.size());
    if (cl.parent_joint >= 0) {
      const RawJoint& other = m.joints[static_cast<std::size_t>(cl.parent_joint)];
      AGP_THROW(r.where(*je) << ctx << ": link '" << child << "' has two parents: joint '"
                             << other.name << "' (line " << other.line
                             << ") already connects it to '"
                             << m.links[static_cast<std::size_t>(other.parent)].name << "'");
    }
    cl.parent_joint = index;
    m.links[static_cast<std::size_t>(j.parent)].child_joints.push_back(index);
    m.joints.push_back(std::move(j));
  }

  // Exactly one root; every other link reachable from it (otherwise the parent chain of an
  // unreachable link loops: every link has at most one parent).
  std::vector<std::string> roots;
  for (std::size_t i = 0; i < m.links.size(); ++i) {
    if (m.links[i].parent_joint < 0) {
      roots.push_back(m.links[i].name);
      if (m.root < 0) m.root = static_cast<int>(i);
    }
  }
  if (roots.size() > 1) {
    std::string list;
    for (const auto& n : roots) list += (list.empty() ? "'" : ", '") + n + "'";
    AGP_THROW(r.source() << ": the tree has several roots (links without a parent joint): "
                         << list);
  }
  std::vector<char> reached(m.links.size(), 0);
  if (m.root >= 0) {
    std::vector<int> stack{m.root};
    while (!stack.empty()) {
      const int k = stack.back();
      stack.pop_back();
      reached[static_cast<std::size_t>(k)] = 1;
      for (const int j : m.links[static_cast<std::size_t>(k)].child_joints)
        stack.push_back(m.joints[static_cast<std::size_t>(j)].child);
    }
  }
  for (std::size_t i = 0; i < m.links.size(); ++i) {
    if (reached[i]) continue;
    // Walk up from the unreachable link until a link repeats: that is the cycle.
    std::vector<int> seen;
    int k = static_cast<int>(i);
    while (std::find(seen.begin(), seen.end(), k) == seen.end()) {
      seen.push_back(k);
      k = m.joints[static_cast<std::size_t>(m.links[static_cast<std::size_t>(k)].parent_joint)]
              .parent;
    }
    std::string cycle;
    const int start = k;
    do {
      const RawJoint& j =
          m.joints[static_cast<std::size_t>(m.links[static_cast<std::size_t>(k)].parent_joint)];
      cycle += (cycle.empty() ? "'" : ", '") + j.name + "' (line " + std::to_string(j.line) + ")";
      k = j.parent;
    } while (k != start);
    AGP_THROW(r.source() << ": joint cycle through joints " << cycle << " (link '"
                         << m.links[static_cast<std::size_t>(start)].name << "')");
  }
  AGP_DEMAND(m.root >= 0, r.source() << ": no root link");
  return m;
}

// ------------------------------------------------------------------------------ urdfdom pass

// Collects urdfdom's console messages so that its complaints reach our error message instead of
// stderr.
class CaptureLog : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN)
      messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

std::mutex& urdfdom_mutex() {
  static std::mutex m;  // console_bridge's handler is process-wide
  return m;
}

urdf::ModelInterfaceSharedPtr parse_with_urdfdom(const std::string& xml, const std::string& source,
                                                 std::string& log) {
  // urdfdom knows no <capsule>; a cylinder in its place keeps the rest of the link readable (the
  // geometry itself is taken from our own pass).
  static const std::regex capsule_tag("<capsule(?=[\\s/>])");
  const std::string text = std::regex_replace(xml, capsule_tag, "<cylinder");
  std::lock_guard<std::mutex> lock(urdfdom_mutex());
  CaptureLog capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(text);
  } catch (const std::exception& e) {
    capture.messages += std::string("; ") + e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  log = capture.messages;
  (void)source;
  return model;
}

Iso3 to_iso3(const urdf::Pose& p) {
  Iso3 X = Iso3::Identity();
  X.linear() =
      Quat(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  X.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  return X;
}

// Joint data from urdfdom's model (origin, axis, limits), checked against our pass.
void take_urdfdom_joints(const urdf::ModelInterface& um, RawModel& m, const std::string& source) {
  for (RawJoint& j : m.joints) {
    const auto uj = um.getJoint(j.name);
    AGP_DEMAND(uj != nullptr,
               source << ":" << j.line << ": joint '" << j.name << "' was dropped by urdfdom");
    j.X_PJ = to_iso3(uj->parent_to_joint_origin_transform);
    if (j.type != JointType::kFixed) j.axis = Vec3(uj->axis.x, uj->axis.y, uj->axis.z);
    if (uj->limits) {
      j.lower = uj->limits->lower;
      j.upper = uj->limits->upper;
      j.velocity = uj->limits->velocity;
    }
  }
}

// ------------------------------------------------------------------------------ ball joints

bool identity_pose(const Iso3& X) {
  return X.translation().norm() < 1e-12 && (X.linear() - Mat3::Identity()).norm() < 1e-12;
}

std::string ball_name(const RawModel& m, const RawJoint& a, const RawJoint& b, const RawJoint& c) {
  const auto stem = [](const std::string& n) {
    const auto u = n.rfind('_');
    return u == std::string::npos ? n : n.substr(0, u);
  };
  std::string name = stem(a.name);
  const bool shared =
      !name.empty() && name != a.name && stem(b.name) == name && stem(c.name) == name;
  if (!shared) name = a.name + "_ball";
  for (const RawJoint& j : m.joints)
    if (!j.removed && j.name == name) name += "_ball";
  return name;
}

// Human-gazebo 3-DoF joints: revolute a (P -> L1), b (L1 -> L2), c (L2 -> C) with L1, L2 massless
// and geometry-free, b and c at identity origins, axes orthogonal. They become one ball joint
// P -> C at a's origin (the chain's product Rot(e1,a1) Rot(e2,a2) Rot(e3,a3) is one rotation
// about the common point).
void merge_ball_joints(RawModel& m) {
  const auto intermediate = [&m](int link, int& next_joint) {
    const RawLink& l = m.links[static_cast<std::size_t>(link)];
    if (!l.massless || !l.collision.empty() || l.child_joints.size() != 1) return false;
    next_joint = l.child_joints[0];
    const RawJoint& j = m.joints[static_cast<std::size_t>(next_joint)];
    return j.type == JointType::kRevolute && !j.removed && identity_pose(j.X_PJ);
  };
  for (std::size_t ia = 0; ia < m.joints.size(); ++ia) {
    RawJoint& a = m.joints[ia];
    if (a.type != JointType::kRevolute || a.removed) continue;
    int ib = -1, ic = -1;
    if (!intermediate(a.child, ib)) continue;
    if (!intermediate(m.joints[static_cast<std::size_t>(ib)].child, ic)) continue;
    RawJoint& b = m.joints[static_cast<std::size_t>(ib)];
    RawJoint& c = m.joints[static_cast<std::size_t>(ic)];
    const Vec3 e[3] = {a.axis.normalized(), b.axis.normalized(), c.axis.normalized()};
    if (std::abs(e[0].dot(e[1])) > 1e-6 || std::abs(e[0].dot(e[2])) > 1e-6 ||
        std::abs(e[1].dot(e[2])) > 1e-6)
      continue;
    const RawJoint* parts[3] = {&a, &b, &c};
    // Twist axis: the axis closest to the bone leaving the child link (mean of its child joint
    // origins), so that swing moves the bone and twist turns it about itself.
    const RawLink& child = m.links[static_cast<std::size_t>(c.child)];
    Vec3 bone = Vec3::Zero();
    for (const int cj : child.child_joints)
      bone += m.joints[static_cast<std::size_t>(cj)].X_PJ.translation();
    int twist = 2;
    if (bone.norm() > 1e-9) {
      double best = -1.0;
      for (int i = 0; i < 3; ++i) {
        const double d = std::abs(e[i].dot(bone.normalized()));
        if (d > best + 1e-12) {
          best = d;
          twist = i;
        }
      }
    }
    int swing[2], n = 0;
    for (int i = 0; i < 3; ++i)
      if (i != twist) swing[n++] = i;
    const double pi = std::numbers::pi;
    const auto lo = [pi](const RawJoint* j) { return std::max(j->lower, -pi); };
    const auto hi = [pi](const RawJoint* j) { return std::min(j->upper, pi); };
    BallLimits bl;
    bl.twist_axis = e[twist];
    bl.swing_axis1 = e[swing[0]];
    bl.swing_axis2 = e[swing[1]];
    bl.twist_lower = lo(parts[twist]);
    bl.twist_upper = hi(parts[twist]);
    bl.swing1_lower = lo(parts[swing[0]]);
    bl.swing1_upper = hi(parts[swing[0]]);
    bl.swing2_lower = lo(parts[swing[1]]);
    bl.swing2_upper = hi(parts[swing[1]]);
    RawJoint ball;
    ball.name = ball_name(m, a, b, c);
    ball.line = a.line;
    ball.type = JointType::kBall;
    ball.parent = a.parent;
    ball.child = c.child;
    ball.X_PJ = a.X_PJ;
    ball.ball = bl;
    ball.velocity = std::min({a.velocity, b.velocity, c.velocity});
    ball.merged_from = {a.name, b.name, c.name};
    ball.merged_axes = {e[0], e[1], e[2]};
    // Re-wire: the ball replaces a in its parent's child list, c's child hangs from the ball.
    const int ball_index = static_cast<int>(ia);
    m.links[static_cast<std::size_t>(a.child)].parent_joint = -2;  // removed links
    m.links[static_cast<std::size_t>(b.child)].parent_joint = -2;
    m.links[static_cast<std::size_t>(c.child)].parent_joint = ball_index;
    b.removed = c.removed = true;
    a = std::move(ball);
  }
}

// ------------------------------------------------------------------------------ building

Model build(const RawModel& m, const std::string& source, const UrdfOptions& options) {
  Model::Builder builder(m.name, source);
  std::vector<int> index(m.links.size(), -1);  // raw link -> model link
  index[static_cast<std::size_t>(m.root)] =
      builder.add_root(m.links[static_cast<std::size_t>(m.root)].name, options.base_pose);
  // Depth first, children in document order.
  std::vector<int> stack;
  const auto push_children = [&](int raw_link) {
    const auto& cj = m.links[static_cast<std::size_t>(raw_link)].child_joints;
    for (auto it = cj.rbegin(); it != cj.rend(); ++it) stack.push_back(*it);
  };
  push_children(m.root);
  while (!stack.empty()) {
    const int ji = stack.back();
    stack.pop_back();
    const RawJoint& rj = m.joints[static_cast<std::size_t>(ji)];
    if (rj.removed) continue;
    // For a ball joint this is the third revolute's child; the intermediate links are gone.
    const int child = rj.child;
    Joint j;
    j.name = rj.name;
    j.type = rj.type;
    j.X_PJ = rj.X_PJ;
    j.axis = rj.axis;
    j.lower = rj.lower;
    j.upper = rj.upper;
    j.velocity_limit = rj.velocity;
    j.ball = rj.ball;
    j.merged_from = rj.merged_from;
    j.merged_axes = rj.merged_axes;
    const int parent = index[static_cast<std::size_t>(rj.parent)];
    AGP_ASSERT(parent >= 0, "parent of joint " << rj.name << " not built");
    const RawLink& rl = m.links[static_cast<std::size_t>(child)];
    try {
      index[static_cast<std::size_t>(child)] = builder.add_link(rl.name, parent, std::move(j));
    } catch (const Error& e) {
      AGP_THROW(source << ":" << rj.line << ": " << e.what());
    }
    push_children(child);
  }
  for (std::size_t i = 0; i < m.links.size(); ++i) {
    if (index[i] < 0) continue;
    for (const Geometry& g : m.links[i].collision) {
      try {
        builder.add_geometry(index[i], g);
      } catch (const Error& e) {
        AGP_THROW(source << ":" << m.links[i].line << ": " << e.what());
      }
    }
  }
  try {
    return std::move(builder).finalize();
  } catch (const Error& e) {
    AGP_THROW(source << ": " << e.what());
  }
}

}  // namespace

Model load_urdf_string(const std::string& xml, const std::string& source,
                       const UrdfOptions& options) {
  const XmlReader reader(source);
  const XmlElement doc = io_detail::parse_xml(xml, source);
  RawModel raw = validate(doc, reader);
  std::string log;
  const auto um = parse_with_urdfdom(xml, source, log);
  AGP_DEMAND(um != nullptr, source << ": urdfdom rejected the model"
                                   << (log.empty() ? std::string() : ": " + log));
  take_urdfdom_joints(*um, raw, source);
  if (options.merge_ball_joints) merge_ball_joints(raw);
  return build(raw, source, options);
}

Model load_urdf(const std::string& path, const UrdfOptions& options) {
  return load_urdf_string(io_detail::read_text_file(path, "URDF"), path, options);
}

}  // namespace agp
