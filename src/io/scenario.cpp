// Scenario files: parsing and validation (docs/scenarios.md). Every name in the file is
// resolved here (joints, links, frames, obstacles) and every fixed configuration is checked, so
// that drawing tasks (scenario_generator.cpp) only samples.

#include "agp/io/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <sstream>

#include "agp/core/error.hpp"
#include "agp/io/moveit.hpp"
#include "agp/io/scenario_spec.hpp"
#include "agp/io/srdf.hpp"
#include "agp/io/urdf.hpp"
#include "agp/model/config_space.hpp"
#include "scenario_yaml.hpp"

namespace agp {

using io_detail::YNode;

std::string_view to_string(QueryKind kind) {
  switch (kind) {
    case QueryKind::kConfig:
      return "config";
    case QueryKind::kNamed:
      return "named";
    case QueryKind::kRandomFree:
      return "random_free";
    case QueryKind::kEeTarget:
      return "ee_target";
    case QueryKind::kMoveItRequest:
      return "moveit_request";
    case QueryKind::kPreviousGoal:
      return "previous_goal";
    case QueryKind::kChoice:
      return "choice";
  }
  return "unknown";
}

namespace {

using NamedValues = std::vector<std::pair<std::string, std::vector<double>>>;

// Runs `f`, turning an agp::Error from a library call (URDF loader, group builder) into one
// that also names the scenario file, line and key it came from.
template <class F>
auto with_context(const YNode& where, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const Error& e) {
    where.fail(e.what());
  }
}

struct Parser {
  std::string file;
  Scenario sc;
  TaskGeneratorSpec gen;
  std::optional<Srdf> srdf;
  std::unique_ptr<ConfigSpace> space;

  // ------------------------------------------------------------------ configurations
  bool in_group(int link) const {
    return std::find(sc.group.joints.begin(), sc.group.joints.end(), link) != sc.group.joints.end();
  }

  // Reads {joint: value or [w, x, y, z]} into (name, values) pairs.
  static NamedValues read_named_values(const YNode& n) {
    n.require_map();
    NamedValues out;
    for (const std::string& name : n.keys()) {
      const YNode v = n.child(name);
      if (std::any_of(out.begin(), out.end(), [&](const auto& p) { return p.first == name; }))
        v.fail("joint '" + name + "' given twice");
      if (v.is_seq())
        out.emplace_back(name, v.as_doubles());
      else
        out.emplace_back(name, std::vector<double>{v.as_double()});
    }
    return out;
  }

