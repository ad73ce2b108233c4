// agp model: a first look at a robot. Loads a URDF (optionally with its SRDF and with the 3-DoF
// joints merged into ball joints) and prints its links, joints, limits, degrees of freedom and,
// when asked, one planning group.
//
//   agp model --urdf robot.urdf [--srdf robot.srdf] [--ball-joints]
//             [--group NAME | --chain FIRST LAST] [--json]

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "agp/core/error.hpp"
#include "agp/io/srdf.hpp"
#include "agp/io/urdf.hpp"
#include "agp/model/group.hpp"
#include "agp/model/humanoid.hpp"
#include "agp/model/kinematics.hpp"
#include "commands.hpp"

namespace agp::cli {

namespace {

struct ModelOptions {
  std::string urdf;
  std::string srdf;
  bool ball_joints = false;
  std::string group;
  std::vector<std::string> chain;
  bool json = false;
};

const char* geometry_name(GeometryType t) {
  switch (t) {
    case GeometryType::kBox:
      return "box";
    case GeometryType::kSphere:
      return "sphere";
    case GeometryType::kCylinder:
      return "cylinder";
    case GeometryType::kCapsule:
      return "capsule";
  }
  return "?";
}

nlohmann::json number(double x) {
  if (std::isfinite(x)) return x;
  return x > 0 ? "inf" : "-inf";  // JSON has no infinity
}

nlohmann::json vec(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}

nlohmann::json joint_json(const Joint& j, const Model& m) {
  nlohmann::json o;
  o["name"] = j.name;
  o["type"] = to_string(j.type);
  o["parent"] = m.link(j.parent_link).name;
  o["child"] = m.link(j.child_link).name;
  o["origin_xyz"] = vec(j.X_PJ.translation());
  if (j.nq > 0) o["q_index"] = j.q_index;
  if (j.type == JointType::kRevolute || j.type == JointType::kPrismatic ||
      j.type == JointType::kContinuous) {
    o["axis"] = vec(j.axis);
    o["lower"] = number(j.lower);
    o["upper"] = number(j.upper);
  }
  if (j.type == JointType::kBall) {
    const BallLimits& b = j.ball;
    o["twist_axis"] = vec(b.twist_axis);
    o["swing_axis1"] = vec(b.swing_axis1);
    o["swing_axis2"] = vec(b.swing_axis2);
    o["twist"] = {b.twist_lower, b.twist_upper};
    o["swing1"] = {b.swing1_lower, b.swing1_upper};
    o["swing2"] = {b.swing2_lower, b.swing2_upper};
    if (!j.merged_from.empty()) o["merged_from"] = j.merged_from;
  }
  if (j.velocity_limit > 0) o["velocity_limit"] = j.velocity_limit;
  return o;
}

std::string limits_text(const Joint& j) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(4);
  switch (j.type) {
    case JointType::kFixed:
      return "";
    case JointType::kContinuous:
      return "(-inf, inf)";
    case JointType::kBall:
      s << "twist [" << j.ball.twist_lower << ", " << j.ball.twist_upper << "] swing1 ["
        << j.ball.swing1_lower << ", " << j.ball.swing1_upper << "] swing2 [" << j.ball.swing2_lower
        << ", " << j.ball.swing2_upper << "]";
      return s.str();
    default:
      s << "[" << j.lower << ", " << j.upper << "]";
      return s.str();
  }
}

int run_model(const ModelOptions& o) {
  UrdfOptions uo;
  uo.merge_ball_joints = o.ball_joints;
  const Model m = load_urdf(o.urdf, uo);
  std::optional<Srdf> srdf;
  if (!o.srdf.empty()) srdf = load_srdf(o.srdf, m);

  std::optional<Group> group;
  if (!o.chain.empty()) {
    AGP_DEMAND(o.chain.size() == 2, "--chain takes FIRST LAST joint names");
    group = make_chain_group(m, o.chain[0] + ".." + o.chain[1], o.chain[0], o.chain[1]);
  } else if (!o.group.empty()) {
    if (srdf && srdf->find_group(o.group)) {
      group = make_srdf_group(m, *srdf, o.group);
    } else {
      bool humanoid = false;
      for (const auto& c : humanoid_groups()) humanoid = humanoid || c.name == o.group;
      AGP_DEMAND(humanoid, "group '"
                               << o.group << "' is neither in "
                               << (srdf ? "'" + o.srdf + "'" : std::string("an SRDF (none given)"))
                               << " nor a humanoid group (right_arm, right_arm_torso, left_arm, "
                                  "left_arm_torso)");
      group = make_humanoid_group(m, o.group);
    }
  }

  int counts[5] = {0, 0, 0, 0, 0};
  int geometry_counts[4] = {0, 0, 0, 0};
  for (int k = 1; k < m.num_links(); ++k) ++counts[static_cast<int>(m.joint(k).type)];
  for (const Link& l : m.links())
    for (const Geometry& g : l.collision) ++geometry_counts[static_cast<int>(g.type)];

  Iso3 X_WT = Iso3::Identity();
  if (group) {
    Data d(m);
    VecX q(group->nq);
    group->from_full(m, group->fixed_posture,
                     ConfigSpan(q.data(), static_cast<std::size_t>(q.size())));
    X_WT =
        end_effector_pose(m, *group, ConfigView(q.data(), static_cast<std::size_t>(q.size())), d);
  }

  if (o.json) {
    nlohmann::json out;
    out["name"] = m.name();
    out["source"] = m.source();
    out["ball_joints_merged"] = o.ball_joints;
    out["num_links"] = m.num_links();
    out["num_joints"] = m.num_links() - 1;
    out["nq"] = m.nq();
    out["nv"] = m.nv();
    out["root"] = m.link(0).name;
    nlohmann::json links = nlohmann::json::array();
    for (const Link& l : m.links()) {
      nlohmann::json lj;
      lj["name"] = l.name;
      nlohmann::json geoms = nlohmann::json::array();
      for (const Geometry& g : l.collision) geoms.push_back(geometry_name(g.type));
      lj["collision"] = geoms;
      links.push_back(lj);
    }
    out["links"] = links;
    nlohmann::json joints = nlohmann::json::array();
    for (int k = 1; k < m.num_links(); ++k) joints.push_back(joint_json(m.joint(k), m));
    out["joints"] = joints;
    if (srdf) {
      nlohmann::json s;
      for (const auto& g : srdf->groups) s["groups"][g.name] = g.joints;
      nlohmann::json states = nlohmann::json::array();
      for (const auto& st : srdf->group_states)
        states.push_back({{"group", st.group}, {"name", st.name}});
      s["group_states"] = states;
      s["disabled_collisions"] = srdf->disabled_collisions.size();
      out["srdf"] = s;
    }
    if (group) {
      nlohmann::json g;
      g["name"] = group->name;
      std::vector<std::string> names;
      for (const int k : group->joints) names.push_back(m.joint(k).name);
      g["joints"] = names;
      g["nq"] = group->nq;
      g["nv"] = group->nv;
      g["end_effector"] =
          group->end_effector.link >= 0 ? m.link(group->end_effector.link).name : "";
      g["end_effector_position_at_held_posture"] = vec(X_WT.translation());
      g["moving_links"] = moving_links(m, *group).size();
      out["group"] = g;
    }
    std::cout << out.dump(2) << "\n";
    return 0;
  }

  std::cout << "model '" << m.name() << "' from " << m.source()
            << (o.ball_joints ? " (3-DoF joints merged into ball joints)" : "") << "\n";
  std::cout << "  " << m.num_links() << " links (root '" << m.link(0).name << "'), "
            << m.num_links() - 1 << " joints: " << counts[1] << " revolute, " << counts[2]
            << " continuous, " << counts[3] << " prismatic, " << counts[4] << " ball, " << counts[0]
            << " fixed\n";
  std::cout << "  configuration: nq = " << m.nq() << ", nv = " << m.nv() << "\n";
  std::cout << "  collision geometry: boxes " << geometry_counts[0] << ", spheres "
            << geometry_counts[1] << ", cylinders " << geometry_counts[2] << ", capsules "
            << geometry_counts[3] << "\n";
  std::cout << "  joints:\n";
  std::size_t width = 4;
  for (int k = 1; k < m.num_links(); ++k) width = std::max(width, m.joint(k).name.size());
  for (int k = 1; k < m.num_links(); ++k) {
    const Joint& j = m.joint(k);
    std::cout << "    " << std::left << std::setw(static_cast<int>(width)) << j.name << "  "
              << std::setw(10) << to_string(j.type) << " " << m.link(j.parent_link).name << " -> "
              << m.link(k).name;
    const std::string lim = limits_text(j);
    if (!lim.empty()) std::cout << "  " << lim;
    std::cout << "\n";
  }
  if (srdf) {
    std::cout << "  SRDF " << o.srdf << ": " << srdf->groups.size() << " groups, "
              << srdf->group_states.size() << " group states, " << srdf->disabled_collisions.size()
              << " disabled collision pairs\n";
    for (const auto& g : srdf->groups) {
      std::cout << "    group '" << g.name << "':";
      for (const auto& n : g.joints) std::cout << " " << n;
      std::cout << "\n";
    }
  }
  if (group) {
    std::cout << "  group '" << group->name << "': " << group->joints.size()
              << " joints, nq = " << group->nq << ", nv = " << group->nv << ", "
              << moving_links(m, *group).size() << " moving links\n";
    for (const int k : group->joints)
      std::cout << "    " << m.joint(k).name << " (" << to_string(m.joint(k).type) << ")\n";
    if (group->end_effector.link >= 0) {
      const Vec3 p = X_WT.translation();
      std::cout << "  end effector '" << m.link(group->end_effector.link).name << "' at (" << p.x()
                << ", " << p.y() << ", " << p.z() << ") in the held posture\n";
    }
  }
  return 0;
}

}  // namespace

void add_model_command(CLI::App& app, Runner& run) {
  auto opts = std::make_shared<ModelOptions>();
  auto* sub =
      app.add_subcommand("model", "Summarise a robot model: links, joints, limits, DoF, a group");
  sub->add_option("--urdf", opts->urdf, "URDF file")->required()->check(CLI::ExistingFile);
  sub->add_option("--srdf", opts->srdf, "SRDF file (groups, states, disabled pairs)")
      ->check(CLI::ExistingFile);
  sub->add_flag("--ball-joints", opts->ball_joints,
                "Merge 3-DoF joints (three revolute joints on massless links) into ball joints");
  auto* group =
      sub->add_option("--group", opts->group, "Planning group: SRDF group or humanoid group name");
  auto* chain = sub->add_option("--chain", opts->chain,
                                "Planning group as the chain FIRST LAST (joint names)")
                    ->expected(2);
  group->excludes(chain);
  sub->add_flag("--json", opts->json, "Print JSON instead of text");
  sub->callback([&run, opts] { run = [opts]() -> int { return run_model(*opts); }; });
}

}  // namespace agp::cli
