#include "agp/io/srdf.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "agp/core/error.hpp"
#include "urdf_xml.hpp"

namespace agp {

namespace {

using io_detail::XmlElement;
using io_detail::XmlReader;

struct Resolver {
  const Model& model;
  const XmlReader& r;
  std::map<std::string, const XmlElement*> group_elements;
  std::map<std::string, std::set<int>> resolved;  // group -> link indices of its joints
  std::map<std::string, std::vector<std::string>> links;
  std::set<std::string> in_progress;

  int link(const XmlElement& e, const std::string& name, const std::string& ctx) const {
    const auto k = model.find_link(name);
    AGP_DEMAND(k.has_value(), r.where(e) << ctx << ": link '" << name << "' is not in model '"
                                         << model.name() << "'");
    return *k;
  }
  int joint(const XmlElement& e, const std::string& name, const std::string& ctx) const {
    const auto k = model.find_joint(name);
    AGP_DEMAND(k.has_value(), r.where(e) << ctx << ": joint '" << name << "' is not in model '"
                                         << model.name() << "'");
    return *k;
  }

  const std::set<int>& resolve(const std::string& name, const XmlElement& from) {
    if (auto it = resolved.find(name); it != resolved.end()) return it->second;
    const auto ge = group_elements.find(name);
    AGP_DEMAND(ge != group_elements.end(), r.where(from)
                                               << "group '" << name << "' is not defined");
    AGP_DEMAND(!in_progress.count(name),
               r.where(from) << "group '" << name << "' includes itself through its subgroups");
    in_progress.insert(name);
    const XmlElement& g = *ge->second;
    const std::string ctx = "group '" + name + "'";
    std::set<int> joints;
    std::vector<std::string> group_links;
    for (const XmlElement& c : g.children) {
      if (c.name == "link") {
        const int k = link(c, r.required(c, "name", ctx), ctx);
        if (k > 0) joints.insert(k);
        group_links.push_back(model.link(k).name);
      } else if (c.name == "joint") {
        joints.insert(joint(c, r.required(c, "name", ctx), ctx));
      } else if (c.name == "chain") {
        const std::string& base_name = r.required(c, "base_link", ctx);
        const std::string& tip_name = r.required(c, "tip_link", ctx);
        const int base = link(c, base_name, ctx);
        const int tip = link(c, tip_name, ctx);
        std::vector<int> path;
        int k = tip;
        for (; k != base && k > 0; k = model.parent_link(k)) path.push_back(k);
        AGP_DEMAND(k == base, r.where(c)
                                  << ctx << ": chain base_link '" << base_name
                                  << "' is not an ancestor of tip_link '" << tip_name << "'");
        joints.insert(path.begin(), path.end());
        group_links.push_back(base_name);
        for (auto it = path.rbegin(); it != path.rend(); ++it)
          group_links.push_back(model.link(*it).name);
      } else if (c.name == "group") {
        const std::string& sub = r.required(c, "name", ctx);
        const auto& s = resolve(sub, c);
        joints.insert(s.begin(), s.end());
        const auto& sl = links[sub];
        group_links.insert(group_links.end(), sl.begin(), sl.end());
      }
      // Other children (passive_joint inside a group, as in the Panda SRDF) carry no members.
    }
    in_progress.erase(name);
    links[name] = group_links;
    return resolved[name] = std::move(joints);
  }
};

std::vector<double> parse_values(const XmlReader& r, const XmlElement& e, const std::string& ctx) {
  const std::string& text = r.required(e, "value", ctx);
  std::istringstream ss(text);
  std::string tok;
  std::vector<double> v;
  while (ss >> tok) {
    double x = 0.0;
    AGP_DEMAND(io_detail::parse_finite_double(tok, x),
               r.where(e) << ctx << ": value is not finite numbers: '" << text << "'");
    v.push_back(x);
  }
  AGP_DEMAND(!v.empty(), r.where(e) << ctx << ": empty value");
  return v;
}

}  // namespace

const SrdfGroup* Srdf::find_group(const std::string& name) const {
  for (const auto& g : groups)
    if (g.name == name) return &g;
  return nullptr;
}

const SrdfGroupState* Srdf::find_group_state(const std::string& group,
                                             const std::string& name) const {
  for (const auto& s : group_states)
    if (s.group == group && s.name == name) return &s;
  return nullptr;
}

Srdf load_srdf_string(const std::string& xml, const std::string& source, const Model& model) {
  const XmlReader r(source);
  const XmlElement doc = io_detail::parse_xml(xml, source);
  AGP_DEMAND(doc.name == "robot", r.where(doc)
                                      << "root element is <" << doc.name << ">, expected <robot>");
  Srdf s;
  s.source = source;
  if (const std::string* n = doc.attribute("name")) s.robot_name = *n;
  Resolver res{model, r, {}, {}, {}, {}};
  std::vector<const XmlElement*> order;
  for (const XmlElement* g : doc.children_named("group")) {
    const std::string& name = r.required(*g, "name", "group");
    const auto [it, fresh] = res.group_elements.emplace(name, g);
    AGP_DEMAND(fresh, r.where(*g) << "group '" << name << "' defined twice (first at line "
                                  << it->second->line << ")");
    order.push_back(g);
  }
  for (const XmlElement* g : order) {
    const std::string& name = *g->attribute("name");
    const auto& members = res.resolve(name, *g);
    SrdfGroup sg;
    sg.name = name;
    for (const int k : members) sg.joints.push_back(model.joint(k).name);
    sg.links = res.links[name];
    s.groups.push_back(std::move(sg));
  }
  for (const XmlElement& e : doc.children) {
    if (e.name == "group_state") {
      SrdfGroupState st;
      st.name = r.required(e, "name", "group_state");
      st.group = r.required(e, "group", "group_state '" + st.name + "'");
      const std::string ctx = "group_state '" + st.name + "' of group '" + st.group + "'";
      AGP_DEMAND(res.group_elements.count(st.group),
                 r.where(e) << ctx << ": group '" << st.group << "' is not defined");
      for (const XmlElement* j : e.children_named("joint")) {
        const std::string& jn = r.required(*j, "name", ctx);
        const int k = res.joint(*j, jn, ctx);
        std::vector<double> v = parse_values(r, *j, ctx + ", joint '" + jn + "'");
        const Joint& mj = model.joint(k);
        const bool merged_component = mj.type == JointType::kBall && jn != mj.name;
        const std::size_t expected = merged_component ? 1u : static_cast<std::size_t>(mj.nq);
        AGP_DEMAND(mj.nq == 0 || v.size() == expected,
                   r.where(*j) << ctx << ": joint '" << jn << "' takes " << expected
                               << " value(s), got " << v.size());
        if (mj.nq == 0)
          continue;  // a fixed joint (e.g. a finger fixed in this URDF): no coordinate
        st.values.emplace_back(jn, std::move(v));
      }
      s.group_states.push_back(std::move(st));
    } else if (e.name == "disable_collisions") {
      SrdfDisabledCollision d;
      d.link1 = r.required(e, "link1", "disable_collisions");
      d.link2 = r.required(e, "link2", "disable_collisions");
      const std::string ctx = "disable_collisions '" + d.link1 + "'/'" + d.link2 + "'";
      res.link(e, d.link1, ctx);
      res.link(e, d.link2, ctx);
      if (const std::string* reason = e.attribute("reason")) d.reason = *reason;
      s.disabled_collisions.push_back(std::move(d));
    } else if (e.name == "end_effector") {
      SrdfEndEffector ee;
      ee.name = r.required(e, "name", "end_effector");
      const std::string ctx = "end_effector '" + ee.name + "'";
      ee.group = r.required(e, "group", ctx);
      ee.parent_link = r.required(e, "parent_link", ctx);
      if (const std::string* pg = e.attribute("parent_group")) ee.parent_group = *pg;
      AGP_DEMAND(res.group_elements.count(ee.group),
                 r.where(e) << ctx << ": group '" << ee.group << "' is not defined");
      AGP_DEMAND(ee.parent_group.empty() || res.group_elements.count(ee.parent_group),
                 r.where(e) << ctx << ": parent_group '" << ee.parent_group << "' is not defined");
      res.link(e, ee.parent_link, ctx);
      s.end_effectors.push_back(std::move(ee));
    } else if (e.name == "passive_joint") {
      const std::string& jn = r.required(e, "name", "passive_joint");
      res.joint(e, jn, "passive_joint");
      s.passive_joints.push_back(jn);
    }
    // virtual_joint, link_sphere_approximations, ...: not used by agp.
  }
  return s;
}

Srdf load_srdf(const std::string& path, const Model& model) {
  return load_srdf_string(io_detail::read_text_file(path, "SRDF"), path, model);
}

Group make_srdf_group(const Model& model, const Srdf& srdf, const std::string& group_name) {
  const SrdfGroup* g = srdf.find_group(group_name);
  AGP_DEMAND(g != nullptr, srdf.source << ": no group '" << group_name << "'");
  Group group = make_group(model, group_name, g->joints);
  for (const SrdfEndEffector& ee : srdf.end_effectors) {
    if (ee.parent_group == group_name) {
      set_end_effector(model, group, ee.parent_link, Iso3::Identity(), ee.name);
      break;
    }
  }
  return group;
}

std::vector<std::pair<int, int>> disabled_collision_pairs(const Model& model, const Srdf& srdf) {
  std::vector<std::pair<int, int>> out;
  for (const auto& d : srdf.disabled_collisions) {
    const auto a = model.find_link(d.link1);
    const auto b = model.find_link(d.link2);
    AGP_DEMAND(a && b, srdf.source << ": disabled pair '" << d.link1 << "'/'" << d.link2
                                   << "' names a link not in model '" << model.name() << "'");
    out.emplace_back(std::min(*a, *b), std::max(*a, *b));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace agp