  // Group configuration from joint values by name: every name must be a group joint (or a
  // revolute component of a group ball joint); unnamed group joints take their neutral value.
  // If `require_all`, every group joint (every component of a merged ball joint) must be named.
  VecX config_from_names(const YNode& where, const NamedValues& values, bool require_all,
                         bool ignore_other_joints) const {
    const Model& m = sc.model;
    NamedValues mine;
    for (const auto& [name, v] : values) {
      const auto k = m.find_joint(name);
      if (!k) {
        if (ignore_other_joints) continue;
        std::vector<std::string> names;
        for (const int g : sc.group.joints) {
          const Joint& j = m.joint(g);
          if (j.merged_from.empty()) names.push_back(j.name);
          for (const auto& c : j.merged_from) names.push_back(c);
        }
        const std::string guess = io_detail::closest_match(name, names);
        where.fail("no joint '" + name + "' in model '" + m.name() + "'" +
                   (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
      }
      if (!in_group(*k)) {
        if (ignore_other_joints) continue;
        where.fail("joint '" + name + "' is not in group '" + sc.group.name + "'");
      }
      mine.emplace_back(name, v);
    }
    if (require_all) {
      for (const int g : sc.group.joints) {
        const Joint& j = m.joint(g);
        std::vector<std::string> need = j.merged_from;
        if (need.empty()) need.push_back(j.name);
        for (const auto& n : need) {
          const bool named = std::any_of(mine.begin(), mine.end(), [&](const auto& p) {
            return p.first == n || p.first == j.name;
          });
          if (!named) where.fail("no value for group joint '" + n + "'");
        }
      }
    }
    Group tmp = sc.group;
    tmp.fixed_posture = m.neutral();
    with_context(where, [&] { set_fixed_posture(m, tmp, mine); });
    VecX q(sc.group.nq);
    sc.group.from_full(m, tmp.fixed_posture,
                       ConfigSpan(q.data(), static_cast<std::size_t>(q.size())));
    return q;
  }

  void check_config(const YNode& where, const VecX& q, const std::string& what) const {
    const ConfigView v(q.data(), static_cast<std::size_t>(q.size()));
    if (!space->is_finite(v)) where.fail(what + " is not finite");
    if (!space->within_limits(v, 1e-9)) {
      std::ostringstream os;
      os << what << " is outside the joint limits of group '" << sc.group.name << "': ["
         << q.transpose() << "]";
      where.fail(os.str());
    }
  }

  VecX read_config_values(const YNode& n) const {
    if (n.is_seq()) {
      auto v = n.as_doubles();
      if (static_cast<int>(v.size()) != sc.group.nq) {
        std::ostringstream os;
        os << "group '" << sc.group.name << "' has " << sc.group.nq << " coordinates, got "
           << v.size() << " values";
        n.fail(os.str());
      }
      VecX q = Eigen::Map<const VecX>(v.data(), static_cast<Eigen::Index>(v.size()));
      // Ball joint quaternions (w, x, y, z) are normalised, zero ones rejected.
      for (std::size_t i = 0; i < sc.group.joints.size(); ++i) {
        const Joint& j = sc.model.joint(sc.group.joints[i]);
        if (j.type != JointType::kBall) continue;
        const int o = sc.group.q_offsets[i];
        const Quat r = io_detail::normalized_quaternion(n, q[o], q[o + 1], q[o + 2], q[o + 3]);
        q[o] = r.w();
        q[o + 1] = r.x();
        q[o + 2] = r.y();
        q[o + 3] = r.z();
      }
      return q;
    }
    return config_from_names(n, read_named_values(n), false, false);
  }

  // ------------------------------------------------------------------ geometry
  static Geometry read_shape(const YNode& n) {
    Geometry g;
    const std::string kind = n.one_of({"box", "sphere", "cylinder", "capsule"});
    const YNode s = n.child(kind);
    if (kind == "box") {
      g.type = GeometryType::kBox;
      const YNode size = s;
      const auto v = size.as_doubles(3);
      for (double x : v)
        if (!(x > 0.0)) size.fail("box extents must be positive");
      g.size = Vec3(v[0], v[1], v[2]);
    } else if (kind == "sphere") {
      g.type = GeometryType::kSphere;
      s.allow_keys({"radius"});
      g.radius = s.required("radius").as_positive();
    } else {
      g.type = kind == "cylinder" ? GeometryType::kCylinder : GeometryType::kCapsule;
      s.allow_keys({"radius", "length"});
      g.radius = s.required("radius").as_positive();
      g.length = s.required("length").as_positive();
    }
    return g;
  }

  int find_frame(const YNode& where, const std::string& name) const {
    for (std::size_t i = 0; i < gen.frames.size(); ++i)
      if (gen.frames[i].name == name) return static_cast<int>(i);
    std::vector<std::string> names;
    for (const auto& f : gen.frames) names.push_back(f.name);
    const std::string guess = io_detail::closest_match(name, names);
    where.fail("no frame '" + name + "' in 'frames'" +
               (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
  }

  int find_obstacle(const YNode& where, const std::string& name) const {
    for (std::size_t i = 0; i < gen.obstacles.size(); ++i)
      if (gen.obstacles[i].obstacle.name == name) return static_cast<int>(i);
    std::vector<std::string> names;
    for (const auto& o : gen.obstacles) names.push_back(o.obstacle.name);
    const std::string guess = io_detail::closest_match(name, names);
    where.fail("no obstacle '" + name + "'" +
               (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
  }

  int find_link(const YNode& where, const std::string& name) const {
    const auto k = sc.model.find_link(name);
    if (!k) {
      std::vector<std::string> names;
      for (const auto& l : sc.model.links()) names.push_back(l.name);
      const std::string guess = io_detail::closest_match(name, names);
      where.fail("no link '" + name + "' in model '" + sc.model.name() + "'" +
                 (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
    }
    return *k;
  }

  // ------------------------------------------------------------------ robot
  void read_robot(const YNode& r) {
    r.allow_keys({"urdf", "srdf", "merge_ball_joints", "base_pose", "group", "end_effector",
                  "fixed_posture", "attached"});
    const YNode urdf = r.required("urdf");
    sc.urdf_path = io_detail::resolve_path(file, urdf.as_string());
    UrdfOptions opt;
    opt.merge_ball_joints = r.get_bool("merge_ball_joints", false);
    if (r.has("base_pose")) opt.base_pose = io_detail::parse_pose(r.child("base_pose"));
    sc.model = with_context(urdf, [&] { return load_urdf(sc.urdf_path, opt); });

    if (r.has("srdf")) {
      const YNode s = r.child("srdf");
      sc.srdf_path = io_detail::resolve_path(file, s.as_string());
      srdf = with_context(s, [&] { return load_srdf(sc.srdf_path, sc.model); });
      for (const auto& d : srdf->disabled_collisions)
        sc.disabled_collisions.emplace_back(d.link1, d.link2);
    }

    const YNode g = r.required("group");
    g.allow_keys({"name", "chain", "joints", "srdf_group"});
    const std::string how = g.one_of({"chain", "joints", "srdf_group"});
    if (how == "chain") {
      const YNode c = g.child("chain");
      c.allow_keys({"first_joint", "last_joint"});
      const std::string first = c.required("first_joint").as_string();
      const std::string last = c.required("last_joint").as_string();
      const std::string name = g.get_string("name", "chain");
      for (const char* key : {"first_joint", "last_joint"}) {
        const std::string jn = c.child(key).as_string();
        if (!sc.model.find_joint(jn)) {
          std::vector<std::string> names;
          for (const auto& j : sc.model.joints()) names.push_back(j.name);
          const std::string guess = io_detail::closest_match(jn, names);
          c.child(key).fail("no joint '" + jn + "' in model '" + sc.model.name() + "'" +
                            (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
        }
      }
      sc.group = with_context(c, [&] { return make_chain_group(sc.model, name, first, last); });
    } else if (how == "joints") {
      const YNode j = g.child("joints");
      const auto names = j.as_strings();
      if (names.empty()) j.fail("the group needs at least one joint");
      sc.group = with_context(
          j, [&] { return make_group(sc.model, g.get_string("name", "group"), names); });
    } else {
      const YNode s = g.child("srdf_group");
      if (!srdf) s.fail("'srdf_group' needs 'robot.srdf'");
      const std::string name = s.as_string();
      sc.group = with_context(s, [&] { return make_srdf_group(sc.model, *srdf, name); });
      if (g.has("name")) sc.group.name = g.child("name").as_string();
    }
    if (sc.group.nq == 0) g.fail("the group has no moving joint");
    space = std::make_unique<ConfigSpace>(sc.model, sc.group);

    if (r.has("end_effector")) {
      const YNode e = r.child("end_effector");
      e.allow_keys({"link", "name", "tool_pose"});
      const YNode link = e.required("link");
      const std::string link_name = link.as_string();
      (void)find_link(link, link_name);
      const Iso3 X_LT =
          e.has("tool_pose") ? io_detail::parse_pose(e.child("tool_pose")) : Iso3::Identity();
      with_context(e, [&] {
        set_end_effector(sc.model, sc.group, link_name, X_LT, e.get_string("name", link_name));
      });
    }
    sc.group.fixed_posture = sc.model.neutral();
    if (r.has("fixed_posture")) {
      const YNode f = r.child("fixed_posture");
      const NamedValues values = read_named_values(f);
      with_context(f, [&] { set_fixed_posture(sc.model, sc.group, values); });
    }
    if (r.has("attached")) read_attached(r.child("attached"));
  }

  void read_attached(const YNode& a) {
    a.allow_keys({"name", "link", "box", "sphere", "cylinder", "capsule", "pose", "touch_links"});
    AttachedObject obj;
    obj.name = a.get_string("name", "attached");
    const YNode link = a.required("link");
    obj.link = find_link(link, link.as_string());
    obj.geometry = read_shape(a);
    if (a.has("pose")) obj.geometry.X_LG = io_detail::parse_pose(a.child("pose"));
    if (a.has("touch_links")) {
      const YNode t = a.child("touch_links");
      for (std::size_t i = 0; i < t.size(); ++i) {
        const int k = find_link(t.at(i), t.at(i).as_string());
        if (k == obj.link) t.at(i).fail("the attachment link is always allowed to touch");
        if (std::find(obj.touch_links.begin(), obj.touch_links.end(), k) != obj.touch_links.end())
          t.at(i).fail("link listed twice");
        obj.touch_links.push_back(k);
      }
    }
    with_context(a, [&] { validate_geometry(obj.geometry, "attached object '" + obj.name + "'"); });
    sc.attached = std::move(obj);
  }

  void read_collision(const YNode& c) {
    c.allow_keys({"max_sphere_excess", "edge_resolution", "self_collision",
                  "self_collision_samples", "seed"});
    CollisionSettings& s = sc.collision;
    if (c.has("max_sphere_excess"))
      s.max_sphere_excess = c.child("max_sphere_excess").as_positive();
    if (c.has("edge_resolution")) s.edge_resolution = c.child("edge_resolution").as_positive();
    s.self_collision = c.get_bool("self_collision", s.self_collision);
    if (c.has("self_collision_samples"))
      s.self_collision_samples = c.child("self_collision_samples").as_int_in(0, 100000000);
    if (c.has("seed")) s.seed = c.child("seed").as_uint64();
    with_context(c, [&] { s.validate(); });
  }

  // ------------------------------------------------------------------ world
  void read_frames(const YNode& f) {
    f.require_map();
    for (const std::string& name : f.keys()) {
      const YNode p = f.child(name);
      if (name.empty()) p.fail("frame names must not be empty");
      for (const auto& existing : gen.frames)
        if (existing.name == name) p.fail("frame '" + name + "' defined twice");
      gen.frames.push_back({name, io_detail::parse_pose(p)});
    }
  }

  // A link name (or the attached object's name) an obstacle may touch.
  void check_touch_name(const YNode& where, const std::string& name) const {
    if (sc.attached && sc.attached->name == name) return;
    (void)find_link(where, name);
  }

  void add_own_obstacle(const YNode& where, Obstacle o, int frame,
                        std::vector<std::string> touch_links) {
    for (const auto& e : gen.obstacles)
      if (e.obstacle.name == o.name) where.fail("obstacle '" + o.name + "' defined twice");
    with_context(where, [&] { validate_geometry(o.geometry, "obstacle '" + o.name + "'"); });
    for (const auto& l : touch_links) check_touch_name(where, l);
    gen.obstacles.push_back({std::move(o), frame, std::move(touch_links)});
  }

  void read_obstacles(const YNode& list) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YNode n = list.at(i);
      n.require_map();
      const int frame =
          n.has("frame") ? find_frame(n.child("frame"), n.child("frame").as_string()) : -1;
      if (n.has("moveit_scene")) {
        n.allow_keys({"moveit_scene", "frame", "prefix"});
        const YNode s = n.child("moveit_scene");
        const std::string path = io_detail::resolve_path(file, s.as_string());
        const Environment env = with_context(s, [&] { return load_planning_scene(path); });
        const std::string prefix = n.get_string("prefix", "");
        for (Obstacle o : env.obstacles) {
          std::vector<std::string> touch;
          for (const auto& a : env.allowed)
            if (a.obstacle == o.name) touch.push_back(a.link);
          o.name = prefix + o.name;
          add_own_obstacle(s, std::move(o), frame, std::move(touch));
        }
        continue;
      }
      n.allow_keys(
          {"name", "frame", "box", "sphere", "cylinder", "capsule", "pose", "touch_links"});
      Obstacle o;
      o.name = n.required("name").as_string();
      if (o.name.empty()) n.child("name").fail("obstacle names must not be empty");
      o.geometry = read_shape(n);
      if (n.has("pose")) o.geometry.X_LG = io_detail::parse_pose(n.child("pose"));
      std::vector<std::string> touch;
      if (n.has("touch_links")) {
        const YNode t = n.child("touch_links");
        touch = t.as_strings();
        for (std::size_t j = 0; j < touch.size(); ++j) check_touch_name(t.at(j), touch[j]);
      }
      add_own_obstacle(n, std::move(o), frame, std::move(touch));
    }
  }

  // ------------------------------------------------------------------ tasks
  // {min: [x, y, z], max: [x, y, z]} (the caller checks the keys).
  Box3 read_box(const YNode& n) const {
    Box3 b;
    b.lower = n.required("min").as_vec3();
    b.upper = n.required("max").as_vec3();
    for (int a = 0; a < 3; ++a)
      if (b.lower[a] > b.upper[a]) {
        std::ostringstream os;
        os << "min[" << a << "] = " << b.lower[a] << " > max[" << a << "] = " << b.upper[a];
        n.fail(os.str());
      }
    return b;
  }

  std::pair<double, double> read_range(const YNode& n) const {
    const auto v = n.as_doubles(2);
    if (v[0] > v[1]) {
      std::ostringstream os;
      os << "range [" << v[0] << ", " << v[1] << "] has lower > upper";
      n.fail(os.str());
    }
    return {v[0], v[1]};
  }

  VecX request_config(const YNode& where, const std::map<std::string, double>& values,
                      const std::string& what) const {
    NamedValues nv;
    for (const auto& [k, v] : values) nv.emplace_back(k, std::vector<double>{v});
    // MoveIt states list every joint of the robot (fingers too): only the group's are read.
    VecX q = config_from_names(where, nv, true, true);
    check_config(where, q, what);
    return q;
  }

  void check_request_group(const YNode& where, const MoveItMotionPlanRequest& r,
                           const std::string& path) const {
    if (!r.group_name.empty() && r.group_name != sc.group.name)
      where.fail(path + ": the request is for group '" + r.group_name +
                 "' but the scenario's group is '" + sc.group.name + "'");
  }

  QuerySpec read_query(const YNode& n, bool is_start) {
    n.require_map();
    QuerySpec q;
    q.key = n.path();
    const YNode kind_node = n.required("kind");
    const std::string kind = kind_node.as_string();
    if (kind == "config") {
      n.allow_keys({"kind", "values"});
      q.kind = QueryKind::kConfig;
      q.config = read_config_values(n.required("values"));
      check_config(n.child("values"), q.config, "the configuration");
    } else if (kind == "named") {
      n.allow_keys({"kind", "state", "srdf_group"});
      q.kind = QueryKind::kNamed;
      const YNode s = n.required("state");
      if (!srdf) s.fail("named states need 'robot.srdf'");
      q.state_name = s.as_string();
      const std::string group = n.get_string("srdf_group", sc.group.name);
      const SrdfGroupState* state = nullptr;
      std::vector<std::string> names;
      for (const auto& gs : srdf->group_states) {
        if (gs.group != group) continue;
        names.push_back(gs.name);
        if (gs.name == q.state_name) state = &gs;
      }
      if (state == nullptr) {
        const std::string guess = io_detail::closest_match(q.state_name, names);
        s.fail("no group_state '" + q.state_name + "' of SRDF group '" + group + "' in " +
               sc.srdf_path + (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
      }
      NamedValues nv;
      for (const auto& [joint, v] : state->values) nv.emplace_back(joint, v);
      q.config = config_from_names(s, nv, false, false);
      check_config(s, q.config, "group_state '" + q.state_name + "'");
    } else if (kind == "random_free") {
      n.allow_keys({"kind", "ee_region", "max_attempts"});
      q.kind = QueryKind::kRandomFree;
      if (n.has("ee_region")) {
        const YNode r = n.child("ee_region");
        r.allow_keys({"frame", "min", "max"});
        if (r.has("frame")) q.frame = find_frame(r.child("frame"), r.child("frame").as_string());
        q.region = read_box(r);
        q.has_region = true;
      }
      q.max_attempts =
          n.has("max_attempts") ? n.child("max_attempts").as_int_in(1, 100000000) : 10000;
    } else if (kind == "ee_target") {
      n.allow_keys({"kind", "frame", "position", "orientation", "orientation_tolerance",
                    "position_tolerance", "angle_tolerance", "ik_restarts", "ik_iterations",
                    "max_attempts"});
      q.kind = QueryKind::kEeTarget;
      if (n.has("frame")) q.frame = find_frame(n.child("frame"), n.child("frame").as_string());
      const YNode p = n.required("position");
      if (p.is_seq()) {
        q.region.lower = q.region.upper = p.as_vec3();
      } else {
        p.allow_keys({"min", "max"});
        q.region = read_box(p);
      }
      q.has_region = true;
      if (n.has("orientation")) {
        const YNode o = n.child("orientation");
        o.allow_keys({"rpy", "quaternion"});
        if (!io_detail::parse_rotation(o, q.R_FT)) o.fail("give 'rpy' or 'quaternion'");
        q.has_orientation = true;
        if (n.has("orientation_tolerance"))
          q.orientation_tolerance =
              n.child("orientation_tolerance").as_double_in(0.0, std::numbers::pi);
      } else if (n.has("orientation_tolerance")) {
        n.child("orientation_tolerance").fail("needs 'orientation'");
      }
      if (n.has("position_tolerance"))
        q.position_tolerance = n.child("position_tolerance").as_positive();
      if (n.has("angle_tolerance")) q.angle_tolerance = n.child("angle_tolerance").as_positive();
      q.ik_restarts =
          n.has("ik_restarts") ? n.child("ik_restarts").as_int_in(1, 100000) : q.ik_restarts;
      q.ik_iterations =
          n.has("ik_iterations") ? n.child("ik_iterations").as_int_in(1, 1000000) : q.ik_iterations;
      q.max_attempts = n.has("max_attempts") ? n.child("max_attempts").as_int_in(1, 10000000) : 200;
    } else if (kind == "moveit_request") {
      n.allow_keys({"kind", "file"});
      q.kind = QueryKind::kMoveItRequest;
      if (n.has("file")) {
        const YNode f = n.child("file");
        MoveItRequestSpec spec;
        spec.path = io_detail::resolve_path(file, f.as_string());
        const auto req = with_context(f, [&] { return load_motion_plan_request(spec.path); });
        check_request_group(f, req, spec.path);
        spec.start = request_config(f, req.start, spec.path + ": start_state");
        spec.goal = request_config(f, req.goal, spec.path + ": goal");
        q.request = static_cast<int>(gen.requests.size());
        gen.requests.push_back(std::move(spec));
      } else {
        q.request = -1;  // the task's problem; checked once problems are read
      }
    } else if (kind == "previous_goal") {
      n.allow_keys({"kind", "first"});
      if (!is_start)
        kind_node.fail("'previous_goal' is only for the start (and not inside 'choice')");
      q.kind = QueryKind::kPreviousGoal;
      const YNode f = n.required("first");
      auto first = std::make_shared<QuerySpec>(read_query(f, true));
      if (first->kind == QueryKind::kPreviousGoal)
        f.fail("the first start cannot itself be 'previous_goal'");
      q.first = std::move(first);
    } else if (kind == "choice") {
      n.allow_keys({"kind", "options", "weights"});
      q.kind = QueryKind::kChoice;
      const YNode opts = n.required("options");
      if (opts.size() == 0) opts.fail("no options");
      for (std::size_t i = 0; i < opts.size(); ++i) {
        auto o = std::make_shared<QuerySpec>(read_query(opts.at(i), false));
        q.options.push_back(std::move(o));
      }
      if (n.has("weights")) {
        const YNode w = n.child("weights");
        q.weights = w.as_doubles(q.options.size());
        for (std::size_t i = 0; i < q.weights.size(); ++i)
          if (!(q.weights[i] > 0.0)) w.at(i).fail("weights must be positive");
      } else {
        q.weights.assign(q.options.size(), 1.0);
      }
    } else {
      const std::vector<std::string> kinds = {"config",    "named",          "random_free",
                                              "ee_target", "moveit_request", "previous_goal",
                                              "choice"};
      const std::string guess = io_detail::closest_match(kind, kinds);
      kind_node.fail("unknown kind '" + kind +
                     "'; one of config, named, random_free, ee_target, moveit_request, "
                     "previous_goal, choice" +
                     (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
    }
    return q;
  }

  void read_problems(const YNode& p) {
    std::vector<std::pair<std::string, std::string>> files;  // (scene, request)
    if (p.is_map()) {
      p.allow_keys({"directory"});
      const YNode d = p.required("directory");
      const std::string dir = io_detail::resolve_path(file, d.as_string());
      std::error_code ec;
      if (!std::filesystem::is_directory(dir, ec)) d.fail("no directory " + dir);
      std::vector<std::string> scenes;
      for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
        const std::string n = e.path().filename().string();
        if (n.rfind("scene", 0) == 0 && e.path().extension() == ".yaml") scenes.push_back(n);
      }
      std::sort(scenes.begin(), scenes.end());
      for (const auto& s : scenes) {
        const std::string r = "request" + s.substr(5);
        const std::filesystem::path rp = std::filesystem::path(dir) / r;
        if (!std::filesystem::is_regular_file(rp, ec))
          d.fail("scene " + s + " has no matching " + r + " in " + dir);
        files.emplace_back((std::filesystem::path(dir) / s).string(), rp.string());
      }
      if (files.empty()) d.fail("no sceneNNNN.yaml files in " + dir);
    } else {
      for (std::size_t i = 0; i < p.size(); ++i) {
        const YNode e = p.at(i);
        e.allow_keys({"scene", "request"});
        files.emplace_back(io_detail::resolve_path(file, e.required("scene").as_string()),
                           io_detail::resolve_path(file, e.required("request").as_string()));
      }
      if (files.empty()) p.fail("the problem list is empty");
    }
    for (const auto& [scene, request] : files) {
      MoveItProblem prob;
      prob.scene_path = scene;
      prob.request_path = request;
      const MoveItPlanningScene ps =
          with_context(p, [&] { return load_moveit_planning_scene(scene); });
      // The scene's virtual joint places the robot; it must agree with the base pose.
      if (!ps.X_W_virtual.isApprox(base_pose(sc.model), 1e-9)) {
        std::ostringstream os;
        os << scene << ": robot_state.multi_dof_joint_state puts the robot base at ["
           << ps.X_W_virtual.translation().transpose() << "], the scenario's base_pose at ["
           << base_pose(sc.model).translation().transpose() << "] (or they differ in rotation)";
        p.fail(os.str());
      }
      prob.environment = ps.environment;
      const auto req = with_context(p, [&] { return load_motion_plan_request(request); });
      check_request_group(p, req, request);
      prob.start = request_config(p, req.start, request + ": start_state");
      prob.goal = request_config(p, req.goal, request + ": goal");
      for (const auto& a : prob.environment.allowed) check_touch_name(p, a.link);
      for (const auto& o : prob.environment.obstacles)
        for (const auto& own : gen.obstacles)
          if (own.obstacle.name == o.name)
            p.fail(scene + ": obstacle '" + o.name +
                   "' has the name of an obstacle of the "
                   "scenario file");
      gen.problems.push_back(std::move(prob));
    }
  }

  void read_motion(const YNode& n, std::vector<char>& moved_obstacle,
                   std::vector<char>& moved_frame) {
    n.allow_keys({"frame", "obstacles", "translation", "translation_frame", "yaw", "pivot",
                  "keep_free", "max_attempts"});
    ObstacleMotion m;
    m.key = n.path();
    const std::string what = n.one_of({"frame", "obstacles"});
    if (what == "frame") {
      const YNode f = n.child("frame");
      m.frame = find_frame(f, f.as_string());
      if (moved_frame[static_cast<std::size_t>(m.frame)]) f.fail("frame moved by two motions");
      moved_frame[static_cast<std::size_t>(m.frame)] = 1;
      m.pivot = gen.frames[static_cast<std::size_t>(m.frame)].X_WF.translation();
    } else {
      const YNode list = n.child("obstacles");
      if (list.size() == 0) list.fail("no obstacle listed");
      Vec3 centroid = Vec3::Zero();
      for (std::size_t i = 0; i < list.size(); ++i) {
        const int k = find_obstacle(list.at(i), list.at(i).as_string());
        if (moved_obstacle[static_cast<std::size_t>(k)])
          list.at(i).fail("obstacle moved by two motions");
        moved_obstacle[static_cast<std::size_t>(k)] = 1;
        m.obstacles.push_back(k);
        const PlacedObstacle& po = gen.obstacles[static_cast<std::size_t>(k)];
        const Iso3 X_WF =
            po.frame < 0 ? Iso3::Identity() : gen.frames[static_cast<std::size_t>(po.frame)].X_WF;
        centroid += (X_WF * po.obstacle.geometry.X_LG).translation();
      }
      m.pivot = centroid / static_cast<double>(list.size());
    }
    if (n.has("translation")) {
      const YNode t = n.child("translation");
      t.allow_keys({"x", "y", "z"});
      const char* axes[3] = {"x", "y", "z"};
      for (int a = 0; a < 3; ++a) {
        if (!t.has(axes[a])) continue;
        const auto [lo, hi] = read_range(t.child(axes[a]));
        m.translation.lower[a] = lo;
        m.translation.upper[a] = hi;
      }
    }
    if (n.has("translation_frame")) {
      const YNode f = n.child("translation_frame");
      m.translation_frame = find_frame(f, f.as_string());
    }
    if (n.has("yaw")) {
      const auto [lo, hi] = read_range(n.child("yaw"));
      m.yaw_lower = lo;
      m.yaw_upper = hi;
    }
    if (n.has("pivot")) {
      m.pivot = n.child("pivot").as_vec3();
      m.pivot_given = true;
    }
    if (n.has("keep_free")) {
      const YNode k = n.child("keep_free");
      for (std::size_t i = 0; i < k.size(); ++i) {
        const std::string s = k.at(i).as_string();
        if (s == "start")
          m.keep_free_start = true;
        else if (s == "goal")
          m.keep_free_goal = true;
        else
          k.at(i).fail("expected 'start' or 'goal', got '" + s + "'");
      }
    }
    if (n.has("max_attempts")) m.max_attempts = n.child("max_attempts").as_int_in(1, 10000000);
    gen.motions.push_back(std::move(m));
  }

  void read_tasks(const YNode& t) {
    t.allow_keys({"count", "start", "goal", "obstacle_motion", "problems", "validate"});
    gen.validate = t.get_bool("validate", true);
    if (t.has("problems")) read_problems(t.child("problems"));
    // Default length: one pass over the problems, else one task.
    gen.count = t.has("count") ? t.child("count").as_int_in(1, 100000000)
                               : std::max<int>(1, static_cast<int>(gen.problems.size()));
    gen.start = read_query(t.required("start"), true);
    gen.goal = read_query(t.required("goal"), false);
    std::vector<const QuerySpec*> all = {&gen.start, &gen.goal};
    for (std::size_t i = 0; i < all.size(); ++i) {
      const QuerySpec* q = all[i];
      if (q->first) all.push_back(q->first.get());
      for (const auto& o : q->options) all.push_back(o.get());
      if (q->kind == QueryKind::kMoveItRequest && q->request < 0 && gen.problems.empty())
        t.fail(q->key + ": 'moveit_request' without 'file' needs 'tasks.problems'");
    }
    std::vector<char> moved_obstacle(gen.obstacles.size(), 0);
    std::vector<char> moved_frame(gen.frames.size(), 0);
    if (t.has("obstacle_motion")) {
      const YNode list = t.child("obstacle_motion");
      for (std::size_t i = 0; i < list.size(); ++i)
        read_motion(list.at(i), moved_obstacle, moved_frame);
    }
    for (const auto& m : gen.motions) {
      const YNode where = t.child("obstacle_motion");
      if (m.keep_free_start && !gen.start.is_fixed())
        where.fail(m.key +
                   ": keep_free 'start' needs a start that does not depend on the "
                   "obstacles (config, named, moveit_request, previous_goal); a '" +
                   std::string(to_string(gen.start.kind)) + "' start is drawn free already");
      if (m.keep_free_goal && !gen.goal.is_fixed())
        where.fail(m.key +
                   ": keep_free 'goal' needs a goal that does not depend on the "
                   "obstacles; a '" +
                   std::string(to_string(gen.goal.kind)) + "' goal is drawn free already");
    }
  }

  // The nominal environment: problem 0's scene (if any) and the file's obstacles in their
  // frames' nominal poses.
  Environment nominal_environment() const {
    Environment env;
    if (!gen.problems.empty()) env = gen.problems.front().environment;
    for (const auto& po : gen.obstacles) {
      Obstacle o = po.obstacle;
      if (po.frame >= 0)
        o.geometry.X_LG = gen.frames[static_cast<std::size_t>(po.frame)].X_WF * o.geometry.X_LG;
      for (const auto& l : po.touch_links) env.allowed.push_back({o.name, l});
      env.obstacles.push_back(std::move(o));
    }
    return env;
  }

  Scenario parse(const YNode& root) {
    root.allow_keys({"name", "description", "seed", "robot", "collision", "frames", "obstacles",
                     "tasks", "agp"});
    sc.source = file;
    sc.name = root.get_string("name", std::filesystem::path(file).stem().string());
    sc.description = root.get_string("description", "");
    if (root.has("seed")) sc.default_seed = root.child("seed").as_uint64();
    read_robot(root.required("robot"));
    if (root.has("collision")) read_collision(root.child("collision"));
    if (root.has("frames")) read_frames(root.child("frames"));
    if (root.has("obstacles")) read_obstacles(root.child("obstacles"));
    read_tasks(root.required("tasks"));
    if (root.has("agp")) {
      const YNode agp = root.child("agp");
      agp.require_map();
      for (const std::string& key : agp.keys()) {
        const YNode v = agp.child(key);
        (void)v.as_double();  // a number (the message names the file and line)
        sc.agp_settings.push_back(key + "=" + v.as_string());
      }
    }
    sc.environment = nominal_environment();
    sc.task_count = gen.count;
    sc.generator = std::make_shared<const TaskGeneratorSpec>(std::move(gen));
    return std::move(sc);
  }
};

}  // namespace

Scenario load_scenario(const std::string& path) {
  Parser p;
  p.file = path;
  return p.parse(io_detail::load_yaml_file(path));
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name) {
  Parser p;
  p.file = source_name;
  return p.parse(io_detail::parse_yaml_string(yaml_text, source_name));
}

}  // namespace agp
